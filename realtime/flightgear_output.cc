#include "realtime/flightgear_output.h"

#include <cmath>
#include <sstream>

#include "engine/core/errors.h"

namespace quadsim {

FlightGearOutput::FlightGearOutput(const FlightGearOutputConfig& c, const GeodeticPoint& home,
                                   double physics_rate_hz)
    : frame_(home), sender_(c.peer, c.where), ticks_per_packet_(physics_rate_hz / c.rate_hz) {
  if (!(c.rate_hz > 0) || c.rate_hz > physics_rate_hz) {
    std::ostringstream msg;
    msg << "rate " << c.rate_hz << " Hz must be positive and at most the physics rate " << physics_rate_hz << " Hz";
    throw InputError(c.where, 0, "outputs.flightgear.rate_hz", msg.str());
  }
}

bool FlightGearOutput::due(int64_t tick) const { return tick >= dueTick(next_packet_); }

int64_t FlightGearOutput::dueTick(int64_t packet) const {
  // Packet j is due at the first tick at or after j / rate_hz (exact when the rate divides
  // the physics rate; otherwise spaced by one tick more or less, never drifting).
  return static_cast<int64_t>(std::ceil(static_cast<double>(packet) * ticks_per_packet_ - 1e-6));
}

void FlightGearOutput::observe(int64_t tick, const FgVehicleState& state) {
  if (!due(tick)) return;
  while (dueTick(next_packet_) <= tick) ++next_packet_;
  const auto packet = encodeFgNetFdm(fgNetFdmFromState(state, frame_));
  sender_.send(packet);
}

}  // namespace quadsim
