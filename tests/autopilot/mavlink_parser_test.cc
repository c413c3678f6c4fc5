// The streaming MAVLink parser (autopilot/mavlink/mavlink.h): garbage between frames,
// chunks of any size, bad and truncated frames, signatures, MAVLink 1, and its counters.
#include "autopilot/mavlink/mavlink.h"

#include <gtest/gtest.h>

#include <cstdio>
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

// A stream of three frames: HEARTBEAT, HIL_SENSOR, COMMAND_LONG, with sequence 0, 1, 2.
Bytes threeFrames() {
  Bytes out;
  FrameHeader h;
  Heartbeat hb;
  hb.type = 2, hb.autopilot = 12;
  appendFrame(out, h, hb);
  h.seq = 1;
  HilSensor hs;
  hs.time_usec = 4000, hs.zacc = -9.81f, hs.fields_updated = 0x1BFF;
  appendFrame(out, h, hs);
  h.seq = 2;
  CommandLong cl;
  cl.command = 400, cl.param1 = 1;
  appendFrame(out, h, cl);
  return out;
}

std::vector<std::uint32_t> ids(const std::vector<Frame>& frames) {
  std::vector<std::uint32_t> out;
  for (const Frame& f : frames) out.push_back(f.msgid);
  return out;
}

const std::vector<std::uint32_t> kThreeIds{0, 107, 76};

TEST(MavlinkParser, ChunksOfAnySizeGiveTheSameFrames) {
  const Bytes stream = threeFrames();
  for (std::size_t chunk : {std::size_t{1}, std::size_t{2}, std::size_t{7}, std::size_t{11},
                            std::size_t{64}, stream.size()}) {
    Parser parser;
    const auto frames = parseAll(parser, stream, chunk);
    EXPECT_EQ(ids(frames), kThreeIds) << "chunk " << chunk;
    EXPECT_EQ(frames[2].seq, 2);
    EXPECT_EQ(parser.counters().frames, 3u);
    EXPECT_EQ(parser.pending(), 0u);
  }
}

TEST(MavlinkParser, RandomChunkBoundariesGiveTheSameFrames) {
  // GIVEN 50 copies of the three frames, cut at pseudo-random places (1..40 bytes)
  Bytes stream;
  for (int i = 0; i < 50; ++i) {
    const Bytes three = threeFrames();
    stream.insert(stream.end(), three.begin(), three.end());
  }
  std::uint32_t state = 12345;
  Parser parser;
  std::vector<Frame> frames;
  Frame frame;
  for (std::size_t i = 0; i < stream.size();) {
    state = state * 1103515245u + 12345u;  // an LCG: the same cuts on every run
    const std::size_t n = std::min<std::size_t>(1 + (state >> 16) % 40, stream.size() - i);
    parser.feed(std::span(stream).subspan(i, n));
    i += n;
    while (parser.poll(frame)) frames.push_back(frame);
  }
  ASSERT_EQ(frames.size(), 150u);
  for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i].msgid, kThreeIds[i % 3]);
  EXPECT_EQ(parser.counters().garbage_bytes + parser.counters().bad_crc, 0u);
}

TEST(MavlinkParser, GarbageBetweenFramesIsSkippedAndCounted) {
  // GIVEN 5 garbage bytes before, 3 between and 4 after the frames (no start byte in them)
  const Bytes frames = threeFrames();
  const std::size_t hb_bytes = 10u + frames[1] + 2u;
  const Bytes hb(frames.begin(), frames.begin() + hb_bytes);
  Bytes stream{0x00, 0x55, 0xAA, 0x13, 0x37};
  stream.insert(stream.end(), hb.begin(), hb.end());
  stream.insert(stream.end(), {0x01, 0x02, 0x03});
  stream.insert(stream.end(), frames.begin() + hb_bytes, frames.end());
  stream.insert(stream.end(), {0x10, 0x20, 0x30, 0x40});
  Parser parser;
  EXPECT_EQ(ids(parseAll(parser, stream, 1)), kThreeIds);
  EXPECT_EQ(parser.counters().garbage_bytes, 12u);
  EXPECT_EQ(parser.counters().frames, 3u);
}

TEST(MavlinkParser, ResynchronisesAfterRandomBytes) {
  // GIVEN 20000 pseudo-random bytes (start bytes among them, so false headers of every
  // kind), then 300 bytes without a start byte (longer than any frame a false header can
  // claim), then the three frames: THEN those three are delivered, in order.
  Bytes stream;
  std::uint32_t state = 777;
  for (int i = 0; i < 20000; ++i) {
    state = state * 1103515245u + 12345u;
    stream.push_back(static_cast<std::uint8_t>(state >> 16));
  }
  stream.insert(stream.end(), 300, 0x55);
  const Bytes three = threeFrames();
  stream.insert(stream.end(), three.begin(), three.end());
  Parser parser;
  const auto frames = parseAll(parser, stream, 17);
  ASSERT_GE(frames.size(), 3u);
  EXPECT_EQ(ids({frames.end() - 3, frames.end()}), kThreeIds);
  EXPECT_EQ(frames.back().seq, 2);
  EXPECT_EQ(parser.pending(), 0u);
  // Nearly every byte is skipped one by one: a false header of an unknown id is skipped
  // whole only when a start byte happens to follow it.
  const ParserCounters& c = parser.counters();
  EXPECT_GT(c.garbage_bytes, 19000u);
  EXPECT_GT(c.bad_incompat_flags, 0u);
  std::printf("garbage %llu, unknown %llu, bad incompat %llu, bad crc %llu, oversize %llu\n",
              static_cast<unsigned long long>(c.garbage_bytes),
              static_cast<unsigned long long>(c.unknown_msgid),
              static_cast<unsigned long long>(c.bad_incompat_flags),
              static_cast<unsigned long long>(c.bad_crc),
              static_cast<unsigned long long>(c.oversize));
}

TEST(MavlinkParser, FalseStartByteIsResynchronised) {
  // GIVEN a stray 0xFD whose would-be header names a known id (HEARTBEAT, len 2) right
  // before a real frame: the checksum fails and the real frame is still found.
  Bytes stream{0xFD, 0x02, 0x00, 0x00, 0x00, 0x01, 0x01, 0x00, 0x00, 0x00};
  const Bytes frames = threeFrames();
  stream.insert(stream.end(), frames.begin(), frames.end());
  Parser parser;
  EXPECT_EQ(ids(parseAll(parser, stream, 5)), kThreeIds);
  EXPECT_EQ(parser.counters().bad_crc, 1u);
}

TEST(MavlinkParser, BadCrcIsDroppedAndCounted) {
  Bytes stream = threeFrames();
  stream[10u + stream[1] + 2u + 10u + 3u] ^= 0x40;  // a payload byte of the HIL_SENSOR
  Parser parser;
  const auto frames = parseAll(parser, stream, 1);
  EXPECT_EQ(ids(frames), (std::vector<std::uint32_t>{0, 76}));
  EXPECT_EQ(parser.counters().bad_crc, 1u);
  EXPECT_EQ(parser.counters().frames, 2u);
}

TEST(MavlinkParser, WrongCrcExtraIsABadCrc) {
  // A frame whose checksum used another message's CRC_EXTRA (a dialect mismatch).
  MessageInfo wrong = HilSensor::kInfo;
  wrong.crc_extra = 109;
  Bytes stream;
  appendFrame(stream, {}, wrong, packPayload(HilSensor{}));
  Parser parser;
  EXPECT_TRUE(parseAll(parser, stream, 100).empty());
  EXPECT_EQ(parser.counters().bad_crc, 1u);
}

TEST(MavlinkParser, UnknownMessageIdIsSkippedWhole) {
  // GIVEN a frame of id 0x010203 (unknown) whose payload holds a start byte
  MessageInfo unknown{0x010203, "UNKNOWN", 0, 4, 4};
  Bytes stream;
  appendFrame(stream, {}, unknown, Bytes{0xFD, 0xFE, 0xFD, 0x01});
  EXPECT_EQ(stream[7], 0x03);
  EXPECT_EQ(stream[9], 0x01);
  const Bytes frames = threeFrames();
  stream.insert(stream.end(), frames.begin(), frames.end());
  Parser parser;
  EXPECT_EQ(ids(parseAll(parser, stream, 1)), kThreeIds);
  EXPECT_EQ(parser.counters().unknown_msgid, 1u);
  EXPECT_EQ(parser.counters().garbage_bytes, 0u);
  EXPECT_EQ(parser.counters().bad_crc, 0u);
}

TEST(MavlinkParser, UnknownIdFollowedByGarbageIsTakenForGarbage) {
  // GIVEN the same unknown frame, followed by a byte that starts no frame
  MessageInfo unknown{0x010203, "UNKNOWN", 0, 4, 4};
  Bytes stream;
  appendFrame(stream, {}, unknown, Bytes{0x11, 0x22, 0x33, 0x44});
  const std::size_t unknown_bytes = stream.size();
  stream.push_back(0x00);
  const Bytes frames = threeFrames();
  stream.insert(stream.end(), frames.begin(), frames.end());
  Parser parser;
  EXPECT_EQ(ids(parseAll(parser, stream, 1)), kThreeIds);
  EXPECT_EQ(parser.counters().unknown_msgid, 0u);
  EXPECT_EQ(parser.counters().garbage_bytes, unknown_bytes + 1);
}

TEST(MavlinkParser, UnknownIdEndingTheStreamIsSkippedWhole) {
  Bytes stream = threeFrames();
  appendFrame(stream, {}, MessageInfo{0x010203, "UNKNOWN", 0, 4, 4}, Bytes{1, 2, 3, 4});
  Parser parser;
  EXPECT_EQ(ids(parseAll(parser, stream, 1)), kThreeIds);
  EXPECT_GT(parser.pending(), 0u);  // not known yet: a start byte may follow
  parser.finish();
  EXPECT_EQ(parser.counters().unknown_msgid, 1u);
  EXPECT_EQ(parser.counters().truncated_at_end + parser.counters().garbage_bytes, 0u);
  EXPECT_EQ(parser.pending(), 0u);
}

TEST(MavlinkParser, OversizeLengthIsDroppedAndCounted) {
  // A HEARTBEAT header claiming 10 payload bytes (its full length is 9).
  Bytes payload(10, 0x11);
  MessageInfo longer = Heartbeat::kInfo;
  longer.payload_bytes = 10;
  Bytes stream;
  appendFrame(stream, {}, longer, payload);
  const Bytes frames = threeFrames();
  stream.insert(stream.end(), frames.begin(), frames.end());
  Parser parser;
  EXPECT_EQ(ids(parseAll(parser, stream, 1)), kThreeIds);
  EXPECT_EQ(parser.counters().oversize, 1u);
  EXPECT_EQ(parser.counters().garbage_bytes, 10u + 10 + 2 - 1);
}

TEST(MavlinkParser, UnknownIncompatFlagIsDropped) {
  Bytes stream = threeFrames();
  stream[2] = 0x02;  // the heartbeat's incompat_flags: a flag this codec cannot handle
  Parser parser;
  EXPECT_EQ(ids(parseAll(parser, stream, 1)), (std::vector<std::uint32_t>{107, 76}));
  EXPECT_EQ(parser.counters().bad_incompat_flags, 1u);
}

TEST(MavlinkParser, TruncatedFrameAtStreamEnd) {
  const Bytes frames = threeFrames();
  const Bytes stream(frames.begin(), frames.end() - 5);  // COMMAND_LONG cut short
  Parser parser;
  EXPECT_EQ(ids(parseAll(parser, stream, 3)), (std::vector<std::uint32_t>{0, 107}));
  EXPECT_GT(parser.pending(), 0u);
  parser.finish();
  EXPECT_EQ(parser.pending(), 0u);
  EXPECT_EQ(parser.counters().truncated_at_end, 1u);
  EXPECT_EQ(parser.counters().frames, 2u);
}

TEST(MavlinkParser, SignatureIsSkippedAndCounted) {
  // GIVEN a signed HIL_SENSOR between two unsigned frames
  FrameHeader h;
  h.signature = std::array<std::uint8_t, kSignatureBytes>{1, 2, 3, 4, 5, 6, 7,
                                                          0xFD, 0xFE, 10, 11, 12, 13};
  HilSensor hs;
  hs.time_usec = 123, hs.id = 2;
  Bytes stream = encode(Heartbeat{});
  appendFrame(stream, h, hs);
  appendFrame(stream, {}, CommandAck{});
  EXPECT_EQ(stream[10 + 9 + 2 + 2], kIncompatSigned);
  Parser parser;
  const auto frames = parseAll(parser, stream, 1);
  EXPECT_EQ(ids(frames), (std::vector<std::uint32_t>{0, 107, 77}));
  EXPECT_EQ(parser.counters().signed_frames, 1u);
  EXPECT_EQ(parser.counters().garbage_bytes, 0u);
  ASSERT_TRUE(frames[1].signature.has_value());
  EXPECT_EQ((*frames[1].signature)[7], 0xFD);
  EXPECT_FALSE(frames[2].signature.has_value());
  EXPECT_EQ(decode<HilSensor>(frames[1])->id, 2);
}

// A MAVLink 1 frame written out by hand: 0xFE len seq sysid compid msgid payload crc.
Bytes v1Frame(const MessageInfo& info, const Bytes& payload) {
  Bytes out{kMagicV1, static_cast<std::uint8_t>(payload.size()), 9, 1, 1,
            static_cast<std::uint8_t>(info.id)};
  out.insert(out.end(), payload.begin(), payload.end());
  std::uint16_t crc = crc16(std::span(out).subspan(1));
  crc = crc16(Bytes{info.crc_extra}, crc);
  out.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  out.push_back(static_cast<std::uint8_t>(crc >> 8));
  return out;
}

TEST(MavlinkParser, MavlinkOneFramesAreDecoded) {
  // GIVEN a v1 HIL_SENSOR (its 64 base bytes, no extension) between v2 frames
  HilSensor hs;
  hs.time_usec = 77, hs.xgyro = 0.5f, hs.id = 0;
  const auto full = packPayload(hs);
  Bytes stream = encode(Heartbeat{});
  const Bytes v1 = v1Frame(HilSensor::kInfo, Bytes(full.begin(), full.begin() + 64));
  stream.insert(stream.end(), v1.begin(), v1.end());
  appendFrame(stream, {}, CommandAck{});
  Parser parser;
  const auto frames = parseAll(parser, stream, 1);
  ASSERT_EQ(ids(frames), (std::vector<std::uint32_t>{0, 107, 77}));
  EXPECT_EQ(frames[1].version, 1);
  EXPECT_EQ(frames[1].seq, 9);
  EXPECT_EQ(decode<HilSensor>(frames[1])->xgyro, 0.5f);
  EXPECT_EQ(parser.counters().frames_v1, 1u);
}

TEST(MavlinkParser, CountersOfAMixedStream) {
  // GIVEN one of each: good, garbage byte, bad CRC, unknown id, truncated at the end
  Bytes stream = threeFrames();                     // 3 good
  stream.push_back(0x42);                           // 1 garbage byte
  Bytes bad = encode(SystemTime{1, 2});
  bad.back() ^= 0xFF;                               // bad CRC
  stream.insert(stream.end(), bad.begin(), bad.end());
  appendFrame(stream, {}, MessageInfo{300, "X", 0, 1, 1}, Bytes{7});  // unknown id
  const Bytes tail = encode(HilGps{});
  stream.insert(stream.end(), tail.begin(), tail.end() - 1);  // truncated
  Parser parser;
  parseAll(parser, stream, 13);
  parser.finish();
  const ParserCounters& c = parser.counters();
  EXPECT_EQ(c.frames, 3u);
  EXPECT_EQ(c.bad_crc, 1u);
  EXPECT_EQ(c.unknown_msgid, 1u);
  EXPECT_EQ(c.truncated_at_end, 1u);
  // The bad frame's bytes after its start byte are scanned as garbage (no start byte in
  // them): 1 + its length less one.
  EXPECT_EQ(c.garbage_bytes, 1u + bad.size() - 1);
  EXPECT_EQ(c.oversize + c.bad_incompat_flags + c.signed_frames + c.frames_v1, 0u);
}

}  // namespace
}  // namespace quadsim::mavlink
