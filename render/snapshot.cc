#include "render/snapshot.h"

#include <filesystem>

namespace quadsim {
namespace fs = std::filesystem;

SnapshotSpec parseSnapshot(const ConfigNode& n) {
  n.expectMap({"camera", "file", "size", "trail", "overlay", "shadow"});
  SnapshotSpec s;
  if (n.has("camera")) s.camera = parseCamera(n.get("camera"));
  const ConfigNode file = n.require("file");
  s.file = file.asString();
  const fs::path p(s.file);
  if (p.extension() != ".png") file.fail("expected a .png file name, got \"" + s.file + "\"");
  if (p.is_absolute()) file.fail("must be relative to the run folder, got \"" + s.file + "\"");
  for (const auto& part : p)
    if (part == "..") file.fail("must stay inside the run folder, got \"" + s.file + "\"");
  if (n.has("size")) {
    const ConfigNode size = n.get("size");
    const std::vector<double> wh = size.asDoubles();
    if (wh.size() != 2) size.fail("expected [width, height] in pixels");
    for (size_t i = 0; i < 2; ++i) {
      size[i].inRange(16, 4096);
      if (wh[i] != static_cast<int>(wh[i])) size[i].fail("expected a whole number of pixels");
    }
    s.width = static_cast<int>(wh[0]);
    s.height = static_cast<int>(wh[1]);
  }
  s.trail = n.getBool("trail", true);
  s.overlay = n.getBool("overlay", true);
  s.shadow = n.getBool("shadow", true);
  return s;
}

Snapshotter::Snapshotter(const VehicleConfig& vehicle, std::string out_dir)
    : model_(Model::load(vehicle)), out_dir_(std::move(out_dir)) {}

Snapshotter::~Snapshotter() = default;

std::string Snapshotter::take(const SnapshotSpec& spec, FrameState state) {
  if (!renderer_) renderer_ = std::make_unique<Renderer>(model_, spec.width, spec.height);
  state.trail_W = trail_;
  state.trail_W.push_back(state.p_WB);
  RenderOptions options;
  options.trail = spec.trail;
  options.overlay = spec.overlay;
  options.shadow = spec.shadow;
  const Image image = renderer_->render(state, spec.camera, spec.width, spec.height, options);
  const fs::path path = fs::path(out_dir_) / spec.file;
  fs::create_directories(path.parent_path());
  writePng(image, path.string());
  return path.string();
}

}  // namespace quadsim
