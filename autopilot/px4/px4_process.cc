#include "autopilot/px4/px4_process.h"

#include <filesystem>

#include "engine/core/errors.h"

namespace quadsim {

std::string px4WorkDir(const std::string& run_dir) { return (std::filesystem::path(run_dir) / "px4").string(); }

// PX4 puts the folder of the px4 it was started as on its PATH and its startup script runs
// the modules' clients as px4-MODULE, links to px4 made by PX4's build (a copy of a build
// can have lost them). quadsim starts PX4 from a bin/ of its own in the working directory:
// px4 and px4-alias.sh (a script the startup sources) link to the build's, every other
// px4-* to px4.
void linkBinaries(const std::filesystem::path& build_bin, const std::filesystem::path& bin) {
  namespace fs = std::filesystem;
  fs::create_directories(bin);
  fs::create_symlink(build_bin / "px4", bin / "px4");
  for (const fs::directory_entry& e : fs::directory_iterator(build_bin)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("px4-", 0) != 0) continue;
    if (name == "px4-alias.sh")
      fs::create_symlink(e.path(), bin / name);
    else
      fs::create_symlink("px4", bin / name);
  }
}

std::unique_ptr<ChildProcess> startPx4(const Px4Config& config, const std::string& run_dir) {
  namespace fs = std::filesystem;
  const std::string work = px4WorkDir(run_dir);
  std::error_code ec;
  fs::remove_all(work, ec);
  fs::create_directories(work, ec);
  if (ec) throw RuntimeFailure("px4: cannot make its working directory " + work + ": " + ec.message());
  const fs::path dir = fs::absolute(config.firmware);
  const fs::path bin = fs::absolute(work) / "bin";
  try {
    linkBinaries(dir / "bin", bin);
  } catch (const fs::filesystem_error& e) {
    throw RuntimeFailure(std::string("px4: cannot link PX4's binaries into ") + bin.string() + ": " + e.what());
  }
  ChildSpec spec;
  spec.name = "px4";
  spec.argv = {(bin / "px4").string(), "-d", "-i", std::to_string(config.instance), (dir / "etc").string()};
  spec.env = {"PX4_SYS_AUTOSTART=" + std::to_string(config.autostart), "PX4_SIM_MODEL=" + config.sim_model};
  spec.work_dir = work;
  spec.log_path = (fs::path(run_dir) / "autopilot.log").string();
  return std::make_unique<ChildProcess>(spec);
}

}  // namespace quadsim
