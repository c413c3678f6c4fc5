#include "autopilot/px4/hil_messages.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/core/geodetic.h"

namespace quadsim {
namespace {

constexpr double kCelsiusZero_K = 273.15;
constexpr double kMinCourseSpeed_mps = 0.1;  // below: course over ground unknown
constexpr uint8_t kSatellitesWithFix = 10;   // EKF2 wants at least 6

template <class T> T clampedRound(double v) {
  const double lo = static_cast<double>(std::numeric_limits<T>::min());
  const double hi = static_cast<double>(std::numeric_limits<T>::max());
  return static_cast<T>(std::llround(std::clamp(v, lo, hi)));
}

}  // namespace

mavlink::HilSensor hilSensor(uint64_t time_usec, const SensorSamples& s, bool with_mag, bool with_baro) {
  mavlink::HilSensor m;
  m.time_usec = time_usec;
  const Eigen::Vector3d a = frdFromFlu(s.imu.accel_B_mps2);
  const Eigen::Vector3d w = frdFromFlu(s.imu.gyro_B_radps);
  const Eigen::Vector3d b = frdFromFlu(s.mag.mag_B_gauss);
  m.xacc = static_cast<float>(a.x()), m.yacc = static_cast<float>(a.y()), m.zacc = static_cast<float>(a.z());
  m.xgyro = static_cast<float>(w.x()), m.ygyro = static_cast<float>(w.y()), m.zgyro = static_cast<float>(w.z());
  m.xmag = static_cast<float>(b.x()), m.ymag = static_cast<float>(b.y()), m.zmag = static_cast<float>(b.z());
  m.abs_pressure = static_cast<float>(s.baro.pressure_Pa / 100.0);
  m.pressure_alt = static_cast<float>(s.baro.baro_alt_m);
  m.temperature = static_cast<float>(s.baro.temperature_K - kCelsiusZero_K);
  m.fields_updated = kHilAccelBits | kHilGyroBits | (with_mag ? kHilMagBits : 0u) | (with_baro ? kHilBaroBits : 0u);
  m.id = 0;
  return m;
}

mavlink::HilGps hilGps(uint64_t time_usec, const GpsSample& gps) {
  mavlink::HilGps m;
  m.time_usec = time_usec;
  m.lat = clampedRound<int32_t>(gps.position.lat_deg * 1e7);
  m.lon = clampedRound<int32_t>(gps.position.lon_deg * 1e7);
  m.alt = clampedRound<int32_t>(gps.position.alt_m * 1000.0);
  m.eph = clampedRound<uint16_t>(gps.eph_m * 100.0);
  m.epv = clampedRound<uint16_t>(gps.epv_m * 100.0);
  const Eigen::Vector3d& v = gps.vel_NED_mps;
  const double ground_mps = std::hypot(v.x(), v.y());
  m.vel = clampedRound<uint16_t>(ground_mps * 100.0);
  m.vn = clampedRound<int16_t>(v.x() * 100.0);
  m.ve = clampedRound<int16_t>(v.y() * 100.0);
  m.vd = clampedRound<int16_t>(v.z() * 100.0);
  if (ground_mps < kMinCourseSpeed_mps) {
    m.cog = 65535;
  } else {
    double cog_deg = std::atan2(v.y(), v.x()) * 180.0 / M_PI;  // clockwise from north
    if (cog_deg < 0) cog_deg += 360.0;
    m.cog = static_cast<uint16_t>(std::llround(cog_deg * 100.0) % 36000);
  }
  const bool fix = gps.fix == GpsFix::k3d;
  m.fix_type = fix ? 3 : 0;
  m.satellites_visible = fix ? kSatellitesWithFix : 0;
  m.id = 0;
  m.yaw = 0;
  return m;
}

}  // namespace quadsim
