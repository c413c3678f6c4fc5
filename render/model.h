// A vehicle's 3D model read with assimp (.ac, .obj and whatever else assimp reads), split
// into the static body and one part per rotor node (DESIGN.md §7). CPU-side only: no GL.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "engine/physics/vehicle_config.h"

namespace quadsim {

/// Triangles of one node in model coordinates (its node transforms applied), interleaved
/// per vertex as x, y, z, nx, ny, nz, r, g, b (linear colour).
struct ModelPart {
  std::string node;
  int channel = -1;  // rotor channel (node rotorK is channel K-1), -1 for the static body
  std::vector<float> vertices;
  size_t vertexCount() const { return vertices.size() / 9; }
};

/// One rotor's pivot and spin axis in model coordinates.
struct RotorPivot {
  bool present = false;                            // the model has this rotor's node
  Eigen::Vector3d pivot_M = Eigen::Vector3d::Zero();  // bounding-box centre of its meshes
  Eigen::Vector3d axis_M = Eigen::Vector3d::UnitZ();  // the vehicle's rotor axis, model axes
};

class Model {
 public:
  /// Loads `vehicle.model` (file resolved by the vehicle parser). Throws InputError naming
  /// the model file and assimp's reason when it cannot be read, has no `body` node, or names
  /// a rotor the vehicle does not have.
  static Model load(const VehicleConfig& vehicle);

  const std::vector<ModelPart>& parts() const { return parts_; }
  size_t triangleCount() const;
  /// Body frame from model coordinates: rotation_deg and scale of the vehicle file.
  const Eigen::Affine3d& bodyFromModel() const { return B_from_M_; }
  /// Model coordinates of a rotor's part turned by `angle_rad` about its axis through its
  /// pivot (identity for a channel the model lacks).
  Eigen::Affine3d rotorTransform(size_t channel, double angle_rad) const;
  const std::vector<RotorPivot>& rotors() const { return rotors_; }
  /// Radius of the model's bounding sphere about the body origin, body frame [m].
  double radius_m() const { return radius_m_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<ModelPart> parts_;
  std::vector<RotorPivot> rotors_;
  Eigen::Affine3d B_from_M_ = Eigen::Affine3d::Identity();
  double radius_m_ = 0;
};

/// The rotation of a `model: {rotation_deg: [roll, pitch, yaw]}` (Z-Y-X, as attitudes).
Eigen::Matrix3d modelRotation(const Eigen::Vector3d& rotation_deg);

}  // namespace quadsim
