// Starting PX4 SITL: `bin/px4 -d -i N DIR/etc` in its working directory, with
// PX4_SYS_AUTOSTART and PX4_SIM_MODEL set (the PX4 build's README). PX4 writes log/ (ULog), parameters*.bson and
// dataman into its working directory (and quadsim a bin/ of links, px4_process.cc), and /tmp/px4_lock-N, /tmp/px4-sock-N.
#pragma once

#include <memory>
#include <string>

#include "autopilot/common/child_process.h"
#include "autopilot/px4/px4_config.h"

namespace quadsim {

/// The working directory quadsim gives PX4: run_dir/px4 (emptied first, so that no
/// parameter of an earlier run carries over).
std::string px4WorkDir(const std::string& run_dir);

/// Starts config.firmware's bin/px4 for config.instance, its console in run_dir/autopilot.log.
/// Throws RuntimeFailure when the working directory cannot be made.
std::unique_ptr<ChildProcess> startPx4(const Px4Config& config, const std::string& run_dir);

}  // namespace quadsim
