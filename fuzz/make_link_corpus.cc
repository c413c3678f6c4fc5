// Writes the seed corpora of the link targets (fuzz/README.md) with the project's own
// encoders: framed, raw and ASCII HIL messages (hil/quadsim_hil.h), serial streams of them,
// MAVLink 2 frames of every known message (and one MAVLink 1 and one signed frame), and
// ArduPilot servo packets. Usage: fuzz_make_link_corpus <fuzz/corpus folder>.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "autopilot/ardupilot/json_backend.h"
#include "autopilot/mavlink/mavlink.h"
#include "hil/quadsim_hil.h"

namespace {
namespace fs = std::filesystem;
using Bytes = std::vector<uint8_t>;

fs::path g_root;

void write(const std::string& target, const std::string& name, const Bytes& bytes) {
  const fs::path dir = g_root / target;
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                                    static_cast<std::streamsize>(bytes.size()));
}

Bytes cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

Bytes text(const std::string& s) { return Bytes(s.begin(), s.end()); }

Bytes framedState(unsigned n_imu, unsigned n_motors) {
  qshl_state s{};
  s.seq = 7;
  s.time_ns = 2000000;
  s.tick = 2000;
  s.dt_ns = 1000000;
  s.flags = QSHL_FLAG_ARMED;
  s.n_motors = static_cast<uint8_t>(n_motors);
  s.n_imu = static_cast<uint8_t>(n_imu);
  s.fresh = QSHL_FRESH_BARO | QSHL_FRESH_GPS;
  s.gps_fix = 3;
  for (unsigned i = 0; i < n_imu; ++i) {
    s.imu[i].tick = 1999 + i;
    s.imu[i].accel_mps2[2] = 9.81f;
    s.imu[i].gyro_radps[0] = 0.01f * static_cast<float>(i);
  }
  s.baro = {2000, 14.0f, 101157.0f};
  s.gps.lat_deg = 37.6189;
  s.gps.lon_deg = -122.375;
  s.quat_wxyz[0] = 1.0f;
  s.pos_m[2] = 10.0f;
  s.sp_mode = QSHL_SP_POSITION;
  s.sp_pos_m[2] = 10.0f;
  for (unsigned i = 0; i < n_motors; ++i) s.omega_radps[i] = 600.0f;
  Bytes b(QSHL_MAX_MESSAGE_BYTES);
  b.resize(qshl_pack_state(&s, b.data(), b.size()));
  return b;
}

Bytes framedCommand(unsigned n_motors, uint32_t seq) {
  qshl_command c{};
  c.seq = seq;
  c.time_ns = 2000000;
  c.n_motors = static_cast<uint8_t>(n_motors);
  for (unsigned i = 0; i < n_motors; ++i) c.sigma[i] = 0.1f * static_cast<float>(i + 1);
  Bytes b(QSHL_MAX_MESSAGE_BYTES);
  b.resize(qshl_pack_command(&c, b.data(), b.size()));
  return b;
}

Bytes framedBye() {
  Bytes b(QSHL_MAX_MESSAGE_BYTES);
  b.resize(qshl_pack_bye(9, 3000000, b.data(), b.size()));
  return b;
}

Bytes asciiCommand(unsigned n_motors, uint32_t seq) {
  float sigma[QSHL_MAX_MOTORS];
  for (unsigned i = 0; i < n_motors; ++i) sigma[i] = 0.1f * static_cast<float>(i + 1);
  char line[QSHL_ASCII_MAX_LINE];
  return Bytes(line, line + qshl_ascii_format_command(line, sizeof(line), seq, sigma, n_motors));
}

Bytes asciiState(uint32_t seq) {
  const float state[9] = {0.01f, -0.02f, 1.5f, 1.0f, 2.0f, 10.0f, 0.1f, 0.2f, 0.3f};
  char line[QSHL_ASCII_MAX_LINE];
  return Bytes(line, line + qshl_ascii_format_state(line, sizeof(line), seq, 2.5, state));
}

Bytes rawCommand(unsigned n_motors) {
  float sigma[QSHL_MAX_MOTORS];
  for (unsigned i = 0; i < n_motors; ++i) sigma[i] = 0.1f * static_cast<float>(i + 1);
  Bytes b(4 * n_motors);
  qshl_raw_pack_command(sigma, n_motors, b.data());
  return b;
}

void writeHil() {
  for (unsigned imu : {0u, 1u, 4u, 16u})
    for (unsigned motors : {4u, 8u})
      write("hil_framed", "state_imu" + std::to_string(imu) + "_motors" + std::to_string(motors), framedState(imu, motors));
  for (unsigned motors : {1u, 4u, 6u, 8u})
    write("hil_framed", "command_motors" + std::to_string(motors), framedCommand(motors, 7));
  write("hil_framed", "bye", framedBye());

  // hil_raw and hil_ascii: byte 0 is the motor count - 1.
  for (unsigned motors : {1u, 4u, 6u, 8u}) {
    const Bytes count{static_cast<uint8_t>(motors - 1)};
    write("hil_raw", "command_motors" + std::to_string(motors), cat({count, rawCommand(motors)}));
    write("hil_ascii", "command_motors" + std::to_string(motors), cat({count, asciiCommand(motors, 42)}));
  }
  const float state[9] = {0.01f, -0.02f, 1.5f, 1.0f, 2.0f, 10.0f, 0.1f, 0.2f, 0.3f};
  Bytes raw_state(QSHL_RAW_STATE_BYTES);
  qshl_raw_pack_state(state, raw_state.data());
  write("hil_raw", "state", cat({{3}, raw_state}));
  write("hil_ascii", "state", cat({{3}, asciiState(42)}));

  // serial_framer: byte 0 the framing (0 framed, 1 ASCII), byte 1 the chunk size - 1.
  write("serial_framer", "framed_exchange",
        cat({{0, 15}, framedState(4, 4), framedCommand(4, 7), text("noise"), framedCommand(4, 8), framedBye()}));
  Bytes damaged = framedCommand(4, 9);
  damaged[7] ^= 0x01;  // the length field
  write("serial_framer", "framed_damaged_length", cat({{0, 63}, damaged, framedCommand(4, 10)}));
  write("serial_framer", "ascii_exchange",
        cat({{1, 7}, asciiState(1), asciiCommand(4, 1), text("$CMD,2,0.1"), asciiCommand(4, 2)}));
}

void writeMavlink() {
  namespace mav = quadsim::mavlink;
  mav::FrameHeader h;
  h.seq = 3;
  Bytes all{63};  // byte 0: the chunk size - 1
  for (const mav::MessageInfo& info : mav::knownMessages()) {
    Bytes payload(info.payload_bytes, 0);
    for (size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<uint8_t>(i * 7 + info.id);
    Bytes frame;
    mav::appendFrame(frame, h, info, payload);
    write("mavlink", std::string(info.name), cat({{255}, frame}));
    all.insert(all.end(), frame.begin(), frame.end());
  }
  write("mavlink", "stream_of_all", all);

  // A MAVLink 1 HEARTBEAT: FE len seq sysid compid msgid payload crc (the spec's layout).
  mav::Heartbeat hb;
  hb.type = 2;
  hb.autopilot = 12;
  const auto p = mav::packPayload(hb);
  Bytes v1{mav::kMagicV1, static_cast<uint8_t>(p.size()), 5, 1, 1, 0};
  v1.insert(v1.end(), p.begin(), p.end());
  uint16_t crc = mav::crc16(std::span<const uint8_t>(v1).subspan(1));
  const uint8_t extra = mav::Heartbeat::kInfo.crc_extra;
  crc = mav::crc16(std::span<const uint8_t>(&extra, 1), crc);
  v1.push_back(static_cast<uint8_t>(crc & 0xFF));
  v1.push_back(static_cast<uint8_t>(crc >> 8));
  write("mavlink", "v1_heartbeat", cat({{255}, v1}));

  mav::FrameHeader signed_header;
  signed_header.signature.emplace();
  for (size_t i = 0; i < signed_header.signature->size(); ++i) (*signed_header.signature)[i] = static_cast<uint8_t>(i);
  write("mavlink", "signed_heartbeat", cat({{255}, mav::encode(hb, signed_header)}));
}

void writeServo() {
  for (size_t channels : {16u, 32u}) {
    quadsim::ServoPacket p;
    p.frame_rate_hz = 400;
    p.frame_count = 1234;
    p.pwm_us.assign(channels, 1000);
    for (size_t i = 0; i < 4; ++i) p.pwm_us[i] = static_cast<uint16_t>(1100 + 100 * i);
    write("ardupilot_servo", "servo" + std::to_string(channels), quadsim::packServoPacket(p));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <fuzz/corpus folder>\n", argv[0]);
    return 2;
  }
  g_root = argv[1];
  writeHil();
  writeMavlink();
  writeServo();
  return 0;
}
