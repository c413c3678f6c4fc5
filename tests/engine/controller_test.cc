// Closed-loop flights of the built-in controllers (engine/cascaded_controller,
// engine/pd_controller) in a World at 1 kHz on the TRUE state (estimator: truth), the
// controller stepped at its own rate (DESIGN.md §2 step 4, §4 Controllers).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/control/cascaded_controller.h"
#include "engine/control/pd_controller.h"
#include "engine/core/euler.h"
#include "engine/physics/world.h"
#include "tests/test_vehicles.h"
#include "vehicles/airframe_builder.h"

namespace quadsim {
namespace {

constexpr double kG = 9.80665;

using test::hexarotor;
VehicleConfig load(const std::string& name) { return test::shippedVehicle(name); }

double tiltRad(const Eigen::Quaterniond& q) {
  return std::acos(std::clamp((q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
}

// What the test reads after each physics tick.
struct Sample {
  double t_s = 0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  double tilt_rad = 0;
  double nose_z = 0;  // world z of the body x axis: < 0 when the nose points down
  double sigma_min = 0, sigma_max = 0;
};

// One vehicle on the ground plane (CoM at its rest height), one controller on the truth.
class Flight {
 public:
  Flight(const VehicleConfig& config, std::unique_ptr<Controller> controller)
      : world_(WorldConfig{}), controller_(std::move(controller)) {
    auto v = buildVehicle(config, world_.dt_s());
    BodyState s;
    s.p_WB.z() = config.collision.bottom_m();
    v->setState(s);
    vehicle_ = &world_.vehicle(world_.addVehicle(std::move(v)));
    sigma_.assign(config.rotors.size(), 0.0);
    const double ratio = world_.config().rate_hz / controller_->rate_hz();
    ticks_per_update_ = static_cast<int64_t>(std::lround(ratio));
    if (std::abs(ratio - static_cast<double>(ticks_per_update_)) > 1e-9)
      throw std::logic_error("controller rate must divide the physics rate");
  }

  // Flies `sp` for duration_s; returns the samples of this leg (one per physics tick).
  std::vector<Sample> fly(const Setpoint& sp, double duration_s) {
    std::vector<Sample> out;
    const auto n = static_cast<int64_t>(std::lround(duration_s * world_.config().rate_hz));
    for (int64_t k = 0; k < n; ++k) {
      if (world_.tick() % ticks_per_update_ == 0) {
        const BodyState s = vehicle_->state();
        Estimate est;
        est.p_WB = s.p_WB;
        est.v_WB_W = s.v_WB_W;
        est.q_WB = s.q_WB;
        est.w_WB_B = s.w_WB_B;
        controller_->update(sp, est, &sigma_);
        vehicle_->setMotorCommands(sigma_);
      }
      world_.step();
      const BodyState s = vehicle_->state();
      Sample x;
      x.t_s = world_.time_s();
      x.p = s.p_WB;
      x.v = s.v_WB_W;
      x.rpy = eulerFromQuat(s.q_WB);
      x.tilt_rad = tiltRad(s.q_WB);
      x.nose_z = (s.q_WB * Eigen::Vector3d::UnitX()).z();
      x.sigma_min = *std::min_element(sigma_.begin(), sigma_.end());
      x.sigma_max = *std::max_element(sigma_.begin(), sigma_.end());
      out.push_back(x);
    }
    return out;
  }

  Controller& controller() { return *controller_; }
  const std::vector<double>& sigma() const { return sigma_; }

 private:
  World world_;
  std::unique_ptr<Controller> controller_;
  Vehicle* vehicle_ = nullptr;
  std::vector<double> sigma_;
  int64_t ticks_per_update_ = 1;
};

using Signal = std::function<double(const Sample&)>;

double maxOf(const std::vector<Sample>& log, const Signal& f, double from_s = -1) {
  double m = -1e300;
  for (const Sample& s : log)
    if (s.t_s >= from_s) m = std::max(m, f(s));
  return m;
}

// Time from the leg's start until |f - target| stays within tol for the rest of the leg;
// +inf when it never settles.
double settleTime(const std::vector<Sample>& log, const Signal& f, double target, double tol) {
  double last_out = log.front().t_s;
  for (const Sample& s : log)
    if (std::abs(f(s) - target) > tol) last_out = s.t_s;
  if (std::abs(f(log.back()) - target) > tol) return INFINITY;
  return last_out - log.front().t_s;
}

// First time from the leg's start at which f crosses `level` (in the direction of the step).
double crossTime(const std::vector<Sample>& log, const Signal& f, double from, double level) {
  for (const Sample& s : log)
    if ((level - from) * (f(s) - level) >= 0) return s.t_s - log.front().t_s;
  return INFINITY;
}

Setpoint positionSp(double x, double y, double z, double yaw_deg = 0) {
  Setpoint sp;
  sp.mode = Setpoint::Mode::kPosition;
  sp.p_W = Eigen::Vector3d(x, y, z);
  sp.yaw_rad = degToRad(yaw_deg);
  return sp;
}

Setpoint attitudeSp(double roll_deg, double pitch_deg, double yaw_deg, double z) {
  Setpoint sp;
  sp.mode = Setpoint::Mode::kAttitude;
  sp.roll_rad = degToRad(roll_deg);
  sp.pitch_rad = degToRad(pitch_deg);
  sp.yaw_rad = degToRad(yaw_deg);
  sp.p_W.z() = z;
  return sp;
}


double meanOf(const std::vector<Sample>& log, const Signal& f, double last_s) {
  double sum = 0;
  int n = 0;
  for (const Sample& s : log)
    if (s.t_s >= log.back().t_s - last_s) sum += f(s), ++n;
  return sum / n;
}

const Signal kX = [](const Sample& s) { return s.p.x(); };
const Signal kY = [](const Sample& s) { return s.p.y(); };
const Signal kZ = [](const Sample& s) { return s.p.z(); };
const Signal kVz = [](const Sample& s) { return s.v.z(); };
const Signal kTiltDeg = [](const Sample& s) { return radToDeg(s.tilt_rad); };
const Signal kRollDeg = [](const Sample& s) { return radToDeg(s.rpy.x()); };
const Signal kPitchDeg = [](const Sample& s) { return radToDeg(s.rpy.y()); };
const Signal kYawDeg = [](const Sample& s) { return radToDeg(s.rpy.z()); };
const Signal kSigmaMin = [](const Sample& s) { return s.sigma_min; };
const Signal kSigmaMax = [](const Sample& s) { return s.sigma_max; };

// Tilt may exceed the tilt-limited set point while the attitude loop tracks it; measured
// at most 34.8 deg against the 35 deg limit on every vehicle, so 0.5 deg of margin.
constexpr double kTiltMarginDeg = 0.5;

std::unique_ptr<Controller> cascaded(const VehicleConfig& v) {
  return std::make_unique<CascadedController>(v, CascadedConfig{});
}

std::unique_ptr<Controller> pd(const VehicleConfig& v) {
  return std::make_unique<PdController>(v, PdConfig{});
}

// The cascaded controller's mission on one airframe with the SAME default gains.
// Measured (iris, crazyflie, fg_quad, dipo_quad, hex), each bound below has margin on the
// worst of them:
//   take-off 0 -> 10 m: settle to +-5 cm 6.3-6.5 s, overshoot <= 1 mm, |z - 10| over
//     10-15 s <= 1.3 mm, tilt <= 0.01 deg;
//   5 m step in x, then y: settle to +-0.1 m 4.2-4.5 s, overshoot <= 2.9 cm, tilt
//     32.9-34.7 deg (limit 35), |z - 10| <= 4.2 cm;
//   90 deg yaw step: settle to +-2 deg 0.8-1.9 s, overshoot <= 0.61 deg, position drift
//     <= 3.1 cm;
//   descent to z = 0.1 m: |vz| below 0.3 m <= 0.21 m/s, final z 0.100 m.
void flyMission(const VehicleConfig& v) {
  SCOPED_TRACE(v.name);
  Flight f(v, cascaded(v));
  const double tilt_limit_deg = radToDeg(CascadedConfig{}.tilt_max_rad) + kTiltMarginDeg;

  // GIVEN the vehicle at rest on the ground WHEN asked for (0, 0, 10)
  const auto up = f.fly(positionSp(0, 0, 10), 15);
  const double t_up = settleTime(up, kZ, 10, 0.05);
  const double over_up = maxOf(up, kZ) - 10;
  const double hold_up = maxOf(up, [](const Sample& s) { return std::abs(s.p.z() - 10); }, 10);
  const double drift_up = maxOf(up, [](const Sample& s) { return s.p.head<2>().norm(); });
  std::printf("[ measured ] %s take-off: settle %.2f s, overshoot %.3f m, hold %.4f m, "
              "tilt %.3f deg\n", v.name.c_str(), t_up, over_up, hold_up, maxOf(up, kTiltDeg));
  EXPECT_LT(t_up, 8.0);
  EXPECT_LT(over_up, 0.05);
  EXPECT_LT(hold_up, 0.01);
  EXPECT_LT(drift_up, 0.05);
  EXPECT_LT(maxOf(up, kTiltDeg), 2.0);

  // WHEN stepped 5 m in x, then 5 m in y
  const double steps[2][2] = {{5, 0}, {5, 5}};
  for (int axis = 0; axis < 2; ++axis) {
    const auto leg = f.fly(positionSp(steps[axis][0], steps[axis][1], 10), 10);
    const Signal& pos = axis == 0 ? kX : kY;
    const double t = settleTime(leg, pos, 5, 0.1);
    const double over = maxOf(leg, pos) - 5;
    const double dz = maxOf(leg, [](const Sample& s) { return std::abs(s.p.z() - 10); });
    std::printf("[ measured ] %s %c step: settle %.2f s, overshoot %.3f m, tilt %.2f deg, "
                "dz %.3f m\n", v.name.c_str(), "xy"[axis], t, over, maxOf(leg, kTiltDeg), dz);
    EXPECT_LT(t, 5.5) << "xy"[axis];
    EXPECT_LT(over, 0.1) << "xy"[axis];
    EXPECT_LT(maxOf(leg, kTiltDeg), tilt_limit_deg) << "xy"[axis];
    EXPECT_LT(dz, 0.1) << "xy"[axis];
    const Eigen::Vector3d err = leg.back().p - Eigen::Vector3d(steps[axis][0], steps[axis][1], 10);
    EXPECT_LT(err.norm(), 0.05);
  }

  // WHEN the yaw set point steps by 90 deg
  const auto yw = f.fly(positionSp(5, 5, 10, 90), 10);
  const double t_yaw = settleTime(yw, kYawDeg, 90, 2.0);
  const double over_yaw = maxOf(yw, kYawDeg) - 90;
  const double dp_yaw =
      maxOf(yw, [](const Sample& s) { return (s.p - Eigen::Vector3d(5, 5, 10)).norm(); });
  std::printf("[ measured ] %s yaw step: settle %.2f s, overshoot %.2f deg, drift %.3f m\n",
              v.name.c_str(), t_yaw, over_yaw, dp_yaw);
  EXPECT_LT(t_yaw, 3.0);
  EXPECT_LT(over_yaw, 2.0);
  EXPECT_LT(dp_yaw, 0.1);
  EXPECT_NEAR(kYawDeg(yw.back()), 90, 0.5);

  // WHEN sent down to z = 0.1 m THEN it arrives slowly (brief: |vz| < 1 m/s near the ground)
  const auto dn = f.fly(positionSp(5, 5, 0.1, 90), 15);
  const double vz_low =
      maxOf(dn, [](const Sample& s) { return s.p.z() < 0.3 ? std::abs(s.v.z()) : 0.0; });
  std::printf("[ measured ] %s descent: |vz| below 0.3 m %.3f m/s, final z %.3f m\n",
              v.name.c_str(), vz_low, dn.back().p.z());
  EXPECT_LT(vz_low, 1.0);
  EXPECT_GE(dn.back().p.z(), v.collision.bottom_m() - 0.01);
  EXPECT_LT(dn.back().p.z(), 0.15);
  EXPECT_LT(maxOf(dn, kTiltDeg), 5.0);
}

TEST(CascadedController, IrisMission) { flyMission(load("iris")); }
TEST(CascadedController, CrazyflieMission) { flyMission(load("crazyflie")); }
TEST(CascadedController, FgQuadMission) { flyMission(load("fg_quad")); }
TEST(CascadedController, DipoQuadMission) { flyMission(load("dipo_quad")); }

TEST(CascadedController, HexarotorFliesWithNoNewCode) {
  const VehicleConfig hex = hexarotor();
  EXPECT_EQ(Mixer(hex).allocation().cols(), 6);
  flyMission(hex);
}

TEST(CascadedController, AbsurdClimbKeepsTiltAndThrottleInRange) {
  // GIVEN iris and crazyflie hovering at 10 m
  // WHEN asked for a point 1 km away and 10 km up with a 100 m/s speed cap and feed-forward,
  // then for 60 deg of roll and pitch at a 100 m/s climb rate
  // THEN tilt stays within the limit (measured 35.00 deg), throttle in [0, 1], climb at the
  // 3 m/s cap (steady 3.00; transients while the thrust tilts peak at 3.11), and the
  // integrators did not wind up: back to holding, the altitude overshoot is what stopping
  // from 3 m/s takes (measured 0.72 m iris, 0.40 m crazyflie) and the hold ends within 5 cm
  // (measured 0.3 mm, 2.5 mm).
  for (const char* name : {"iris", "crazyflie"}) {
    SCOPED_TRACE(name);
    const VehicleConfig v = load(name);
    Flight f(v, cascaded(v));
    f.fly(positionSp(0, 0, 10), 12);
    Setpoint sp = positionSp(1000, 500, 10000);
    sp.speed_limit_mps = 100;
    sp.v_ff_W = Eigen::Vector3d(50, 50, 100);
    const auto climb = f.fly(sp, 10);
    Setpoint att = attitudeSp(60, -60, 30, 0);
    att.climb_rate_mode = true;
    att.climb_rate_mps = 100;
    const auto tilt = f.fly(att, 5);
    const double tilt_limit_deg = radToDeg(CascadedConfig{}.tilt_max_rad) + kTiltMarginDeg;
    std::printf("[ measured ] %s absurd climb: tilt %.2f / %.2f deg, max vz %.2f m/s, "
                "sigma [%.3f, %.3f]\n", name, maxOf(climb, kTiltDeg), maxOf(tilt, kTiltDeg),
                std::max(maxOf(climb, kVz), maxOf(tilt, kVz)),
                -std::max(maxOf(climb, [](const Sample& s) { return -s.sigma_min; }),
                          maxOf(tilt, [](const Sample& s) { return -s.sigma_min; })),
                std::max(maxOf(climb, kSigmaMax), maxOf(tilt, kSigmaMax)));
    for (const auto* leg : {&climb, &tilt}) {
      EXPECT_LT(maxOf(*leg, kTiltDeg), tilt_limit_deg);
      EXPECT_LE(maxOf(*leg, kSigmaMax), 1.0);
      EXPECT_GE(-maxOf(*leg, [](const Sample& s) { return -s.sigma_min; }), 0.0);
      EXPECT_LT(maxOf(*leg, kVz), CascadedConfig{}.climb_max_mps + 0.25);
    }
    EXPECT_NEAR(climb.back().v.z(), CascadedConfig{}.climb_max_mps, 0.05);
    // Tilt-limited attitude: 35 deg reached, not 60.
    EXPECT_GT(meanOf(tilt, kTiltDeg, 1.0), 34.0);

    const Eigen::Vector3d here = tilt.back().p;
    const auto hold = f.fly(positionSp(here.x(), here.y(), here.z()), 15);
    const double over = maxOf(hold, kZ) - here.z();
    std::printf("[ measured ] %s hold after absurd climb: overshoot %.3f m, final %.4f m\n",
                name, over, std::abs(hold.back().p.z() - here.z()));
    EXPECT_LT(over, 1.5);
    EXPECT_LT(std::abs(hold.back().p.z() - here.z()), 0.05);
  }
}

TEST(Controller, RollSetpointPlus10GivesMeasuredPlus10) {
  // GIVEN a hover; WHEN kAttitude asks +10 deg roll THEN the measured roll is +10 deg
  // (mean of the last 0.5 s within 0.3 deg; measured 10.00 both) and, FLU, the thrust
  // tips toward -y (right side down), so the vehicle moves -y.
  for (const char* name : {"cascaded", "pd"}) {
    SCOPED_TRACE(name);
    const VehicleConfig v = load("dipo_quad");
    Flight f(v, std::string(name) == "pd" ? pd(v) : cascaded(v));
    f.fly(positionSp(0, 0, 5), 10);
    const auto r = f.fly(attitudeSp(10, 0, 0, 5), 2);
    EXPECT_NEAR(meanOf(r, kRollDeg, 0.5), 10.0, 0.3);
    EXPECT_LT(r.back().v.y(), -1.0);
    EXPECT_NEAR(meanOf(r, kPitchDeg, 0.5), 0.0, 0.3);
    EXPECT_NEAR(r.back().p.z(), 5.0, 0.1);
  }
}

TEST(Controller, TargetAtPlusXPitchesNoseDownAndMovesPlusX) {
  // GIVEN a hover at the origin; WHEN the target is 5 m at +x THEN the vehicle pitches
  // POSITIVE (FLU: nose down, body x axis below the horizon) and moves +x, never -x.
  for (const char* name : {"cascaded", "pd"}) {
    SCOPED_TRACE(name);
    const VehicleConfig v = load("dipo_quad");
    Flight f(v, std::string(name) == "pd" ? pd(v) : cascaded(v));
    f.fly(positionSp(0, 0, 5), 10);
    const auto go = f.fly(positionSp(5, 0, 5), 1.0);
    EXPECT_GT(maxOf(go, kPitchDeg), 5.0);
    EXPECT_LT(-maxOf(go, [](const Sample& s) { return -s.nose_z; }), -0.05);
    EXPECT_GT(go.back().p.x(), 0.2);
    EXPECT_GT(go.back().v.x(), 0.5);
    EXPECT_GT(-maxOf(go, [](const Sample& s) { return -s.p.x(); }), -0.01);
  }
}

TEST(Controller, IdleOutputsZerosAndResets) {
  const VehicleConfig v = load("iris");
  for (const char* name : {"cascaded", "pd"}) {
    SCOPED_TRACE(name);
    auto c = std::string(name) == "pd" ? pd(v) : cascaded(v);
    std::vector<double> sigma(4, 0.7);
    Estimate est;
    est.p_WB.z() = 3;
    c->update(Setpoint{}, est, &sigma);
    for (double s : sigma) EXPECT_EQ(s, 0.0);
    std::vector<double> three(3, 0.0);
    EXPECT_THROW(c->update(positionSp(0, 0, 1), est, &three), std::invalid_argument);
  }
}

TEST(Controller, BadConfigNamesTheField) {
  const VehicleConfig v = load("iris");
  CascadedConfig c;
  c.tilt_max_rad = 2.0;
  try {
    CascadedController bad(v, c);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cascaded controller: tilt_max_rad"), std::string::npos)
        << e.what();
  }
  c = CascadedConfig{};
  c.thrust_max_fraction = 0.01;
  EXPECT_THROW(CascadedController(v, c), std::invalid_argument);
  PdConfig p;
  p.rate_hz = 0;
  try {
    PdController bad(v, p);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pd controller: rate_hz"), std::string::npos)
        << e.what();
  }
}

TEST(Controller, AttitudeFromBodyZReproducesYawAndAxis) {
  // Closed form: for any roll, pitch, yaw (|tilt| < 90 deg) the attitude rebuilt from its
  // body z axis and yaw is the same rotation.
  for (double r : {-30.0, 0.0, 12.0})
    for (double p : {-25.0, 0.0, 20.0})
      for (double y : {-170.0, -45.0, 0.0, 90.0, 179.0}) {
        const Eigen::Quaterniond q = quatFromEuler(degToRad(r), degToRad(p), degToRad(y));
        const Eigen::Quaterniond q2 = attitudeFromBodyZ(q * Eigen::Vector3d::UnitZ(), degToRad(y));
        EXPECT_LT(q.angularDistance(q2), 1e-9) << r << " " << p << " " << y;
      }
}

TEST(Controller, RollPitchForAccelerationSigns) {
  // R e3 of the returned roll/pitch (R = Rz Ry Rx) must point along (a_x, a_y, g):
  // +x world at yaw 0 -> positive pitch, zero roll; +y -> negative roll; at yaw 90 deg a
  // +y world acceleration is forward -> positive pitch.
  struct Case { Eigen::Vector3d a; double yaw_deg; };
  const Case cases[] = {{{2, 0, 0}, 0}, {{0, 2, 0}, 0}, {{-1, 3, 0}, 0}, {{0, 2, 0}, 90},
                        {{1.5, -2, 0}, -135}};
  for (const Case& c : cases) {
    const Eigen::Vector2d rp = rollPitchForAcceleration(c.a, degToRad(c.yaw_deg), kG);
    const Eigen::Vector3d n =
        quatFromEuler(rp.x(), rp.y(), degToRad(c.yaw_deg)) * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d want = Eigen::Vector3d(c.a.x(), c.a.y(), kG).normalized();
    EXPECT_LT((n - want).norm(), 1e-12) << c.a.transpose() << " yaw " << c.yaw_deg;
  }
  EXPECT_GT(rollPitchForAcceleration({2, 0, 0}, 0, kG).y(), 0);
  EXPECT_DOUBLE_EQ(rollPitchForAcceleration({2, 0, 0}, 0, kG).x(), 0);
  EXPECT_LT(rollPitchForAcceleration({0, 2, 0}, 0, kG).x(), 0);
  EXPECT_GT(rollPitchForAcceleration({0, 2, 0}, degToRad(90), kG).y(), 0);
}

TEST(PdController, DipoHoldsAltitudeAt2m) {
  // GIVEN dipo_quad on the ground WHEN kPosition (0, 0, 2) THEN the altitude P (0.65) +
  // vertical-rate PD settles to +-5 cm (measured 4.4 s), without overshoot (measured
  // none), and holds within 1 cm (measured 0.2 mm) over 10-15 s; xy stays put.
  const VehicleConfig v = load("dipo_quad");
  Flight f(v, pd(v));
  const auto up = f.fly(positionSp(0, 0, 2), 15);
  const double t = settleTime(up, kZ, 2, 0.05);
  const double over = maxOf(up, kZ) - 2;
  const double hold = maxOf(up, [](const Sample& s) { return std::abs(s.p.z() - 2); }, 10);
  std::printf("[ measured ] pd take-off to 2 m: settle %.2f s, overshoot %.4f m, hold %.5f m\n",
              t, over, hold);
  EXPECT_LT(t, 6.0);
  EXPECT_LT(over, 0.02);
  EXPECT_LT(hold, 0.01);
  EXPECT_LT(maxOf(up, [](const Sample& s) { return s.p.head<2>().norm(); }), 0.01);
  EXPECT_LT(maxOf(up, kTiltDeg), 0.5);
}

TEST(PdController, VerticalRateStepMatchesPdDesign) {
  // The PD on vertical rate with the derivative on the measurement gives
  // (m + Kd) dvz/dt = Kp (vz_ref - vz): a first-order lag, tau = (1.8 + 0.375) / 6 =
  // 0.3625 s, no steady-state error. GIVEN a hover at 2 m WHEN the climb-rate stick
  // steps 0 -> 1 m/s THEN vz reaches 63 % at tau (measured 0.358 s: motor lag 30 ms and the
  // 10 ms sample shift it by less than 1 %; bound +-0.04 s) and 1 m/s at the end.
  const VehicleConfig v = load("dipo_quad");
  const PdConfig c;
  const double tau = (v.mass_kg + c.vz_kd_Ns2pm) / c.vz_kp_Nspm;
  EXPECT_NEAR(tau, 0.3625, 1e-12);
  Flight f(v, pd(v));
  f.fly(positionSp(0, 0, 2), 10);
  Setpoint sp = attitudeSp(0, 0, 0, 0);
  sp.climb_rate_mode = true;
  sp.climb_rate_mps = 0;
  f.fly(sp, 1);
  sp.climb_rate_mps = 1;
  const auto step = f.fly(sp, 3);
  const double t63 = crossTime(step, kVz, 0, 1 - std::exp(-1.0));
  const double t95 = crossTime(step, kVz, 0, 0.95);
  std::printf("[ measured ] pd vz step: t63 %.3f s (tau %.4f), t95 %.3f s (3 tau %.4f), "
              "end %.4f m/s\n", t63, tau, t95, 3 * tau, step.back().v.z());
  EXPECT_NEAR(t63, tau, 0.04);
  EXPECT_NEAR(t95, 3 * tau, 0.08);
  EXPECT_NEAR(step.back().v.z(), 1.0, 0.01);
  EXPECT_LT(maxOf(step, kVz), 1.01);  // first order: no overshoot
}

// Step response of I x'' = Kp (1 - x) - Kd x' (the PD loop on a rigid axis, no motor lag,
// continuous time), integrated here by RK4 at 0.1 ms: the time x first reaches `level`.
double pdDesignCrossTime(double I, double kp, double kd, double level) {
  double x = 0, xd = 0, t = 0;
  const double h = 1e-4;
  auto acc = [&](double xx, double vv) { return (kp * (1 - xx) - kd * vv) / I; };
  while (x < level && t < 10) {
    const double k1x = xd, k1v = acc(x, xd);
    const double k2x = xd + h / 2 * k1v, k2v = acc(x + h / 2 * k1x, xd + h / 2 * k1v);
    const double k3x = xd + h / 2 * k2v, k3v = acc(x + h / 2 * k2x, xd + h / 2 * k2v);
    const double k4x = xd + h * k3v, k4v = acc(x + h * k3x, xd + h * k3v);
    x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    xd += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    t += h;
  }
  return t;
}

TEST(PdController, RollAndPitchStepsFollowThePublishedGains) {
  // GIVEN dipo_quad hovering at 2 m WHEN 10 deg roll, then 10 deg pitch, are asked THEN
  // the angle settles at +10 deg (sign and magnitude, within 0.2 deg; measured 10.000),
  // overshoot-free as the design (Kp 12, Kd 2.177 on Ixx 0.0397: poles -6.2 and -48.6 1/s,
  // zeta 1.58), with the 90 % time of the design model (measured 0.392 s against the
  // model's; the 30 ms motor lag and the 10 ms sample add a few tens of ms: bound 0.06 s),
  // and the tilt-compensated U1 holds the altitude (measured 1 mm).
  const VehicleConfig v = load("dipo_quad");
  const PdConfig c;
  const double t90_design =
      pdDesignCrossTime(v.inertia_kgm2(0, 0), c.roll_kp_Nmprad, c.roll_kd_Nmsprad, 0.9);
  Flight f(v, pd(v));
  f.fly(positionSp(0, 0, 2), 10);
  for (int axis = 0; axis < 2; ++axis) {
    SCOPED_TRACE(axis == 0 ? "roll" : "pitch");
    f.fly(attitudeSp(0, 0, 0, 2), 2);
    const auto leg = f.fly(axis == 0 ? attitudeSp(10, 0, 0, 2) : attitudeSp(0, 10, 0, 2), 2.5);
    const Signal& angle = axis == 0 ? kRollDeg : kPitchDeg;
    const Signal& other = axis == 0 ? kPitchDeg : kRollDeg;
    const double t90 = crossTime(leg, angle, 0, 9.0);
    const double dz = maxOf(leg, [](const Sample& s) { return std::abs(s.p.z() - 2); });
    std::printf("[ measured ] pd %s step: t90 %.3f s (design %.3f s), overshoot %.4f deg, "
                "final %.4f deg, dz %.4f m\n", axis == 0 ? "roll" : "pitch", t90, t90_design,
                maxOf(leg, angle) - 10, angle(leg.back()), dz);
    EXPECT_NEAR(angle(leg.back()), 10.0, 0.2);
    EXPECT_LT(maxOf(leg, angle), 10.5);
    EXPECT_NEAR(t90, t90_design, 0.06);
    EXPECT_LT(maxOf(leg, [&](const Sample& s) { return std::abs(other(s)); }), 0.5);
    EXPECT_LT(dz, 0.05);
  }
}

TEST(PdController, PositionStepReachesTarget) {
  // GIVEN a hover at (0, 0, 2) WHEN kPosition (5, 0, 2) THEN the outer P loops (zeta 0.94)
  // fly there: settled to 0.1 m in 6.3 s, no overshoot, peak pitch 15.2 deg (clamp 20),
  // altitude within 2.2 mm (all measured).
  const VehicleConfig v = load("dipo_quad");
  Flight f(v, pd(v));
  f.fly(positionSp(0, 0, 2), 10);
  const auto leg = f.fly(positionSp(5, 0, 2), 15);
  const double t = settleTime(leg, kX, 5, 0.1);
  std::printf("[ measured ] pd 5 m x step: settle %.2f s, overshoot %.3f m, pitch %.2f deg, "
              "dz %.4f m\n", t, maxOf(leg, kX) - 5, maxOf(leg, kPitchDeg),
              maxOf(leg, [](const Sample& s) { return std::abs(s.p.z() - 2); }));
  EXPECT_LT(t, 8.0);
  EXPECT_LT(maxOf(leg, kX) - 5, 0.1);
  EXPECT_GT(maxOf(leg, kPitchDeg), 5.0);
  EXPECT_LT(maxOf(leg, kTiltDeg), radToDeg(PdConfig{}.angle_max_rad) + 0.5);
  EXPECT_LT(maxOf(leg, [](const Sample& s) { return std::abs(s.p.z() - 2); }), 0.1);
}

}  // namespace
}  // namespace quadsim
