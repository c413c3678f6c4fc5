// The streaming MAVLink parser (autopilot/mavlink/mavlink.h): garbage between frames,
// chunks of any size, bad and truncated frames, signatures, MAVLink 1, and its counters.
#include "autopilot/mavlink/mavlink.h"

#include <gtest/gtest.h>

#include <vector>

namespace quadsim::mavlink {
namespace {

using Bytes = std::vector<std::uint8_t>;

}  // namespace
}  // namespace quadsim::mavlink
