// Helpers of the real-time tests: a loopback UDP receiver on an ephemeral port.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace quadsim::test {

/// A UDP socket bound to 127.0.0.1 on a free port the kernel picks.
class UdpReceiver {
 public:
  UdpReceiver() {
    fd_ = socket(AF_INET, SOCK_DGRAM, 0);
    if (fd_ < 0) throw std::runtime_error("socket");
    const int buf = 4 << 20;
    setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &buf, sizeof(buf));
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    if (bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0) throw std::runtime_error("bind");
    socklen_t len = sizeof(a);
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
  }
  ~UdpReceiver() { close(fd_); }
  UdpReceiver(const UdpReceiver&) = delete;
  UdpReceiver& operator=(const UdpReceiver&) = delete;

  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  /// Every datagram waiting now (the sender has finished), in arrival order.
  std::vector<std::vector<uint8_t>> drain(int wait_ms = 200) {
    std::vector<std::vector<uint8_t>> out;
    for (;;) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, wait_ms) <= 0) break;
      std::vector<uint8_t> d(65536);
      const ssize_t n = recv(fd_, d.data(), d.size(), 0);
      if (n < 0) break;
      d.resize(static_cast<size_t>(n));
      out.push_back(std::move(d));
      wait_ms = 50;
    }
    return out;
  }

 private:
  int fd_ = -1;
  uint16_t port_ = 0;
};

}  // namespace quadsim::test
