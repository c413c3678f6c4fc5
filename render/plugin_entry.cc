// libquadsim_render.so's entry point: the renderer behind render/render_plugin.h.
#include "render/model.h"
#include "render/render_plugin.h"
#include "render/snapshotter.h"

namespace quadsim {
namespace {

class Plugin final : public RenderPlugin {
 public:
  std::unique_ptr<SnapshotSink> snapshots(const VehicleConfig& vehicle, const SceneConfig& scene,
                                          std::string out_dir) override {
    return std::make_unique<Snapshotter>(vehicle, scene, std::move(out_dir));
  }
  size_t renderLog(const std::string& log_path, const VehicleConfig& vehicle, const LogRenderOptions& options,
                   const std::function<void(size_t, size_t)>& progress) override {
    const Model model = Model::load(vehicle);
    const LoggedFlight flight = readLoggedFlight(log_path, vehicle);
    return renderLogFrames(flight, model, options, progress);
  }
};

}  // namespace
}  // namespace quadsim

extern "C" __attribute__((visibility("default"))) const char* quadsim_render_plugin_abi() {
  static const std::string abi = quadsim::renderPluginAbi();
  return abi.c_str();
}

extern "C" __attribute__((visibility("default"))) quadsim::RenderPlugin* quadsim_render_plugin() {
  static quadsim::Plugin plugin;
  return &plugin;
}
