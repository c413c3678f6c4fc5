// ArduPilot SITL's JSON physics interface, as data (/work/shared/reference/autopilots.md):
// the servo packet SITL sends, the PWM -> throttle map, the ENU/FLU -> NED/FRD frames and
// the state line quadsim answers with. Pure functions; the socket is the controller's.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace quadsim {

inline constexpr uint16_t kServoMagic16 = 18458;  // 16 channels, 40 bytes
inline constexpr uint16_t kServoMagic32 = 29569;  // 32 channels, 72 bytes (SERVO_32_ENABLE)
inline constexpr size_t kServoPacket16Bytes = 40;
inline constexpr size_t kServoPacket32Bytes = 72;

/// One servo packet: little-endian, packed `u16 magic, u16 frame_rate, u32 frame_count,
/// u16 pwm[16 or 32]` (µs; channel i + 1 is pwm[i]).
struct ServoPacket {
  uint16_t frame_rate_hz = 0;
  uint32_t frame_count = 0;
  std::vector<uint16_t> pwm_us;  // 16 or 32
};

enum class ServoParse { kOk, kWrongSize, kBadMagic };

/// Parses a datagram; a size other than the one its magic announces is kWrongSize, an
/// unknown magic kBadMagic.
ServoParse parseServoPacket(std::span<const uint8_t> bytes, ServoPacket* out);

/// Writes a packet (the fake SITL of the tests; 16 or 32 channels by pwm_us.size()).
std::vector<uint8_t> packServoPacket(const ServoPacket& p);

/// PWM [µs] -> throttle in [0, 1]: 1000 -> 0, 2000 -> 1, clamped (0, a channel SITL does not
/// drive, is 0 too).
double throttleFromPwm(uint16_t pwm_us);

/// World ENU -> NED: (x, y, z) -> (y, x, -z).
Eigen::Vector3d nedFromEnu(const Eigen::Vector3d& v_ENU);
/// Body FLU -> FRD: (x, y, z) -> (x, -y, -z).
Eigen::Vector3d frdFromFlu(const Eigen::Vector3d& v_FLU);
/// q_WB (body FLU -> world ENU) -> body FRD -> world NED.
Eigen::Quaterniond qNedFrdFromEnuFlu(const Eigen::Quaterniond& q_WB);

/// What one answer says, already in ArduPilot's frames.
struct JsonState {
  double timestamp_s = 0;
  Eigen::Vector3d gyro_FRD_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_FRD_mps2 = Eigen::Vector3d::Zero();  // specific force
  Eigen::Vector3d p_NED_m = Eigen::Vector3d::Zero();         // from home
  Eigen::Vector3d v_NED_mps = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_NED_FRD = Eigen::Quaterniond::Identity();
};

/// The answer datagram: "\n{...}\n", vectors written "key":[a,b,c] (SITL reads them with
/// sscanf, so no space between ':' and '['), quaternion [w,x,y,z].
std::string formatJsonState(const JsonState& s);

}  // namespace quadsim
