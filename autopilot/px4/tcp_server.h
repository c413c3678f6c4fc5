// The TCP server side of PX4's simulator link: quadsim listens on 127.0.0.1:4560 + instance
// and PX4's simulator_mavlink connects as the one client (it never reconnects). A byte
// stream; MAVLink framing is the caller's.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace quadsim {

class TcpServer {
 public:
  /// Listens on 127.0.0.1:port. Throws RuntimeFailure when the port cannot be bound (in
  /// use: another quadsim or simulator on this instance).
  explicit TcpServer(uint16_t port);
  ~TcpServer();
  TcpServer(const TcpServer&) = delete;
  TcpServer& operator=(const TcpServer&) = delete;

  /// Waits up to timeout_s (wall clock) for the client; true once it is connected.
  bool accept(double timeout_s);
  bool connected() const { return client_fd_ >= 0; }
  /// True once the client closed its end (or the connection failed).
  bool peerClosed() const { return closed_; }

  /// Writes all of `bytes` (waits while the socket is full). A closed peer: nothing is sent.
  void send(const std::vector<uint8_t>& bytes);
  /// Appends what arrives within timeout_s (0: only what is there already) to `out`;
  /// returns the number of bytes read, 0 on timeout or once the peer closed.
  size_t receive(std::vector<uint8_t>* out, double timeout_s);

  uint16_t port() const { return port_; }
  uint64_t bytesSent() const { return sent_; }
  uint64_t bytesReceived() const { return received_; }

 private:
  void closeClient();

  uint16_t port_;
  int listen_fd_ = -1;
  int client_fd_ = -1;
  bool closed_ = false;
  uint64_t sent_ = 0;
  uint64_t received_ = 0;
};

}  // namespace quadsim
