// What a controller's link (HIL, an autopilot in another process) has exchanged so far:
// the link metrics (link_failsafe_pct, link_timeouts) are made of it.
#pragma once

#include <cstdint>

namespace quadsim {

/// A link's counts so far; all 0 for a built-in controller, which has no link.
struct LinkTotals {
  uint64_t exchanges = 0;           // controller periods that sent a state
  uint64_t failsafe_exchanges = 0;  // of those, the ones that ended on the failsafe
  uint64_t timeouts = 0;            // lockstep: exchanges without an accepted answer;
                                    // free-running: silences longer than timeout_s
  // An autopilot's ground-station link: commands it refused (a final answer other than
  // ACCEPTED, a parameter it kept) or never answered (metric commands_refused).
  uint64_t commands_refused = 0;
};

}  // namespace quadsim
