// HIL link faults (DESIGN.md §4, §6): per-packet decisions for a link that drops, corrupts,
// duplicates or delays packets, drawn from the link's own seeded stream (STYLE.md 7).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/noise.h"

namespace quadsim {

/// The link's fault state at one tick (all active link faults composed).
struct LinkFaultConfig {
  double loss_pct = 0;       // chance a packet is dropped [0, 100]
  double corrupt_pct = 0;    // chance one byte of a delivered packet is altered
  double duplicate_pct = 0;  // chance a delivered packet is delivered twice
  double delay_s = 0;        // added latency

  bool any() const { return loss_pct > 0 || corrupt_pct > 0 || duplicate_pct > 0 || delay_s > 0; }
};

/// What happens to one packet.
struct PacketDecision {
  bool drop = false;
  bool corrupt = false;
  size_t corrupt_byte = 0;      // index into the packet (when corrupt)
  uint8_t corrupt_xor = 0;      // non-zero mask XORed into that byte (when corrupt)
  bool duplicate = false;
  int64_t delay_ticks = 0;      // round(delay_s / dt)
};

class LinkFaultModel {
 public:
  /// Stream name "fault.link" by default, seeded from the scenario seed.
  LinkFaultModel(uint64_t scenario_seed, double dt_s, std::string name = "fault.link");

  /// Decides the fate of one packet of `packet_bytes` bytes. Always consumes exactly four
  /// uniforms (drop, corrupt, byte and mask, duplicate) so the stream position depends only
  /// on the number of packets, not on the percentages.
  PacketDecision decide(const LinkFaultConfig& config, size_t packet_bytes);
  /// The same decision drawn from four uniforms that depend only on the stream's seed and
  /// `key` (which packet of the run this is, e.g. the exchange it answers), not on how many
  /// packets came before: packets that come or not with wall-clock timing do not shift
  /// the decisions on the others. The stream itself is not advanced.
  PacketDecision decideKeyed(const LinkFaultConfig& config, size_t packet_bytes, uint64_t key) const;

  const NoiseSource& source() const { return source_; }

 private:
  PacketDecision fromUniforms(const LinkFaultConfig& c, size_t packet_bytes, const double u[4]) const;

  NoiseSource source_;
  double dt_s_;
};

/// Applies a decision's corruption to a packet (no-op unless decision.corrupt).
void applyCorruption(const PacketDecision& decision, std::vector<uint8_t>* packet);

}  // namespace quadsim
