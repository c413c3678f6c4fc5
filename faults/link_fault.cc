#include "faults/link_fault.h"

#include <cmath>

namespace quadsim {

LinkFaultModel::LinkFaultModel(uint64_t scenario_seed, double dt_s, std::string name)
    : source_(scenario_seed, std::move(name)), dt_s_(dt_s) {}

PacketDecision LinkFaultModel::decide(const LinkFaultConfig& c, size_t packet_bytes) {
  const double u_drop = source_.uniform();
  const double u_corrupt = source_.uniform();
  const double u_where = source_.uniform();
  const double u_dup = source_.uniform();
  PacketDecision d;
  d.drop = u_drop * 100.0 < c.loss_pct;
  d.delay_ticks = std::llround(c.delay_s / dt_s_);
  if (d.drop) return d;
  if (packet_bytes > 0 && u_corrupt * 100.0 < c.corrupt_pct) {
    // One uniform picks byte and mask: 255 * bytes equally likely (byte, mask 1..255) pairs.
    const auto pick = static_cast<uint64_t>(u_where * 255.0 * static_cast<double>(packet_bytes));
    d.corrupt = true;
    d.corrupt_byte = static_cast<size_t>(pick / 255);
    d.corrupt_xor = static_cast<uint8_t>(pick % 255 + 1);
  }
  d.duplicate = u_dup * 100.0 < c.duplicate_pct;
  return d;
}

void applyCorruption(const PacketDecision& d, std::vector<uint8_t>* packet) {
  if (!d.corrupt || d.corrupt_byte >= packet->size()) return;
  (*packet)[d.corrupt_byte] ^= d.corrupt_xor;
}

}  // namespace quadsim
