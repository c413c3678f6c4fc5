#include "hil/link_counters.h"

#include <algorithm>
#include <cmath>

namespace quadsim {
namespace {

double percentile(std::vector<float> v, double p) {
  if (v.empty()) return 0;
  const auto k = static_cast<size_t>(std::min<double>(static_cast<double>(v.size() - 1),
                                                      std::floor(p * static_cast<double>(v.size()))));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

}  // namespace

nlohmann::json LinkCounters::toJson() const {
  nlohmann::json j = {
      {"states_sent", states_sent},
      {"exchanges", exchanges},
      {"commands_accepted", commands_accepted},
      {"timeouts", timeouts},
      {"failsafe_applied", failsafe_applied},
      {"peer_lost", peer_lost},
      {"lost_exchanges", lost_exchanges},
      {"dropped_total", dropped()},
      {"dropped",
       {{"wrong_size", wrong_size},
        {"truncated", truncated},
        {"oversized", oversized},
        {"bad_magic", bad_magic},
        {"bad_version", bad_version},
        {"bad_crc", bad_crc},
        {"bad_type", bad_type},
        {"bad_count", bad_count},
        {"nan", nan},
        {"out_of_range", out_of_range},
        {"duplicate", duplicate},
        {"late", late},
        {"reordered", reordered}}},
      {"garbage_bytes", garbage_bytes},
      {"injected",
       {{"loss", injected_loss},
        {"delay", injected_delay},
        {"corrupt", injected_corrupt},
        {"duplicate", injected_duplicate}}},
  };
  if (!rtt_us.empty()) {
    j["rtt_p50_us"] = percentile(rtt_us, 0.5);
    j["rtt_p99_us"] = percentile(rtt_us, 0.99);
    j["rtt_max_us"] = *std::max_element(rtt_us.begin(), rtt_us.end());
  }
  return j;
}

}  // namespace quadsim
