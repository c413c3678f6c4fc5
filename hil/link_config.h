// The `controller: {type: external, link: {...}}` block of a scenario (DESIGN.md §6): how
// quadsim talks to an external flight controller. Validated once, immutable afterwards.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/config/config_node.h"

namespace quadsim {

enum class LinkTransport { kUdp, kSerial };
enum class LinkProtocol { kRaw, kFramed, kAscii };
enum class LinkFailsafe { kHold, kCut };

/// A host:port pair (IPv4 dotted quad or "localhost").
struct HostPort {
  std::string host = "127.0.0.1";
  uint16_t port = 0;
  std::string str() const { return host + ":" + std::to_string(port); }
};

struct LinkConfig {
  LinkTransport transport = LinkTransport::kUdp;
  LinkProtocol protocol = LinkProtocol::kRaw;
  HostPort peer{"127.0.0.1", 9002};  // where quadsim sends (udp)
  HostPort bind{"127.0.0.1", 0};     // where quadsim receives (udp); port 0 = any free port
  double rate_hz = 500;              // exchanges per simulated second; divides the physics rate
  bool lockstep = true;              // wait for the answer to each state
  double timeout_s = 0.5;            // wall-clock wait for an answer before the failsafe
  LinkFailsafe failsafe = LinkFailsafe::kHold;
  double startup_timeout_s = 10;     // wall-clock wait for the peer's first answer
  std::string device;                // serial
  int baud = 921600;                 // serial
};

/// Parses `link:` (a null node gives the defaults). Throws InputError naming the key.
LinkConfig parseLinkConfig(const ConfigNode& link);

/// "127.0.0.1:9002" -> HostPort; throws InputError at `where` when malformed.
HostPort parseHostPort(const std::string& text, const ConfigNode& where);
/// A `failsafe:` key: hold or cut (InputError at the node otherwise).
LinkFailsafe parseFailsafe(const ConfigNode& node);
/// A `channels:` key of an autopilot link: one whole 1-based output channel per rotor
/// (1..max_channel), no channel twice. `output` names one of the firmware's outputs in
/// messages ("servo channel", "PX4 output"). InputError at the node or entry otherwise.
std::vector<int> parseChannelMap(const ConfigNode& node, size_t n_rotors, int max_channel, const std::string& output);

const char* toString(LinkProtocol p);
const char* toString(LinkTransport t);

}  // namespace quadsim
