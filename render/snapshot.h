// Snapshots from scenarios (DESIGN.md §7): the timeline's `snapshot:` action. This part has
// no GL in it and links into quadsim; render/snapshotter.h draws them, in the plugin.
#pragma once

#include <string>

#include "engine/config/config_node.h"
#include "render/camera.h"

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

}  // namespace quadsim
