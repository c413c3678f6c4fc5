#include "bench/mavlink_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "autopilot/mavlink/mavlink.h"

namespace mav = quadsim::mavlink;

namespace {

// Seconds per frame of `frames` HIL_SENSOR messages, each encoded into one stream buffer,
// fed to the parser and decoded back, as the simulator link does 250 times a second.
double encodeParseDecode_s(int frames) {
  mav::HilSensor m;
  m.zacc = -9.81f, m.abs_pressure = 1013.25f, m.temperature = 15.0f, m.fields_updated = 0x1BFF;
  std::vector<std::uint8_t> stream;
  stream.reserve(mav::kMaxFrameBytes);
  mav::Parser parser;
  mav::Frame frame;
  double checksum = 0;  // the decoded values are used, so nothing is optimized away
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < frames; ++i) {
    m.time_usec = 4000 + 4000 * static_cast<std::uint64_t>(i);
    m.xgyro = 1e-3f * static_cast<float>(i % 100);
    mav::FrameHeader header;
    header.seq = static_cast<std::uint8_t>(i);
    stream.clear();
    mav::appendFrame(stream, header, m);
    parser.feed(stream);
    while (parser.poll(frame)) checksum += mav::decode<mav::HilSensor>(frame)->xgyro;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (parser.counters().frames != static_cast<std::uint64_t>(frames) || checksum < 0) {
    std::printf("mavlink bench: frames lost\n");
  }
  return s / frames;
}

}  // namespace

void benchMavlink() {
  double best_s = 1e9;
  for (int run = 0; run < 5; ++run) best_s = std::min(best_s, encodeParseDecode_s(200000));
  std::printf("MAVLink 2 HIL_SENSOR encode+parse+decode %5.3f us/frame  (77 bytes, best of 5 x 200000)\n",
              best_s * 1e6);
}
