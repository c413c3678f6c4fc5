// Models through assimp (render/model.h): the shipped assets carry the nodes the renderer
// needs, rotors turn about their own axis through their hub, bad files are bad input.
#include "render/model.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "engine/core/errors.h"
#include "tests/test_support.h"
#include "tests/test_vehicles.h"
#include "vehicles/vehicle_file.h"

namespace quadsim {
namespace {
namespace fs = std::filesystem;

VehicleConfig shipped(const std::string& name) { return test::shippedVehicle(name); }

std::string modelError(VehicleConfig v, const std::string& path) {
  v.model.path = path;
  return test::inputError([&] { Model::load(v); });
}

TEST(Model, EveryShippedVehicleHasAModelWithItsRotorsAtItsRotorPositions) {
  for (const std::string& name : listVehicles()) {
    SCOPED_TRACE(name);
    const VehicleConfig v = shipped(name);
    ASSERT_FALSE(v.model.path.empty()) << "no model: block";
    const Model m = Model::load(v);
    ASSERT_EQ(m.rotors().size(), v.rotors.size());
    for (size_t i = 0; i < v.rotors.size(); ++i) {
      SCOPED_TRACE(i);
      ASSERT_TRUE(m.rotors()[i].present) << "no node rotor" << i + 1;
      // The pivot (bounding-box centre of the rotor's mesh) sits over the vehicle file's hub.
      const Eigen::Vector3d pivot_B = m.bodyFromModel() * m.rotors()[i].pivot_M;
      EXPECT_NEAR(pivot_B.x(), v.rotors[i].p_BR_B.x(), 1e-4);
      EXPECT_NEAR(pivot_B.y(), v.rotors[i].p_BR_B.y(), 1e-4);
      EXPECT_NEAR(pivot_B.z(), v.rotors[i].p_BR_B.z(), 0.02);
    }
    // The model reaches down to the collision shape's bottom (it stands on its skids).
    double lowest = 0;
    for (const ModelPart& p : m.parts())
      for (size_t k = 0; k < p.vertexCount(); ++k) lowest = std::min<double>(lowest, p.vertices[9 * k + 2]);
    EXPECT_NEAR(lowest, -v.collision.bottom_m(), 1e-4);
  }
}

TEST(Model, AcAndObjOfTheQuadrotorHoldTheSameNodesAndTriangles) {
  VehicleConfig v = shipped("iris");
  const Model ac = Model::load(v);
  v.model.path = (fs::path(QUADSIM_SOURCE_DIR) / "assets" / "quadrotor.obj").string();
  const Model obj = Model::load(v);
  EXPECT_EQ(ac.triangleCount(), obj.triangleCount());
  EXPECT_NEAR(ac.radius_m(), obj.radius_m(), 1e-5);
  for (size_t i = 0; i < 4; ++i)
    EXPECT_LT((ac.rotors()[i].pivot_M - obj.rotors()[i].pivot_M).norm(), 1e-6);
}

TEST(Model, RotorTransformTurnsAboutTheHubAndChangesWithTheAngle) {
  const VehicleConfig v = shipped("iris");
  const Model m = Model::load(v);
  const Eigen::Vector3d hub = m.rotors()[1].pivot_M;
  const Eigen::Affine3d a = m.rotorTransform(1, 0.3);
  const Eigen::Affine3d b = m.rotorTransform(1, 1.2);
  EXPECT_GT((a.matrix() - b.matrix()).norm(), 0.1);
  EXPECT_LT((a * hub - hub).norm(), 1e-12) << "the hub stays put";
  // A point on the blade, 0.1 m out along x, moves on a circle about the rotor's z axis by
  // exactly the angle (closed form: rotation by 1.2 rad about +z).
  const Eigen::Vector3d tip = hub + Eigen::Vector3d(0.1, 0, 0);
  const Eigen::Vector3d turned = b * tip;
  EXPECT_NEAR(turned.x() - hub.x(), 0.1 * std::cos(1.2), 1e-12);
  EXPECT_NEAR(turned.y() - hub.y(), 0.1 * std::sin(1.2), 1e-12);
  EXPECT_NEAR(turned.z(), hub.z(), 1e-12);
  EXPECT_TRUE(m.rotorTransform(1, 0).matrix().isIdentity(1e-12));
}

TEST(Model, ScaleAndRotationOfTheVehicleFileApply) {
  VehicleConfig v = shipped("iris");
  const double r1 = Model::load(v).radius_m();
  v.model.scale = 2;
  v.model.rotation_deg = {0, 0, 90};
  const Model m = Model::load(v);
  EXPECT_NEAR(m.radius_m(), 2 * r1, 1e-9);
  // Model +x becomes body +y after a 90 degree yaw.
  EXPECT_LT((m.bodyFromModel() * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(0, 2, 0)).norm(), 1e-12);
}

TEST(ModelBadInput, MissingBrokenAndIncompleteFilesNameThePathAndTheReason) {
  const VehicleConfig v = shipped("iris");
  const std::string data = (fs::path(QUADSIM_SOURCE_DIR) / "tests" / "render" / "data").string();
  const std::string missing = modelError(v, data + "/nothing.ac");
  EXPECT_EQ(missing.rfind(data + "/nothing.ac: model: assimp cannot read it: ", 0), 0u) << missing;
  const std::string broken = modelError(v, data + "/broken.ac");
  EXPECT_EQ(broken.rfind(data + "/broken.ac: model: assimp cannot read it: ", 0), 0u) << broken;
  EXPECT_GT(broken.size(), (data + "/broken.ac: model: assimp cannot read it: ").size() + 5)
      << "assimp's reason follows";
  EXPECT_EQ(modelError(v, data + "/no_body.ac"),
            data + "/no_body.ac: model: no node named body (the model needs body and rotor1..rotor4)");
  VehicleConfig three = v;
  three.rotors.resize(3);
  EXPECT_EQ(modelError(three, v.model.path),
            v.model.path + ": node rotor4: vehicle iris has rotors rotor1..rotor3");
}

TEST(ModelBadInput, VehicleFileNamesAMissingModel) {
  test::TempDir dir;
  std::string text = test::readFile(fs::path(QUADSIM_SOURCE_DIR) / "vehicles" / "iris.yaml");
  const size_t at = text.find("model: {file: quadrotor.ac");
  ASSERT_NE(at, std::string::npos);
  text = text.substr(0, at) + "model: {file: nope.ac, scale: 1.0}\n";
  test::writeFile(dir.path() / "v.yaml", text);
  const int line = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  try {
    loadVehicleFile(dir.str("v.yaml"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir.str("v.yaml") + ":" + std::to_string(line) +
                                         ": model.file: no model file " +
                                         (fs::path(dataDir()) / "assets" / "nope.ac").string());
  }
}

}  // namespace
}  // namespace quadsim
