// A UDP socket that sends datagrams to one peer (`host:port`), never blocking the loop.
#pragma once

#include <netinet/in.h>

#include <cstdint>
#include <span>
#include <string>

namespace quadsim {

/// Splits "host:port" (IPv4 host name or address); throws InputError on `what` otherwise.
void parseHostPort(const std::string& text, const std::string& what, std::string* host, uint16_t* port);

class UdpSender {
 public:
  /// Resolves `host:port` (IPv4); throws InputError naming `what` if it does not resolve.
  UdpSender(const std::string& host_port, const std::string& what);
  ~UdpSender();
  UdpSender(const UdpSender&) = delete;
  UdpSender& operator=(const UdpSender&) = delete;

  /// Sends one datagram; false (and counted) when the kernel refused it.
  bool send(std::span<const uint8_t> data);
  int64_t sent() const { return sent_; }
  int64_t failed() const { return failed_; }

 private:
  int fd_ = -1;
  sockaddr_in peer_{};
  int64_t sent_ = 0;
  int64_t failed_ = 0;
};

}  // namespace quadsim
