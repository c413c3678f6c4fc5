#include "realtime/udp_sender.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "engine/core/errors.h"

namespace quadsim {

void parseHostPort(const std::string& text, const std::string& what, std::string* host, uint16_t* port) {
  const auto colon = text.rfind(':');
  const std::string port_text = colon == std::string::npos ? "" : text.substr(colon + 1);
  if (colon == std::string::npos || colon == 0 || port_text.empty() || port_text.size() > 5 ||
      port_text.find_first_not_of("0123456789") != std::string::npos || std::stoul(port_text) == 0 ||
      std::stoul(port_text) > 65535)
    throw InputError(what, 0, "", "expected host:port (port 1..65535), got \"" + text + "\"");
  *host = text.substr(0, colon);
  *port = static_cast<uint16_t>(std::stoul(port_text));
}

UdpSender::UdpSender(const std::string& host_port, const std::string& what) {
  std::string host;
  uint16_t port = 0;
  parseHostPort(host_port, what, &host, &port);
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (rc != 0 || found == nullptr)
    throw InputError(what, 0, "", "cannot resolve host \"" + host + "\": " + gai_strerror(rc));
  std::memcpy(&peer_, found->ai_addr, sizeof(peer_));
  freeaddrinfo(found);
  peer_.sin_port = htons(port);
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw RuntimeFailure(what + ": cannot open a UDP socket: " + std::strerror(errno));
}

UdpSender::~UdpSender() {
  if (fd_ >= 0) close(fd_);
}

bool UdpSender::send(std::span<const uint8_t> data) {
  const ssize_t n = sendto(fd_, data.data(), data.size(), 0, reinterpret_cast<const sockaddr*>(&peer_), sizeof(peer_));
  if (n == static_cast<ssize_t>(data.size())) {
    ++sent_;
    return true;
  }
  ++failed_;
  return false;
}

}  // namespace quadsim
