#include "render/snapshotter.h"

#include <filesystem>

#include "render/png_writer.h"

namespace quadsim {
namespace fs = std::filesystem;

Snapshotter::Snapshotter(const VehicleConfig& vehicle, SceneConfig scene, std::string out_dir)
    : model_(Model::load(vehicle)), scene_(std::move(scene)), out_dir_(std::move(out_dir)) {}

Snapshotter::~Snapshotter() = default;

std::string Snapshotter::take(const SnapshotSpec& spec, FrameState state) {
  if (!renderer_) renderer_ = std::make_unique<Renderer>(model_, scene_, spec.width, spec.height);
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
