#include "realtime/flightgear_state.h"

#include <algorithm>
#include <cmath>

#include "engine/core/euler.h"

namespace quadsim {

double headingFromEnuYaw(double yaw_rad) {
  double psi = std::fmod(kPi / 2 - yaw_rad, 2 * kPi);
  if (psi < 0) psi += 2 * kPi;
  return psi;
}

FgNetFdm fgNetFdmFromState(const FgVehicleState& s, const LocalEnuFrame& frame) {
  FgNetFdm f;
  const GeodeticPoint g = frame.geodeticFromEnu(s.p_WB);
  f.latitude_rad = degToRad(g.lat_deg);
  f.longitude_rad = degToRad(g.lon_deg);
  f.altitude_m = g.alt_m;
  f.agl_m = static_cast<float>(s.agl_m);

  // Attitude: Z-Y-X Euler angles in NED / FRD (see headingFromEnuYaw).
  const Eigen::Vector3d rpy = eulerFromQuat(s.q_WB);
  const double phi = rpy[0], theta = -rpy[1];
  f.phi_rad = static_cast<float>(phi);
  f.theta_rad = static_cast<float>(theta);
  f.psi_rad = static_cast<float>(headingFromEnuYaw(rpy[2]));

  // Euler-angle rates from the body rates in FRD (p, q, r):
  // phidot = p + (q sin phi + r cos phi) tan theta, thetadot = q cos phi - r sin phi,
  // psidot = (q sin phi + r cos phi) / cos theta.
  const Eigen::Vector3d w_frd = frdFromFlu(s.w_WB_B);
  const double p = w_frd.x(), q = w_frd.y(), r = w_frd.z();
  const double cos_theta = std::max(std::abs(std::cos(theta)), 1e-6);
  const double qr = q * std::sin(phi) + r * std::cos(phi);
  f.phidot_radps = static_cast<float>(p + qr * std::tan(theta));
  f.thetadot_radps = static_cast<float>(q * std::cos(phi) - r * std::sin(phi));
  f.psidot_radps = static_cast<float>(qr / cos_theta);

  // Velocities: NED in the world, FRD in the body; air-relative for alpha, beta, airspeed.
  const Eigen::Matrix3d R_WB = s.q_WB.normalized().toRotationMatrix();
  const Eigen::Vector3d v_ned = nedFromEnu(s.v_WB_W);
  f.v_north_ftps = static_cast<float>(v_ned.x() * kFtPerM);
  f.v_east_ftps = static_cast<float>(v_ned.y() * kFtPerM);
  f.v_down_ftps = static_cast<float>(v_ned.z() * kFtPerM);
  f.climb_rate_ftps = static_cast<float>(s.v_WB_W.z() * kFtPerM);
  const Eigen::Vector3d v_frd = frdFromFlu(R_WB.transpose() * s.v_WB_W);
  f.v_body_u_ftps = static_cast<float>(v_frd.x() * kFtPerM);
  f.v_body_v_ftps = static_cast<float>(v_frd.y() * kFtPerM);
  f.v_body_w_ftps = static_cast<float>(v_frd.z() * kFtPerM);
  const Eigen::Vector3d air_frd = frdFromFlu(R_WB.transpose() * (s.v_WB_W - s.wind_W));
  const double airspeed = air_frd.norm();
  f.vcas_kt = static_cast<float>(airspeed * kKtPerMps);
  if (airspeed > 0.1) {
    f.alpha_rad = static_cast<float>(std::atan2(air_frd.z(), air_frd.x()));
    f.beta_rad = static_cast<float>(std::asin(std::clamp(air_frd.y() / airspeed, -1.0, 1.0)));
  }

  // Specific force (what an accelerometer at the pilot reads), body FRD: -1 g on z at rest.
  const Eigen::Vector3d f_W = s.a_WB_W + Eigen::Vector3d(0, 0, s.gravity_mps2);
  const Eigen::Vector3d f_frd = frdFromFlu(R_WB.transpose() * f_W);
  f.a_x_pilot_ftps2 = static_cast<float>(f_frd.x() * kFtPerM);
  f.a_y_pilot_ftps2 = static_cast<float>(f_frd.y() * kFtPerM);
  f.a_z_pilot_ftps2 = static_cast<float>(f_frd.z() * kFtPerM);

  // Rotors as engines: rpm, running while turning.
  const size_t engines = std::min<size_t>(s.omega_radps.size(), kFgMaxEngines);
  f.num_engines = static_cast<uint32_t>(engines);
  for (size_t i = 0; i < engines; ++i) {
    f.rpm[i] = static_cast<float>(s.omega_radps[i] * 60.0 / (2 * kPi));
    f.eng_state[i] = s.omega_radps[i] > 1.0 ? 2 : 0;
  }

  // Fuel that never runs out (see kFgTankLevelGalUs).
  f.num_tanks = kFgMaxTanks;
  f.fuel_quantity.fill(kFgTankLevelGalUs);

  // One "wheel": the landing gear, weight on it while on the ground.
  f.num_wheels = 1;
  f.wow[0] = s.on_ground ? 1 : 0;
  f.gear_pos[0] = 1;
  f.cur_time = static_cast<uint32_t>(std::max(0.0, s.t_s));
  f.visibility_m = 20000;
  return f;
}

}  // namespace quadsim
