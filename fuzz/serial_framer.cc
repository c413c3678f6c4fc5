// Fuzz target: the serial framer (hil/transport.h, StreamFramer), framed and ASCII. Input:
// byte 0 picks the framing (even: framed, odd: ASCII) and byte 1 the chunk size the stream
// arrives in (1..64 bytes, as reads of a serial line cut it); the rest is the stream. Then a
// good message is appended. Contract: each message is one candidate of the framing (framed:
// starts with the magic, at most QSHL_MAX_MESSAGE_BYTES, the length its header announces;
// ASCII: "$" .. "\n", at most QSHL_ASCII_MAX_LINE + 2 bytes); no byte is counted twice
// (messages + garbage <= bytes in); and the good message after any garbage comes out intact
// ("a damaged length field never swallows the good frames after it"); and the stream cut in
// reads of that size gives the same messages and garbage count as the stream in one piece
// (unless two good frames overlap: then the first complete one wins, by design).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz/fuzz_support.h"
#include "hil/quadsim_hil.h"
#include "hil/transport.h"

namespace {

constexpr const char* kTarget = "serial_framer";

std::vector<uint8_t> goodMessage(bool ascii) {
  if (ascii) {
    const float sigma[4] = {0.25f, 0.5f, 0.75f, 1.0f};
    char line[QSHL_ASCII_MAX_LINE];
    const size_t n = qshl_ascii_format_command(line, sizeof(line), 4242, sigma, 4);
    return std::vector<uint8_t>(line, line + n);
  }
  qshl_command c{};
  c.seq = 4242;
  c.time_ns = 123456789;
  c.n_motors = 4;
  for (int i = 0; i < 4; ++i) c.sigma[i] = 0.25f * static_cast<float>(i + 1);
  std::vector<uint8_t> out(QSHL_MAX_MESSAGE_BYTES);
  out.resize(qshl_pack_command(&c, out.data(), out.size()));
  return out;
}

void checkMessage(const std::vector<uint8_t>& m, bool ascii) {
  using quadsim::fuzz::require;
  if (ascii) {
    require(m.size() >= 2 && m.size() <= QSHL_ASCII_MAX_LINE + 2 && m.front() == '$' && m.back() == '\n', kTarget,
            "an ASCII message that is not one line of at most the longest sentence");
    return;
  }
  require(m.size() >= 8 && std::memcmp(m.data(), "QSHL", 4) == 0 && m.size() <= QSHL_MAX_MESSAGE_BYTES, kTarget,
          "a framed message that does not start with the magic or is too long");
  require((static_cast<size_t>(m[6]) | (static_cast<size_t>(m[7]) << 8)) == m.size(), kTarget,
          "a framed message of another length than its header announces");
}

// Whether a frame with a good CRC starts inside another one in the stream.
bool goodFramesOverlap(const uint8_t* stream, size_t n) {
  size_t end_of_good = 0;  // the end of the good frames seen so far
  for (size_t k = 0; k + 8 <= n; ++k) {
    if (std::memcmp(stream + k, "QSHL", 4) != 0) continue;
    const size_t length = static_cast<size_t>(stream[k + 6]) | (static_cast<size_t>(stream[k + 7]) << 8);
    if (length < QSHL_HEADER_BYTES + QSHL_CRC_BYTES || length > QSHL_MAX_MESSAGE_BYTES || k + length > n) continue;
    const uint8_t* crc_at = stream + k + length - QSHL_CRC_BYTES;
    if (qshl_get_u32(&crc_at) != qshl_crc32(stream + k, length - QSHL_CRC_BYTES)) continue;
    if (k < end_of_good) return true;
    end_of_good = std::max(end_of_good, k + length);
  }
  return false;
}

// What the framer makes of the stream, then of the good message after it, cut in `chunk`s.
struct Outcome {
  std::vector<std::vector<uint8_t>> messages;
  uint64_t garbage = 0;
  bool found_good = false;
};

Outcome frame(const uint8_t* stream, size_t n, size_t chunk, bool ascii, const std::vector<uint8_t>& good) {
  using namespace quadsim;
  StreamFramer framer(ascii ? StreamFraming::kAscii : StreamFraming::kFramed);
  Outcome out;
  std::vector<uint8_t> msg;
  for (size_t at = 0; at < n; at += chunk) {
    framer.append(stream + at, std::min(chunk, n - at));
    while (framer.extract(&msg)) {
      checkMessage(msg, ascii);
      out.messages.push_back(msg);
    }
  }
  framer.append(good.data(), good.size());
  while (framer.extract(&msg)) {
    checkMessage(msg, ascii);
    out.messages.push_back(msg);
    out.found_good = out.found_good || msg == good;
  }
  out.garbage = framer.garbageBytes();
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using quadsim::fuzz::require;
  if (size < 2) return 0;
  const bool ascii = data[0] % 2 == 1;
  const size_t chunk = 1 + data[1] % 64;
  const uint8_t* stream = data + 2;
  const size_t n = size - 2;
  const std::vector<uint8_t> good = goodMessage(ascii);

  const Outcome cut = frame(stream, n, chunk, ascii, good);
  uint64_t message_bytes = 0;
  for (const auto& m : cut.messages) message_bytes += m.size();
  require(message_bytes + cut.garbage <= n + good.size(), kTarget, "bytes counted twice");
  require(cut.found_good, kTarget, "the good message after the stream did not come out");
  // The same stream in one piece: how reads cut it must not change what comes out, except
  // where two good frames overlap: the framer takes a complete good frame at once rather
  // than wait for the end of a longer candidate around it (hil/transport.cc).
  std::vector<uint8_t> all(stream, stream + n);
  all.insert(all.end(), good.begin(), good.end());
  if (!ascii && goodFramesOverlap(all.data(), all.size())) return 0;
  const Outcome whole = frame(stream, n, n + 1, ascii, good);
  require(whole.messages == cut.messages && whole.garbage == cut.garbage, kTarget,
          "the stream cut in " + std::to_string(chunk) + "-byte reads gives other messages than in one piece");
  return 0;
}
