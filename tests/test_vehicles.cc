#include "tests/test_vehicles.h"

#include <cmath>

#include "engine/core/euler.h"
#include "tests/test_support.h"
#include "vehicles/vehicle_file.h"

namespace quadsim::test {

VehicleConfig shippedVehicle(const std::string& name) {
  return loadVehicleFile(sourcePath("vehicles/" + name + ".yaml"));
}

VehicleConfig quadVehicle() {
  VehicleConfig v;
  v.name = "test_quad";
  v.mass_kg = 1.5;
  MotorConfig m;
  m.kf_Ns2 = 5.84e-6;
  m.km_Nms2 = 3.504e-7;
  m.tau_up_s = 0.0125;
  m.tau_down_s = 0.025;
  m.omega_max_radps = 1100;
  m.cr_radps = 1100;
  for (int i = 0; i < 4; ++i) {
    RotorConfig r;
    r.motor = m;
    v.rotors.push_back(r);
  }
  return v;
}

VehicleConfig hexarotor() {
  VehicleConfig v = shippedVehicle("iris");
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

}  // namespace quadsim::test
