// What happened on a HIL link: messages exchanged, dropped (by reason), faults injected,
// failsafes, round-trip times. Reported as the `link` object of summary.json.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

namespace quadsim {

struct LinkCounters {
  uint64_t states_sent = 0;  // state messages sent (a startup resend counts too)
  uint64_t exchanges = 0;    // controller periods that sent a new state
  uint64_t commands_accepted = 0;
  uint64_t timeouts = 0;     // exchanges that ended without an accepted answer
  uint64_t failsafe_applied = 0;
  // Times the peer was given up for lost (no accepted answer for startup_timeout_s in a
  // row; free-running too), and (lockstep) exchanges then sent without waiting for one.
  uint64_t peer_lost = 0;
  uint64_t lost_exchanges = 0;
  // Dropped messages, by reason.
  uint64_t wrong_size = 0;   // raw: not 4 N bytes
  uint64_t truncated = 0;
  uint64_t oversized = 0;
  uint64_t bad_magic = 0;
  uint64_t bad_version = 0;
  uint64_t bad_crc = 0;      // framed CRC-32 or ASCII checksum
  uint64_t bad_type = 0;
  uint64_t bad_count = 0;    // wrong motor count or malformed fields
  uint64_t nan = 0;
  uint64_t out_of_range = 0;
  uint64_t duplicate = 0;    // answers a state already answered
  uint64_t late = 0;         // answers a state whose exchange is over
  uint64_t reordered = 0;    // older than an answer already accepted (free-running)
  uint64_t garbage_bytes = 0;  // serial bytes outside any message
  // Faults injected by the scenario's link faults (faults/link_fault.h) on received messages.
  uint64_t injected_loss = 0;
  uint64_t injected_delay = 0;
  uint64_t injected_corrupt = 0;
  uint64_t injected_duplicate = 0;
  std::vector<float> rtt_us;  // wall-clock send -> accepted answer, lockstep only

  uint64_t dropped() const {
    return wrong_size + truncated + oversized + bad_magic + bad_version + bad_crc + bad_type +
           bad_count + nan + out_of_range + duplicate + late + reordered;
  }
  nlohmann::json toJson() const;
};

}  // namespace quadsim
