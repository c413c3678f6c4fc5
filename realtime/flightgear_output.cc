#include "realtime/flightgear_output.h"

#include <cmath>
#include <sstream>

#include "engine/errors.h"

namespace quadsim {

FlightGearOutput::FlightGearOutput(const FlightGearOutputConfig& c, const GeodeticPoint& home,
                                   double physics_rate_hz)
    : frame_(home), sender_(c.peer, c.where) {
  const double ratio = physics_rate_hz / c.rate_hz;
  per_packet_ = std::llround(ratio);
  if (!(c.rate_hz > 0) || per_packet_ < 1 || std::abs(ratio - static_cast<double>(per_packet_)) > 1e-9 * ratio) {
    std::ostringstream msg;
    msg << "rate " << c.rate_hz << " Hz must divide the physics rate " << physics_rate_hz << " Hz";
    throw InputError(c.where, 0, "outputs.flightgear.rate_hz", msg.str());
  }
}

void FlightGearOutput::observe(int64_t tick, const FgVehicleState& state) {
  if (tick % per_packet_ != 0) return;
  const auto packet = encodeFgNetFdm(fgNetFdmFromState(state, frame_));
  sender_.send(packet);
}

}  // namespace quadsim
