#include "autopilot/ardupilot/json_backend.h"

#include <algorithm>
#include <cstdio>

namespace quadsim {
namespace {

uint16_t getU16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
uint32_t getU32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) | (static_cast<uint32_t>(p[2]) << 16) |
         (static_cast<uint32_t>(p[3]) << 24);
}
void putU16(std::vector<uint8_t>* b, uint16_t v) {
  b->push_back(static_cast<uint8_t>(v & 0xFF));
  b->push_back(static_cast<uint8_t>(v >> 8));
}

// "%.9g" of each component: floats as SITL reads them, with digits to spare.
std::string vec(const Eigen::Vector3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "[%.9g,%.9g,%.9g]", v.x(), v.y(), v.z());
  return buf;
}

}  // namespace

ServoParse parseServoPacket(std::span<const uint8_t> b, ServoPacket* out) {
  if (b.size() < 2) return ServoParse::kWrongSize;
  const uint16_t magic = getU16(b.data());
  size_t channels = 0;
  if (magic == kServoMagic16) channels = 16;
  else if (magic == kServoMagic32) channels = 32;
  else return ServoParse::kBadMagic;
  if (b.size() != 8 + 2 * channels) return ServoParse::kWrongSize;
  out->frame_rate_hz = getU16(b.data() + 2);
  out->frame_count = getU32(b.data() + 4);
  out->pwm_us.resize(channels);
  for (size_t i = 0; i < channels; ++i) out->pwm_us[i] = getU16(b.data() + 8 + 2 * i);
  return ServoParse::kOk;
}

std::vector<uint8_t> packServoPacket(const ServoPacket& p) {
  std::vector<uint8_t> b;
  putU16(&b, p.pwm_us.size() > 16 ? kServoMagic32 : kServoMagic16);
  putU16(&b, p.frame_rate_hz);
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>((p.frame_count >> (8 * i)) & 0xFF));
  const size_t channels = p.pwm_us.size() > 16 ? 32 : 16;
  for (size_t i = 0; i < channels; ++i) putU16(&b, i < p.pwm_us.size() ? p.pwm_us[i] : 0);
  return b;
}

double throttleFromPwm(uint16_t pwm_us) {
  return std::clamp((static_cast<double>(pwm_us) - 1000.0) / 1000.0, 0.0, 1.0);
}

Eigen::Vector3d nedFromEnu(const Eigen::Vector3d& v) { return {v.y(), v.x(), -v.z()}; }

Eigen::Vector3d frdFromFlu(const Eigen::Vector3d& v) { return {v.x(), -v.y(), -v.z()}; }

Eigen::Quaterniond qNedFrdFromEnuFlu(const Eigen::Quaterniond& q_WB) {
  // R_NED_FRD = R_NED_ENU R_ENU_FLU R_FLU_FRD; both fixed rotations are their own inverse.
  Eigen::Matrix3d R_NED_ENU;
  R_NED_ENU << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const Eigen::Matrix3d R_FLU_FRD = Eigen::Vector3d(1, -1, -1).asDiagonal();
  Eigen::Quaterniond q(R_NED_ENU * q_WB.normalized().toRotationMatrix() * R_FLU_FRD);
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // one of the two signs, w >= 0
  return q.normalized();
}

std::string formatJsonState(const JsonState& s) {
  char head[64];
  std::snprintf(head, sizeof(head), "\n{\"timestamp\":%.12f,", s.timestamp_s);
  const Eigen::Quaterniond& q = s.q_NED_FRD;
  char quat[128];
  std::snprintf(quat, sizeof(quat), "[%.9g,%.9g,%.9g,%.9g]", q.w(), q.x(), q.y(), q.z());
  return std::string(head) + "\"imu\":{\"gyro\":" + vec(s.gyro_FRD_radps) + ",\"accel_body\":" +
         vec(s.accel_FRD_mps2) + "},\"position\":" + vec(s.p_NED_m) + ",\"velocity\":" + vec(s.v_NED_mps) +
         ",\"quaternion\":" + quat + "}\n";
}

}  // namespace quadsim
