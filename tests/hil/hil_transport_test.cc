// The serial framer (hil/transport.h StreamFramer) and a pty carrying a damaged stream.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <ctime>
#include <vector>

#include "engine/core/errors.h"
#include "hil/quadsim_hil.h"
#include "hil/transport.h"

namespace quadsim {
namespace {

std::vector<uint8_t> command(uint32_t seq, float sigma = 0.5f) {
  qshl_command c{};
  c.seq = seq;
  c.n_motors = 4;
  for (int i = 0; i < 4; ++i) c.sigma[i] = sigma;
  std::vector<uint8_t> out(qshl_command_bytes(4));
  qshl_pack_command(&c, out.data(), out.size());
  return out;
}

void append(std::vector<uint8_t>* stream, const std::vector<uint8_t>& m) {
  stream->insert(stream->end(), m.begin(), m.end());
}

/// Seqs of the messages that parse as commands; *others counts those that do not.
std::vector<uint32_t> goodSeqs(const std::vector<std::vector<uint8_t>>& messages, int* others = nullptr) {
  std::vector<uint32_t> seqs;
  for (const auto& m : messages) {
    qshl_command c;
    if (qshl_parse_command(m.data(), m.size(), &c) == QSHL_OK) {
      seqs.push_back(c.seq);
    } else if (others) {
      ++*others;
    }
  }
  return seqs;
}

std::vector<std::vector<uint8_t>> cut(const std::vector<uint8_t>& stream, size_t chunk, StreamFramer* f) {
  std::vector<std::vector<uint8_t>> out;
  std::vector<uint8_t> msg;
  for (size_t i = 0; i < stream.size(); i += chunk) {
    f->append(stream.data() + i, std::min(chunk, stream.size() - i));
    while (f->extract(&msg)) out.push_back(msg);
  }
  return out;
}

TEST(HilFramer, ADamagedLengthFieldNeverSwallowsTheGoodFramesAfterIt) {
  const std::vector<uint32_t> expected = {2, 3, 4, 5, 6};
  // Every flip of every bit of the two length bytes, fed at once and byte by byte.
  for (int byte = 6; byte <= 7; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      for (const size_t chunk : {size_t{1}, size_t{7}, size_t{4096}}) {
        std::vector<uint8_t> stream;
        std::vector<uint8_t> bad = command(1);
        bad[static_cast<size_t>(byte)] ^= static_cast<uint8_t>(1u << bit);
        append(&stream, bad);
        for (const uint32_t s : expected) append(&stream, command(s));
        StreamFramer f(StreamFraming::kFramed);
        int others = 0;
        EXPECT_EQ(goodSeqs(cut(stream, chunk, &f), &others), expected)
            << "length byte " << byte << " bit " << bit << " chunk " << chunk;
        EXPECT_LE(others, 1);  // the damaged frame, at most once
      }
    }
  }
}

TEST(HilFramer, ResynchronisesAtOnceWhenTheDamagedLengthIsLongerThanWhatFollows) {
  // GIVEN a frame announcing 1000 bytes followed by one good frame (lockstep: nothing more
  // comes until that one is answered), THEN the good frame comes out without waiting.
  std::vector<uint8_t> stream = command(1);
  stream[6] = 0xE8;
  stream[7] = 0x03;
  append(&stream, command(2));
  StreamFramer f(StreamFraming::kFramed);
  EXPECT_EQ(goodSeqs(cut(stream, stream.size(), &f)), std::vector<uint32_t>{2});
  EXPECT_EQ(f.garbageBytes(), qshl_command_bytes(4));  // the damaged frame's bytes
}

TEST(HilFramer, ADamagedPayloadIsAMessageWithABadCrcAndNoGarbage) {
  std::vector<uint8_t> stream;
  std::vector<uint8_t> bad = command(1);
  bad[30] ^= 0x40;
  append(&stream, bad);
  append(&stream, command(2));
  StreamFramer f(StreamFraming::kFramed);
  const auto messages = cut(stream, 1, &f);
  ASSERT_EQ(messages.size(), 2u);
  qshl_command c;
  EXPECT_EQ(qshl_parse_command(messages[0].data(), messages[0].size(), &c), QSHL_ERR_CRC);
  EXPECT_EQ(goodSeqs(messages), std::vector<uint32_t>{2});
  EXPECT_EQ(f.garbageBytes(), 0u);
}

TEST(HilFramer, AFrameOfAnotherVersionWithAGoodCrcIsAMessageForTheParser) {
  std::vector<uint8_t> other = command(1);
  other[4] = 2;
  uint8_t* end = other.data() + other.size() - QSHL_CRC_BYTES;
  qshl_put_crc(other.data(), &end);
  std::vector<uint8_t> stream = {'x', 'y'};
  append(&stream, other);
  append(&stream, command(2));
  StreamFramer f(StreamFraming::kFramed);
  const auto messages = cut(stream, 3, &f);
  ASSERT_EQ(messages.size(), 2u);
  qshl_command c;
  EXPECT_EQ(qshl_parse_command(messages[0].data(), messages[0].size(), &c), QSHL_ERR_VERSION);
  EXPECT_EQ(goodSeqs(messages), std::vector<uint32_t>{2});
  EXPECT_EQ(f.garbageBytes(), 2u);
}

TEST(HilFramer, ADamagedFrameInsideALongCandidateCountsTheSameHoweverTheStreamIsCut) {
  // GIVEN a frame whose length field says 200 bytes, then a frame with a damaged payload,
  // then three good ones (220 bytes in all). Read at once, the long candidate fails its CRC
  // and the damaged frame is a bad_crc message; found by fuzz/serial_framer: read in pieces,
  // the resynchronisation jumped to the first good frame and the damaged one became garbage.
  std::vector<uint8_t> stream = command(1);
  stream[6] = 200;
  stream[7] = 0;
  std::vector<uint8_t> damaged = command(2);
  damaged[30] ^= 0x40;
  append(&stream, damaged);
  for (uint32_t s = 3; s <= 5; ++s) append(&stream, command(s));
  for (const size_t chunk : {size_t{1}, size_t{16}, size_t{44}, stream.size()}) {
    StreamFramer f(StreamFraming::kFramed);
    const auto messages = cut(stream, chunk, &f);
    ASSERT_EQ(messages.size(), 4u) << "chunk " << chunk;
    qshl_command c;
    EXPECT_EQ(qshl_parse_command(messages[0].data(), messages[0].size(), &c), QSHL_ERR_CRC) << "chunk " << chunk;
    EXPECT_EQ(goodSeqs(messages), (std::vector<uint32_t>{3, 4, 5})) << "chunk " << chunk;
    EXPECT_EQ(f.garbageBytes(), qshl_command_bytes(4)) << "chunk " << chunk;  // the long candidate's own
  }
}

TEST(HilFramer, AnAsciiLineLongerThanTheLongestSentenceIsGarbageHoweverTheStreamIsCut) {
  // GIVEN a 300-byte line (the longest sentence is QSHL_ASCII_MAX_LINE + "\r\n") and then a
  // good command. Found by fuzz/serial_framer: cut in 8-byte reads the long line came out
  // as a message when its '\n' arrived with the read that took it past the limit.
  std::string long_line = "$CMD,1";
  while (long_line.size() < 297) long_line += ",0.5";
  long_line.resize(297);
  long_line += "*00\n";
  const float sigma[4] = {0.5f, 0.5f, 0.5f, 0.5f};
  char good[QSHL_ASCII_MAX_LINE];
  const size_t good_bytes = qshl_ascii_format_command(good, sizeof(good), 2, sigma, 4);
  std::vector<uint8_t> stream(long_line.begin(), long_line.end());
  stream.insert(stream.end(), good, good + good_bytes);
  for (const size_t chunk : {size_t{1}, size_t{8}, size_t{64}, stream.size()}) {
    StreamFramer f(StreamFraming::kAscii);
    const auto messages = cut(stream, chunk, &f);
    ASSERT_EQ(messages.size(), 1u) << "chunk " << chunk;
    EXPECT_EQ(messages[0], std::vector<uint8_t>(good, good + good_bytes)) << "chunk " << chunk;
    EXPECT_EQ(f.garbageBytes(), long_line.size()) << "chunk " << chunk;
  }
}

TEST(HilFramer, APtyCarryingADamagedLengthDeliversTheGoodFrames) {
  std::string slave;
  const int master = openPtyMaster(&slave);
  SerialPort port(slave, 921600, StreamFraming::kFramed);
  std::vector<uint8_t> stream = command(1);
  stream[6] ^= 0x20;  // 44 -> 12: not a length at all
  append(&stream, command(2));
  stream.push_back('!');
  append(&stream, command(3));
  std::vector<uint8_t> damaged_long = command(4);
  damaged_long[6] ^= 0x80;  // 44 -> 172
  append(&stream, damaged_long);
  for (uint32_t s = 5; s <= 7; ++s) append(&stream, command(s));
  ASSERT_EQ(write(master, stream.data(), stream.size()), static_cast<ssize_t>(stream.size()));
  std::vector<std::vector<uint8_t>> got;
  std::vector<uint8_t> msg;
  while (port.receive(&msg, 0.5) == Received::kMessage) got.push_back(msg);
  EXPECT_EQ(goodSeqs(got), (std::vector<uint32_t>{2, 3, 5, 6, 7}));
  EXPECT_EQ(port.garbageBytes(), 2 * qshl_command_bytes(4) + 1);
  close(master);
}

size_t openDescriptors() {
  size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator("/proc/self/fd")) ++n;
  return n;
}

TEST(HilSerial, AFailedConfigurationClosesTheDescriptor) {
  std::string slave;
  const int master = openPtyMaster(&slave);
  const size_t before = openDescriptors();
  EXPECT_THROW(SerialPort(slave, 1234, StreamFraming::kFramed), RuntimeFailure);  // no such baud
  EXPECT_THROW(SerialPort("/dev/null", 921600, StreamFraming::kFramed), RuntimeFailure);  // no tty
  EXPECT_EQ(openDescriptors(), before);
  close(master);
}

double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// CPU seconds spent by one receive() that waits 0.5 s on a line nobody is at. The wait
/// is checked to last at least its 0.5 s (it is waited out, not cut short); how much longer
/// a loaded machine makes it is not this test's business, so there is no upper bound.
double cpuOfAHalfSecondWait(Transport* port) {
  std::vector<uint8_t> msg;
  const double cpu0 = threadCpuSeconds();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(port->receive(&msg, 0.5), Received::kNothing);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(wall, 0.49);
  return threadCpuSeconds() - cpu0;
}

TEST(HilSerial, AClosedPeerIsWaitedOutNotSpunOn) {
  // The simulator's side (the slave) after the controller (the master) is gone.
  {
    std::string slave;
    const int master = openPtyMaster(&slave);
    SerialPort port(slave, 921600, StreamFraming::kFramed);
    close(master);
    EXPECT_LT(cpuOfAHalfSecondWait(&port), 0.1);
  }
  // The controller's side (the master) after the simulator closed the slave.
  {
    std::string slave;
    const int master = openPtyMaster(&slave);
    const int fd = open(slave.c_str(), O_RDWR | O_NOCTTY);
    ASSERT_GE(fd, 0);
    SerialPort port(master, "pty master", 921600, StreamFraming::kFramed);
    close(fd);
    EXPECT_LT(cpuOfAHalfSecondWait(&port), 0.1);
  }
}

}  // namespace
}  // namespace quadsim
