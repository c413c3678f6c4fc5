#include "engine/config/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "engine/core/errors.h"

namespace quadsim {
namespace {

// What a file that is not a regular one is, for the message.
const char* kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a plain file";
}

[[noreturn]] void failOpen(const std::string& path, int error) {
  // A missing file keeps the short message the CLI has always given.
  if (error == ENOENT) throw InputError(path, 0, "", "cannot open file");
  throw InputError(path, 0, "", std::string("cannot open file (").append(std::strerror(error)).append(")"));
}

// "is 20000000 bytes" or "grows": the problem before the limit.
[[noreturn]] void failTooBig(const std::string& path, const std::string& problem, uint64_t max_bytes,
                             const std::string& what) {
  throw InputError(path, 0, "", problem + ", more than the " + describeBytes(max_bytes) + " a " + what + " may have");
}

// The file opened without blocking (O_NONBLOCK: opening a FIFO without a writer returns at
// once) and checked to be regular and small enough; closed by the destructor.
class CheckedFile {
 public:
  CheckedFile(const std::string& path, uint64_t max_bytes, const std::string& what) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) failOpen(path, errno);
    struct stat st{};
    if (::fstat(fd_, &st) != 0) failOpen(path, errno);
    if (!S_ISREG(st.st_mode))
      throw InputError(path, 0, "", std::string("not a regular file (").append(kindOf(st.st_mode)).append(")"));
    if (static_cast<uint64_t>(st.st_size) > max_bytes)
      failTooBig(path, "is " + std::to_string(st.st_size) + " bytes", max_bytes, what);
  }
  ~CheckedFile() { ::close(fd_); }
  CheckedFile(const CheckedFile&) = delete;
  CheckedFile& operator=(const CheckedFile&) = delete;
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
};

}  // namespace

std::string describeBytes(uint64_t bytes) {
  if (bytes >= (uint64_t{1} << 30) && bytes % (uint64_t{1} << 30) == 0)
    return std::to_string(bytes >> 30) + " GiB";
  if (bytes >= (uint64_t{1} << 20) && bytes % (uint64_t{1} << 20) == 0)
    return std::to_string(bytes >> 20) + " MiB";
  if (bytes >= (uint64_t{1} << 10) && bytes % (uint64_t{1} << 10) == 0)
    return std::to_string(bytes >> 10) + " KiB";
  return std::to_string(bytes) + " bytes";
}

std::string readInputFile(const std::string& path, uint64_t max_bytes, const std::string& what) {
  const CheckedFile file(path, max_bytes, what);
  // Read to the end but never past the limit: a file that grows (or a /proc file, whose
  // size reads 0) is still bounded.
  std::string text;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(file.fd(), buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      throw InputError(path, 0, "", std::string("cannot read file (").append(std::strerror(errno)).append(")"));
    if (n == 0) break;
    if (text.size() + static_cast<size_t>(n) > max_bytes)
      throw InputError(path, 0, "", "is longer than the " + describeBytes(max_bytes) + " a " + what + " may have");
    text.append(buf, static_cast<size_t>(n));
  }
  return text;
}

void checkInputFile(const std::string& path, uint64_t max_bytes, const std::string& what) {
  const CheckedFile file(path, max_bytes, what);
}

}  // namespace quadsim
