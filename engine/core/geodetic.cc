#include "engine/core/geodetic.h"

#include <cmath>

#include "engine/core/euler.h"

namespace quadsim {
namespace {
// Prime-vertical radius of curvature N(lat) [m].
double primeVerticalRadius(double sin_lat) {
  return wgs84::kSemiMajor_m / std::sqrt(1 - wgs84::kEccentricitySq * sin_lat * sin_lat);
}
}  // namespace

Eigen::Vector3d ecefFromGeodetic(const GeodeticPoint& g) {
  // Standard closed form, e.g. Hofmann-Wellenhof et al., "GNSS", eq. 10.34.
  const double lat = degToRad(g.lat_deg);
  const double lon = degToRad(g.lon_deg);
  const double s = std::sin(lat), c = std::cos(lat);
  const double n = primeVerticalRadius(s);
  const double e2 = wgs84::kEccentricitySq;
  return {(n + g.alt_m) * c * std::cos(lon), (n + g.alt_m) * c * std::sin(lon),
          (n * (1 - e2) + g.alt_m) * s};
}

GeodeticPoint geodeticFromEcef(const Eigen::Vector3d& p_ecef_m) {
  const double x = p_ecef_m.x(), y = p_ecef_m.y(), z = p_ecef_m.z();
  const double e2 = wgs84::kEccentricitySq;
  const double p = std::hypot(x, y);
  // Start from the geocentric-to-geodetic guess for h = 0 and iterate; each pass shrinks the
  // error by about e^2 h / (N + h), so it converges in a handful of passes.
  double lat = std::atan2(z, p * (1 - e2));
  double h = 0;
  for (int i = 0; i < 30; ++i) {
    const double s = std::sin(lat), c = std::cos(lat);
    const double n = primeVerticalRadius(s);
    h = p * c + z * s - wgs84::kSemiMajor_m * std::sqrt(1 - e2 * s * s);
    const double next = std::atan2(z, p * (1 - e2 * n / (n + h)));
    const bool done = std::abs(next - lat) < 1e-15;
    lat = next;
    if (done) break;
  }
  const double s = std::sin(lat), c = std::cos(lat);
  h = p * c + z * s - wgs84::kSemiMajor_m * std::sqrt(1 - e2 * s * s);
  return {radToDeg(lat), radToDeg(std::atan2(y, x)), h};
}

LocalEnuFrame::LocalEnuFrame(const GeodeticPoint& home)
    : home_(home), p_home_ecef_m_(ecefFromGeodetic(home)) {
  const double lat = degToRad(home.lat_deg), lon = degToRad(home.lon_deg);
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  R_enu_ecef_ << -so, co, 0,          //
      -sl * co, -sl * so, cl,         //
      cl * co, cl * so, sl;
}

Eigen::Vector3d LocalEnuFrame::enuFromGeodetic(const GeodeticPoint& g) const {
  return R_enu_ecef_ * (ecefFromGeodetic(g) - p_home_ecef_m_);
}

GeodeticPoint LocalEnuFrame::geodeticFromEnu(const Eigen::Vector3d& p_W_m) const {
  return geodeticFromEcef(p_home_ecef_m_ + R_enu_ecef_.transpose() * p_W_m);
}

}  // namespace quadsim
