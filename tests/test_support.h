// Helpers the test suites share: a temporary folder and whole-file reads and writes.
#pragma once

#include <stdlib.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace quadsim::test {

/// A fresh, empty folder under the system temp dir, removed with everything in it when the
/// test ends.
class TempDir {
 public:
  TempDir() {
    std::string templ = (std::filesystem::temp_directory_path() / "quadsim_test_XXXXXX").string();
    if (mkdtemp(templ.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = templ;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string str(const std::string& child) const { return (path_ / child).string(); }

 private:
  std::filesystem::path path_;
};

inline std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Writes `text` to `p`, creating its folder if needed.
inline void writeFile(const std::filesystem::path& p, const std::string& text) {
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary);
  out << text;
}

/// Single-quotes an argument for /bin/sh.
inline std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct Result {
  int exit_code = -1;  // 128 + signal when the program was killed
  std::string out;
  std::string err;
};

#if defined(QUADSIM_BINARY) && defined(QUADSIM_SOURCE_DIR)
/// Runs `quadsim ARGS...` with the source tree as working directory (so relative paths like
/// scenarios/open_loop_hop.yaml name the shipped files), stdout and stderr captured.
inline Result quadsim(const std::vector<std::string>& args) {
  TempDir capture;
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.
  std::string cmd = "cd ";
  cmd.append(shellQuote(QUADSIM_SOURCE_DIR)).append(" && ").append(shellQuote(QUADSIM_BINARY));
  for (const std::string& a : args) cmd.append(" ").append(shellQuote(a));
  cmd.append(" >").append(shellQuote(capture.str("out")));
  cmd.append(" 2>").append(shellQuote(capture.str("err")));
  const int status = std::system(cmd.c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = readFile(capture.path() / "out");
  r.err = readFile(capture.path() / "err");
  return r;
}
#endif

}  // namespace quadsim::test
