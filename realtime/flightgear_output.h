// Streams the flight to FlightGear (DESIGN.md §6 interop outputs): one native-fdm packet
// every N physics ticks (by simulation time, not the wall clock), over UDP.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "engine/geodetic.h"
#include "realtime/flightgear_state.h"
#include "realtime/udp_sender.h"

namespace quadsim {

/// `outputs: {flightgear: {peer: host:port, rate_hz: 30}}` or `--flightgear host:port`.
struct FlightGearOutputConfig {
  std::string peer;     // where FlightGear listens (its --native-fdm port)
  double rate_hz = 30;  // must divide the physics rate
  std::string where;    // "file:line" or "--flightgear", for messages
};

class FlightGearOutput {
 public:
  /// Throws InputError when the rate does not divide the physics rate or the peer is bad.
  FlightGearOutput(const FlightGearOutputConfig& config, const GeodeticPoint& home, double physics_rate_hz);

  /// Sends the state of tick k when a packet is due (k a multiple of the send period).
  void observe(int64_t tick, const FgVehicleState& state);

  int64_t sent() const { return sender_.sent(); }
  int64_t failed() const { return sender_.failed(); }
  int64_t ticksPerPacket() const { return per_packet_; }

 private:
  LocalEnuFrame frame_;
  UdpSender sender_;
  int64_t per_packet_ = 1;
};

}  // namespace quadsim
