// FlightGear's native-fdm packet (struct FGNetFDM, version 24): the field values, and the
// 408-byte big-endian datagram FlightGear 2020.3 accepts with --native-fdm=socket,in,...
// Layout from the field table in shared/reference/flightgear-native-fdm.md; written here,
// not taken from FlightGear. Units are FlightGear's: radians, metres for position, feet
// per second for velocities, knots for airspeed.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace quadsim {

inline constexpr uint32_t kFgNetFdmVersion = 24;
inline constexpr size_t kFgNetFdmSize = 408;
inline constexpr int kFgMaxEngines = 4;
inline constexpr int kFgMaxTanks = 4;
inline constexpr int kFgMaxWheels = 3;

/// One FGNetFDM record. Angles are NED / FRD aircraft conventions: phi roll (right wing
/// down positive), theta pitch (nose up positive), psi true heading (clockwise from north).
struct FgNetFdm {
  double longitude_rad = 0, latitude_rad = 0, altitude_m = 0;  // geodetic, above sea level
  float agl_m = 0;
  float phi_rad = 0, theta_rad = 0, psi_rad = 0;
  float alpha_rad = 0, beta_rad = 0;
  float phidot_radps = 0, thetadot_radps = 0, psidot_radps = 0;  // Euler-angle rates
  float vcas_kt = 0;
  float climb_rate_ftps = 0;
  float v_north_ftps = 0, v_east_ftps = 0, v_down_ftps = 0;
  float v_body_u_ftps = 0, v_body_v_ftps = 0, v_body_w_ftps = 0;
  float a_x_pilot_ftps2 = 0, a_y_pilot_ftps2 = 0, a_z_pilot_ftps2 = 0;  // specific force, FRD
  float stall_warning = 0, slip_deg = 0;
  uint32_t num_engines = 0;
  std::array<uint32_t, kFgMaxEngines> eng_state{};  // 0 off, 1 cranking, 2 running
  std::array<float, kFgMaxEngines> rpm{};
  std::array<float, kFgMaxEngines> fuel_flow{}, fuel_px{}, egt{}, cht{}, mp_osi{}, tit{}, oil_temp{}, oil_px{};
  uint32_t num_tanks = 0;
  std::array<float, kFgMaxTanks> fuel_quantity{};
  uint32_t num_wheels = 0;
  std::array<uint32_t, kFgMaxWheels> wow{};
  std::array<float, kFgMaxWheels> gear_pos{}, gear_steer{}, gear_compression{};
  uint32_t cur_time = 0;
  int32_t warp = 0;
  float visibility_m = 0;
  float elevator = 0, elevator_trim_tab = 0, left_flap = 0, right_flap = 0, left_aileron = 0,
        right_aileron = 0, rudder = 0, nose_wheel = 0, speedbrake = 0, spoilers = 0;
};

/// The datagram: every field in network byte order at its offset, version 24, 408 bytes.
std::array<uint8_t, kFgNetFdmSize> encodeFgNetFdm(const FgNetFdm& f);

}  // namespace quadsim
