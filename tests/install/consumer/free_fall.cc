// Steps a quadsim World from outside the quadsim tree: a rotorless 1 kg box dropped in the
// gravity a YAML text gives, against the closed form of free fall. Exits 0 when the motion
// matches, 1 when it does not, 2 when the config is refused.
#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <type_traits>
#include <utility>

#include "engine/config/config_node.h"
#include "engine/core/errors.h"
#include "engine/physics/world.h"

// The package's Bullet flags must make Bullet double precision here too (STYLE.md, trap 8).
static_assert(std::is_same_v<btScalar, double>, "bullet-float64 flags did not reach the consumer");

namespace {

// A 1 kg box, 0.2 m on a side, no rotors and no drag (the defaults), at rest at p_WB.
std::unique_ptr<quadsim::Vehicle> box(double dt_s, const Eigen::Vector3d& p_WB) {
  quadsim::VehicleConfig config;
  config.name = "box";
  config.mass_kg = 1.0;
  const double I_kgm2 = config.mass_kg * (0.2 * 0.2 + 0.2 * 0.2) / 12;
  config.inertia_kgm2 = Eigen::Vector3d::Constant(I_kgm2).asDiagonal();
  config.collision.box_m = Eigen::Vector3d::Constant(0.2);

  quadsim::VehicleParts parts;
  parts.shapes.push_back(std::make_unique<btBoxShape>(btVector3(0.1, 0.1, 0.1)));
  btRigidBody::btRigidBodyConstructionInfo info(config.mass_kg, nullptr, parts.shapes.back().get(),
                                                btVector3(I_kgm2, I_kgm2, I_kgm2));
  parts.body = std::make_unique<btRigidBody>(info);
  auto vehicle = std::make_unique<quadsim::Vehicle>(config, std::move(parts), dt_s);
  quadsim::BodyState s;
  s.p_WB = p_WB;
  vehicle->setState(s);
  return vehicle;
}

}  // namespace

int main() {
  quadsim::WorldConfig wc;
  wc.ground = false;
  try {
    const quadsim::ConfigNode root =
        quadsim::ConfigNode::parse("world: {gravity_mps2: 9.80665, rate_hz: 1000}\n", "consumer.yaml");
    const quadsim::ConfigNode world = root.require("world");
    wc.gravity_mps2 = world.require("gravity_mps2").positive();
    wc.rate_hz = world.require("rate_hz").positive();
  } catch (const quadsim::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }

  quadsim::World world(wc);
  const double z0_m = 100;
  quadsim::Vehicle& v = world.vehicle(world.addVehicle(box(world.dt_s(), {0, 0, z0_m})));
  const int ticks = 2000;
  for (int n = 0; n < ticks; ++n) world.step();

  // Bullet's semi-implicit Euler gives exactly z_n = z0 - g dt^2 n (n+1) / 2 and v_n = -g t_n:
  // the closed form z0 - g t^2 / 2 less g t dt / 2 (tests/engine/world_test.cc).
  const double g_mps2 = wc.gravity_mps2;
  const double dt_s = world.dt_s();
  const double t_s = world.time_s();
  const double z_closed_m = z0_m - g_mps2 * t_s * t_s / 2;
  const double z_discrete_m = z0_m - g_mps2 * dt_s * dt_s * ticks * (ticks + 1.0) / 2;
  const double bound_m = g_mps2 * t_s * dt_s / 2 + 1e-9;
  const quadsim::BodyState& s = v.state();
  std::printf("free fall: t = %.3f s, z = %.6f m, closed form %.6f m (bound %.3g m), vz = %.6f m/s\n",
              t_s, s.p_WB.z(), z_closed_m, bound_m, s.v_WB_W.z());
  const bool ok = world.tick() == ticks && std::abs(s.p_WB.z() - z_closed_m) <= bound_m &&
                  std::abs(s.p_WB.z() - z_discrete_m) < 1e-9 &&
                  std::abs(s.v_WB_W.z() + g_mps2 * t_s) < 1e-9 && std::abs(s.p_WB.x()) < 1e-12 &&
                  std::abs(s.p_WB.y()) < 1e-12;
  std::printf("%s\n", ok ? "ok" : "FAILED: the fall does not follow the closed form");
  return ok ? 0 : 1;
}
