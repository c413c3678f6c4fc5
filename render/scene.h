// What a frame's world holds besides the vehicle: the scenario's box obstacles. Config, not
// state: it is fixed for a run, so the renderer makes its buffers once (DESIGN.md §7).
#pragma once

#include <vector>

#include "engine/physics/world.h"

namespace quadsim {

/// The world's static geometry as the renderer draws it: each box lit like the vehicle, with
/// its planar shadow on the ground.
struct SceneConfig {
  std::vector<BoxObstacle> obstacles;  // as WorldConfig::obstacles: centre in W, yaw about z
};

}  // namespace quadsim
