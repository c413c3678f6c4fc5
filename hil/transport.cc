#include "hil/transport.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "engine/core/errors.h"
#include "hil/quadsim_hil.h"

namespace quadsim {
namespace {

constexpr size_t kMaxDatagram = QSHL_MAX_MESSAGE_BYTES;

std::string errnoText() { return std::strerror(errno); }

sockaddr_in toSockaddr(const HostPort& hp) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(hp.port);
  inet_pton(AF_INET, hp.host.c_str(), &a.sin_addr);
  return a;
}

enum class Readiness { kTimeout, kReadable, kHungUp };

// Waits until fd is readable or timeout_s passes. kHungUp: poll reports a hang-up or an
// error (the other end is gone; poll would return at once again).
Readiness waitReadable(int fd, double timeout_s) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration<double>(std::max(0.0, timeout_s));
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
    const int ms = left <= 0 ? 0 : static_cast<int>(std::ceil(left * 1000));
    const int r = poll(&p, 1, ms);
    if (r == 0) return Readiness::kTimeout;
    // A hung-up tty reports POLLHUP (with POLLIN too) although reads return nothing; the
    // caller reads before it waits, so bytes still there are never left behind.
    if (r > 0) return (p.revents & (POLLHUP | POLLERR | POLLNVAL)) ? Readiness::kHungUp : Readiness::kReadable;
    // EINTR: wait again for what is left of the timeout, not the whole of it.
    if (errno != EINTR) throw RuntimeFailure("poll: " + errnoText());
  }
}

speed_t baudConstant(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 576000: return B576000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 2000000: return B2000000;
  }
  throw RuntimeFailure("unsupported baud rate " + std::to_string(baud));
}

}  // namespace

UdpSocket::UdpSocket(const HostPort& local) {
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw RuntimeFailure("udp socket: " + errnoText());
  const sockaddr_in a = toSockaddr(local);
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) != 0) {
    const std::string why = errnoText();
    close(fd_);
    throw RuntimeFailure("cannot bind udp " + local.str() + ": " + why);
  }
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) close(fd_);
}

void UdpSocket::setPeer(const HostPort& peer) {
  const sockaddr_in a = toSockaddr(peer);
  last_from_.assign(reinterpret_cast<const uint8_t*>(&a), reinterpret_cast<const uint8_t*>(&a) + sizeof(a));
  peer_ = peer;
  has_peer_ = true;
}

void UdpSocket::answerLastSender() {
  if (last_from_.size() != sizeof(sockaddr_in)) return;
  sockaddr_in a;
  std::memcpy(&a, last_from_.data(), sizeof(a));
  char host[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &a.sin_addr, host, sizeof(host));
  peer_ = HostPort{host, ntohs(a.sin_port)};
  has_peer_ = true;
}

void UdpSocket::send(const uint8_t* data, size_t n) {
  if (!has_peer_) return;
  const sockaddr_in a = toSockaddr(peer_);
  // A full socket buffer or an ICMP "port unreachable" from a peer not yet started is a lost
  // datagram, as on any real link: the exchange's timeout deals with it.
  (void)sendto(fd_, data, n, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&a), sizeof(a));
}

Received UdpSocket::receive(std::vector<uint8_t>* msg, double timeout_s) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration<double>(std::max(0.0, timeout_s));
  msg->resize(kMaxDatagram);
  for (;;) {
    sockaddr_in from{};
    socklen_t from_len = sizeof(from);
    const ssize_t n = recvfrom(fd_, msg->data(), msg->size(), MSG_DONTWAIT | MSG_TRUNC,
                               reinterpret_cast<sockaddr*>(&from), &from_len);
    if (n >= 0) {
      last_from_.assign(reinterpret_cast<const uint8_t*>(&from),
                        reinterpret_cast<const uint8_t*>(&from) + sizeof(from));
      if (static_cast<size_t>(n) > kMaxDatagram) {
        msg->clear();
        return Received::kOversized;
      }
      msg->resize(static_cast<size_t>(n));
      return Received::kMessage;
    }
    // ECONNREFUSED: an earlier datagram met a closed port (ICMP); not a message.
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR && errno != ECONNREFUSED)
      throw RuntimeFailure("udp receive: " + errnoText());
    const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (left <= 0 || waitReadable(fd_, left) == Readiness::kTimeout) {
      if (Clock::now() >= deadline) {
        msg->clear();
        return Received::kNothing;
      }
    }
  }
}

std::string UdpSocket::peerName() const { return "udp " + peer_.str(); }

HostPort UdpSocket::local() const {
  sockaddr_in a{};
  socklen_t len = sizeof(a);
  getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
  char host[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &a.sin_addr, host, sizeof(host));
  return HostPort{host, ntohs(a.sin_port)};
}

SerialPort::SerialPort(const std::string& device, int baud, StreamFraming framing)
    : name_(device), framer_(framing) {
  fd_ = open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw RuntimeFailure("cannot open serial device " + device + ": " + errnoText());
  configure(baud);
  // Whatever the device received or buffered before this run is not part of it.
  tcflush(fd_, TCIOFLUSH);
}

SerialPort::SerialPort(int fd, const std::string& name, int baud, StreamFraming framing)
    : fd_(fd), name_(name), framer_(framing) {
  configure(baud);
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) close(fd_);
}

void SerialPort::configure(int baud) {
  // The constructor throws on failure, so no destructor will close the descriptor: close
  // it here, whatever fails.
  auto fail = [this](const std::string& what) {
    close(fd_);
    fd_ = -1;
    throw RuntimeFailure(what);
  };
  termios t{};
  if (tcgetattr(fd_, &t) != 0) fail("serial device " + name_ + " is not a terminal: " + errnoText());
  speed_t speed = B0;
  try {
    speed = baudConstant(baud);
  } catch (const RuntimeFailure& e) {
    fail(std::string(e.what()) + " for " + name_);
  }
  cfmakeraw(&t);  // no echo, no line editing, no CR/LF translation, 8 bits
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB | PARENB);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  cfsetispeed(&t, speed);
  cfsetospeed(&t, speed);
  if (tcsetattr(fd_, TCSANOW, &t) != 0) fail("tcsetattr " + name_ + ": " + errnoText());
  fcntl(fd_, F_SETFL, fcntl(fd_, F_GETFL) | O_NONBLOCK);
}

void SerialPort::send(const uint8_t* data, size_t n) {
  size_t done = 0;
  int spins = 0;
  while (done < n) {
    const ssize_t w = write(fd_, data + done, n - done);
    if (w > 0) {
      done += static_cast<size_t>(w);
      continue;
    }
    // EIO: the other end of a pty is closed (a cable pulled): the message is lost, as on
    // UDP, and the exchange's timeout deals with it.
    if (w < 0 && errno == EIO) return;
    if (w < 0 && errno != EAGAIN && errno != EINTR) throw RuntimeFailure("serial write " + name_ + ": " + errnoText());
    // Output buffer full (nobody reading): wait a little, then give the message up.
    pollfd p{fd_, POLLOUT, 0};
    if (poll(&p, 1, 10) <= 0 && ++spins > 10) return;
  }
}

void StreamFramer::drop(size_t n) {
  garbage_ += n;
  rx_.erase(rx_.begin(), rx_.begin() + static_cast<long>(n));
}

bool StreamFramer::extract(std::vector<uint8_t>* msg) {
  return framing_ == StreamFraming::kAscii ? extractAscii(msg) : extractFramed(msg);
}

bool StreamFramer::extractAscii(std::vector<uint8_t>* msg) {
  for (;;) {
    const auto start = std::find(rx_.begin(), rx_.end(), static_cast<uint8_t>('$'));
    drop(static_cast<size_t>(start - rx_.begin()));
    if (rx_.empty()) return false;
    const auto end = std::find(rx_.begin(), rx_.end(), static_cast<uint8_t>('\n'));
    const auto next = std::find(rx_.begin() + 1, end, static_cast<uint8_t>('$'));
    if (next != end) {  // a sentence cut short by the start of another
      drop(static_cast<size_t>(next - rx_.begin()));
      continue;
    }
    // Longer than the longest sentence (+ "\r\n"): garbage, whether its end has come or not,
    // so that how reads cut the stream does not change what comes out.
    const size_t line_bytes = static_cast<size_t>(end - rx_.begin()) + (end == rx_.end() ? 0 : 1);
    if (line_bytes > QSHL_ASCII_MAX_LINE + 2) {
      drop(1);
      continue;
    }
    if (end == rx_.end()) return false;
    msg->assign(rx_.begin(), end + 1);
    rx_.erase(rx_.begin(), end + 1);
    return true;
  }
}

namespace {

constexpr uint8_t kMagic[4] = {'Q', 'S', 'H', 'L'};

// Index of the first magic that starts in [from, limit) of rx (the magic itself may run
// past limit), or SIZE_MAX.
size_t findMagic(const std::vector<uint8_t>& rx, size_t from, size_t limit) {
  const size_t stop = std::min(rx.size(), limit + 3);
  if (from >= stop) return SIZE_MAX;
  const auto it = std::search(rx.begin() + static_cast<long>(from), rx.begin() + static_cast<long>(stop),
                              kMagic, kMagic + 4);
  return it == rx.begin() + static_cast<long>(stop) ? SIZE_MAX : static_cast<size_t>(it - rx.begin());
}

// Whether the bytes from some k in [from, limit) to the end of rx are a proper prefix of
// the magic (one that more bytes may complete).
bool magicMayStartIn(const std::vector<uint8_t>& rx, size_t from, size_t limit) {
  for (size_t k = from; k < limit; ++k) {
    const size_t have = rx.size() - k;
    if (have < 4 && std::equal(rx.begin() + static_cast<long>(k), rx.end(), kMagic)) return true;
  }
  return false;
}

// The length field of a header at p (8 bytes readable), or 0 when no message can be that
// long or short. Any version: a frame of another version with a good CRC is a message,
// for the parser to count as bad_version.
size_t announcedLength(const uint8_t* p) {
  const size_t length = static_cast<size_t>(p[6]) | (static_cast<size_t>(p[7]) << 8);
  return length < QSHL_HEADER_BYTES + QSHL_CRC_BYTES || length > QSHL_MAX_MESSAGE_BYTES ? 0 : length;
}

bool crcHolds(const uint8_t* p, size_t length) {
  const uint8_t* q = p + length - QSHL_CRC_BYTES;
  return qshl_get_u32(&q) == qshl_crc32(p, length - QSHL_CRC_BYTES);
}

}  // namespace

bool StreamFramer::extractFramed(std::vector<uint8_t>* msg) {
  for (;;) {
    // Sync on the magic; keep the last 3 bytes when none is found (a magic may be arriving).
    const size_t start = findMagic(rx_, 0, rx_.size());
    drop(start == SIZE_MAX ? rx_.size() - std::min<size_t>(rx_.size(), 3) : start);
    if (rx_.size() < 8) return false;
    const size_t length = announcedLength(rx_.data());
    if (length == 0) {  // not a header: a magic inside other bytes
      drop(1);
      continue;
    }
    // Another magic inside the candidate: where the stream may really go on.
    const size_t inner = findMagic(rx_, 1, length);
    if (rx_.size() < length) {
      // Incomplete. If a complete frame with a good CRC already starts at a later magic,
      // this candidate's length is wrong (damaged, or the magic was in other bytes):
      // resynchronise now rather than wait for bytes that may not come. Resume at the
      // first magic inside the candidate, as a complete candidate with a bad CRC would, so
      // the candidates before the good frame count the same however reads cut the stream.
      bool resynchronise = false;
      for (size_t j = inner; j != SIZE_MAX && !resynchronise; j = findMagic(rx_, j + 1, rx_.size())) {
        if (rx_.size() - j < 8) break;
        const size_t n = announcedLength(rx_.data() + j);
        resynchronise = n != 0 && j + n <= rx_.size() && crcHolds(rx_.data() + j, n);
      }
      if (!resynchronise) return false;
      drop(inner);
      continue;
    }
    const bool good = crcHolds(rx_.data(), length);
    // A bad CRC with no other magic inside, at this version: a frame with damaged bytes,
    // not a mis-sync; the parser counts it (bad_crc). Otherwise skip one byte and resync.
    // Whether a magic starts in the candidate's last 3 bytes is only known once the bytes
    // after it are here: until then, wait (the frame is not good either way).
    if (!good && inner == SIZE_MAX && magicMayStartIn(rx_, length - 3, length)) return false;
    if (good || (inner == SIZE_MAX && rx_[4] == QSHL_VERSION)) {
      msg->assign(rx_.begin(), rx_.begin() + static_cast<long>(length));
      rx_.erase(rx_.begin(), rx_.begin() + static_cast<long>(length));
      return true;
    }
    drop(1);
  }
}

Received SerialPort::receive(std::vector<uint8_t>* msg, double timeout_s) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration<double>(std::max(0.0, timeout_s));
  uint8_t buf[4096];
  for (;;) {
    if (framer_.extract(msg)) return Received::kMessage;
    const ssize_t n = read(fd_, buf, sizeof(buf));
    if (n > 0) {
      framer_.append(buf, static_cast<size_t>(n));
      continue;
    }
    // n == 0 is "nothing there" in raw mode (VMIN = VTIME = 0) but also what a hung-up
    // line reads; EIO: the other end of a pty is closed. Neither is an error: silence.
    const int err = n < 0 ? errno : 0;
    if (n < 0 && err != EAGAIN && err != EINTR && err != EIO)
      throw RuntimeFailure("serial read " + name_ + ": " + errnoText());
    const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (left <= 0) {
      msg->clear();
      return Received::kNothing;
    }
    // A closed peer makes poll() report POLLHUP at once, every time: sleep a little
    // instead of spinning, until the timeout or until bytes come again.
    const bool hung_up = err == EIO || waitReadable(fd_, left) == Readiness::kHungUp;
    if (hung_up) {
      pollfd none{-1, 0, 0};
      poll(&none, 0, std::max(1, static_cast<int>(std::min(left, 0.01) * 1000)));
    }
  }
}

int openPtyMaster(std::string* slave_path) {
  const int fd = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) throw RuntimeFailure("posix_openpt: " + errnoText());
  if (grantpt(fd) != 0 || unlockpt(fd) != 0) {
    close(fd);
    throw RuntimeFailure("grantpt/unlockpt: " + errnoText());
  }
  const char* name = ptsname(fd);
  if (name == nullptr) {
    close(fd);
    throw RuntimeFailure("ptsname: " + errnoText());
  }
  *slave_path = name;
  return fd;
}

std::unique_ptr<Transport> openLinkTransport(const LinkConfig& c) {
  if (c.transport == LinkTransport::kSerial)
    return std::make_unique<SerialPort>(
        c.device, c.baud, c.protocol == LinkProtocol::kAscii ? StreamFraming::kAscii : StreamFraming::kFramed);
  auto udp = std::make_unique<UdpSocket>(c.bind);
  udp->setPeer(c.peer);
  return udp;
}

}  // namespace quadsim
