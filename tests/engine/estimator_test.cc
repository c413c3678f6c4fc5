// The state estimator (engine/estimator.h and its filters attitude_filter.h,
// altitude_filter.h, position_filter.h, axis_kalman_filter.h): unit checks of each filter
// against closed forms and an independent computation, then real flights of the iris in a
// World with the default Sensors and the CascadedController flying ON THE ESTIMATE.
#include "engine/estimation/estimator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/control/cascaded_controller.h"
#include "engine/core/euler.h"
#include "engine/physics/world.h"
#include "engine/sensors/sensors.h"
#include "tests/test_vehicles.h"
#include "vehicles/airframe_builder.h"

namespace quadsim {
namespace {

constexpr double kG = 9.80665;

VehicleConfig iris() { return test::shippedVehicle("iris"); }

std::string invalidArgument(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

double wrapDeg(double a) { return std::remainder(a, 360.0); }

// Angle between body z and world z [deg].
double tiltDeg(const Eigen::Quaterniond& q) {
  return radToDeg(std::acos(std::clamp((q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0)));
}

// Per-signal RMS accumulator.
struct Rms {
  double sum = 0;
  int n = 0;
  void add(double e) {
    sum += e * e;
    ++n;
  }
  double value() const { return n > 0 ? std::sqrt(sum / n) : 0; }
};

// Estimate-vs-truth and hold errors over a window.
struct Errors {
  Rms roll_deg, pitch_deg, yaw_deg, z_m, xy_m, vel_mps, hold_m;
  Rms true_roll_deg, true_pitch_deg, true_yaw_deg;
};

// One iris on the ground (CoM at rest height), its default sensor suite, the estimator and
// the cascaded controller flying on the estimate (DESIGN.md §2 steps 3-4).
class EstimatedFlight {
 public:
  explicit EstimatedFlight(uint64_t seed, double yaw_rad = 0,
                           const SensorsConfig& sensors = SensorsConfig{},
                           EstimatorConfig est = EstimatorConfig{})
      : vehicle_config_(iris()), world_(WorldConfig{}) {
    auto v = buildVehicle(vehicle_config_, world_.dt_s());
    BodyState s0;
    s0.p_WB.z() = vehicle_config_.collision.bottom_m();
    s0.q_WB = quatFromEuler(0, 0, yaw_rad);
    v->setState(s0);
    vehicle_ = &world_.vehicle(world_.addVehicle(std::move(v)));
    SensorContext ctx;
    ctx.physics_rate_hz = world_.config().rate_hz;
    ctx.scenario_seed = seed;
    sensors_ = std::make_unique<Sensors>(sensors, ctx);
    est.initial_p_WB = s0.p_WB;
    estimator_ = std::make_unique<Estimator>(est, ctx, sensors.mag.field);
    controller_ = std::make_unique<CascadedController>(vehicle_config_, CascadedConfig{});
    sigma_.assign(vehicle_config_.rotors.size(), 0.0);
    estimator_->update(sensors_->update(0, vehicle_->state()));
  }

  // Flies sp for duration_s; after each tick calls observe(truth, estimate).
  void fly(const Setpoint& sp, double duration_s,
           const std::function<void(const BodyState&, const Estimate&)>& observe = {}) {
    const auto n = static_cast<int64_t>(std::lround(duration_s * world_.config().rate_hz));
    for (int64_t k = 0; k < n; ++k) {
      if (world_.tick() % 2 == 0) {  // controller at 500 Hz
        controller_->update(sp, estimator_->estimate(), &sigma_);
        vehicle_->setMotorCommands(sigma_);
      }
      world_.step();
      const BodyState truth = vehicle_->state();
      estimator_->update(sensors_->update(world_.tick(), truth));
      if (observe) observe(truth, estimator_->estimate());
    }
  }

  const Estimator& estimator() const { return *estimator_; }
  const Sensors& sensors() const { return *sensors_; }
  const VehicleConfig& vehicleConfig() const { return vehicle_config_; }

 private:
  VehicleConfig vehicle_config_;
  World world_;
  Vehicle* vehicle_ = nullptr;
  std::unique_ptr<Sensors> sensors_;
  std::unique_ptr<Estimator> estimator_;
  std::unique_ptr<CascadedController> controller_;
  std::vector<double> sigma_;
};

Setpoint idle() { return Setpoint{}; }
Setpoint hold(double x, double y, double z, double yaw_rad = 0) {
  Setpoint sp;
  sp.mode = Setpoint::Mode::kPosition;
  sp.p_W = Eigen::Vector3d(x, y, z);
  sp.yaw_rad = yaw_rad;
  return sp;
}

// Adds one tick's estimate-vs-truth errors, and the hold error against sp.
void accumulate(const BodyState& t, const Estimate& e, const Eigen::Vector3d& sp, Errors* out) {
  const Eigen::Vector3d rt = eulerFromQuat(t.q_WB);
  const Eigen::Vector3d re = eulerFromQuat(e.q_WB);
  out->roll_deg.add(wrapDeg(radToDeg(re.x() - rt.x())));
  out->pitch_deg.add(wrapDeg(radToDeg(re.y() - rt.y())));
  out->yaw_deg.add(wrapDeg(radToDeg(re.z() - rt.z())));
  out->z_m.add(e.p_WB.z() - t.p_WB.z());
  out->xy_m.add((e.p_WB - t.p_WB).head<2>().norm());
  out->vel_mps.add((e.v_WB_W - t.v_WB_W).norm());
  out->hold_m.add((t.p_WB - sp).norm());
  out->true_roll_deg.add(radToDeg(rt.x()));
  out->true_pitch_deg.add(radToDeg(rt.y()));
  out->true_yaw_deg.add(wrapDeg(radToDeg(rt.z())));  // yaw set point 0
}

// ---------------------------------------------------------------------- AxisKalmanFilter

TEST(AxisKalmanFilter, PredictIntegratesAccelerationExactly) {
  // GIVEN p = 1, v = 2, input error b = 0.5 and an input of 3.5 (true acceleration 3)
  AxisKalmanFilter kf;
  kf.reset(1, 2, 0.5, 0, 0, 0);
  for (int k = 0; k < 1000; ++k) kf.predict(3.5, 1e-3, AxisKalmanNoise{});
  // THEN after 1 s: p = 1 + 2 + 3/2, v = 2 + 3 (constant acceleration, closed form)
  EXPECT_NEAR(kf.p(), 4.5, 1e-9);
  EXPECT_NEAR(kf.v(), 5.0, 1e-9);
  EXPECT_NEAR(kf.b(), 0.5, 1e-12);
}

TEST(AxisKalmanFilter, CovariancePredictEqualsMatrixForm) {
  // GIVEN a correlated covariance (from an update) and the discrete model written as
  // matrices: F = [1 dt -dt^2/2; 0 1 -dt; 0 0 1], Q from Bar-Shalom eq. 6.2.2-12 plus the
  // bias random walk
  AxisKalmanFilter kf;
  kf.reset(0.3, -0.2, 0.1, 1.5, 0.7, 0.2);
  kf.updatePosition(1.0, 0.5);
  kf.updateVelocity(0.4, 0.3);
  const AxisKalmanNoise noise{0.3, 0.05};
  const double dt = 0.02;
  Eigen::Matrix3d F;
  F << 1, dt, -0.5 * dt * dt, 0, 1, -dt, 0, 0, 1;
  const double qa = noise.accel_noise_mps2_rthz * noise.accel_noise_mps2_rthz;
  const double qb = noise.bias_rw_mps3_rthz * noise.bias_rw_mps3_rthz;
  Eigen::Matrix3d Q = Eigen::Matrix3d::Zero();
  Q(0, 0) = qa * dt * dt * dt / 3;
  Q(0, 1) = Q(1, 0) = qa * dt * dt / 2;
  Q(1, 1) = qa * dt;
  Q(2, 2) = qb * dt;
  const Eigen::Matrix3d expected = F * kf.P() * F.transpose() + Q;
  const Eigen::Vector3d x_expected = F * kf.x() + Eigen::Vector3d(0.5 * dt * dt, dt, 0) * 2.5;
  // WHEN the filter predicts one step with input 2.5
  kf.predict(2.5, dt, noise);
  // THEN state and covariance equal the matrix form
  EXPECT_LT((kf.x() - x_expected).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((kf.P() - expected).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(AxisKalmanFilter, ScalarUpdateMatchesClosedForm) {
  // GIVEN prior sigma_p 2, measurement sigma 1: gain 4 / 5, posterior variance 4 / 5
  AxisKalmanFilter kf;
  kf.reset(0, 0, 0, 2, 1, 1);
  kf.updatePosition(5, 1);
  EXPECT_NEAR(kf.p(), 4.0, 1e-12);
  EXPECT_NEAR(kf.P()(0, 0), 0.8, 1e-12);
  EXPECT_NEAR(kf.v(), 0.0, 1e-12);  // uncorrelated prior: v untouched
}

// ------------------------------------------------------------------------ AttitudeFilter

TEST(AttitudeFilter, InitialisesRollPitchYawFromAccelAndMag) {
  const MagneticFieldConfig field;
  const Eigen::Vector3d m_W = earthField_W_gauss(field);
  AttitudeFilter f(AttitudeFilterConfig{}, m_W, kG);
  for (const Eigen::Vector3d& rpy_deg : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, -5, 90),
                                        Eigen::Vector3d(-20, 15, -135)}) {
    const Eigen::Quaterniond q =
        quatFromEuler(degToRad(rpy_deg.x()), degToRad(rpy_deg.y()), degToRad(rpy_deg.z()));
    // At rest f_B = R^T (0, 0, g); the field m_B = R^T m_W.
    f.initialise(q.conjugate() * Eigen::Vector3d(0, 0, kG), q.conjugate() * m_W,
                 Eigen::Vector3d::Zero());
    EXPECT_LT(f.q_WB().angularDistance(q), 1e-9) << rpy_deg.transpose();
  }
}

TEST(AttitudeFilter, GyroBiasConvergesFromZero) {
  // GIVEN a body at rest yawed 30 deg, a gyro with a constant 0.02 rad/s bias per axis, ideal
  // accel and mag, the filter started with bias 0
  const Eigen::Vector3d m_W = earthField_W_gauss(MagneticFieldConfig{});
  AttitudeFilter f(AttitudeFilterConfig{}, m_W, kG);
  const Eigen::Quaterniond q = quatFromEuler(0, 0, degToRad(30));
  const Eigen::Vector3d f_B = q.conjugate() * Eigen::Vector3d(0, 0, kG);
  const Eigen::Vector3d m_B = q.conjugate() * m_W;
  const Eigen::Vector3d bias(0.02, -0.02, 0.02);
  f.initialise(f_B, m_B, Eigen::Vector3d::Zero());
  for (int k = 0; k < 600000; ++k) {  // 600 s at 1 kHz, mag at 100 Hz
    f.updateImu(1e-3, bias, f_B, nullptr, Eigen::Vector3d::Zero());
    if (k % 10 == 0) f.updateMag(1e-2, m_B);
  }
  // THEN the bias is found (the integrator's time constant is kP / kI = 25 s) and the
  // attitude holds
  EXPECT_LT((f.gyroBias_B() - bias).norm(), 1e-5);
  EXPECT_LT(radToDeg(f.q_WB().angularDistance(q)), 0.01);
}

TEST(AttitudeFilter, AccelBiasTrackerRemovesTiltError) {
  // GIVEN a level body and an accelerometer x bias of 0.2 m/s^2 (a tilt of 1.17 deg if taken
  // as gravity), perfect gyro and mag
  const Eigen::Vector3d m_W = earthField_W_gauss(MagneticFieldConfig{});
  AttitudeFilterConfig tracker_on;
  tracker_on.accel_bias_tau_s = 10.0;  // off by default (it misreads wind drag as bias)
  AttitudeFilter f(tracker_on, m_W, kG);
  const Eigen::Vector3d f_B(0.2, 0, kG);
  f.initialise(f_B, m_W, Eigen::Vector3d::Zero());
  EXPECT_NEAR(tiltDeg(f.q_WB()), radToDeg(std::atan2(0.2, kG)), 1e-6);
  for (int k = 0; k < 120000; ++k) {
    f.updateImu(1e-3, Eigen::Vector3d::Zero(), f_B, nullptr, Eigen::Vector3d::Zero());
    if (k % 10 == 0) f.updateMag(1e-2, m_W);
  }
  // THEN after 120 s (12 tracker time constants) the bias is known and the tilt is gone
  EXPECT_NEAR(f.accelBias_B().x(), 0.2, 1e-4);
  EXPECT_LT(radToDeg(f.q_WB().angularDistance(Eigen::Quaterniond::Identity())), 0.01);
}

TEST(AttitudeFilter, RejectsBadConfig) {
  AttitudeFilterConfig c;
  c.kp_accel_per_s = -1;
  EXPECT_EQ(invalidArgument([&] { c.validate(); }),
            "AttitudeFilterConfig.kp_accel_per_s: expected >= 0, got -1.000000");
}

// ------------------------------------------------------------------------ AltitudeFilter

TEST(AltitudeFilter, RemovesBaroOffsetAndFollowsClimb) {
  // GIVEN a baro that reads 3 m too high, a vehicle at rest at 0.05 m then climbing at 1 m/s
  AltitudeFilter f(AltitudeFilterConfig{}, 0.05);
  for (int k = 0; k < 10; ++k) f.updateBaro(0.05 + 3.0);
  EXPECT_TRUE(f.ready());
  EXPECT_NEAR(f.baroOffset_m(), 3.0, 1e-12);
  EXPECT_NEAR(f.z_m(), 0.05, 1e-12);
  // WHEN it accelerates at 1 m/s^2 for 1 s, then climbs at 1 m/s for 9 s (ideal IMU and
  // baro at 50 Hz; truth z(t) = 0.05 + t^2 / 2, then 0.55 + (t - 1))
  auto truth_z = [](double t) { return t < 1 ? 0.05 + 0.5 * t * t : 0.55 + (t - 1); };
  for (int k = 1; k <= 10000; ++k) {
    f.predict(k <= 1000 ? 1.0 : 0.0, 1e-3);
    if (k % 20 == 0) f.updateBaro(truth_z(k * 1e-3) + 3.0);
  }
  // THEN the estimate follows (closed form 9.55 m, 1 m/s)
  EXPECT_NEAR(f.z_m(), 9.55, 0.01);
  EXPECT_NEAR(f.vz_mps(), 1.0, 0.01);
  EXPECT_NEAR(f.accelError_mps2(), 0.0, 0.01);
}

TEST(AltitudeFilter, RejectsBadConfig) {
  AltitudeFilterConfig c;
  c.baro_sigma_m = 0;
  EXPECT_EQ(invalidArgument([&] { c.validate(); }),
            "AltitudeFilterConfig.baro_sigma_m: expected > 0, got 0.000000");
}

// ------------------------------------------------------------------------ PositionFilter

TEST(PositionFilter, DelayedUpdateEqualsUndelayedFilter) {
  // GIVEN two filters fed the same accelerations; A gets each GPS sample 120 ticks late
  // (replayed), B at its measured tick, as if there were no latency
  const double dt = 1e-3;
  PositionFilter a(PositionFilterConfig{}, Eigen::Vector2d::Zero(), dt);
  PositionFilter b(PositionFilterConfig{}, Eigen::Vector2d::Zero(), dt);
  auto accel = [](int64_t k) { return Eigen::Vector2d(std::sin(k * 1e-3), 0.3); };
  auto truthP = [](int64_t k) { return Eigen::Vector2d(0.01 * k * 1e-3, -0.2); };
  std::vector<std::pair<int64_t, Eigen::Vector2d>> pending;
  for (int64_t k = 0; k <= 3000; ++k) {
    a.predict(k, accel(k), dt, Eigen::Vector2d::Zero());
    b.predict(k, accel(k), dt, Eigen::Vector2d::Zero());
    if (k % 200 == 0) b.updateGps(k, truthP(k), Eigen::Vector2d(0.01, 0));
    if (k % 200 == 120 && k >= 120) a.updateGps(k - 120, truthP(k - 120), Eigen::Vector2d(0.01, 0));
    // THEN, once A has received the sample B got, both have the same state
    if (k % 200 == 120 && k >= 120) {
      EXPECT_NEAR((a.p_xy() - b.p_xy()).norm(), 0, 1e-12) << k;
      EXPECT_NEAR((a.v_xy() - b.v_xy()).norm(), 0, 1e-12) << k;
    }
  }
}

TEST(PositionFilter, TracksPositionStepThroughLatency) {
  // GIVEN a GPS with 120 ms latency and a true position that steps by 1 m east at t = 2 s
  // (the accelerations not seen by the IMU: the worst case for the filter)
  const double dt = 1e-3;
  GpsConfig receiver;
  receiver.rate_hz = 5;  // fixes every 200 ticks below
  PositionFilterConfig config;
  config.setGpsWeights(receiver);
  PositionFilter f(config, Eigen::Vector2d::Zero(), dt);
  auto truth = [](int64_t k) { return Eigen::Vector2d(k >= 2000 ? 1.0 : 0.0, 0.0); };
  EXPECT_FALSE(f.hasFix());
  double p_at_first_fix = 1e9;
  for (int64_t k = 0; k <= 8000; ++k) {
    f.predict(k, Eigen::Vector2d::Zero(), dt, Eigen::Vector2d::Zero());
    if (k % 200 == 0 && k >= 120) {
      f.updateGps(k - 120, truth(k - 120), Eigen::Vector2d::Zero());
      if (p_at_first_fix > 1e8) p_at_first_fix = f.p_xy().x();
    }
    if (k == 100) {  // before the first fix: held at the initial position
      EXPECT_EQ(f.p_xy(), Eigen::Vector2d::Zero());
    }
  }
  EXPECT_TRUE(f.hasFix());
  // THEN 6 s after the step the estimate has followed it to within a centimetre
  EXPECT_NEAR(f.p_xy().x(), 1.0, 0.01);
  EXPECT_NEAR(f.p_xy().y(), 0.0, 1e-6);
  EXPECT_EQ(f.droppedSamples(), 0);
}

TEST(PositionFilter, GpsWeightsFollowTheReceiver) {
  // GIVEN the default receiver (velocity density 0.2 m/s/sqrt(Hz)) at 5 and at 10 Hz
  GpsConfig gps;
  PositionFilterConfig c;
  gps.rate_hz = 5;
  c.setGpsWeights(gps);
  // THEN velocity sigma = 1.1 x the per-sample sigma 0.2 sqrt(5), position 5 cm
  EXPECT_NEAR(c.gps_vel_sigma_mps, 1.1 * 0.2 * std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(c.gps_pos_sigma_m, 0.05, 1e-12);
  // AND at 10 Hz the position variance doubles (the same information per second); the
  // defaults are the default receiver's weights
  gps.rate_hz = 10;
  c.setGpsWeights(gps);
  EXPECT_NEAR(c.gps_pos_sigma_m * c.gps_pos_sigma_m, 2 * 0.05 * 0.05, 1e-12);
  EXPECT_NEAR(c.gps_pos_sigma_m, PositionFilterConfig{}.gps_pos_sigma_m, 1e-12);
  EXPECT_NEAR(c.gps_vel_sigma_mps, PositionFilterConfig{}.gps_vel_sigma_mps, 1e-12);
  EXPECT_EQ(GpsConfig{}.rate_hz, 10);
}

TEST(PositionFilter, RejectsBadConfig) {
  PositionFilterConfig c;
  c.history_s = 0;
  EXPECT_EQ(invalidArgument([&] { c.validate(); }),
            "PositionFilterConfig.history_s: expected > 0, got 0.000000");
}

// ---------------------------------------------------------------------------- Estimator

TEST(EstimatorStatic, AtRestConvergesToTruth) {
  // GIVEN the iris at rest on the ground with the default sensors (turn-on biases drawn)
  EstimatedFlight f(11);
  const double rest_z = f.vehicleConfig().collision.bottom_m();
  Errors err;
  f.fly(idle(), 30, [&](const BodyState& t, const Estimate& e) {
    if (f.estimator().startupDone()) accumulate(t, e, t.p_WB, &err);
  });
  Estimate e;
  f.fly(idle(), 0.001, [&](const BodyState&, const Estimate& x) { e = x; });
  const Eigen::Vector3d rpy = eulerFromQuat(e.q_WB);
  std::printf("static: roll %.4f pitch %.4f yaw %.4f deg, z %.4f (rest %.4f) m, "
              "rms roll %.4f pitch %.4f yaw %.4f deg\n",
              radToDeg(rpy.x()), radToDeg(rpy.y()), radToDeg(rpy.z()), e.p_WB.z(), rest_z,
              err.roll_deg.value(), err.pitch_deg.value(), err.yaw_deg.value());
  // THEN level within 0.3 deg (measured 0.02 / 0.19: the start-up gyro-bias mean leaves
  // 4.8e-4 rad/s per axis, 0.06 deg at kP 0.5 until the integrator removes it, and the
  // GPS-aided term passes on ~0.1 deg of GPS wander), the true yaw 0 within 0.6 deg (a tilt
  // error d shows as a heading error of tan(61 deg) d = 1.8 d through the inclined field,
  // plus mag noise), z within 0.1 m of the rest height (baro 0.085 m per sample, filtered)
  EXPECT_LT(std::abs(radToDeg(rpy.x())), 0.3);
  EXPECT_LT(std::abs(radToDeg(rpy.y())), 0.3);
  EXPECT_LT(std::abs(radToDeg(rpy.z())), 0.6);
  EXPECT_NEAR(e.p_WB.z(), rest_z, 0.1);
  EXPECT_LT(e.p_WB.head<2>().norm(), 0.3);  // the GPS position wander: 0.11 m sigma
  EXPECT_LT(e.v_WB_W.norm(), 0.1);
}

TEST(EstimatorStatic, YawInitialisedAt90Degrees) {
  // GIVEN the iris at rest, yawed 90 deg (nose north)
  EstimatedFlight f(5, degToRad(90));
  // THEN the very first estimate (tick 0: first accel + mag) already has the yaw
  const double yaw0 = radToDeg(eulerFromQuat(f.estimator().estimate().q_WB).z());
  double yaw_end = 0;
  f.fly(idle(), 5, [&](const BodyState&, const Estimate& e) {
    yaw_end = radToDeg(eulerFromQuat(e.q_WB).z());
  });
  std::printf("yaw 90: first %.3f deg, after 5 s %.3f deg\n", yaw0, yaw_end);
  EXPECT_NEAR(yaw0, 90, 3.0);     // one mag sample: 1 deg sigma on the horizontal field
  EXPECT_NEAR(yaw_end, 90, 0.5);  // start-up means and 4.5 s of filtering
}

TEST(EstimatorStatic, GyroTurnOnBiasEstimated) {
  // GIVEN a gyro with a large turn-on bias (sigma 0.03 rad/s, 3.5 times the default; the
  // filter clamps its bias estimate at 0.1 rad/s per axis, 3.3 sigma of this draw)
  SensorsConfig sensors;
  sensors.imu.gyro = NoiseConfig3::uniform({3.3948e-4, 3.8785e-5, 1000.0, 0.03});
  EstimatedFlight f(3, 0, sensors);
  f.fly(idle(), 20);
  const Eigen::Vector3d truth_bias = f.sensors().imu().gyroNoise().state().bias();
  const Eigen::Vector3d est_bias = f.estimator().attitude().gyroBias_B();
  std::printf("gyro bias true %s, estimated error %.2e rad/s\n",
              std::to_string(truth_bias.norm()).c_str(), (est_bias - truth_bias).norm());
  ASSERT_GT(truth_bias.norm(), 0.02);  // the draw is large (the test would be vacuous)
  // THEN the bias is known to 1e-3 rad/s (the mean of 0.5 s of 0.0107 rad/s samples, then
  // the integrator), and the rate output is bias-free
  EXPECT_LT((est_bias - truth_bias).norm(), 1e-3);
  const Eigen::Quaterniond q = f.estimator().estimate().q_WB;
  EXPECT_LT(radToDeg(q.angularDistance(Eigen::Quaterniond::Identity())), 0.5);
}

TEST(EstimatorFlight, IrisHoverOnEstimate) {
  // GIVEN the iris on the ground, default sensors, the cascaded controller on the estimate
  EstimatedFlight f(7);
  const Eigen::Vector3d sp(0, 0, 10);
  // WHEN it rests 1 s (start-up), takes off to 10 m, settles 19 s and hovers 60 s
  f.fly(idle(), 1);
  f.fly(hold(0, 0, 10), 19);
  Errors err;
  f.fly(hold(0, 0, 10), 60,
        [&](const BodyState& t, const Estimate& e) { accumulate(t, e, sp, &err); });
  std::printf("hover 60 s, estimate vs truth RMS: roll %.4f pitch %.4f yaw %.4f deg, "
              "z %.4f m, xy %.4f m, vel %.4f m/s\n",
              err.roll_deg.value(), err.pitch_deg.value(), err.yaw_deg.value(),
              err.z_m.value(), err.xy_m.value(), err.vel_mps.value());
  std::printf("hover 60 s, true: hold RMS %.4f m, roll %.4f pitch %.4f yaw %.4f deg\n",
              err.hold_m.value(), err.true_roll_deg.value(), err.true_pitch_deg.value(),
              err.true_yaw_deg.value());
  // THEN the estimate is close to the truth: roll/pitch are GPS-aided; their residual is
  // the accelerometer's bias random walk, unobservable as tilt in a steady hover (6e-3
  // m/s^3/sqrt(Hz) over ~80 s = 0.054 m/s^2 = 0.32 deg; measured 0.31 deg with the bias
  // tracker off, its default), yaw carries the mag noise, z the baro noise, xy the GPS
  // position wander (0.11 m stationary sigma), velocity the GPS velocity noise (0.45 m/s
  // per sample) filtered. The walk is random: over seeds 1-16 roll and pitch ranged
  // 0.08-0.51 deg and yaw 0.14-0.91 deg (seed 7, used here, is the worst of them); the
  // limits sit above that spread.
  EXPECT_LT(err.roll_deg.value(), 0.65);
  EXPECT_LT(err.pitch_deg.value(), 0.65);
  EXPECT_LT(err.yaw_deg.value(), 1.2);
  EXPECT_LT(err.z_m.value(), 0.2);
  EXPECT_LT(err.xy_m.value(), 0.3);
  EXPECT_LT(err.vel_mps.value(), 0.15);
  // AND the true hold meets the FlightGear rig's figures (0.3 m; roll, pitch, yaw RMS
  // 0.8, 0.7, 1.2 deg)
  EXPECT_LT(err.hold_m.value(), 0.3);
  EXPECT_LT(err.true_roll_deg.value(), 0.8);
  EXPECT_LT(err.true_pitch_deg.value(), 0.7);
  EXPECT_LT(err.true_yaw_deg.value(), 1.2);
}

TEST(EstimatorFlight, TracksPositionStepDespiteGpsLatency) {
  // GIVEN the iris hovering at 10 m on the estimate
  EstimatedFlight f(9);
  f.fly(idle(), 1);
  f.fly(hold(0, 0, 10), 15);
  // WHEN the set point steps 5 m east
  double max_err = 0;
  Eigen::Vector3d p_end = Eigen::Vector3d::Zero();
  f.fly(hold(5, 0, 10), 15, [&](const BodyState& t, const Estimate& e) {
    max_err = std::max(max_err, (e.p_WB - t.p_WB).head<2>().norm());
    p_end = t.p_WB;
  });
  std::printf("5 m step: max estimate error %.4f m, true end x %.4f m\n", max_err, p_end.x());
  // THEN during the move (up to ~3 m/s) the estimate stays within 0.4 m of the truth: an
  // uncompensated 120 ms latency alone would lag by 0.36 m at 3 m/s, plus the GPS wander
  EXPECT_LT(max_err, 0.4);
  EXPECT_NEAR(p_end.x(), 5, 0.3);
}

TEST(EstimatorFlight, DeterministicAcrossRuns) {
  // GIVEN two identical runs (same seed, same flight)
  auto run = [] {
    EstimatedFlight f(21);
    std::vector<double> out;
    f.fly(idle(), 1);
    f.fly(hold(1, -1, 5, 0.5), 5, [&](const BodyState&, const Estimate& e) {
      out.insert(out.end(), {e.p_WB.x(), e.p_WB.y(), e.p_WB.z(), e.v_WB_W.x(), e.q_WB.w(),
                             e.q_WB.x(), e.q_WB.z(), e.w_WB_B.z()});
    });
    return out;
  };
  // THEN the estimates are bit-identical
  const std::vector<double> a = run();
  const std::vector<double> b = run();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_TRUE(a == b);
}

TEST(Estimator, RejectsBadConfig) {
  EstimatorConfig c;
  c.startup_s = -1;
  EXPECT_EQ(invalidArgument([&] { c.validate(); }),
            "EstimatorConfig.startup_s: expected >= 0, got -1.000000");
}

}  // namespace
}  // namespace quadsim
