// Fuzz target: the ASCII HIL sentences (hil/quadsim_hil.h): qshl_ascii_parse_seq on "$CMD"
// (quadsim's side, 1..QSHL_MAX_MOTORS throttles) and "$STA" (the flight computer's side, 10
// numbers). Input: the first byte picks the motor count, the rest is the line. Contract: one
// of the qshl_result codes; an accepted command with throttles in [0, 1] formats back
// (qshl_ascii_format_command) to a sentence that parses to the same seq and throttles.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_support.h"
#include "hil/quadsim_hil.h"

namespace {

constexpr const char* kTarget = "hil_ascii";

bool isResult(int r) { return r >= QSHL_OK && r <= QSHL_ERR_RANGE; }

void roundTrip(uint32_t seq, const double* f, unsigned n_motors) {
  using quadsim::fuzz::require;
  float sigma[QSHL_MAX_MOTORS];
  for (unsigned i = 0; i < n_motors; ++i) {
    if (!(f[i] >= 0 && f[i] <= 1)) return;  // the controller refuses it (nan, out_of_range)
    sigma[i] = static_cast<float>(f[i]);
  }
  char line[QSHL_ASCII_MAX_LINE + 3];
  const size_t n = qshl_ascii_format_command(line, sizeof(line), seq, sigma, n_motors);
  require(n > 0, kTarget, "an accepted command does not format");
  uint32_t seq2 = 0;
  double g[QSHL_MAX_MOTORS];
  require(qshl_ascii_parse_seq(line, n, "CMD", &seq2, g, n_motors) == QSHL_OK && seq2 == seq, kTarget,
          "a formatted command does not parse back: " + std::string(line, n));
  for (unsigned i = 0; i < n_motors; ++i)
    require(std::fabs(g[i] - sigma[i]) <= 5e-7, kTarget, "a throttle changed in the round trip");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using quadsim::fuzz::require;
  if (size == 0) return 0;
  const unsigned n_motors = 1u + data[0] % QSHL_MAX_MOTORS;
  const char* line = reinterpret_cast<const char*>(data + 1);
  const size_t n = size - 1;

  uint32_t seq = 0;
  double f[10];
  const int r = qshl_ascii_parse_seq(line, n, "CMD", &seq, f, n_motors);
  require(isResult(r), kTarget, "CMD result " + std::to_string(r));
  if (r == QSHL_OK) roundTrip(seq, f, n_motors);
  const int rs = qshl_ascii_parse_seq(line, n, "STA", &seq, f, 10);
  require(isResult(rs), kTarget, "STA result " + std::to_string(rs));
  require(!(r == QSHL_OK && rs == QSHL_OK), kTarget, "a line accepted as both CMD and STA");
  return 0;
}
