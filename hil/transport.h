// Byte transports of the HIL link (DESIGN.md §6): a UDP socket, and a serial device or
// pseudo-terminal in termios raw mode that cuts the byte stream into framed messages or
// ASCII lines. Plain POSIX: poll(2) waits, nothing else runs in the background.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hil/link_config.h"

namespace quadsim {

enum class Received {
  kNothing,    // the wait ended without a message
  kMessage,    // *msg holds one datagram / frame / line
  kOversized,  // a datagram longer than the largest message; discarded
};

class Transport {
 public:
  virtual ~Transport() = default;
  /// Sends one message (a datagram, or bytes on the stream). Never blocks for long.
  virtual void send(const uint8_t* data, size_t n) = 0;
  /// Waits up to timeout_s of wall time (0: only what is already there) for one message.
  virtual Received receive(std::vector<uint8_t>* msg, double timeout_s) = 0;
  /// "udp 127.0.0.1:9002" / "serial /dev/pts/3": the peer, for messages.
  virtual std::string peerName() const = 0;
  /// Bytes of a stream that were not part of any message (0 for UDP).
  virtual uint64_t garbageBytes() const { return 0; }
};

/// A bound UDP socket. The simulator sends to its configured peer; quadsim-fc answers the
/// address the last datagram came from.
class UdpSocket : public Transport {
 public:
  /// Binds `local` (port 0: a free port); throws RuntimeFailure naming the address.
  explicit UdpSocket(const HostPort& local);
  ~UdpSocket() override;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  void setPeer(const HostPort& peer);
  void send(const uint8_t* data, size_t n) override;
  Received receive(std::vector<uint8_t>* msg, double timeout_s) override;
  std::string peerName() const override;
  /// The address actually bound (its port when 0 was asked).
  HostPort local() const;
  /// After receive(): where the last message came from; answering it sets the peer.
  void answerLastSender();

 private:
  int fd_ = -1;
  HostPort peer_;
  bool has_peer_ = false;
  std::vector<uint8_t> last_from_;  // sockaddr_in of the last sender
};

/// How a byte stream is cut into messages.
enum class StreamFraming { kFramed, kAscii };

/// Cuts a byte stream into framed messages or ASCII lines (docs/hil-protocol.md, "Over
/// serial"). Framed: a candidate starts at the magic and is accepted only when its CRC
/// holds over the length it announces; a candidate that fails is dropped one byte at a
/// time (garbage) and the search restarts at the next magic, so a damaged length field
/// never swallows the good frames after it. A CRC failure that cannot be a mis-sync (no
/// other magic inside the candidate, this version) is handed on for the parser to count
/// as bad_crc.
class StreamFramer {
 public:
  explicit StreamFramer(StreamFraming framing) : framing_(framing) {}
  void append(const uint8_t* data, size_t n) { rx_.insert(rx_.end(), data, data + n); }
  /// One complete message out of the bytes appended so far; false when none is complete.
  bool extract(std::vector<uint8_t>* msg);
  /// Bytes that were not part of any message.
  uint64_t garbageBytes() const { return garbage_; }

 private:
  bool extractFramed(std::vector<uint8_t>* msg);
  bool extractAscii(std::vector<uint8_t>* msg);
  void drop(size_t n);

  StreamFraming framing_;
  std::vector<uint8_t> rx_;
  uint64_t garbage_ = 0;
};

/// A serial device or pty: termios raw mode, 8N1, no flow control, at `baud`.
class SerialPort : public Transport {
 public:
  /// Opens and configures `device`; throws RuntimeFailure naming it.
  SerialPort(const std::string& device, int baud, StreamFraming framing);
  /// Adopts an open descriptor (one end of a pty pair) and configures it.
  SerialPort(int fd, const std::string& name, int baud, StreamFraming framing);
  ~SerialPort() override;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  void send(const uint8_t* data, size_t n) override;
  Received receive(std::vector<uint8_t>* msg, double timeout_s) override;
  std::string peerName() const override { return "serial " + name_; }
  uint64_t garbageBytes() const override { return framer_.garbageBytes(); }

 private:
  void configure(int baud);

  int fd_ = -1;
  std::string name_;
  StreamFramer framer_;
};

/// Opens a pseudo-terminal master (posix_openpt); returns its fd and the slave's path.
int openPtyMaster(std::string* slave_path);

/// The simulator's side of a link configuration.
std::unique_ptr<Transport> openLinkTransport(const LinkConfig& config);

}  // namespace quadsim
