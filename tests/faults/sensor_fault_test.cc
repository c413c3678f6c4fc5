// Sensor fault models (faults/sensor_fault.h) through FaultSet::corruptSensors: each kind
// against its formula on synthetic samples, on the named axes only.
#include "faults/sensor_fault.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/geodetic.h"
#include "engine/sensors/barometer.h"
#include "faults/fault_set.h"
#include "tests/faults/fault_from.h"

namespace quadsim {
namespace {

using test::faultFrom;
using test::quadVehicle;

constexpr double kDt = 0.001;
const LocalEnuFrame kFrame(kKsfoHome);

// Synthetic raw samples at 1 kHz physics: IMU every tick, baro every 20, mag every 10,
// GPS every 100; every value changes with the tick so a wrong tick shows.
SensorSamples raw(int64_t tick) {
  const double t = static_cast<double>(tick);
  SensorSamples s;
  s.imu.tick = tick;
  s.imu.fresh = true;
  s.imu.gyro_B_radps = {0.001 * t, -0.002 * t, 0.5 + 0.0001 * t};
  s.imu.accel_B_mps2 = {0.01 * t, 0.02, 9.81 - 0.001 * t};
  const int64_t baro_tick = tick - tick % 20;
  s.baro.tick = baro_tick;
  s.baro.fresh = tick % 20 == 0;
  s.baro.baro_alt_m = 4 + 0.01 * static_cast<double>(baro_tick);
  s.baro.pressure_Pa = isa::pressure_Pa(s.baro.baro_alt_m);
  const int64_t mag_tick = tick - tick % 10;
  s.mag.tick = mag_tick;
  s.mag.fresh = tick % 10 == 0;
  s.mag.mag_B_gauss = {0.2 + 1e-5 * static_cast<double>(mag_tick), 0.05, -0.4};
  const int64_t gps_tick = tick - tick % 100;
  s.gps.tick = gps_tick;
  s.gps.fresh = tick % 100 == 0;
  s.gps.measured_tick = gps_tick - 120;
  s.gps.fix = GpsFix::k3d;
  s.gps.position = kFrame.geodeticFromEnu({0.1 * static_cast<double>(gps_tick) / 100, 20, 10});
  s.gps.vel_NED_mps = {0, 0.1, 0};
  return s;
}

struct Rig {
  FaultSet set{quadVehicle(), 5, kDt, kKsfoHome};
  SensorSamples at(int64_t tick) {
    SensorSamples s = raw(tick);
    set.corruptSensors(tick, &s);
    return s;
  }
  // Runs ticks [from, to) and returns the sample at to - 1.
  SensorSamples run(int64_t from, int64_t to) {
    SensorSamples s;
    for (int64_t t = from; t < to; ++t) s = at(t);
    return s;
  }
};

TEST(SensorFault, NoFaultPassesSamplesThrough) {
  Rig rig;
  for (int64_t t = 0; t < 250; ++t) {
    const SensorSamples in = raw(t), out = rig.at(t);
    EXPECT_EQ(out.imu.gyro_B_radps, in.imu.gyro_B_radps);
    EXPECT_EQ(out.baro.baro_alt_m, in.baro.baro_alt_m);
    EXPECT_EQ(out.baro.fresh, in.baro.fresh);
    EXPECT_EQ(out.mag.mag_B_gauss, in.mag.mag_B_gauss);
    EXPECT_EQ(out.gps.position.lat_deg, in.gps.position.lat_deg);
    EXPECT_EQ(out.gps.fresh, in.gps.fresh);
  }
}

TEST(SensorFault, BiasAddsExactlyValueToTheNamedAxisOnly) {
  Rig rig;
  rig.run(0, 10);
  rig.set.activate(faultFrom("{sensor: imu.gyro.x, kind: bias, value: 0.02}"), 10);
  for (int64_t t = 10; t < 30; ++t) {
    const SensorSamples in = raw(t), out = rig.at(t);
    EXPECT_EQ(out.imu.gyro_B_radps.x(), in.imu.gyro_B_radps.x() + 0.02);
    EXPECT_EQ(out.imu.gyro_B_radps.y(), in.imu.gyro_B_radps.y());
    EXPECT_EQ(out.imu.gyro_B_radps.z(), in.imu.gyro_B_radps.z());
    EXPECT_EQ(out.imu.accel_B_mps2, in.imu.accel_B_mps2);
  }
}

TEST(SensorFault, BaroBiasMovesAltitudeAndPressureTogether) {
  Rig rig;
  rig.set.activate(faultFrom("{sensor: baro, kind: bias, value: 3}"), 0);
  const SensorSamples out = rig.at(40), in = raw(40);
  EXPECT_EQ(out.baro.baro_alt_m, in.baro.baro_alt_m + 3);
  EXPECT_EQ(out.baro.pressure_Pa, isa::pressure_Pa(in.baro.baro_alt_m + 3));
}

TEST(SensorFault, RampHalfwayGivesHalfTheBias) {
  Rig rig;
  rig.set.activate(faultFrom("{sensor: imu.accel.z, kind: bias, value: 0.4, ramp_s: 2}"), 100);
  EXPECT_DOUBLE_EQ(rig.at(1100).imu.accel_B_mps2.z(), raw(1100).imu.accel_B_mps2.z() + 0.2);
  EXPECT_DOUBLE_EQ(rig.at(2100).imu.accel_B_mps2.z(), raw(2100).imu.accel_B_mps2.z() + 0.4);
}

TEST(SensorFault, DriftGrowsRateTimesTime) {
  Rig rig;
  rig.set.activate(faultFrom("{sensor: imu.accel.z, kind: drift, rate: 0.1}"), 200);
  for (int64_t t : {200, 700, 1200, 3200}) {
    const double expected = raw(t).imu.accel_B_mps2.z() + 0.1 * static_cast<double>(t - 200) * kDt;
    EXPECT_DOUBLE_EQ(rig.at(t).imu.accel_B_mps2.z(), expected) << t;
  }
  EXPECT_EQ(rig.at(3201).imu.accel_B_mps2.x(), raw(3201).imu.accel_B_mps2.x());
}

TEST(SensorFault, ScaleMultipliesExactly) {
  Rig rig;
  rig.set.activate(faultFrom("{sensor: mag.y, kind: scale, factor: 1.5}"), 0);
  const SensorSamples out = rig.at(30), in = raw(30);
  EXPECT_EQ(out.mag.mag_B_gauss.y(), in.mag.mag_B_gauss.y() * 1.5);
  EXPECT_EQ(out.mag.mag_B_gauss.x(), in.mag.mag_B_gauss.x());
  EXPECT_EQ(out.mag.mag_B_gauss.z(), in.mag.mag_B_gauss.z());
}

TEST(SensorFault, MagInterferenceAddsTheFieldExactly) {
  Rig rig;
  rig.set.activate(faultFrom("{sensor: mag, kind: interference, field: [0.1, -0.2, 0.05]}"), 0);
  const SensorSamples out = rig.at(50), in = raw(50);
  EXPECT_EQ(out.mag.mag_B_gauss, in.mag.mag_B_gauss + Eigen::Vector3d(0.1, -0.2, 0.05));
}

TEST(SensorFault, StuckHoldsTheValueAtActivation) {
  Rig rig;
  rig.run(0, 300);
  rig.set.activate(faultFrom("{sensor: imu.gyro, kind: stuck}"), 300);
  const Eigen::Vector3d held = raw(300).imu.gyro_B_radps;
  for (int64_t t = 300; t < 400; ++t) {
    const SensorSamples out = rig.at(t);
    EXPECT_EQ(out.imu.gyro_B_radps, held) << t;
    EXPECT_TRUE(out.imu.fresh);
    EXPECT_EQ(out.imu.accel_B_mps2, raw(t).imu.accel_B_mps2);
  }
}

TEST(SensorFault, DropoutClearsFreshAndHoldsTheLastSample) {
  Rig rig;
  rig.run(0, 100);
  rig.set.activate(faultFrom("{sensor: imu, kind: dropout, id: d}"), 100);
  for (int64_t t = 100; t < 150; ++t) {
    const SensorSamples out = rig.at(t);
    EXPECT_FALSE(out.imu.fresh) << t;
    EXPECT_EQ(out.imu.tick, 99);
    EXPECT_EQ(out.imu.gyro_B_radps, raw(99).imu.gyro_B_radps);
    EXPECT_EQ(out.baro.fresh, raw(t).baro.fresh);  // other sensors unaffected
  }
  rig.set.clear("d", 150);
  EXPECT_TRUE(rig.at(150).imu.fresh);
  EXPECT_EQ(rig.at(151).imu.gyro_B_radps, raw(151).imu.gyro_B_radps);
}

TEST(SensorFault, DelayReturnsTheSampleFromDelayAgoExactly) {
  Rig rig;
  rig.set.declare(faultFrom("{sensor: imu, kind: delay, delay_s: 0.05}"));
  rig.set.declare(faultFrom("{sensor: baro, kind: delay, delay_s: 0.1}"));
  rig.run(0, 500);
  rig.set.activate(faultFrom("{sensor: imu, kind: delay, delay_s: 0.05}"), 500);
  rig.set.activate(faultFrom("{sensor: baro, kind: delay, delay_s: 0.1}"), 500);
  for (int64_t t = 500; t < 700; ++t) {
    const SensorSamples out = rig.at(t);
    EXPECT_TRUE(out.imu.fresh);
    EXPECT_EQ(out.imu.tick, t);
    EXPECT_EQ(out.imu.gyro_B_radps, raw(t - 50).imu.gyro_B_radps) << t;
    EXPECT_EQ(out.imu.accel_B_mps2, raw(t - 50).imu.accel_B_mps2) << t;
    // Baro fresh every 20 ticks: its sample 100 ticks ago is one of them.
    EXPECT_EQ(out.baro.fresh, t % 20 == 0) << t;
    EXPECT_EQ(out.baro.baro_alt_m, raw(t - t % 20 - 100).baro.baro_alt_m) << t;
  }
}

TEST(SensorFault, SpikeOnceEveryPeriodFromActivation) {
  Rig rig;
  rig.set.activate(faultFrom("{sensor: baro, kind: spike, magnitude: 5, period_s: 0.1}"), 10);
  for (int64_t t = 10; t < 400; ++t) {
    const SensorSamples out = rig.at(t);
    if (!out.baro.fresh) continue;
    // Spikes due at 10, 110, 210, 310 land on the first baro sample after: 20, 120, 220, 320.
    const bool spike = t == 20 || t == 120 || t == 220 || t == 320;
    EXPECT_EQ(out.baro.baro_alt_m, raw(t).baro.baro_alt_m + (spike ? 5 : 0)) << t;
  }
}

TEST(SensorFault, GpsGlitchOffsetsPositionThroughTheGeodeticFrame) {
  Rig rig;
  rig.set.activate(faultFrom("{sensor: gps, kind: glitch, offset_m: [3, -4, 5], id: g}"), 150);
  const SensorSamples out = rig.at(200), in = raw(200);
  ASSERT_TRUE(out.gps.fresh);
  const Eigen::Vector3d d = kFrame.enuFromGeodetic(out.gps.position) - kFrame.enuFromGeodetic(in.gps.position);
  EXPECT_NEAR(d.x(), 3, 1e-6);
  EXPECT_NEAR(d.y(), -4, 1e-6);
  EXPECT_NEAR(d.z(), 5, 1e-6);
  EXPECT_EQ(out.gps.vel_NED_mps, in.gps.vel_NED_mps);
  rig.set.clear("g", 250);
  EXPECT_EQ(rig.at(300).gps.position.lat_deg, raw(300).gps.position.lat_deg);
}

TEST(SensorFault, GpsLossMeansNoFixAndNoFreshSamples) {
  Rig rig;
  rig.run(0, 150);
  rig.set.activate(faultFrom("{sensor: gps, kind: loss, duration_s: 0.5}"), 150);
  for (int64_t t = 150; t < 650; ++t) {
    const SensorSamples out = rig.at(t);
    EXPECT_FALSE(out.gps.fresh) << t;
    EXPECT_EQ(out.gps.fix, GpsFix::kNone);
  }
  const SensorSamples back = rig.at(700);
  EXPECT_TRUE(back.gps.fresh);
  EXPECT_EQ(back.gps.fix, GpsFix::k3d);
}

// Standard deviation of (corrupted - raw) gyro x over n IMU samples.
std::vector<double> gyroNoise(uint64_t seed, const std::string& map, int n) {
  FaultSet set(quadVehicle(), seed, kDt);
  set.activate(faultFrom(map), 0);
  std::vector<double> out;
  for (int64_t t = 0; t < n; ++t) {
    SensorSamples s = raw(t);
    set.corruptSensors(t, &s);
    out.push_back(s.imu.gyro_B_radps.x() - raw(t).imu.gyro_B_radps.x());
  }
  return out;
}

double stddev(const std::vector<double>& v) {
  double m = 0, q = 0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  for (double x : v) q += (x - m) * (x - m);
  return std::sqrt(q / static_cast<double>(v.size() - 1));
}

TEST(SensorFault, NoiseScaleIsTimesTheSensorsOwnSigma) {
  // Own gyro sigma: 3.3948e-4 rad/s/sqrt(Hz) / sqrt(1 ms) = 1.0735e-2 rad/s per sample.
  const double own = 3.3948e-4 / std::sqrt(0.001);
  EXPECT_DOUBLE_EQ(ownWhiteSigma(SensorSignal::kGyro, SensorsConfig{}, 0).x(), own);
  const std::vector<double> a = gyroNoise(3, "{sensor: imu.gyro, kind: noise, scale: 2}", 40000);
  EXPECT_NEAR(stddev(a), 2 * own, 2 * own * 0.02);
  EXPECT_EQ(a, gyroNoise(3, "{sensor: imu.gyro, kind: noise, scale: 2}", 40000));
  EXPECT_NE(a, gyroNoise(4, "{sensor: imu.gyro, kind: noise, scale: 2}", 40000));
  const std::vector<double> b = gyroNoise(3, "{sensor: imu.gyro.x, kind: noise, sigma: 0.1}", 40000);
  EXPECT_NEAR(stddev(b), 0.1, 0.1 * 0.02);
}

TEST(SensorFault, BaroOwnSigmaIsThePressureNoiseInMetres) {
  // Near sea level 1 Pa is about 0.083 m of ISA altitude.
  const SensorsConfig c;
  const double p = isa::pressure_Pa(4);
  const double numeric = isa::altitude_m(p - 0.5) - isa::altitude_m(p + 0.5);
  EXPECT_NEAR(ownWhiteSigma(SensorSignal::kBaro, c, p).x(), numeric * c.baro.noise_rms_Pa, 1e-9);
  EXPECT_NEAR(numeric, 0.0833, 5e-4);
}

TEST(SampleDelayLine, KeysSamplesByTick) {
  SampleDelayLine<BaroSample> line(39);  // 40 slots
  for (int64_t t = 0; t < 100; t += 20) {
    BaroSample s;
    s.tick = t;
    s.fresh = true;
    s.baro_alt_m = static_cast<double>(t);
    line.record(s);
  }
  ASSERT_NE(line.at(80), nullptr);
  EXPECT_EQ(line.at(80)->baro_alt_m, 80);
  EXPECT_EQ(line.at(70), nullptr);     // never produced
  EXPECT_EQ(line.at(40), nullptr);     // its slot was reused by tick 80
  line.reserve(100);
  ASSERT_NE(line.at(60), nullptr);
  EXPECT_EQ(line.at(80)->baro_alt_m, 80);  // kept across growth
  EXPECT_EQ(line.at(60)->baro_alt_m, 60);
  EXPECT_EQ(line.horizonTicks(), 100);
}

}  // namespace
}  // namespace quadsim
