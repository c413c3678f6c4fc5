// Streams the flight to FlightGear (DESIGN.md §6 interop outputs): one native-fdm packet
// every N physics ticks (by simulation time, not the wall clock), over UDP.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "engine/core/geodetic.h"
#include "realtime/flightgear_state.h"
#include "realtime/udp_sender.h"

namespace quadsim {

/// `outputs: {flightgear: {peer: host:port, rate_hz: 30}}` or `--flightgear host:port`.
struct FlightGearOutputConfig {
  std::string peer;     // where FlightGear listens (its --native-fdm port)
  double rate_hz = 30;  // packets per second of simulated time, at most the physics rate
  std::string where;    // "file:line" or "--flightgear", for messages
};

class FlightGearOutput {
 public:
  /// Throws InputError when the rate exceeds the physics rate or the peer is bad.
  FlightGearOutput(const FlightGearOutputConfig& config, const GeodeticPoint& home, double physics_rate_hz);

  /// Whether a packet is due at this tick (packet j at the first tick >= j / rate_hz).
  bool due(int64_t tick) const;
  /// Sends the state of this tick when a packet is due; ticks must not decrease.
  void observe(int64_t tick, const FgVehicleState& state);

  int64_t sent() const { return sender_.sent(); }
  int64_t failed() const { return sender_.failed(); }

 private:
  LocalEnuFrame frame_;
  UdpSender sender_;
  int64_t dueTick(int64_t packet) const;
  double ticks_per_packet_;
  int64_t next_packet_ = 0;
};

}  // namespace quadsim
