// The HIL protocols of hil/quadsim_hil.h and the link block of a scenario.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include "engine/config/config_node.h"
#include "engine/core/errors.h"
#include "hil/link_config.h"
#include "hil/quadsim_hil.h"
#include "tests/test_support.h"

namespace quadsim {
namespace {

TEST(HilProtocol, Crc32MatchesTheStandardCheckValue) {
  // The CRC-32/ISO-HDLC check value (the CRC of the ASCII digits 1..9), as zlib computes it.
  const char* digits = "123456789";
  EXPECT_EQ(qshl_crc32(reinterpret_cast<const uint8_t*>(digits), 9), 0xCBF43926u);
  EXPECT_EQ(qshl_crc32(nullptr, 0), 0u);
}

TEST(HilProtocol, NmeaChecksumOfAPublishedSentence) {
  // The NMEA 0183 GLL example sentence "$GPGLL,4916.45,N,12311.12,W,225444,A,*1D".
  const char* body = "GPGLL,4916.45,N,12311.12,W,225444,A,";
  EXPECT_EQ(qshl_nmea_checksum(body, std::strlen(body)), 0x1D);
}

qshl_state sampleState() {
  qshl_state s{};
  s.seq = 77;
  s.time_ns = 123456789012ull;
  s.tick = 123456;
  s.dt_ns = 1000000;
  s.flags = QSHL_FLAG_ARMED;
  s.n_motors = 4;
  s.n_imu = 2;
  s.fresh = QSHL_FRESH_BARO | QSHL_FRESH_GPS;
  s.gps_fix = 3;
  s.imu[0] = {123455, {0.1f, -0.2f, 0.3f}, {0.01f, 0.02f, 9.81f}};
  s.imu[1] = {123456, {0.4f, -0.5f, 0.6f}, {0.03f, 0.04f, 9.79f}};
  s.baro = {123450, 14.25f, 101156.5f};
  s.mag = {123400, {0.22f, 0.05f, -0.42f}};
  s.gps = {123400, 123200, 37.6189123456789, -122.375987654321, 14.5f, {0.1f, -0.2f, 0.3f}, 0.5f, 0.8f};
  s.pos_m[2] = 10.5f;
  s.quat_wxyz[0] = 1;
  s.sp_mode = QSHL_SP_POSITION;
  s.sp_pos_m[2] = 10;
  s.sp_yaw_rad = 0.5f;
  for (int i = 0; i < 4; ++i) s.omega_radps[i] = 700.0f + static_cast<float>(i);
  return s;
}

TEST(HilProtocol, StateRoundTripsFieldByField) {
  const qshl_state s = sampleState();
  std::vector<uint8_t> buf(QSHL_MAX_MESSAGE_BYTES);
  const size_t n = qshl_pack_state(&s, buf.data(), buf.size());
  ASSERT_EQ(n, qshl_state_bytes(2, 4));
  // Little-endian header on the wire: magic bytes "QSHL", version, type, length.
  EXPECT_EQ(std::string(buf.begin(), buf.begin() + 4), "QSHL");
  EXPECT_EQ(buf[4], QSHL_VERSION);
  EXPECT_EQ(buf[5], QSHL_STATE);
  EXPECT_EQ(buf[6] | (buf[7] << 8), static_cast<int>(n));
  EXPECT_EQ(buf[8], 77);  // seq, low byte first
  qshl_state r;
  ASSERT_EQ(qshl_parse_state(buf.data(), n, &r), QSHL_OK);
  EXPECT_EQ(r.seq, 77u);
  EXPECT_EQ(r.time_ns, 123456789012ull);
  EXPECT_EQ(r.n_imu, 2);
  EXPECT_EQ(r.imu[1].tick, 123456u);
  EXPECT_EQ(r.imu[1].accel_mps2[2], 9.79f);
  EXPECT_EQ(r.baro.pressure_pa, 101156.5f);
  EXPECT_EQ(r.gps.lat_deg, 37.6189123456789);  // binary64: no rounding
  EXPECT_EQ(r.gps.measured_tick, 123200u);
  EXPECT_EQ(r.gps.epv_m, 0.8f);
  EXPECT_EQ(r.sp_yaw_rad, 0.5f);
  EXPECT_EQ(r.omega_radps[3], 703.0f);
  EXPECT_EQ(r.fresh, QSHL_FRESH_BARO | QSHL_FRESH_GPS);
}

TEST(HilProtocol, EveryDamagedStateIsRejected) {
  const qshl_state s = sampleState();
  std::vector<uint8_t> buf(QSHL_MAX_MESSAGE_BYTES);
  const size_t n = qshl_pack_state(&s, buf.data(), buf.size());
  qshl_state r;
  EXPECT_EQ(qshl_parse_state(buf.data(), n - 1, &r), QSHL_ERR_TRUNCATED);
  EXPECT_EQ(qshl_parse_state(buf.data(), 10, &r), QSHL_ERR_TRUNCATED);
  EXPECT_EQ(qshl_parse_state(buf.data(), n + 1, &r), QSHL_ERR_OVERSIZED);
  // Any single flipped byte, length field excepted, reads as a CRC error.
  for (size_t i = 0; i < n; ++i) {
    if (i == 6 || i == 7) continue;
    std::vector<uint8_t> bad(buf.begin(), buf.begin() + static_cast<long>(n));
    bad[i] ^= 0x40;
    EXPECT_EQ(qshl_parse_state(bad.data(), n, &r), QSHL_ERR_CRC) << "byte " << i;
  }
  // A consistent message of the wrong type, version or magic (CRC recomputed).
  auto reCrc = [&](std::vector<uint8_t> m) {
    uint8_t* end = m.data() + m.size() - 4;
    qshl_put_crc(m.data(), &end);
    return m;
  };
  std::vector<uint8_t> m(buf.begin(), buf.begin() + static_cast<long>(n));
  auto typed = m;
  typed[5] = QSHL_COMMAND;
  EXPECT_EQ(qshl_parse_state(reCrc(typed).data(), n, &r), QSHL_ERR_TYPE);
  auto versioned = m;
  versioned[4] = 9;
  EXPECT_EQ(qshl_parse_state(reCrc(versioned).data(), n, &r), QSHL_ERR_VERSION);
  auto magic = m;
  magic[0] = 'X';
  EXPECT_EQ(qshl_parse_state(reCrc(magic).data(), n, &r), QSHL_ERR_MAGIC);
}

TEST(HilProtocol, CommandsOutsideZeroOneOrNotFiniteAreRejected) {
  qshl_command c{};
  c.seq = 5;
  c.n_motors = 4;
  for (int i = 0; i < 4; ++i) c.sigma[i] = 0.25f * static_cast<float>(i);
  uint8_t buf[64];
  const size_t n = qshl_pack_command(&c, buf, sizeof(buf));
  ASSERT_EQ(n, 44u);  // 20 header + 4 + 4 x 4 + 4 CRC
  qshl_command r;
  ASSERT_EQ(qshl_parse_command(buf, n, &r), QSHL_OK);
  EXPECT_EQ(r.sigma[3], 0.75f);
  c.sigma[2] = std::numeric_limits<float>::quiet_NaN();
  qshl_pack_command(&c, buf, sizeof(buf));
  EXPECT_EQ(qshl_parse_command(buf, n, &r), QSHL_ERR_NAN);
  c.sigma[2] = 1.5f;
  qshl_pack_command(&c, buf, sizeof(buf));
  EXPECT_EQ(qshl_parse_command(buf, n, &r), QSHL_ERR_RANGE);
  c.n_motors = 9;
  EXPECT_EQ(qshl_pack_command(&c, buf, sizeof(buf)), 0u);
}

TEST(HilProtocol, RawLayoutIsNineLittleEndianFloats) {
  const float st[9] = {0.1f, -0.2f, 1.5f, 1, 2, 3, 0.01f, 0.02f, 0.03f};
  uint8_t buf[36];
  qshl_raw_pack_state(st, buf);
  // Independent decode: byte 12..15 is x = 1.0f = 0x3F800000 little-endian.
  EXPECT_EQ(buf[12], 0x00);
  EXPECT_EQ(buf[14], 0x80);
  EXPECT_EQ(buf[15], 0x3F);
  float sigma[4];
  const float cmd[4] = {0.5f, 0.5f, 0.5f, 0.5f};
  uint8_t out[20];
  ASSERT_EQ(qshl_raw_pack_command(cmd, 4, out), 16u);
  EXPECT_EQ(qshl_raw_parse_command(out, 16, 4, sigma), QSHL_OK);
  EXPECT_EQ(qshl_raw_parse_command(out, 15, 4, sigma), QSHL_ERR_TRUNCATED);
  EXPECT_EQ(qshl_raw_parse_command(out, 20, 4, sigma), QSHL_ERR_OVERSIZED);
}

TEST(HilProtocol, AsciiSentencesCarryAnXorChecksum) {
  const float sigma[4] = {0.5f, 0.25f, 0, 1};
  char line[QSHL_ASCII_MAX_LINE];
  const size_t n = qshl_ascii_format_command(line, sizeof(line), 42, sigma, 4);
  ASSERT_GT(n, 0u);
  const std::string text(line, n);
  EXPECT_EQ(text.rfind("$CMD,42,0.500000,0.250000,0.000000,1.000000*", 0), 0u) << text;
  EXPECT_EQ(text.substr(n - 2), "\r\n");
  double f[5];
  ASSERT_EQ(qshl_ascii_parse(line, n, "CMD", f, 5), QSHL_OK);
  EXPECT_EQ(f[0], 42);
  EXPECT_EQ(f[2], 0.25);
  EXPECT_EQ(qshl_ascii_parse(line, n, "STA", f, 5), QSHL_ERR_TYPE);
  EXPECT_EQ(qshl_ascii_parse(line, n, "CMD", f, 4), QSHL_ERR_COUNT);
  std::string bad = text;
  bad[6] = '3';  // seq 43: the checksum no longer matches
  EXPECT_EQ(qshl_ascii_parse(bad.data(), bad.size(), "CMD", f, 5), QSHL_ERR_CRC);
  EXPECT_EQ(qshl_ascii_parse(line, 10, "CMD", f, 5), QSHL_ERR_TRUNCATED);
}

TEST(HilProtocol, AsciiSequenceNumbersArePlainUnsigned32BitIntegers) {
  auto parse = [](const std::string& seq_text, uint32_t* seq) {
    char line[QSHL_ASCII_MAX_LINE];
    const int n = std::snprintf(line, sizeof(line), "$CMD,%s,0.5", seq_text.c_str());
    const size_t total = qshl_ascii_finish(line, static_cast<size_t>(n), sizeof(line));
    double f[1];
    return qshl_ascii_parse_seq(line, total, "CMD", seq, f, 1);
  };
  uint32_t seq = 7;
  EXPECT_EQ(parse("0", &seq), QSHL_OK);
  EXPECT_EQ(seq, 0u);
  EXPECT_EQ(parse("4294967295", &seq), QSHL_OK);
  EXPECT_EQ(seq, 4294967295u);
  for (const char* bad : {"-5", "1.5", "4294967296", "99999999999999999999", "+5", " 5", "0x10", "1e3", ""})
    EXPECT_EQ(parse(bad, &seq), QSHL_ERR_COUNT) << bad;
}

// ---- link: block ----

LinkConfig linkFrom(const std::string& yaml) {
  return parseLinkConfig(ConfigNode::parse(yaml, "s.yaml").get("link"));
}

std::string linkError(const std::string& yaml) {
  return test::inputError([&] { linkFrom(yaml); });
}

TEST(HilLinkConfig, DefaultsAndKeys) {
  const LinkConfig d = linkFrom("link: {peer: \"127.0.0.1:9002\"}");
  EXPECT_EQ(d.transport, LinkTransport::kUdp);
  EXPECT_EQ(d.protocol, LinkProtocol::kRaw);
  EXPECT_TRUE(d.lockstep);
  EXPECT_EQ(d.bind.port, 0);
  const LinkConfig c = linkFrom(
      "link: {protocol: framed, peer: \"localhost:7000\", bind: \"127.0.0.1:7001\", rate_hz: 250,\n"
      "       lockstep: false, timeout_s: 0.1, failsafe: cut, startup_timeout_s: 3}");
  EXPECT_EQ(c.protocol, LinkProtocol::kFramed);
  EXPECT_EQ(c.peer.host, "127.0.0.1");
  EXPECT_EQ(c.peer.port, 7000);
  EXPECT_EQ(c.bind.port, 7001);
  EXPECT_EQ(c.rate_hz, 250);
  EXPECT_FALSE(c.lockstep);
  EXPECT_EQ(c.failsafe, LinkFailsafe::kCut);
  const LinkConfig s = linkFrom("link: {transport: serial, device: /dev/ttyUSB0, baud: 115200}");
  EXPECT_EQ(s.protocol, LinkProtocol::kFramed);
  EXPECT_EQ(s.baud, 115200);
}

TEST(HilLinkConfig, BadValuesNameFileLineAndKey) {
  EXPECT_EQ(linkError("link: {protocol: mavlink}"),
            "s.yaml:1: link.protocol: expected raw, framed or ascii, got \"mavlink\"");
  EXPECT_EQ(linkError("link:\n  peer: \"127.0.0.1\""),
            "s.yaml:2: link.peer: expected host:port, got \"127.0.0.1\"");
  EXPECT_EQ(linkError("link: {peer: \"127.0.0.1:70000\"}"),
            "s.yaml:1: link.peer: expected a port 0..65535, got \"70000\"");
  EXPECT_EQ(linkError("link: {peer: \"example.org:5\"}"),
            "s.yaml:1: link.peer: expected an IPv4 address (or localhost) before the port, got \"example.org\"");
  EXPECT_EQ(linkError("link: {failsafe: land}"), "s.yaml:1: link.failsafe: expected hold or cut, got \"land\"");
  EXPECT_EQ(linkError("link: {transport: serial}"),
            "s.yaml:1: link: a serial link needs device: (e.g. /dev/ttyUSB0 or a pty)");
  EXPECT_EQ(linkError("link: {transport: serial, device: /dev/x, baud: 1234}").substr(0, 40),
            "s.yaml:1: link.baud: unsupported baud ra");
  EXPECT_NE(linkError("link: {protocol: ascii}").find("ascii is the serial form"), std::string::npos);
  EXPECT_NE(linkError("link: {transport: serial, device: /dev/x, protocol: raw}").find("raw has no message boundaries"),
            std::string::npos);
  EXPECT_NE(linkError("link: {colour: red}").find("colour"), std::string::npos);
}

}  // namespace
}  // namespace quadsim
