// Opening the files a user names (scenarios, vehicles, campaign plans, logs): only regular
// files, and only up to a size limit, so that `quadsim check /dev/zero` or a FIFO is a
// message naming the file instead of a process that eats memory or waits forever.
#pragma once

#include <cstdint>
#include <string>

namespace quadsim {

/// Largest YAML file quadsim reads (scenario, vehicle, campaign plan): 16 MiB. The shipped
/// files are a few kB; a replay-sticks scenario of an hour of stick input is about 5 MB.
inline constexpr uint64_t kMaxYamlFileBytes = uint64_t{16} << 20;
/// Largest log.csv quadsim reads back (replay, replay-sticks, render): 1 GiB, a run of
/// about four hours at the default 100 Hz log rate.
inline constexpr uint64_t kMaxLogFileBytes = uint64_t{1} << 30;

/// "16 MiB", "1 GiB", "512 bytes": a size limit as messages state it.
std::string describeBytes(uint64_t bytes);

/// The whole text of `path`, which must be a regular file of at most `max_bytes`; `what`
/// names the kind of file in messages ("YAML file", "log"). Throws InputError naming the
/// file: "cannot open file" (with the system's reason unless the file does not exist),
/// "not a regular file (a FIFO)", "is 20000000 bytes, more than the 16 MiB a YAML file may
/// have". Never blocks on a FIFO or device.
std::string readInputFile(const std::string& path, uint64_t max_bytes, const std::string& what);

/// The checks of readInputFile without reading, for readers that stream a file themselves
/// (a log read line by line): throws the same InputErrors.
void checkInputFile(const std::string& path, uint64_t max_bytes, const std::string& what);

}  // namespace quadsim
