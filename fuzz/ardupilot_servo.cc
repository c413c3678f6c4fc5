// Fuzz target: ArduPilot SITL's servo packet (autopilot/ardupilot/json_backend.h,
// parseServoPacket), the datagram the JSON backend reads. Contract: kOk only for the 40 or
// 72 bytes its magic announces, with 16 or 32 channels that pack back to the same bytes;
// every PWM maps to a throttle in [0, 1].
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "autopilot/ardupilot/json_backend.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace quadsim;
  using fuzz::require;
  constexpr const char* kTarget = "ardupilot_servo";
  ServoPacket p;
  const ServoParse r = parseServoPacket(std::span<const uint8_t>(data, size), &p);
  require(r == ServoParse::kOk || r == ServoParse::kWrongSize || r == ServoParse::kBadMagic, kTarget,
          "an unknown ServoParse value");
  if (r != ServoParse::kOk) return 0;
  require((size == kServoPacket16Bytes && p.pwm_us.size() == 16) || (size == kServoPacket32Bytes && p.pwm_us.size() == 32),
          kTarget, "accepted a packet of the wrong size");
  const std::vector<uint8_t> again = packServoPacket(p);
  require(again == std::vector<uint8_t>(data, data + size), kTarget, "an accepted packet packs to other bytes");
  for (uint16_t pwm : p.pwm_us) {
    const double t = throttleFromPwm(pwm);
    require(t >= 0 && t <= 1, kTarget, "a throttle outside [0, 1]");
  }
  return 0;
}
