// Snapshots from scenarios (DESIGN.md §7): the timeline's `snapshot:` action and the object
// that draws them during a run. Rendering only reads the simulation's state.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "engine/config_node.h"
#include "engine/vehicle_config.h"
#include "render/camera.h"
#include "render/model.h"
#include "render/renderer.h"

namespace quadsim {

/// `snapshot: {camera: chase, file: hover.png, size: [640, 480], trail: true,
/// overlay: true, shadow: true}`.
struct SnapshotSpec {
  CameraConfig camera;
  std::string file;  // relative to the run folder
  int width = 640;
  int height = 480;
  bool trail = true;
  bool overlay = true;
  bool shadow = true;
};

/// Reads a snapshot action; throws InputError naming the key.
SnapshotSpec parseSnapshot(const ConfigNode& n);

/// Draws a run's snapshots. Constructing one loads the model (InputError naming the model
/// file and assimp's reason when it cannot); the GL context is created at the first take().
class Snapshotter {
 public:
  Snapshotter(const VehicleConfig& vehicle, std::string out_dir);
  ~Snapshotter();
  /// Adds a point to the trajectory trail (call at a fixed rate).
  void addTrailPoint(const Eigen::Vector3d& p_W) { trail_.push_back(p_W); }
  /// Renders `state` (its trail replaced by the recorded one) and writes the PNG; returns
  /// the path written. Throws RuntimeFailure when rendering or writing fails.
  std::string take(const SnapshotSpec& spec, FrameState state);

 private:
  Model model_;
  std::string out_dir_;
  std::unique_ptr<Renderer> renderer_;
  std::vector<Eigen::Vector3d> trail_;
};

}  // namespace quadsim
