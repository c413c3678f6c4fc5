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

#include "engine/cascaded_controller.h"
#include "engine/euler.h"
#include "engine/pd_controller.h"
#include "engine/world.h"
#include "vehicles/airframe_builder.h"
#include "vehicles/vehicle_file.h"

namespace quadsim {
namespace {

constexpr double kG = 9.80665;

VehicleConfig load(const std::string& name) {
  std::string path = QUADSIM_SOURCE_DIR;
  path.append("/vehicles/").append(name).append(".yaml");
  return loadVehicleFile(path);
}

// A hexarotor built here, not shipped: 6 iris motors on a 0.25 m circle, arms at 30 + 60 k
// deg, spins alternating ccw/cw; 2.5 kg (thrust-to-weight 1.73), inertia of a 550-class hex.
VehicleConfig hexarotor() {
  VehicleConfig v = load("iris");
  v.name = "hex";
  v.mass_kg = 2.5;
  v.inertia_kgm2 = Eigen::Vector3d(0.045, 0.045, 0.08).asDiagonal();
  v.collision.box_m = Eigen::Vector3d(0.55, 0.55, 0.12);
  const MotorConfig m = v.rotors.at(0).motor;
  v.rotors.clear();
  for (int k = 0; k < 6; ++k) {
    const double a = degToRad(30.0 + 60.0 * k);
    RotorConfig r;
    r.p_BR_B = Eigen::Vector3d(0.25 * std::cos(a), 0.25 * std::sin(a), 0.02);
    r.spin = k % 2 == 0 ? Spin::kCcw : Spin::kCw;
    r.motor = m;
    v.rotors.push_back(r);
  }
  return v;
}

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

const Signal kX = [](const Sample& s) { return s.p.x(); };
const Signal kY = [](const Sample& s) { return s.p.y(); };
const Signal kZ = [](const Sample& s) { return s.p.z(); };
const Signal kTiltDeg = [](const Sample& s) { return radToDeg(s.tilt_rad); };
const Signal kRollDeg = [](const Sample& s) { return radToDeg(s.rpy.x()); };
const Signal kPitchDeg = [](const Sample& s) { return radToDeg(s.rpy.y()); };
const Signal kYawDeg = [](const Sample& s) { return radToDeg(s.rpy.z()); };


// The full mission of the cascaded controller on one airframe.
void flyMission(const VehicleConfig& v, const CascadedConfig& cc = {}) {
  Flight f(v, std::make_unique<CascadedController>(v, cc));
  const double tilt_max_deg = radToDeg(CascadedConfig{}.tilt_max_rad);

  auto up = f.fly(positionSp(0, 0, 10), 15);
  const double t_up = settleTime(up, kZ, 10, 0.05);
  const double over_up = maxOf(up, kZ) - 10;
  const double hold_up = maxOf(up, [](const Sample& s) { return std::abs(s.p.z() - 10); }, 12);
  const double tilt_up = maxOf(up, kTiltDeg);
  std::printf("%s takeoff: settle %.2f s, overshoot %.3f m, hold %.4f m, tilt %.2f deg\n",
              v.name.c_str(), t_up, over_up, hold_up, tilt_up);

  auto sx = f.fly(positionSp(5, 0, 10), 10);
  const double tx = settleTime(sx, kX, 5, 0.1);
  const double over_x = maxOf(sx, kX) - 5;
  const double tilt_x = maxOf(sx, kTiltDeg);
  const double dz_x = maxOf(sx, [](const Sample& s) { return std::abs(s.p.z() - 10); });
  std::printf("%s x step: settle %.2f s, overshoot %.3f m, tilt %.2f deg, dz %.3f\n",
              v.name.c_str(), tx, over_x, tilt_x, dz_x);

  auto sy = f.fly(positionSp(5, 5, 10), 10);
  const double ty = settleTime(sy, kY, 5, 0.1);
  const double over_y = maxOf(sy, kY) - 5;
  const double tilt_y = maxOf(sy, kTiltDeg);
  std::printf("%s y step: settle %.2f s, overshoot %.3f m, tilt %.2f deg\n", v.name.c_str(),
              ty, over_y, tilt_y);

  auto yw = f.fly(positionSp(5, 5, 10, 90), 10);
  const double tyaw = settleTime(yw, kYawDeg, 90, 2.0);
  const double over_yaw = maxOf(yw, kYawDeg) - 90;
  const double dp_yaw = maxOf(yw, [](const Sample& s) { return (s.p - Eigen::Vector3d(5, 5, 10)).norm(); });
  std::printf("%s yaw step: settle %.2f s, overshoot %.2f deg, dp %.3f m\n", v.name.c_str(),
              tyaw, over_yaw, dp_yaw);

  auto dn = f.fly(positionSp(5, 5, 0.1, 90), 15);
  const double vz_low = maxOf(dn, [](const Sample& s) { return s.p.z() < 0.3 ? std::abs(s.v.z()) : 0.0; });
  const double z_end = dn.back().p.z();
  std::printf("%s land: |vz| below 0.3 m %.3f m/s, final z %.3f, min z %.3f\n", v.name.c_str(),
              vz_low, z_end, -maxOf(dn, [](const Sample& s) { return -s.p.z(); }));
  (void)tilt_max_deg;
}

TEST(CascadedController, IrisMission) { flyMission(load("iris")); }
TEST(CascadedController, CrazyflieMission) { flyMission(load("crazyflie")); }
TEST(CascadedController, FgQuadMission) { flyMission(load("fg_quad")); }
TEST(CascadedController, DipoQuadMission) { flyMission(load("dipo_quad")); }
TEST(CascadedController, HexarotorMission) { flyMission(hexarotor()); }

TEST(CascadedTune, Sweep) {
  for (double kv : {3.0})
    for (double kp : {0.95})
      for (double ki : {0.2}) {
        CascadedConfig c;
        c.vel_p_xy_per_s = kv;
        c.pos_p_xy_per_s = kp;
        c.vel_i_xy_per_s2 = ki;
        std::printf("kv %.2f kp %.2f ki %.2f\n", kv, kp, ki);
        flyMission(load("iris"), c);
        flyMission(load("crazyflie"), c);
      }
}

TEST(PdController, Explore) {
  const VehicleConfig v = load("dipo_quad");
  Flight f(v, std::make_unique<PdController>(v, PdConfig{}));
  auto up = f.fly(positionSp(0, 0, 2), 15);
  std::printf("pd takeoff: settle %.2f s, overshoot %.3f m, hold %.4f m, tilt %.3f\n",
              settleTime(up, kZ, 2, 0.05), maxOf(up, kZ) - 2,
              maxOf(up, [](const Sample& s) { return std::abs(s.p.z() - 2); }, 10), maxOf(up, kTiltDeg));
  auto r = f.fly(attitudeSp(10, 0, 0, 2), 3);
  std::printf("pd roll: t90 %.3f, over %.3f, end %.3f, dz %.3f\n", crossTime(r, kRollDeg, 0, 9),
              maxOf(r, kRollDeg) - 10, kRollDeg(r.back()),
              maxOf(r, [](const Sample& s) { return std::abs(s.p.z() - 2); }));
  auto b = f.fly(attitudeSp(0, 0, 0, 2), 3);
  auto p = f.fly(attitudeSp(0, 10, 0, 2), 3);
  std::printf("pd pitch: t90 %.3f, over %.3f, end %.3f\n", crossTime(p, kPitchDeg, 0, 9),
              maxOf(p, kPitchDeg) - 10, kPitchDeg(p.back()));
  Setpoint c = attitudeSp(0, 0, 0, 0);
  c.climb_rate_mode = true;
  c.climb_rate_mps = 0;
  f.fly(c, 3);
  c.climb_rate_mps = 1;
  auto vz = f.fly(c, 3);
  std::printf("pd vz: t63 %.3f, end %.3f\n",
              crossTime(vz, [](const Sample& s) { return s.v.z(); }, 0, 0.632), vz.back().v.z());
  auto px = f.fly(positionSp(5, 0, 5), 15);
  for (size_t i = 0; i < px.size(); i += 500)
    std::printf("  t %.1f p %.2f %.2f %.2f v %.2f %.2f %.2f rpy %.2f %.2f %.2f\n", px[i].t_s, px[i].p.x(), px[i].p.y(), px[i].p.z(), px[i].v.x(), px[i].v.y(), px[i].v.z(), kRollDeg(px[i]), kPitchDeg(px[i]), kYawDeg(px[i]));
  std::printf("pd x: settle %.2f over %.3f maxpitch %.2f\n", settleTime(px, kX, 5, 0.1),
              maxOf(px, kX) - 5, maxOf(px, kPitchDeg));
}

}  // namespace
}  // namespace quadsim
