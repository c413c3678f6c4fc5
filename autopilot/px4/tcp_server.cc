#include "autopilot/px4/tcp_server.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "engine/core/errors.h"

namespace quadsim {
namespace {

int pollMs(double timeout_s) {
  if (timeout_s <= 0) return 0;
  return static_cast<int>(std::min(std::ceil(timeout_s * 1000.0), 2.0e9));
}

}  // namespace

TcpServer::TcpServer(uint16_t port) : port_(port) {
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) throw RuntimeFailure(std::string("px4: socket: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0 || ::listen(listen_fd_, 1) != 0) {
    const std::string why = std::strerror(errno);
    ::close(listen_fd_);
    listen_fd_ = -1;
    throw RuntimeFailure("px4: cannot listen on tcp 127.0.0.1:" + std::to_string(port) + ": " + why +
                         " (another simulator on this PX4 instance? choose another controller.instance)");
  }
}

TcpServer::~TcpServer() {
  closeClient();
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

void TcpServer::closeClient() {
  if (client_fd_ >= 0) ::close(client_fd_);
  client_fd_ = -1;
}

bool TcpServer::accept(double timeout_s) {
  if (client_fd_ >= 0) return true;
  pollfd p{listen_fd_, POLLIN, 0};
  if (::poll(&p, 1, pollMs(timeout_s)) <= 0) return false;
  const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
  if (fd < 0) return false;
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
  client_fd_ = fd;
  // One client: the listening socket is not needed any more (PX4 never reconnects).
  ::close(listen_fd_);
  listen_fd_ = -1;
  return true;
}

void TcpServer::send(const std::vector<uint8_t>& bytes) {
  size_t done = 0;
  while (client_fd_ >= 0 && done < bytes.size()) {
    const ssize_t n = ::send(client_fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
    if (n > 0) {
      done += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      pollfd p{client_fd_, POLLOUT, 0};
      ::poll(&p, 1, 100);
      continue;
    }
    closed_ = true;
    closeClient();
  }
  sent_ += done;
}

size_t TcpServer::receive(std::vector<uint8_t>* out, double timeout_s) {
  if (client_fd_ < 0) return 0;
  pollfd p{client_fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, pollMs(timeout_s));
  if (r <= 0) return 0;
  uint8_t buf[4096];
  const ssize_t n = ::recv(client_fd_, buf, sizeof(buf), MSG_DONTWAIT);
  if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
    closed_ = true;
    closeClient();
    return 0;
  }
  if (n < 0) return 0;
  out->insert(out->end(), buf, buf + n);
  received_ += static_cast<uint64_t>(n);
  return static_cast<size_t>(n);
}

}  // namespace quadsim
