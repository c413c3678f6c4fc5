#include "vehicles/airframe_builder.h"

#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "engine/physics/bullet_convert.h"

namespace quadsim {
namespace {

std::unique_ptr<btConvexInternalShape> makeShape(const CollisionConfig& c) {
  std::unique_ptr<btConvexInternalShape> shape;
  double smallest_half = 0;
  if (c.kind == CollisionConfig::Kind::kBox) {
    shape = std::make_unique<btBoxShape>(toBt(Eigen::Vector3d(c.box_m / 2)));
    smallest_half = c.box_m.minCoeff() / 2;
  } else {
    shape = std::make_unique<btCylinderShapeZ>(btVector3(c.radius_m, c.radius_m, c.length_m / 2));
    smallest_half = std::min(c.radius_m, c.length_m / 2);
  }
  // Bullet's 4 cm default margin is larger than a Crazyflie; the outer size stays as given.
  shape->setMargin(std::min(0.04, 0.2 * smallest_half));
  return shape;
}

}  // namespace

std::unique_ptr<Vehicle> buildVehicle(const VehicleConfig& config, double dt_s) {
  const Eigen::Matrix3d& I_B = config.inertia_kgm2;
  const bool diagonal = I_B(0, 1) == 0 && I_B(0, 2) == 0 && I_B(1, 2) == 0;

  // Principal frame P: I_B = R_BP diag(I_P) R_BP^T, R_BP a proper rotation.
  Eigen::Vector3d I_P = I_B.diagonal();
  Eigen::Matrix3d R_BP = Eigen::Matrix3d::Identity();
  if (!diagonal) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I_B);
    I_P = eig.eigenvalues();
    R_BP = eig.eigenvectors();
    if (R_BP.determinant() < 0) R_BP.col(2) *= -1;
  }

  VehicleParts parts;
  parts.q_BP = Eigen::Quaterniond(R_BP).normalized();
  std::unique_ptr<btCollisionShape> root = makeShape(config.collision);
  if (!diagonal) {
    // The shape is given in B; Bullet's body frame is P.
    auto compound = std::make_unique<btCompoundShape>(false, 1);
    compound->addChildShape(btTransform(toBt(parts.q_BP.conjugate()), btVector3(0, 0, 0)),
                            root.get());
    parts.shapes.push_back(std::move(root));
    root = std::move(compound);
  }

  btRigidBody::btRigidBodyConstructionInfo info(config.mass_kg, nullptr, root.get(),
                                                toBt(I_P));
  info.m_linearDamping = 0;
  info.m_angularDamping = 0;
  info.m_linearSleepingThreshold = 0;
  info.m_angularSleepingThreshold = 0;
  parts.body = std::make_unique<btRigidBody>(info);
  parts.body->setFlags(BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
  parts.shapes.push_back(std::move(root));

  auto vehicle = std::make_unique<Vehicle>(config, std::move(parts), dt_s);
  vehicle->setState(BodyState{});
  return vehicle;
}

}  // namespace quadsim
