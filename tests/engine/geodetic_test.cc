// WGS-84 geodetic <-> ECEF <-> local ENU (engine/geodetic.h) against known points and
// round trips, and the ENU/NED, FLU/FRD swaps.
#include "engine/core/geodetic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace quadsim {
namespace {

TEST(GeodeticEcef, KnownPoints) {
  const Eigen::Vector3d eq = ecefFromGeodetic({0, 0, 0});
  EXPECT_NEAR(eq.x(), wgs84::kSemiMajor_m, 1e-9);
  EXPECT_NEAR(eq.y(), 0, 1e-9);
  EXPECT_NEAR(eq.z(), 0, 1e-9);
  const Eigen::Vector3d pole = ecefFromGeodetic({90, 0, 100});
  EXPECT_NEAR(pole.z(), wgs84::kSemiMinor_m + 100, 1e-6);
  EXPECT_NEAR(std::hypot(pole.x(), pole.y()), 0, 1e-6);
  const Eigen::Vector3d east = ecefFromGeodetic({0, 90, 0});
  EXPECT_NEAR(east.y(), wgs84::kSemiMajor_m, 1e-9);
}

TEST(GeodeticEcef, RoundTripEverywhere) {
  for (const double lat : {-90.0, -89.999, -45.0, 0.0, 12.3, 37.6189, 60.0, 89.9, 90.0}) {
    for (const double lon : {-179.9, -122.375, 0.0, 45.0, 180.0}) {
      for (const double alt : {-100.0, 0.0, 4.0, 10000.0, 400000.0}) {
        const GeodeticPoint g = geodeticFromEcef(ecefFromGeodetic({lat, lon, alt}));
        EXPECT_NEAR(g.lat_deg, lat, 1e-11) << lat << " " << lon << " " << alt;
        if (std::abs(lat) < 90) {
          EXPECT_NEAR(std::remainder(g.lon_deg - lon, 360.0), 0, 1e-11);
        }
        EXPECT_NEAR(g.alt_m, alt, 1e-6) << lat << " " << lon << " " << alt;
      }
    }
  }
}

TEST(GeodeticEnu, HomeMapsToOrigin) {
  const LocalEnuFrame frame(kKsfoHome);
  EXPECT_LT(frame.enuFromGeodetic(kKsfoHome).norm(), 1e-9);
  const GeodeticPoint g = frame.geodeticFromEnu(Eigen::Vector3d::Zero());
  EXPECT_NEAR(g.lat_deg, kKsfoHome.lat_deg, 1e-12);
  EXPECT_NEAR(g.lon_deg, kKsfoHome.lon_deg, 1e-12);
  EXPECT_NEAR(g.alt_m, kKsfoHome.alt_m, 1e-8);
}

TEST(GeodeticEnu, RoundTripWithin1umAt10km) {
  const LocalEnuFrame frame(kKsfoHome);
  double worst = 0;
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(10000, 0, 0), Eigen::Vector3d(0, 10000, 0),
                                  Eigen::Vector3d(0, 0, 10000), Eigen::Vector3d(-7071, 7071, 500),
                                  Eigen::Vector3d(5773, -5773, -5773), Eigen::Vector3d(1, 2, 3)}) {
    const Eigen::Vector3d back = frame.enuFromGeodetic(frame.geodeticFromEnu(p));
    worst = std::max(worst, (back - p).norm());
  }
  // Measured: 1.9e-9 m.
  EXPECT_LT(worst, 1e-6);
}

TEST(GeodeticEnu, OneDegreeNorthAndEastAtKsfo) {
  // Meridian arc of 1 deg at 37.6 N is 110.99 km (M = a (1 - e^2) / (1 - e^2 sin^2)^1.5);
  // the ENU north of the point 1 deg north is the chord's projection (measured 110.993 km), with the
  // Earth's curvature putting it ~969 m below the tangent plane. 1 deg of longitude is
  // N cos(lat) pi / 180 = 88.28 km.
  const LocalEnuFrame frame(kKsfoHome);
  const Eigen::Vector3d n = frame.enuFromGeodetic({kKsfoHome.lat_deg + 1, kKsfoHome.lon_deg, kKsfoHome.alt_m});
  EXPECT_NEAR(n.x(), 0, 1e-6);
  EXPECT_NEAR(n.y(), 110.99e3, 50);
  EXPECT_NEAR(n.z(), -969, 5);
  const Eigen::Vector3d e = frame.enuFromGeodetic({kKsfoHome.lat_deg, kKsfoHome.lon_deg + 1, kKsfoHome.alt_m});
  EXPECT_NEAR(e.x(), 88.28e3, 50);
  // Small offsets match the local radii of curvature to first order.
  const double s = std::sin(kKsfoHome.lat_deg * std::numbers::pi / 180);
  const double w = 1 - wgs84::kEccentricitySq * s * s;
  const double m_per_rad = wgs84::kSemiMajor_m * (1 - wgs84::kEccentricitySq) / std::pow(w, 1.5);
  const Eigen::Vector3d small =
      frame.enuFromGeodetic({kKsfoHome.lat_deg + 1e-4, kKsfoHome.lon_deg, kKsfoHome.alt_m});
  EXPECT_NEAR(small.y(), (m_per_rad + kKsfoHome.alt_m) * 1e-4 * std::numbers::pi / 180, 1e-3);
}

TEST(GeodeticEnu, UpIsAlongTheEllipsoidNormal) {
  const LocalEnuFrame frame(kKsfoHome);
  const GeodeticPoint g = frame.geodeticFromEnu({0, 0, 1000});
  EXPECT_NEAR(g.lat_deg, kKsfoHome.lat_deg, 1e-12);
  EXPECT_NEAR(g.lon_deg, kKsfoHome.lon_deg, 1e-12);
  EXPECT_NEAR(g.alt_m, kKsfoHome.alt_m + 1000, 1e-8);
}

TEST(GeodeticAxes, NedEnuAndFrdFluSwaps) {
  const Eigen::Vector3d v(1, 2, 3);
  EXPECT_EQ(nedFromEnu(v), Eigen::Vector3d(2, 1, -3));
  EXPECT_EQ(enuFromNed(nedFromEnu(v)), v);
  EXPECT_EQ(frdFromFlu(v), Eigen::Vector3d(1, -2, -3));
  EXPECT_EQ(fluFromFrd(frdFromFlu(v)), v);
}

}  // namespace
}  // namespace quadsim
