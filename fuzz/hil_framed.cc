// Fuzz target: the framed HIL protocol's decoders (hil/quadsim_hil.h): qshl_message_type,
// qshl_parse_command (quadsim's side) and qshl_parse_state (the flight computer's side).
// Their contract: any bytes give one of the qshl_result codes; QSHL_OK only for a message
// whose counts are in range (a command's throttles finite and in [0, 1]) and that packs back
// to the same bytes (a command's three reserved bytes aside, which the parser skips).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "fuzz/fuzz_support.h"
#include "hil/quadsim_hil.h"

namespace {

constexpr const char* kTarget = "hil_framed";

bool isResult(int r) { return r >= QSHL_OK && r <= QSHL_ERR_RANGE; }

void checkCommand(const uint8_t* data, size_t size) {
  using quadsim::fuzz::require;
  qshl_command c;
  const int r = qshl_parse_command(data, size, &c);
  require(isResult(r), kTarget, "qshl_parse_command returned " + std::to_string(r));
  if (r != QSHL_OK) return;
  require(c.n_motors >= 1 && c.n_motors <= QSHL_MAX_MOTORS, kTarget, "command n_motors out of range");
  for (unsigned i = 0; i < c.n_motors; ++i)
    require(std::isfinite(c.sigma[i]) && c.sigma[i] >= 0.0f && c.sigma[i] <= 1.0f, kTarget,
            "accepted a throttle outside [0, 1]");
  uint8_t again[QSHL_MAX_MESSAGE_BYTES];
  const size_t n = qshl_pack_command(&c, again, sizeof(again));
  require(n == size, kTarget, "an accepted command packs to another size");
  // Header, then from the throttles on; bytes 21..23 are reserved.
  require(std::memcmp(again, data, QSHL_HEADER_BYTES + 1) == 0 &&
              std::memcmp(again + QSHL_HEADER_BYTES + 4, data + QSHL_HEADER_BYTES + 4,
                          size - QSHL_HEADER_BYTES - 4 - QSHL_CRC_BYTES) == 0,
          kTarget, "an accepted command packs to other bytes");
}

void checkState(const uint8_t* data, size_t size) {
  using quadsim::fuzz::require;
  qshl_state s;
  const int r = qshl_parse_state(data, size, &s);
  require(isResult(r), kTarget, "qshl_parse_state returned " + std::to_string(r));
  if (r != QSHL_OK) return;
  require(s.n_motors >= 1 && s.n_motors <= QSHL_MAX_MOTORS && s.n_imu <= QSHL_MAX_IMU, kTarget,
          "state counts out of range");
  uint8_t again[QSHL_MAX_MESSAGE_BYTES];
  const size_t n = qshl_pack_state(&s, again, sizeof(again));
  require(n == size && std::memcmp(again, data, size) == 0, kTarget, "an accepted state packs to other bytes");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using quadsim::fuzz::require;
  const int type = qshl_message_type(data, size);
  require(type == 0 || type == data[5], kTarget, "qshl_message_type returned another type than byte 5");
  if (type != 0) require(qshl_peek_length(data, size) == size, kTarget, "a valid message whose length field differs");
  checkCommand(data, size);
  checkState(data, size);
  return 0;
}
