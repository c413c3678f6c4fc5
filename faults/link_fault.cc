#include "faults/link_fault.h"

#include <cmath>
#include <string>

namespace quadsim {

LinkFaultModel::LinkFaultModel(uint64_t scenario_seed, double dt_s, std::string name)
    : source_(scenario_seed, std::move(name)), dt_s_(dt_s) {}

PacketDecision LinkFaultModel::decide(const LinkFaultConfig& c, size_t packet_bytes) {
  double u[4];
  for (double& x : u) x = source_.uniform();  // drop, corrupt, byte and mask, duplicate
  return fromUniforms(c, packet_bytes, u);
}

PacketDecision LinkFaultModel::decideKeyed(const LinkFaultConfig& c, size_t packet_bytes, uint64_t key) const {
  // A stream of its own per key: a SplitMix64 generator seeded with componentSeed of the
  // link's seed and the key; each output's top 53 bits are a uniform in [0, 1).
  const uint64_t seed = componentSeed(source_.seed(), "packet " + std::to_string(key));
  double u[4];
  for (uint64_t i = 0; i < 4; ++i)
    u[i] = static_cast<double>(splitmix64(seed + i * 0x9e3779b97f4a7c15ULL) >> 11) * 0x1.0p-53;
  return fromUniforms(c, packet_bytes, u);
}

PacketDecision LinkFaultModel::fromUniforms(const LinkFaultConfig& c, size_t packet_bytes, const double u[4]) const {
  const double u_drop = u[0], u_corrupt = u[1], u_where = u[2], u_dup = u[3];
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
