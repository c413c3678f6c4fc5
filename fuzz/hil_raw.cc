// Fuzz target: the raw HIL protocol's decoders (hil/quadsim_hil.h, the FlightGear rig's
// layout). Input: the first byte picks the motor count (1..QSHL_MAX_MOTORS), the rest is the
// datagram. qshl_raw_parse_command's contract: wrong sizes are QSHL_ERR_TRUNCATED or
// _OVERSIZED, QSHL_OK only for finite throttles in [0, 1], which pack back to the same
// bytes; qshl_raw_parse_state takes any 36 bytes.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "fuzz/fuzz_support.h"
#include "hil/quadsim_hil.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using quadsim::fuzz::require;
  constexpr const char* kTarget = "hil_raw";
  if (size == 0) return 0;
  const unsigned n_motors = 1u + data[0] % QSHL_MAX_MOTORS;
  const uint8_t* msg = data + 1;
  const size_t n = size - 1;

  float sigma[QSHL_MAX_MOTORS];
  const int r = qshl_raw_parse_command(msg, n, n_motors, sigma);
  if (n != 4u * n_motors) {
    require(r == QSHL_ERR_TRUNCATED || r == QSHL_ERR_OVERSIZED, kTarget, "a command of the wrong size not refused for it");
  } else {
    require(r == QSHL_OK || r == QSHL_ERR_NAN || r == QSHL_ERR_RANGE, kTarget, "raw command result " + std::to_string(r));
  }
  if (r == QSHL_OK) {
    uint8_t again[4 * QSHL_MAX_MOTORS];
    for (unsigned i = 0; i < n_motors; ++i)
      require(std::isfinite(sigma[i]) && sigma[i] >= 0.0f && sigma[i] <= 1.0f, kTarget, "accepted a throttle outside [0, 1]");
    require(qshl_raw_pack_command(sigma, n_motors, again) == n && std::memcmp(again, msg, n) == 0, kTarget,
            "an accepted command packs to other bytes");
  }
  if (n == QSHL_RAW_STATE_BYTES) {
    float state[QSHL_RAW_STATE_FLOATS];
    uint8_t again[QSHL_RAW_STATE_BYTES];
    qshl_raw_parse_state(msg, state);
    qshl_raw_pack_state(state, again);
    require(std::memcmp(again, msg, n) == 0, kTarget, "a state packs to other bytes");
  }
  return 0;
}
