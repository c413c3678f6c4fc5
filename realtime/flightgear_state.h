// The simulation's state (world ENU, body FLU, SI) as a FlightGear native-fdm record
// (geodetic, NED / FRD, feet and knots): the protocol-boundary conversion of DESIGN.md §3.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "engine/core/geodetic.h"
#include "realtime/fg_net_fdm.h"

namespace quadsim {

inline constexpr double kFtPerM = 1.0 / 0.3048;   // international foot
inline constexpr double kKtPerMps = 3600.0 / 1852.0;

/// What each of the packet's four fuel tanks reads, US gallons. quadsim burns no fuel, but
/// FlightGear's native-fdm input writes fuel_quantity[i] to
/// /consumables/fuel/tank[i]/level-gal_us for i < num_tanks, and aircraft scripts watch it
/// (the default c172p pops up "Out of fuel!" while its engine runs and no selected tank
/// holds more than 0 gal), so all four tanks are sent full. FlightGear reads a level back
/// only from a tank with a density (and a capacity, against scripts that set level-norm):
/// flightgear/quadsim/ gives its tanks both; the c172p under --fdm=null has neither, so
/// there the packet alone does not stop the popup (docs/flightgear.md).
inline constexpr float kFgTankLevelGalUs = 10.0f;

/// What FlightGear is told about one vehicle at one instant.
struct FgVehicleState {
  double t_s = 0;
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();    // m, world ENU about home
  Eigen::Vector3d v_WB_W = Eigen::Vector3d::Zero();  // m/s
  Eigen::Vector3d a_WB_W = Eigen::Vector3d::Zero();  // m/s^2, acceleration (not specific force)
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_WB_B = Eigen::Vector3d::Zero();  // rad/s, body FLU
  Eigen::Vector3d wind_W = Eigen::Vector3d::Zero();  // m/s, air velocity in world ENU
  std::vector<double> omega_radps;                   // rotor speeds by channel
  double agl_m = 0;                                  // height of the body origin above ground
  bool on_ground = false;
  double gravity_mps2 = 9.80665;
};

/// Heading (true, clockwise from north, [0, 2 pi)) from ENU yaw (counter-clockwise from
/// east): psi = pi/2 - yaw. With roll unchanged and pitch negated this is the exact Z-Y-X
/// Euler set of the same attitude in NED / FRD: R_NED_FRD = T R_ENU_FLU F with
/// T F = Rz(pi/2), F Ry(t) F = Ry(-t), F Rz(y) F = Rz(-y) (F = diag(1, -1, -1)).
double headingFromEnuYaw(double yaw_rad);

/// The record for one instant; rotors beyond the packet's four are left out.
FgNetFdm fgNetFdmFromState(const FgVehicleState& s, const LocalEnuFrame& frame);

}  // namespace quadsim
