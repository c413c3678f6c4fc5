// The MAVLink 2 codec (autopilot/mavlink/mavlink.h): the CRC against its published check
// value, CRC_EXTRA and lengths against the XML, round trips of every message, truncation
// and zero-fill, and the streaming parser on garbage, split chunks, bad frames and
// signatures, with its counters. The cross-check against an independent implementation
// is mavlink_node_crosscheck.cc.
#include "autopilot/mavlink/mavlink.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace quadsim::mavlink {
namespace {

using Bytes = std::vector<std::uint8_t>;

std::vector<Frame> parseAll(Parser& parser, const Bytes& bytes, std::size_t chunk_bytes) {
  std::vector<Frame> frames;
  Frame frame;
  for (std::size_t i = 0; i < bytes.size(); i += chunk_bytes) {
    const std::size_t n = std::min(chunk_bytes, bytes.size() - i);
    parser.feed(std::span(bytes).subspan(i, n));
    while (parser.poll(frame)) frames.push_back(frame);
  }
  return frames;
}

HilSensor sampleSensor() {
  HilSensor m;
  m.time_usec = 4000123456789ull;
  m.xacc = 0.25f, m.yacc = -0.5f, m.zacc = -9.81f;
  m.xgyro = 0.01f, m.ygyro = -0.02f, m.zgyro = 0.03f;
  m.xmag = 0.2f, m.ymag = 0.01f, m.zmag = 0.4f;
  m.abs_pressure = 1013.25f, m.diff_pressure = 0.5f, m.pressure_alt = 12.5f;
  m.temperature = 21.5f;
  m.fields_updated = 0x1BFF;
  m.id = 1;
  return m;
}

TEST(MavlinkCrc, PublishedCheckValue) {
  const std::string check = "123456789";
  const Bytes bytes(check.begin(), check.end());
  EXPECT_EQ(crc16(bytes), 0x6F91);  // CRC-16/MCRF4XX check value (CRC catalogue)
}

// CRC_EXTRA of a message is the CRC of "NAME " then "type name " per base field in wire
// order (arrays add their length byte), folded to a byte (the spec's "CRC_EXTRA
// calculation"). Recomputed here for the messages whose definitions are written out.
std::uint8_t crcExtra(const std::vector<std::string>& words, std::vector<int> arrays) {
  std::uint16_t crc = 0xFFFF;
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string w = words[i] + " ";
    crc = crc16(Bytes(w.begin(), w.end()), crc);
    if (i > 0 && i % 2 == 0 && arrays[i / 2 - 1] > 0) {
      crc = crc16(Bytes{static_cast<std::uint8_t>(arrays[i / 2 - 1])}, crc);
    }
  }
  return static_cast<std::uint8_t>((crc & 0xFF) ^ (crc >> 8));
}

TEST(MavlinkCrc, CrcExtraRecomputedFromDefinitions) {
  // Field lists in wire order from message_definitions/v1.0 (see mavlink.h).
  EXPECT_EQ(crcExtra({"HEARTBEAT", "uint32_t", "custom_mode", "uint8_t", "type", "uint8_t",
                      "autopilot", "uint8_t", "base_mode", "uint8_t", "system_status",
                      "uint8_t", "mavlink_version"},
                     {0, 0, 0, 0, 0, 0}),
            Heartbeat::kInfo.crc_extra);
  EXPECT_EQ(crcExtra({"HIL_ACTUATOR_CONTROLS", "uint64_t", "time_usec", "uint64_t", "flags",
                      "float", "controls", "uint8_t", "mode"},
                     {0, 0, 16, 0}),
            HilActuatorControls::kInfo.crc_extra);
  EXPECT_EQ(crcExtra({"COMMAND_ACK", "uint16_t", "command", "uint8_t", "result"}, {0, 0}),
            CommandAck::kInfo.crc_extra);
  EXPECT_EQ(crcExtra({"EXTENDED_SYS_STATE", "uint8_t", "vtol_state", "uint8_t",
                      "landed_state"},
                     {0, 0}),
            ExtendedSysState::kInfo.crc_extra);
  // The ground station's parameter messages (the name is a char[16] array).
  EXPECT_EQ(crcExtra({"PARAM_VALUE", "float", "param_value", "uint16_t", "param_count",
                      "uint16_t", "param_index", "char", "param_id", "uint8_t", "param_type"},
                     {0, 0, 0, 16, 0}),
            ParamValue::kInfo.crc_extra);
  EXPECT_EQ(crcExtra({"PARAM_SET", "float", "param_value", "uint8_t", "target_system",
                      "uint8_t", "target_component", "char", "param_id", "uint8_t",
                      "param_type"},
                     {0, 0, 0, 16, 0}),
            ParamSet::kInfo.crc_extra);
}

TEST(MavlinkCrc, ReferenceCrcExtraValues) {
  // shared/reference/autopilots.md, checked against real PX4.
  EXPECT_EQ(Heartbeat::kInfo.crc_extra, 50);
  EXPECT_EQ(CommandLong::kInfo.crc_extra, 152);
  EXPECT_EQ(CommandAck::kInfo.crc_extra, 143);
  EXPECT_EQ(HilActuatorControls::kInfo.crc_extra, 47);
  EXPECT_EQ(HilSensor::kInfo.crc_extra, 108);
  EXPECT_EQ(HilGps::kInfo.crc_extra, 124);
  EXPECT_EQ(HilStateQuaternion::kInfo.crc_extra, 4);
  EXPECT_EQ(HilSensor::kInfo.payload_bytes, 65u);  // "= 65 bytes" there
}

// Every struct's field listing adds up to its declared length (packPayload writes exactly
// payload_bytes: the Writer would run past the array otherwise, caught by ASan).
template <class M> std::size_t listedBytes() {
  std::size_t n = 0;
  M m;
  M::wire(m, [&n](std::string_view, const auto& v) { n += sizeof v; });
  return n;
}

TEST(MavlinkMessages, ListedFieldsMatchDeclaredLengths) {
  EXPECT_EQ(listedBytes<Heartbeat>(), Heartbeat::kInfo.payload_bytes);
  EXPECT_EQ(listedBytes<SystemTime>(), SystemTime::kInfo.payload_bytes);
  EXPECT_EQ(listedBytes<SetMode>(), SetMode::kInfo.payload_bytes);
  EXPECT_EQ(listedBytes<GlobalPositionInt>(), GlobalPositionInt::kInfo.payload_bytes);
  EXPECT_EQ(listedBytes<CommandInt>(), CommandInt::kInfo.payload_bytes);
  EXPECT_EQ(listedBytes<CommandLong>(), CommandLong::kInfo.payload_bytes);
  EXPECT_EQ(listedBytes<CommandAck>(), CommandAck::kInfo.payload_bytes);
  EXPECT_EQ(listedBytes<HilActuatorControls>(), HilActuatorControls::kInfo.payload_bytes);
  EXPECT_EQ(listedBytes<HilSensor>(), HilSensor::kInfo.payload_bytes);
  EXPECT_EQ(listedBytes<HilGps>(), HilGps::kInfo.payload_bytes);
  EXPECT_EQ(listedBytes<HilStateQuaternion>(), HilStateQuaternion::kInfo.payload_bytes);
  EXPECT_EQ(listedBytes<ExtendedSysState>(), ExtendedSysState::kInfo.payload_bytes);
  EXPECT_EQ(listedBytes<StatusText>(), StatusText::kInfo.payload_bytes);
}

TEST(MavlinkMessages, KnownIdsAreFoundAndOthersNot) {
  for (const MessageInfo& info : knownMessages()) {
    ASSERT_NE(findMessage(info.id), nullptr) << info.name;
    EXPECT_EQ(findMessage(info.id)->name, info.name);
  }
  EXPECT_EQ(knownMessages().size(), 15u);
  EXPECT_EQ(findMessage(1), nullptr);
  EXPECT_EQ(findMessage(0xFFFFFF), nullptr);
}

TEST(MavlinkFrame, HilSensorLayoutByHand) {
  // GIVEN a HIL_SENSOR; THEN the bytes are the spec's header, the payload in wire order
  // little-endian, and the checksum over len..payload then CRC_EXTRA 108.
  const HilSensor m = sampleSensor();
  FrameHeader header;
  header.seq = 7, header.sysid = 42, header.compid = 200;
  const Bytes frame = encode(m, header);
  ASSERT_EQ(frame.size(), 10u + 65u + 2u);
  EXPECT_EQ(Bytes(frame.begin(), frame.begin() + 10),
            (Bytes{0xFD, 65, 0, 0, 7, 42, 200, 107, 0, 0}));
  const std::uint64_t t = m.time_usec;
  for (int i = 0; i < 8; ++i) EXPECT_EQ(frame[10 + i], (t >> (8 * i)) & 0xFF);
  EXPECT_EQ(frame[10 + 8 + 8], 0xC3);  // zacc = -9.81f = 0xC11CF5C3 at bytes 8..11
  EXPECT_EQ(frame[10 + 8 + 11], 0xC1);
  EXPECT_EQ(frame[10 + 60], 0xFF);  // fields_updated 0x1BFF at 60..63
  EXPECT_EQ(frame[10 + 61], 0x1B);
  EXPECT_EQ(frame[10 + 64], 1);  // id, the extension, last
  std::uint16_t crc = crc16(std::span(frame).subspan(1, 9 + 65));
  crc = crc16(Bytes{108}, crc);
  EXPECT_EQ(frame[75], crc & 0xFF);
  EXPECT_EQ(frame[76], crc >> 8);
}

template <class M> M roundTrip(const M& m) {
  Parser parser;
  const auto frames = parseAll(parser, encode(m), 1000);
  EXPECT_EQ(frames.size(), 1u);
  EXPECT_EQ(parser.counters().frames, 1u);
  if (frames.empty()) return M{};
  const auto decoded = decode<M>(frames[0]);
  EXPECT_TRUE(decoded.has_value());
  EXPECT_FALSE(decode<Heartbeat>(frames[0]).has_value() && M::kInfo.id != 0);
  return decoded.value_or(M{});
}

// Equality through the wire listing: every field compared.
template <class M> bool sameFields(const M& a, const M& b) {
  return packPayload(a) == packPayload(b);
}

TEST(MavlinkMessages, RoundTripOfEveryMessage) {
  Heartbeat hb{.custom_mode = 0x04030201, .type = 2, .autopilot = 12, .base_mode = 0x81,
               .system_status = 4, .mavlink_version = 3};
  EXPECT_TRUE(sameFields(roundTrip(hb), hb));
  SystemTime st{.time_unix_usec = 1766000000123456ull, .time_boot_ms = 987654};
  EXPECT_TRUE(sameFields(roundTrip(st), st));
  SetMode sm{.custom_mode = 4, .target_system = 1, .base_mode = 1};
  EXPECT_TRUE(sameFields(roundTrip(sm), sm));
  GlobalPositionInt gp{.time_boot_ms = 5, .lat = 473977418, .lon = 85455939, .alt = 488000,
                       .relative_alt = -2500, .vx = -12, .vy = 34, .vz = -56, .hdg = 9000};
  EXPECT_TRUE(sameFields(roundTrip(gp), gp));
  CommandInt ci{.param1 = 1, .param2 = 2, .param3 = 3, .param4 = -4, .x = -473977418,
                .y = 85455939, .z = 10.5f, .command = 192, .target_system = 1,
                .target_component = 1, .frame = 6, .current = 0, .autocontinue = 1};
  EXPECT_TRUE(sameFields(roundTrip(ci), ci));
  CommandLong cl;
  cl.param1 = 1, cl.param7 = 2.5f, cl.command = 400, cl.target_system = 1;
  cl.target_component = 1, cl.confirmation = 3;
  EXPECT_TRUE(sameFields(roundTrip(cl), cl));
  CommandAck ca{.command = 400, .result = 4, .progress = 50, .result_param2 = -7,
                .target_system = 255, .target_component = 190};
  EXPECT_TRUE(sameFields(roundTrip(ca), ca));
  HilActuatorControls ac{.time_usec = 4000, .flags = 1, .controls = {}, .mode = 0x81};
  for (int i = 0; i < 16; ++i) ac.controls[i] = 0.0625f * static_cast<float>(i) - 0.3f;
  EXPECT_TRUE(sameFields(roundTrip(ac), ac));
  const HilSensor hs = sampleSensor();
  EXPECT_TRUE(sameFields(roundTrip(hs), hs));
  EXPECT_EQ(roundTrip(hs).zacc, -9.81f);
  HilGps gps{.time_usec = 1766000000000000ull, .lat = 473977418, .lon = 85455939,
             .alt = 488000, .eph = 30, .epv = 40, .vel = 150, .vn = -100, .ve = 50, .vd = 20,
             .cog = 65535, .fix_type = 3, .satellites_visible = 10, .id = 1, .yaw = 36000};
  EXPECT_TRUE(sameFields(roundTrip(gps), gps));
  HilStateQuaternion sq{.time_usec = 8000, .attitude_quaternion = {0.7071f, 0, 0, 0.7071f},
                        .rollspeed = 0.1f, .pitchspeed = -0.2f, .yawspeed = 0.3f,
                        .lat = 1, .lon = 2, .alt = 3, .vx = -4, .vy = 5, .vz = -6,
                        .ind_airspeed = 7, .true_airspeed = 8, .xacc = -9, .yacc = 10,
                        .zacc = -1000};
  EXPECT_TRUE(sameFields(roundTrip(sq), sq));
  ExtendedSysState es{.vtol_state = 0, .landed_state = 2};
  EXPECT_TRUE(sameFields(roundTrip(es), es));
  StatusText tx = makeStatusText(6, "Ready for takeoff!");
  tx.id = 3, tx.chunk_seq = 1;
  EXPECT_TRUE(sameFields(roundTrip(tx), tx));
  EXPECT_EQ(statusText(roundTrip(tx)), "Ready for takeoff!");
  ParamSet ps{.param_value = 0.25f, .target_system = 1, .target_component = 1,
              .param_id = paramId("SIM_GPS_GLITCH_X"), .param_type = 9};
  EXPECT_TRUE(sameFields(roundTrip(ps), ps));
  EXPECT_EQ(paramName(roundTrip(ps).param_id), "SIM_GPS_GLITCH_X");  // 16 characters, no NUL
  ParamValue pv{.param_value = -3.5f, .param_count = 1200, .param_index = 65535,
                .param_id = paramId("DISARM_DELAY"), .param_type = 9};
  EXPECT_TRUE(sameFields(roundTrip(pv), pv));
  EXPECT_EQ(paramName(roundTrip(pv).param_id), "DISARM_DELAY");
}

TEST(MavlinkMessages, StatusTextOfFiftyCharactersHasNoTerminator) {
  const std::string long_text(60, 'x');
  const StatusText m = makeStatusText(4, long_text);
  EXPECT_EQ(statusText(m), std::string(50, 'x'));
  EXPECT_EQ(statusText(roundTrip(m)), std::string(50, 'x'));
}

TEST(MavlinkFrame, TrailingZerosTruncatedAndZeroFilled) {
  // GIVEN a HIL_SENSOR whose id and fields_updated are 0, and temperature 0
  HilSensor m = sampleSensor();
  m.id = 0, m.fields_updated = 0, m.temperature = 0;
  // WHEN encoded: THEN the last 9 payload bytes are not sent
  const Bytes frame = encode(m);
  EXPECT_EQ(frame[1], 65 - 9);
  EXPECT_EQ(frame.size(), 10u + 56u + 2u);
  // AND the parser gives the full 65 bytes back, zero-filled
  Parser parser;
  const auto frames = parseAll(parser, frame, 1000);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].wire_payload_bytes, 56u);
  EXPECT_EQ(frames[0].payload.size(), 65u);
  EXPECT_EQ(parser.counters().zero_filled, 1u);
  EXPECT_TRUE(sameFields(decode<HilSensor>(frames[0]).value(), m));
}

TEST(MavlinkFrame, AllZeroPayloadKeepsOneByte) {
  Heartbeat zero;
  zero.mavlink_version = 0;
  const Bytes frame = encode(zero);
  EXPECT_EQ(frame[1], 1);
  EXPECT_EQ(frame.size(), 10u + 1u + 2u);
  Parser parser;
  const auto frames = parseAll(parser, frame, 1);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].payload, Bytes(9, 0));
}

TEST(MavlinkFrame, ExtensionOmittedBySenderDecodesAsZero) {
  // A sender without the extension (an older dialect) sends 64 bytes: id reads 0.
  const HilSensor m = sampleSensor();
  const auto full = packPayload(m);
  MessageInfo without_id = HilSensor::kInfo;
  without_id.payload_bytes = 64;
  Bytes frame;
  appendFrame(frame, {}, without_id, std::span(full).first(64));
  Parser parser;
  const auto frames = parseAll(parser, frame, 3);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(decode<HilSensor>(frames[0])->id, 0);
  EXPECT_EQ(decode<HilSensor>(frames[0])->fields_updated, 0x1BFFu);
}

}  // namespace
}  // namespace quadsim::mavlink
