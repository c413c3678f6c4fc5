// The one module that converts between quadsim's world frame and the outside world's
// (DESIGN.md §3): WGS-84 geodetic <-> ECEF <-> local ENU about the scenario's home, exact
// (ellipsoidal, not flat-earth), and the ENU <-> NED / FLU <-> FRD axis swaps.
#pragma once

#include <Eigen/Core>

namespace quadsim {

/// WGS-84 ellipsoid (NIMA TR8350.2, 3rd ed., table 3.1).
namespace wgs84 {
inline constexpr double kSemiMajor_m = 6378137.0;
inline constexpr double kFlattening = 1.0 / 298.257223563;
inline constexpr double kSemiMinor_m = kSemiMajor_m * (1 - kFlattening);
inline constexpr double kEccentricitySq = kFlattening * (2 - kFlattening);  // e^2
}  // namespace wgs84

/// A point on/above the WGS-84 ellipsoid. Degrees, as GPS, MAVLink and FlightGear use them.
/// alt_m is the height above the ellipsoid; quadsim has no geoid model, so it takes the
/// geoid as the ellipsoid and alt_m doubles as altitude above mean sea level (home.alt_m,
/// the barometer's ISA altitude and the GPS altitude all share that one datum).
struct GeodeticPoint {
  double lat_deg = 0;  // north positive
  double lon_deg = 0;  // east positive
  double alt_m = 0;
};

/// The default home: KSFO (DESIGN.md §3).
inline constexpr GeodeticPoint kKsfoHome{37.6189, -122.3750, 4.0};

/// Earth-centred, earth-fixed position [m].
Eigen::Vector3d ecefFromGeodetic(const GeodeticPoint& g);

/// Inverse of ecefFromGeodetic: latitude by fixed-point iteration of
/// tan(lat) = z / (p (1 - e^2 N / (N + h))) to below 1e-15 rad (a few iterations near the
/// surface), height from h = p cos(lat) + z sin(lat) - a sqrt(1 - e^2 sin^2 lat), which stays
/// well conditioned at the poles.
GeodeticPoint geodeticFromEcef(const Eigen::Vector3d& p_ecef_m);

/// Local east-north-up tangent frame at a home point; world frame W of the simulation.
class LocalEnuFrame {
 public:
  explicit LocalEnuFrame(const GeodeticPoint& home = kKsfoHome);

  /// Position in W (ENU about home, metres) of a geodetic point.
  Eigen::Vector3d enuFromGeodetic(const GeodeticPoint& g) const;
  /// Geodetic point of a position in W.
  GeodeticPoint geodeticFromEnu(const Eigen::Vector3d& p_W_m) const;

  /// Rotation taking ECEF axes to ENU axes at home (rows: east, north, up).
  const Eigen::Matrix3d& R_enu_ecef() const { return R_enu_ecef_; }
  const GeodeticPoint& home() const { return home_; }

 private:
  GeodeticPoint home_;
  Eigen::Vector3d p_home_ecef_m_;
  Eigen::Matrix3d R_enu_ecef_;
};

/// ENU (x east, y north, z up) <-> NED (x north, y east, z down); the swap is its own inverse.
inline Eigen::Vector3d nedFromEnu(const Eigen::Vector3d& v_enu) { return {v_enu.y(), v_enu.x(), -v_enu.z()}; }
inline Eigen::Vector3d enuFromNed(const Eigen::Vector3d& v_ned) { return {v_ned.y(), v_ned.x(), -v_ned.z()}; }

/// Body FLU (forward, left, up) <-> FRD (forward, right, down); its own inverse.
inline Eigen::Vector3d frdFromFlu(const Eigen::Vector3d& v_flu) { return {v_flu.x(), -v_flu.y(), -v_flu.z()}; }
inline Eigen::Vector3d fluFromFrd(const Eigen::Vector3d& v_frd) { return {v_frd.x(), -v_frd.y(), -v_frd.z()}; }

}  // namespace quadsim
