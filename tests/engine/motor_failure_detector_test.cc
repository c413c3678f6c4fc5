// Motor-failure detection (engine/control/motor_failure_detector.h) from its contract: a
// motor asked for at least min_command whose measured speed stays below speed_ratio of the
// speed its command asks for, for confirm_s without a break, is reported once; and the
// re-allocation that follows (CascadedController::motorFailed, Mixer::setAvailable): the
// failed channel gets 0 and the others still make the demanded thrust and torques.
#include "engine/control/motor_failure_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/control/cascaded_controller.h"
#include "engine/control/mixer.h"
#include "tests/test_vehicles.h"

namespace quadsim {
namespace {

constexpr double kG = 9.80665;

// 1/512 s: a power of two, so that n samples add up to exactly n * kDt and the sample on
// which confirm_s (0.25 s = 128 samples) is reached is known to the sample.
constexpr double kDt = 1.0 / 512;
constexpr int kConfirmSamples = 128;

// Four iris motors: speed command Omega_cmd = 1100 sigma (c_r 1100, Omega_b 0), at most 1100.
VehicleConfig quad() { return test::quadVehicle(); }

// The speed the first-order motor settles at for sigma: what a healthy ESC reports.
double commanded(const MotorConfig& m, double sigma) {
  return std::clamp(m.cr_radps * sigma + m.omega_b_radps, m.omega_min_radps, m.omega_max_radps);
}

// Feeds `samples` identical samples; returns every channel reported, in order.
std::vector<size_t> feed(MotorFailureDetector& d, int samples, const std::vector<double>& sigma,
                         const std::vector<double>& omega_radps) {
  std::vector<size_t> all;
  for (int k = 0; k < samples; ++k) {
    const std::vector<size_t> found = d.update(kDt, sigma, omega_radps);
    all.insert(all.end(), found.begin(), found.end());
  }
  return all;
}

TEST(MotorFailureDetector, DefaultsAreTheDocumentedOnes) {
  const MotorFailureDetectorConfig c;
  EXPECT_DOUBLE_EQ(c.min_command, 0.2);
  EXPECT_DOUBLE_EQ(c.speed_ratio, 0.3);
  EXPECT_DOUBLE_EQ(c.confirm_s, 0.25);
  EXPECT_EQ(kConfirmSamples * kDt, c.confirm_s);
}

TEST(MotorFailureDetector, HealthyMotorsAreNeverReported) {
  const VehicleConfig v = quad();
  MotorFailureDetector d(v, {});
  const std::vector<double> sigma = {0.6, 0.7, 0.8, 1.0};
  std::vector<double> omega;
  for (size_t i = 0; i < 4; ++i) omega.push_back(commanded(v.rotors[i].motor, sigma[i]));
  EXPECT_TRUE(feed(d, 10 * kConfirmSamples, sigma, omega).empty());
}

TEST(MotorFailureDetector, AStoppedMotorIsReportedOnceOnTheSampleThatCompletesConfirmS) {
  // GIVEN motor 2 asked for 0.6 (660 rad/s) and standing still, the others healthy
  const VehicleConfig v = quad();
  MotorFailureDetector d(v, {});
  const std::vector<double> sigma(4, 0.6);
  const std::vector<double> omega = {660, 660, 0, 660};
  // WHEN fed 127 samples (0.248 s): not yet
  EXPECT_TRUE(feed(d, kConfirmSamples - 1, sigma, omega).empty());
  // THEN the 128th (0.25 s of suspicion) reports channel 2
  EXPECT_EQ(d.update(kDt, sigma, omega), std::vector<size_t>{2});
  // AND never again, however long it stays stopped
  EXPECT_TRUE(feed(d, 10 * kConfirmSamples, sigma, omega).empty());
}

TEST(MotorFailureDetector, TheSpeedThresholdIsSpeedRatioOfTheCommandedSpeed) {
  // 0.3 x 660 rad/s = 198 rad/s: exactly there is not below it; just under is.
  const VehicleConfig v = quad();
  const std::vector<double> sigma(4, 0.6);
  const double threshold = 0.3 * commanded(v.rotors[1].motor, 0.6);
  ASSERT_NEAR(threshold, 198, 1e-9);
  MotorFailureDetector at(v, {});
  EXPECT_TRUE(feed(at, 4 * kConfirmSamples, sigma, {660, threshold, 660, 660}).empty());
  MotorFailureDetector below(v, {});
  EXPECT_EQ(feed(below, kConfirmSamples, sigma, {660, std::nextafter(threshold, 0.0), 660, 660}),
            std::vector<size_t>{1});
}

TEST(MotorFailureDetector, TheCommandedSpeedIsClampedToTheMotorsRange) {
  // GIVEN motor 0 with Omega_b 100 and Omega_max 800: sigma 1 asks for min(1100 + 100, 800)
  // = 800 rad/s, so its threshold is 240 rad/s (not 0.3 x 1200 = 360); and motor 1 with
  // Omega_min 400: sigma 0.2 asks for max(220, 400) = 400 rad/s, threshold 120 (not 66).
  VehicleConfig v = quad();
  v.rotors[0].motor.omega_b_radps = 100;
  v.rotors[0].motor.omega_max_radps = 800;
  v.rotors[1].motor.omega_min_radps = 400;
  const std::vector<double> sigma = {1.0, 0.2, 1.0, 1.0};
  MotorFailureDetector turning(v, {});
  EXPECT_TRUE(feed(turning, 4 * kConfirmSamples, sigma, {300, 130, 1100, 1100}).empty());
  MotorFailureDetector slow(v, {});
  EXPECT_EQ(feed(slow, kConfirmSamples, sigma, {239, 110, 1100, 1100}), (std::vector<size_t>{0, 1}));
}

TEST(MotorFailureDetector, ABriefDipDoesNotCountAndRestartsTheClock) {
  // GIVEN motor 1 below threshold for 127 samples, then one healthy sample, repeatedly
  const VehicleConfig v = quad();
  MotorFailureDetector d(v, {});
  const std::vector<double> sigma(4, 0.6);
  const std::vector<double> dipped = {660, 10, 660, 660};
  const std::vector<double> healthy(4, 660);
  for (int round = 0; round < 5; ++round) {
    EXPECT_TRUE(feed(d, kConfirmSamples - 1, sigma, dipped).empty()) << "round " << round;
    EXPECT_TRUE(d.update(kDt, sigma, healthy).empty());
  }
  // THEN it takes a full confirm_s of unbroken suspicion after the last healthy sample
  EXPECT_TRUE(feed(d, kConfirmSamples - 1, sigma, dipped).empty());
  EXPECT_EQ(d.update(kDt, sigma, dipped), std::vector<size_t>{1});
}

TEST(MotorFailureDetector, AMotorAskedForLittleThrustIsNotJudged) {
  // GIVEN every motor stopped: those asked for less than min_command 0.2 are not suspects
  // (an idling or disarmed motor may stand still); 0.2 itself is judged.
  const VehicleConfig v = quad();
  MotorFailureDetector d(v, {});
  const std::vector<double> sigma = {0.0, 0.1, std::nextafter(0.2, 0.0), 0.2};
  EXPECT_EQ(feed(d, 4 * kConfirmSamples, sigma, {0, 0, 0, 0}), std::vector<size_t>{3});
  // AND a motor's suspicion ends when its command drops below min_command
  MotorFailureDetector e(v, {});
  EXPECT_TRUE(feed(e, kConfirmSamples - 1, {0.6, 0.6, 0.6, 0.6}, {0, 660, 660, 660}).empty());
  EXPECT_TRUE(e.update(kDt, {0.1, 0.6, 0.6, 0.6}, {0, 660, 660, 660}).empty());
  EXPECT_TRUE(feed(e, kConfirmSamples - 1, {0.6, 0.6, 0.6, 0.6}, {0, 660, 660, 660}).empty());
}

TEST(MotorFailureDetector, SeveralMotorsAreEachReportedOnceAtTheirOwnTime) {
  // GIVEN motor 3 fails at sample 0 and motor 0 at sample 50, both asked for 0.5
  const VehicleConfig v = quad();
  MotorFailureDetector d(v, {});
  const std::vector<double> sigma(4, 0.5);
  std::vector<std::pair<int, size_t>> reports;  // (sample, channel)
  for (int k = 0; k < 4 * kConfirmSamples; ++k) {
    const std::vector<double> omega = {k >= 50 ? 0.0 : 550.0, 550, 550, 0};
    for (size_t c : d.update(kDt, sigma, omega)) reports.emplace_back(k, c);
  }
  // THEN each after its own 128 samples of suspicion, once
  const std::vector<std::pair<int, size_t>> want = {{kConfirmSamples - 1, 3},
                                                    {50 + kConfirmSamples - 1, 0}};
  EXPECT_EQ(reports, want);
  // AND two that fail together are reported in the same update, in channel order
  MotorFailureDetector both(v, {});
  EXPECT_TRUE(feed(both, kConfirmSamples - 1, sigma, {550, 0, 550, 0}).empty());
  EXPECT_EQ(both.update(kDt, sigma, {550, 0, 550, 0}), (std::vector<size_t>{1, 3}));
}

TEST(MotorFailureDetector, ItsConfigIsHonoured) {
  // min_command 0.5, speed_ratio 0.8, confirm_s 1/16 s (32 samples)
  const VehicleConfig v = quad();
  MotorFailureDetectorConfig c;
  c.min_command = 0.5;
  c.speed_ratio = 0.8;
  c.confirm_s = 1.0 / 16;
  MotorFailureDetector d(v, c);
  // Motor 0 at 0.4 (not judged), motor 1 at 0.79 of its 660 rad/s (suspect).
  const std::vector<double> sigma = {0.4, 0.6, 0.6, 0.6};
  const std::vector<double> omega = {0, 0.79 * 660, 660, 660};
  EXPECT_TRUE(feed(d, 31, sigma, omega).empty());
  EXPECT_EQ(d.update(kDt, sigma, omega), std::vector<size_t>{1});
}

// ---------------------------------------------------------------------------- re-allocation

// Thrust along body z and body torque that rotor thrusts f make, written out from the
// geometry (independent of the mixer's matrix): T = sum f_i a_z, tau = sum r_i x f_i a_i -
// s_i kappa f_i a_i.
Eigen::Vector4d wrenchOf(const VehicleConfig& v, const RotorVector& f) {
  Eigen::Vector4d w = Eigen::Vector4d::Zero();
  for (size_t i = 0; i < v.rotors.size(); ++i) {
    const RotorConfig& r = v.rotors[i];
    const double fi = f[static_cast<Eigen::Index>(i)];
    const double kappa = r.motor.km_Nms2 / r.motor.kf_Ns2;
    w[0] += fi * r.axis_B.z();
    w.tail<3>() += r.p_BR_B.cross(fi * r.axis_B) - spinSign(r.spin) * kappa * fi * r.axis_B;
  }
  return w;
}

// Hover of test::hexarotor() (arms at 30 + 60 k deg, spins alternating from ccw) with rotor 0
// out. By the mirror symmetry through rotor 0's arm, rotors 1 and 5 take thrust p, 2 and 4
// take q, the opposite rotor 3 takes r. Thrust: 2p + 2q + r = T. Moment about the axis
// across that arm (lever L cos 60 for 1 and 5, L cos 120 for 2 and 4, -L for 3):
// p - q - r = 0. Yaw (cw 1, 3, 5 against ccw 2, 4, same kappa): 2p + r = 2q. Hence p = q =
// T/4 and r = 0: the hexarotor flies as a quadrotor on 1, 2, 4, 5.
TEST(MotorReallocation, AHexarotorWithRotor0OutHoversOnFourRotorsClosedForm) {
  const VehicleConfig v = test::hexarotor();
  Mixer mixer(v);
  ASSERT_TRUE(mixer.setAvailable({false, true, true, true, true, true}));
  const double T = v.mass_kg * kG;
  const RotorVector f = mixer.allocate(T, Eigen::Vector3d::Zero());
  const std::vector<double> want = {0, T / 4, T / 4, 0, T / 4, T / 4};
  for (size_t i = 0; i < 6; ++i) EXPECT_NEAR(f[static_cast<Eigen::Index>(i)], want[i], 1e-9 * T) << i;
  EXPECT_EQ(mixer.maxThrust_N()[0], 0.0);
  // Throttle: sqrt(T / (4 k_f)) / c_r (Omega_b 0) for the four, 0 for rotors 0 and 3.
  const std::vector<double> sigma = mixer.mix(T, Eigen::Vector3d::Zero());
  const double sigma4 = std::sqrt(T / (4 * v.rotors[1].motor.kf_Ns2)) / v.rotors[1].motor.cr_radps;
  EXPECT_EQ(sigma[0], 0.0);
  EXPECT_NEAR(sigma[3], 0.0, 1e-6);
  for (size_t i : {1, 2, 4, 5}) EXPECT_NEAR(sigma[i], sigma4, 1e-9) << i;
}

TEST(MotorReallocation, TheRestStillMakeTheDemandedThrustAndRollPitchTorques) {
  // GIVEN each rotor of the hexarotor out in turn, and a demand of hover thrust with roll
  // and pitch torques inside what five rotors can make (at hover the busiest rotor has
  // 5/18 T = 6.8 N of its 7.07 N before the yaw step: a few hundredths of N m fit)
  const VehicleConfig v = test::hexarotor();
  const double T = v.mass_kg * kG;
  const Eigen::Vector3d tau_B(0.03, -0.02, 0);
  for (size_t out = 0; out < 6; ++out) {
    SCOPED_TRACE("rotor " + std::to_string(out) + " out");
    Mixer mixer(v);
    std::vector<bool> available(6, true);
    available[out] = false;
    ASSERT_TRUE(mixer.setAvailable(available));
    const RotorVector f = mixer.allocate(T, tau_B);
    // THEN the failed rotor gets nothing and the wrench of the others (from the geometry)
    // has the demanded thrust, roll and pitch torque. (Yaw comes last and gives way: with
    // the rotor opposite the failed one near 0 thrust, one sign of yaw cannot be made.)
    EXPECT_EQ(f[static_cast<Eigen::Index>(out)], 0.0);
    EXPECT_EQ(mixer.mix(T, tau_B)[out], 0.0);
    const Eigen::Vector4d w = wrenchOf(v, f);
    EXPECT_NEAR(w[0], T, 1e-9 * T);
    EXPECT_NEAR(w[1], tau_B.x(), 1e-9);
    EXPECT_NEAR(w[2], tau_B.y(), 1e-9);
    for (Eigen::Index i = 0; i < f.size(); ++i) {
      EXPECT_GE(f[i], 0.0);
      EXPECT_LE(f[i], mixer.maxThrust_N()[i] + 1e-12);
    }
  }
}

TEST(MotorReallocation, TheCascadedControllerFliesOnTheRest) {
  // GIVEN the cascaded controller on the hexarotor, holding its position at rest and level
  const VehicleConfig v = test::hexarotor();
  CascadedController ctrl(v, CascadedConfig{});
  Setpoint sp;
  sp.mode = Setpoint::Mode::kPosition;
  sp.p_W = Eigen::Vector3d(0, 0, 2);
  Estimate est;
  est.p_WB = sp.p_W;
  // WHEN motor 0 is reported failed
  ASSERT_TRUE(ctrl.motorFailed(0));
  std::vector<double> sigma(6, -1.0);
  ctrl.update(sp, est, &sigma);
  // THEN with no error to correct the demand is m g and no torque, which the five
  // remaining rotors make as the closed form above says: channel 0 and the opposite 3 at 0
  const double T = v.mass_kg * kG;
  EXPECT_NEAR(ctrl.thrustSetpoint_N(), T, 1e-9 * T);
  const double sigma4 = std::sqrt(T / (4 * v.rotors[1].motor.kf_Ns2)) / v.rotors[1].motor.cr_radps;
  EXPECT_EQ(sigma[0], 0.0);
  EXPECT_NEAR(sigma[3], 0.0, 1e-6);
  for (size_t i : {1, 2, 4, 5}) EXPECT_NEAR(sigma[i], sigma4, 1e-9) << i;
  // AND a channel already out, or one that does not exist, changes nothing
  EXPECT_FALSE(ctrl.motorFailed(0));
  EXPECT_FALSE(ctrl.motorFailed(6));
}

TEST(MotorReallocation, AQuadrotorCannotLoseAMotorAndKeepsItsAllocation) {
  // Three rotors cannot control thrust, roll, pitch and yaw (rank 3 < 4): the controller
  // says so and keeps mixing over all four.
  const VehicleConfig v = test::shippedVehicle("iris");
  CascadedController ctrl(v, CascadedConfig{});
  const std::vector<double> before = ctrl.mixer().mix(v.mass_kg * kG, Eigen::Vector3d(0.1, 0, 0));
  for (size_t c = 0; c < 4; ++c) EXPECT_FALSE(ctrl.motorFailed(c)) << c;
  EXPECT_EQ(ctrl.mixer().mix(v.mass_kg * kG, Eigen::Vector3d(0.1, 0, 0)), before);
  EXPECT_GT(before[2], 0.0);
}

TEST(MotorReallocation, DetectionThenReallocationEndToEnd) {
  // GIVEN the hexarotor's controller commanding hover and motor 4's ESC reporting 0 rad/s
  // while the others turn as commanded
  const VehicleConfig v = test::hexarotor();
  CascadedController ctrl(v, CascadedConfig{});
  MotorFailureDetector detector(v, {});
  Setpoint sp;
  sp.mode = Setpoint::Mode::kPosition;
  Estimate est;
  std::vector<double> sigma(6, 0.0);
  std::vector<size_t> reported;
  int reported_at = -1;
  for (int k = 0; k < 2 * kConfirmSamples; ++k) {
    ctrl.update(sp, est, &sigma);
    std::vector<double> omega(6);
    for (size_t i = 0; i < 6; ++i) omega[i] = i == 4 ? 0.0 : commanded(v.rotors[i].motor, sigma[i]);
    for (size_t c : detector.update(kDt, sigma, omega)) {
      reported.push_back(c);
      reported_at = k;
      EXPECT_TRUE(ctrl.motorFailed(c));
    }
  }
  // THEN motor 4 is reported once, after confirm_s, and is commanded 0 from then on
  EXPECT_EQ(reported, std::vector<size_t>{4});
  EXPECT_EQ(reported_at, kConfirmSamples - 1);
  EXPECT_EQ(sigma[4], 0.0);
  EXPECT_GT(sigma[0], 0.0);
}

}  // namespace
}  // namespace quadsim
