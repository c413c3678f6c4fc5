// Sensor models (engine/imu.h, barometer.h, magnetometer.h, gps.h, sensors.h) against
// closed forms: specific force at rest and in free fall, bias and noise statistics, ISA,
// the magnetic field geometry, GPS geodesy, rate and latency, validation messages, and
// determinism of the per-sensor streams.
#include "engine/sensors/sensors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "engine/core/errors.h"
#include "engine/core/euler.h"
#include "engine/physics/world.h"
#include "tests/test_support.h"
#include "tests/test_vehicles.h"
#include "vehicles/airframe_builder.h"

namespace quadsim {
namespace {

constexpr double kG = 9.80665;

SensorContext context(uint64_t seed = 7) {
  SensorContext c;
  c.scenario_seed = seed;
  return c;
}

// A perfect three-axis sensor and a perfect GPS/baro, to look at one term at a time.
NoiseConfig3 perfect() { return NoiseConfig3::uniform({}); }
SensorsConfig perfectSensors() {
  SensorsConfig s;
  s.imu.gyro = perfect();
  s.imu.accel = perfect();
  s.baro.noise_rms_Pa = 0;
  s.mag.noise = perfect();
  s.gps.pos_xy = s.gps.pos_z = s.gps.vel_xy = s.gps.vel_z = {};
  return s;
}

using test::inputError;

struct Stats {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d std = Eigen::Vector3d::Zero();
};
Stats stats(const std::vector<Eigen::Vector3d>& x) {
  Stats s;
  for (const auto& v : x) s.mean += v;
  s.mean /= static_cast<double>(x.size());
  for (const auto& v : x) s.std += (v - s.mean).cwiseAbs2();
  s.std = (s.std / static_cast<double>(x.size() - 1)).cwiseSqrt();
  return s;
}

// ---------------------------------------------------------------------------- IMU

TEST(ImuAccel, AtRestReadsPlusGOnZ) {
  // GIVEN a body at rest, level, default ADIS16448 IMU
  Imu imu(ImuConfig{}, context());
  ImuSample s;
  BodyState truth;
  std::vector<Eigen::Vector3d> minus_bias;
  for (int64_t k = 0; k < 5000; ++k) {
    imu.update(k, truth, &s);
    ASSERT_TRUE(s.fresh);
    minus_bias.push_back(s.accel_B_mps2 - imu.accelNoise().state().bias());
  }
  // THEN sample - bias = (0, 0, +g) + white noise of sigma 4e-3 / sqrt(1e-3) = 0.1265
  const Stats st = stats(minus_bias);
  const double sigma = 4.0e-3 / std::sqrt(1e-3);
  EXPECT_NEAR((st.mean - Eigen::Vector3d(0, 0, kG)).norm(), 0, 5 * sigma / std::sqrt(5000.0));
  EXPECT_NEAR(st.std.z() / sigma, 1, 0.05);
}

TEST(ImuAccel, TiltedAtRestSeesGravityInBodyAxes) {
  Imu imu(perfectSensors().imu, context());
  ImuSample s;
  BodyState truth;
  truth.q_WB = quatFromEuler(degToRad(30), degToRad(-20), degToRad(70));
  imu.update(0, truth, &s);
  imu.update(1, truth, &s);
  // R^T (0, 0, g) for Z-Y-X angles: g (-sin pitch, cos pitch sin roll, cos pitch cos roll).
  const double r = degToRad(30), p = degToRad(-20);
  EXPECT_TRUE(s.accel_B_mps2.isApprox(
      kG * Eigen::Vector3d(-std::sin(p), std::cos(p) * std::sin(r), std::cos(p) * std::cos(r)), 1e-12));
}

TEST(ImuAccel, FreeFallReadsZero) {
  // GIVEN true velocities of a free fall v_k = v0 - g k dt (exact), tilted body
  Imu imu(perfectSensors().imu, context());
  ImuSample s;
  BodyState truth;
  truth.q_WB = quatFromEuler(0.3, 0.2, 0.1);
  for (int64_t k = 0; k < 100; ++k) {
    truth.v_WB_W = Eigen::Vector3d(1, 0, 2 - kG * static_cast<double>(k) * 1e-3);
    imu.update(k, truth, &s);
  }
  EXPECT_LT(s.accel_B_mps2.norm(), 1e-9);
}

TEST(ImuAccel, ContactForceCountsOnBulletGroundAndFreeFall) {
  // GIVEN iris resting on the Bullet ground (motors off) and another iris falling without
  // ground; a perfect IMU fed every tick from World::step
  // THEN the resting one reads +g on z (the contact force), the falling one 0.
  // Body drag is zeroed: in a drag-free fall the only force is gravity (with iris's drag
  // the accelerometer rightly reads the drag, 0.32 m/s^2 up after 0.5 s).
  // Measured: |f - (0,0,g)| 6.9e-10 m/s^2 at rest after 0.5 s; |f| 1.9e-13 in free fall.
  VehicleConfig iris = test::shippedVehicle("iris");
  iris.drag_linear_Nspm.setZero();
  iris.drag_quadratic_Nspm2.setZero();
  for (const bool ground : {true, false}) {
    WorldConfig wc;
    wc.ground = ground;
    World world(wc);
    auto v = buildVehicle(iris, world.dt_s());
    BodyState start;
    start.p_WB.z() = ground ? iris.collision.bottom_m() : 100.0;
    v->setState(start);
    const Vehicle& vehicle = world.vehicle(world.addVehicle(std::move(v)));
    Imu imu(perfectSensors().imu, context());
    ImuSample s;
    imu.update(world.tick(), vehicle.state(), &s);
    for (int k = 0; k < 500; ++k) {
      world.step();
      imu.update(world.tick(), vehicle.state(), &s);
    }
    const Eigen::Vector3d want = ground ? Eigen::Vector3d(0, 0, kG) : Eigen::Vector3d::Zero();
    EXPECT_LT((s.accel_B_mps2 - want).norm(), 1e-6) << "ground " << ground << ": " << s.accel_B_mps2.transpose();
  }
}

TEST(ImuGyro, MeanIsTrueRatePlusBias) {
  // GIVEN a constant true rate, ADIS16448 gyro without random walk (turn-on bias + white)
  ImuConfig c;
  c.gyro = NoiseConfig3::uniform({3.3948e-4, 0, 0, 8.7e-3});
  Imu imu(c, context());
  const Eigen::Vector3d w(0.1, -0.2, 0.3);
  BodyState truth;
  truth.w_WB_B = w;
  ImuSample s;
  std::vector<Eigen::Vector3d> x;
  for (int64_t k = 0; k < 10000; ++k) {
    imu.update(k, truth, &s);
    x.push_back(s.gyro_B_radps);
  }
  const Stats st = stats(x);
  const Eigen::Vector3d bias = imu.gyroNoise().state().turn_on_bias;
  EXPECT_GT(bias.norm(), 0);
  const double sigma = 3.3948e-4 / std::sqrt(1e-3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(st.mean[i], w[i] + bias[i], 5 * sigma / std::sqrt(10000.0)) << i;
    EXPECT_NEAR(st.std[i] / sigma, 1, 0.04) << i;
  }
}

TEST(ImuRate, SamplesOnlyOnItsTicks) {
  ImuConfig c;
  c.rate_hz = 250;
  Imu imu(c, context());
  ImuSample s;
  for (int64_t k = 0; k < 40; ++k) {
    imu.update(k, BodyState{}, &s);
    EXPECT_EQ(s.fresh, k % 4 == 0) << k;
    EXPECT_EQ(s.tick, k - k % 4);
  }
}

TEST(ImuConfigCheck, RejectsRateThatDoesNotDividePhysics) {
  ImuConfig c;
  c.rate_hz = 300;
  EXPECT_EQ(inputError([&] { Imu imu(c, context()); }),
            "sensors: sensors.imu.rate_hz: rate 300 Hz does not divide the physics rate 1000 Hz");
  c.rate_hz = 1000;
  c.accel.y.density_per_rthz = -1;
  EXPECT_EQ(inputError([&] { Imu imu(c, context()); }),
            "sensors: sensors.imu.accel.y.density_per_rthz: expected a finite value >= 0, got -1");
}

// ---------------------------------------------------------------------------- barometer

TEST(BaroIsa, PressureAndInverse) {
  EXPECT_DOUBLE_EQ(isa::pressure_Pa(0), 101325.0);
  EXPECT_NEAR(isa::pressure_Pa(1000), 89874.6, 0.05);
  for (const double h : {-300.0, 0.0, 4.0, 1000.0, 5000.0, 10000.0}) {
    EXPECT_NEAR(isa::altitude_m(isa::pressure_Pa(h)), h, 1e-8) << h;
  }
  EXPECT_DOUBLE_EQ(isa::temperature_K(0), 288.15);
}

TEST(BaroSampleCheck, NoiseFreeAltitudeIsHomePlusZ) {
  Barometer baro(perfectSensors().baro, context());
  BodyState truth;
  truth.p_WB.z() = 996;  // KSFO home at 4 m: 1000 m MSL
  BaroSample s;
  baro.update(0, truth, &s);
  ASSERT_TRUE(s.fresh);
  EXPECT_NEAR(s.pressure_Pa, 89874.6, 0.05);
  EXPECT_NEAR(s.baro_alt_m, 1000, 1e-8);
}

TEST(BaroSampleCheck, NoiseIsOnePascalRmsAndRateIs50Hz) {
  Barometer baro(BarometerConfig{}, context());
  BaroSample s;
  std::vector<Eigen::Vector3d> p;
  for (int64_t k = 0; k < 400000; ++k) {
    baro.update(k, BodyState{}, &s);
    ASSERT_EQ(s.fresh, k % 20 == 0) << k;
    if (s.fresh) p.push_back(Eigen::Vector3d::Constant(s.pressure_Pa - isa::pressure_Pa(4)));
  }
  // 20000 samples: standard error of the std 0.5 %.
  EXPECT_NEAR(stats(p).std.x(), 1.0, 0.03);
  EXPECT_NEAR(stats(p).mean.x(), 0, 0.03);
}

TEST(BaroSampleCheck, DriftIsLinearInTickTime) {
  BarometerConfig c = perfectSensors().baro;
  c.drift_Pa_per_s = 0.5;
  Barometer baro(c, context());
  BaroSample s;
  for (int64_t k = 0; k <= 10000; ++k) baro.update(k, BodyState{}, &s);
  EXPECT_EQ(s.tick, 10000);
  EXPECT_NEAR(s.pressure_Pa - isa::pressure_Pa(4), 5.0, 1e-9);
}

// ---------------------------------------------------------------------------- magnetometer

TEST(MagField, KsfoDefaultsHaveTheirDeclinationInclinationStrength) {
  const Eigen::Vector3d m = earthField_W_gauss(MagneticFieldConfig{});
  EXPECT_NEAR(m.norm(), 0.49, 1e-12);
  EXPECT_NEAR(radToDeg(std::atan2(m.x(), m.y())), 13.0, 1e-9);               // east of north
  EXPECT_NEAR(radToDeg(std::atan2(-m.z(), std::hypot(m.x(), m.y()))), 61.0, 1e-9);  // dip
}

TEST(MagSampleCheck, FieldIsRotatedIntoBodyAxes) {
  Magnetometer mag(perfectSensors().mag, context());
  BodyState truth;
  // GIVEN the body yawed to face magnetic north (yaw = 90 deg - 13 deg from east)
  truth.q_WB = quatFromEuler(0, 0, degToRad(90 - 13));
  MagSample s;
  mag.update(0, truth, &s);
  ASSERT_TRUE(s.fresh);
  // THEN x (forward) holds the horizontal part, y nothing, z the downward part.
  const double h = 0.49 * std::cos(degToRad(61)), v = 0.49 * std::sin(degToRad(61));
  EXPECT_NEAR(s.mag_B_gauss.x(), h, 1e-12);
  EXPECT_NEAR(s.mag_B_gauss.y(), 0, 1e-12);
  EXPECT_NEAR(s.mag_B_gauss.z(), -v, 1e-12);
}

TEST(MagSampleCheck, NoiseAndRate) {
  MagnetometerConfig c;
  c.noise = NoiseConfig3::uniform({4e-4, 0, 0, 0});
  Magnetometer mag(c, context());
  MagSample s;
  std::vector<Eigen::Vector3d> x;
  for (int64_t k = 0; k < 500000; ++k) {
    mag.update(k, BodyState{}, &s);
    ASSERT_EQ(s.fresh, k % 10 == 0);
    if (s.fresh) x.push_back(s.mag_B_gauss - mag.field_W_gauss());
  }
  const double sigma = 4e-4 / std::sqrt(0.01);  // 4e-3 gauss at 100 Hz
  EXPECT_NEAR(stats(x).std.z() / sigma, 1, 0.03);
}

// ---------------------------------------------------------------------------- GPS

TEST(GpsGeodesy, HomeAndOffsetsAndNedVelocity) {
  GpsConfig c = perfectSensors().gps;
  c.latency_s = 0;
  Gps gps(c, context());
  BodyState truth;
  truth.p_WB = Eigen::Vector3d(0, 0, 0);
  truth.v_WB_W = Eigen::Vector3d(1, 2, 3);
  GpsSample s;
  gps.update(0, truth, &s);
  ASSERT_TRUE(s.fresh);
  EXPECT_EQ(s.fix, GpsFix::k3d);
  EXPECT_NEAR(s.position.lat_deg, kKsfoHome.lat_deg, 1e-12);
  EXPECT_NEAR(s.position.lon_deg, kKsfoHome.lon_deg, 1e-12);
  EXPECT_NEAR(s.position.alt_m, kKsfoHome.alt_m, 1e-8);
  EXPECT_EQ(s.vel_NED_mps, Eigen::Vector3d(2, 1, -3));
  // 1 km north and 10 m up: matches the geodetic module.
  truth.p_WB = Eigen::Vector3d(0, 1000, 10);
  for (int64_t k = 1; k <= 200; ++k) gps.update(k, truth, &s);
  const GeodeticPoint want = LocalEnuFrame(kKsfoHome).geodeticFromEnu(truth.p_WB);
  EXPECT_NEAR(s.position.lat_deg, want.lat_deg, 1e-12);
  EXPECT_GT(s.position.lat_deg - kKsfoHome.lat_deg, 1000 / 111.1e3);
}

TEST(GpsLatency, StepInPositionShowsUpExactlyLatencyLater) {
  // GIVEN 5 Hz (period 200 ticks), 120 ms latency (120 ticks), a 5 m east step at tick 880
  GpsConfig c = perfectSensors().gps;
  c.rate_hz = 5;
  Gps gps(c, context());
  ASSERT_EQ(gps.periodTicks(), 200);
  ASSERT_EQ(gps.latencyTicks(), 120);
  GpsSample s;
  int64_t first_moved = -1;
  for (int64_t k = 0; k <= 2000; ++k) {
    BodyState truth;
    if (k >= 880) truth.p_WB.x() = 5;
    gps.update(k, truth, &s);
    if (!s.fresh) continue;
    EXPECT_EQ(s.measured_tick, k - 120);
    const double east = LocalEnuFrame(kKsfoHome).enuFromGeodetic(s.position).x();
    EXPECT_NEAR(east, s.measured_tick >= 880 ? 5.0 : 0.0, 1e-6) << k;
    if (east > 2.5 && first_moved < 0) first_moved = k;
  }
  // THEN the first sample showing it is delivered at tick 1000 = 880 + 120.
  EXPECT_EQ(first_moved, 1000);
}

TEST(GpsRate, SamplesOnlyOnItsTicksAndNoFixBeforeLatency) {
  GpsConfig c;
  c.rate_hz = 10;
  c.latency_s = 0.25;
  Gps gps(c, context());
  GpsSample s;
  for (int64_t k = 0; k <= 3000; ++k) {
    gps.update(k, BodyState{}, &s);
    const bool due = k % 100 == 0 && k >= 250;
    ASSERT_EQ(s.fresh, due) << k;
    if (k < 300) {
      EXPECT_EQ(s.fix, GpsFix::kNone) << k;
    } else {
      EXPECT_EQ(s.fix, GpsFix::k3d) << k;
    }
  }
}

TEST(GpsConfigCheck, RejectsRateAndLatency) {
  GpsConfig c;
  c.rate_hz = 20;
  EXPECT_EQ(inputError([&] { Gps g(c, context()); }),
            "sensors: sensors.gps.rate_hz: expected 5..10 Hz, got 20");
  c.rate_hz = 7;
  EXPECT_EQ(inputError([&] { Gps g(c, context()); }),
            "sensors: sensors.gps.rate_hz: rate 7 Hz does not divide the physics rate 1000 Hz");
  c.rate_hz = 5;
  c.latency_s = 0.1205;
  EXPECT_EQ(inputError([&] { Gps g(c, context()); }),
            "sensors: sensors.gps.latency_s: latency 0.1205 s is not a whole number of physics "
            "ticks (1000 Hz)");
}

// ---------------------------------------------------------------------------- suite

// Runs a suite for `ticks` ticks of a slowly tumbling, accelerating body and returns every
// fresh sample's values flattened, one vector per sensor.
struct Streams {
  std::vector<double> imu, baro, mag, gps;
};
Streams run(const SensorsConfig& config, const SensorContext& ctx, int64_t ticks) {
  Sensors sensors(config, ctx);
  Streams out;
  for (int64_t k = 0; k < ticks; ++k) {
    const double t = static_cast<double>(k) * 1e-3;
    BodyState truth;
    truth.p_WB = Eigen::Vector3d(t, 2 * t, 0.5 * t * t);
    truth.v_WB_W = Eigen::Vector3d(1, 2, t);
    truth.q_WB = quatFromEuler(0.1 * t, 0.05, 0.3 * t);
    truth.w_WB_B = Eigen::Vector3d(0.1, 0, 0.3);
    const SensorSamples& s = sensors.update(k, truth);
    if (s.imu.fresh) {
      for (int i = 0; i < 3; ++i) out.imu.push_back(s.imu.gyro_B_radps[i]);
      for (int i = 0; i < 3; ++i) out.imu.push_back(s.imu.accel_B_mps2[i]);
    }
    if (s.baro.fresh) out.baro.push_back(s.baro.pressure_Pa);
    if (s.mag.fresh) {
      for (int i = 0; i < 3; ++i) out.mag.push_back(s.mag.mag_B_gauss[i]);
    }
    if (s.gps.fresh) {
      out.gps.push_back(s.gps.position.lat_deg);
      out.gps.push_back(s.gps.position.alt_m);
      out.gps.push_back(s.gps.vel_NED_mps.x());
    }
  }
  return out;
}

TEST(SensorDeterminism, SameSeedGivesIdenticalStreams) {
  const Streams a = run(SensorsConfig{}, context(7), 3000);
  const Streams b = run(SensorsConfig{}, context(7), 3000);
  EXPECT_EQ(a.imu, b.imu);
  EXPECT_EQ(a.baro, b.baro);
  EXPECT_EQ(a.mag, b.mag);
  EXPECT_EQ(a.gps, b.gps);
  EXPECT_EQ(a.imu.size(), 3000u * 6);
  EXPECT_EQ(a.baro.size(), 150u);
  EXPECT_EQ(a.mag.size(), 300u * 3);
  EXPECT_EQ(a.gps.size(), 28u * 3);  // 10 Hz: ticks 200..2900 (the first after the 120 ms latency)
}

TEST(SensorDeterminism, DifferentSeedOrPrefixGivesDifferentStreams) {
  const Streams a = run(SensorsConfig{}, context(7), 1000);
  const Streams b = run(SensorsConfig{}, context(8), 1000);
  SensorContext other = context(7);
  other.name_prefix = "vehicle1.";
  const Streams c = run(SensorsConfig{}, other, 1000);
  EXPECT_NE(a.imu, b.imu);
  EXPECT_NE(a.baro, b.baro);
  EXPECT_NE(a.mag, b.mag);
  EXPECT_NE(a.imu, c.imu);
  EXPECT_NE(a.mag, c.mag);
}

TEST(SensorDeterminism, OneSensorsChangeLeavesTheOthersStreamsAlone) {
  // GIVEN the same seed; WHEN the GPS runs at 5 Hz instead of 10 and the barometer is
  // noisier, THEN the IMU and magnetometer streams are bit-identical.
  SensorsConfig changed;
  changed.gps.rate_hz = 5;
  changed.baro.noise_rms_Pa = 3;
  const Streams a = run(SensorsConfig{}, context(7), 3000);
  const Streams b = run(changed, context(7), 3000);
  EXPECT_EQ(a.imu, b.imu);
  EXPECT_EQ(a.mag, b.mag);
  EXPECT_NE(a.baro, b.baro);
  EXPECT_NE(a.gps.size(), b.gps.size());
}

TEST(SensorSuite, FreshFlagsFollowEachRate) {
  Sensors sensors(SensorsConfig{}, context());
  int imu = 0, baro = 0, mag = 0, gps = 0;
  for (int64_t k = 0; k < 10000; ++k) {
    const SensorSamples& s = sensors.update(k, BodyState{});
    imu += s.imu.fresh;
    baro += s.baro.fresh;
    mag += s.mag.fresh;
    gps += s.gps.fresh;
    if (s.gps.fresh) {
      EXPECT_EQ(s.gps.tick % 100, 0);
    }
  }
  EXPECT_EQ(imu, 10000);
  EXPECT_EQ(baro, 500);
  EXPECT_EQ(mag, 1000);
  EXPECT_EQ(gps, 98);  // 10 Hz: ticks 200, 300, ..., 9900 (none before the 120 ms latency)
}

}  // namespace
}  // namespace quadsim
