// Cross-check of quadsim's MAVLink codec against an independent implementation, the npm
// package node-mavlink (tests/autopilot/node/), run by node_crosscheck.sh as the ctest
// autopilot/mavlink_node_crosscheck. Three checks, each byte for byte:
//   1. node-mavlink's CRC_EXTRA and full payload length of every message equal ours;
//   2. frames node-mavlink serialized (random field values, and truncated payloads) are
//      parsed by our parser with no error counted, every field (by its XML name) decoded
//      to the value node-mavlink set, and re-encoded by us identically;
//   3. frames we encoded, sent to node-mavlink as one stream, are parsed by it with no CRC
//      error and re-serialized by it identically.
// A negative control: a frame with one flipped bit must be dropped by both sides.
//
//   mavlink_node_crosscheck NODE_SCRIPT      (NODE_PATH must name the node_modules)
// Exit 0 when all hold, 1 otherwise; the script turns a missing node or package into 77.
#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "autopilot/mavlink/mavlink.h"

namespace mav = quadsim::mavlink;
using Bytes = std::vector<std::uint8_t>;

namespace {

int g_failures = 0;

void check(bool ok, const std::string& what) {
  if (!ok) {
    ++g_failures;
    std::cout << "FAIL: " << what << "\n";
  }
}

std::string toHex(const Bytes& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (std::uint8_t b : bytes) out += {digits[b >> 4], digits[b & 15]};
  return out;
}

Bytes fromHex(const std::string& hex) {
  Bytes out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    out.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  }
  return out;
}

// The lines a shell command prints; exits 1 when it fails.
std::vector<std::string> run(const std::string& command) {
  std::vector<std::string> lines;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) {
    std::cout << "FAIL: cannot run " << command << "\n";
    std::exit(1);
  }
  std::string line;
  for (int c; (c = std::fgetc(pipe)) != EOF;) {
    if (c != '\n') {
      line += static_cast<char>(c);
    } else {
      lines.push_back(line);
      line.clear();
    }
  }
  if (pclose(pipe) != 0) {
    std::cout << "FAIL: " << command << " exited non-zero\n";
    std::exit(1);
  }
  return lines;
}

void checkTables(const std::string& node) {
  const auto lines = run(node + " info");
  check(lines.size() == mav::knownMessages().size(), "info: one line per message");
  for (const std::string& line : lines) {
    std::istringstream in(line);
    std::uint32_t id = 0;
    unsigned crc_extra = 0;
    std::size_t length = 0;
    in >> id >> crc_extra >> length;
    const mav::MessageInfo* info = mav::findMessage(id);
    check(info != nullptr, "info: id " + std::to_string(id) + " known");
    if (info == nullptr) continue;
    check(info->crc_extra == crc_extra, std::string(info->name) + ": CRC_EXTRA " +
                                            std::to_string(info->crc_extra) + " vs node " +
                                            std::to_string(crc_extra));
    check(info->payload_bytes == length, std::string(info->name) + ": length");
  }
  std::cout << "tables: " << lines.size() << " messages, CRC_EXTRA and length equal\n";
}

}  // namespace

namespace {

// A message's fields as crosscheck.js fields() prints them: name=value in wire order.
struct Printer {
  std::string out;
  template <class T> static std::string show(const T& v) {
    if constexpr (std::is_same_v<T, float>) {
      char hex[16];
      std::snprintf(hex, sizeof hex, "0x%08x", std::bit_cast<std::uint32_t>(v));
      return hex;
    } else {
      return std::to_string(v);
    }
  }
  template <class T> void operator()(std::string_view name, const T& v) {
    if (!out.empty()) out += ' ';
    out.append(name).append("=");
    if constexpr (std::is_arithmetic_v<T>) {
      out += show(v);
    } else if constexpr (std::is_same_v<typename T::value_type, char>) {
      out += toHex(Bytes(v.begin(), std::find(v.begin(), v.end(), '\0')));
    } else {
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (i > 0) out += ',';
        out += show(v[i]);
      }
    }
  }
};

// Our decoding of a parsed frame, printed field by field.
std::string fieldsOf(const mav::Frame& frame) {
  Printer printer;
  mav::withMessageType(frame.msgid, [&]<class M>(std::type_identity<M>) {
    const M m = mav::decode<M>(frame).value();
    M::wire(m, printer);
  });
  return printer.out;
}

// Our re-encoding of a parsed frame, through its message struct (decode, then encode).
Bytes reencode(const mav::Frame& frame) {
  Bytes out;
  const bool known = mav::withMessageType(frame.msgid, [&]<class M>(std::type_identity<M>) {
    mav::FrameHeader header;
    header.seq = frame.seq, header.sysid = frame.sysid, header.compid = frame.compid;
    mav::appendFrame(out, header, mav::decode<M>(frame).value());
  });
  check(known, "reencode: id " + std::to_string(frame.msgid) + " known");
  return out;
}

void checkNodeFramesDecodeHere(const std::string& node) {
  const auto lines = run(node + " emit");
  check(lines.size() == 2 * mav::knownMessages().size(), "emit: two frames per message");
  mav::Parser parser;
  std::size_t identical = 0;
  std::size_t same_fields = 0;
  for (const std::string& line : lines) {
    const std::size_t space = line.find(' ');
    const Bytes bytes = fromHex(line.substr(0, space));
    const std::string node_fields = space == std::string::npos ? "" : line.substr(space + 1);
    parser.feed(bytes);
    mav::Frame frame;
    if (!parser.poll(frame)) {
      check(false, "node frame not parsed: " + line);
      continue;
    }
    const std::string our_fields = fieldsOf(frame);
    check(our_fields == node_fields, "fields decoded differently:\n  node " + node_fields +
                                         "\n  ours " + our_fields);
    same_fields += our_fields == node_fields ? 1 : 0;
    const Bytes ours = reencode(frame);
    check(ours == bytes, "node frame re-encoded differently:\n  node " + line + "\n  ours " +
                             toHex(ours));
    identical += ours == bytes ? 1 : 0;
  }
  const mav::ParserCounters& c = parser.counters();
  check(c.frames == lines.size() && c.garbage_bytes + c.bad_crc + c.unknown_msgid +
                                            c.oversize + c.bad_incompat_flags == 0,
        "node frames: no error counted");
  std::cout << "node -> quadsim: " << identical << " of " << lines.size()
            << " frames parsed and re-encoded byte-identically (" << c.zero_filled
            << " zero-filled), " << same_fields << " with every field decoded to node's value\n";
}

// Deterministic field values (xorshift32): integers over their whole range, floats
// finite, text printable. With `all` false only the first field is set (a truncation).
struct Randomizer {
  std::uint32_t state = 0x9E3779B9u;
  bool all = true;
  int field = 0;
  std::uint32_t next() {
    state ^= state << 13, state ^= state >> 17, state ^= state << 5;
    return state;
  }
  template <class T> void value(T& v) {
    if constexpr (std::is_same_v<T, float>) {
      v = static_cast<float>(static_cast<std::int32_t>(next())) / 65536.0f;
    } else if constexpr (std::is_same_v<T, char>) {
      v = static_cast<char>(32 + next() % 95);
    } else if constexpr (sizeof(T) == 8) {
      v = static_cast<T>((std::uint64_t{next()} << 32) | next());
    } else {
      v = static_cast<T>(next());
    }
  }
  template <class T> void operator()(std::string_view, T& v) {
    if (all || field == 0) {
      if constexpr (std::is_arithmetic_v<T>) value(v); else for (auto& e : v) value(e);
    }
    ++field;
  }
};

// Our frames of every message: all fields random, then only the first.
std::vector<Bytes> ourFrames() {
  std::vector<Bytes> frames;
  Randomizer random;
  std::uint8_t seq = 0;
  for (const mav::MessageInfo& info : mav::knownMessages()) {
    mav::withMessageType(info.id, [&]<class M>(std::type_identity<M>) {
      for (bool all : {true, false}) {
        M m;
        random.all = all, random.field = 0;
        M::wire(m, random);
        mav::FrameHeader header;
        header.seq = seq++, header.sysid = 42, header.compid = 200;
        frames.push_back(mav::encode(m, header));
      }
    });
  }
  return frames;
}

// node-mavlink's parse and re-serialization of `frames` sent as one stream.
std::vector<std::string> nodeEcho(const std::string& node, const std::vector<Bytes>& frames) {
  const std::string path = "mavlink_node_crosscheck_frames.txt";
  {
    std::ofstream out(path);
    for (const Bytes& f : frames) out << toHex(f) << "\n";
  }
  return run(node + " echo < " + path);
}

void checkOurFramesDecodeInNode(const std::string& node) {
  const std::vector<Bytes> frames = ourFrames();
  const auto lines = nodeEcho(node, frames);
  check(lines.size() == frames.size() + 1, "echo: one line per frame, then crc_errors");
  check(!lines.empty() && lines.back() == "crc_errors 0", "echo: node counted no CRC error");
  std::size_t identical = 0;
  for (std::size_t i = 0; i < frames.size() && i + 1 < lines.size(); ++i) {
    const bool same = lines[i] == toHex(frames[i]);
    check(same, "our frame re-serialized by node differently:\n  ours " + toHex(frames[i]) +
                    "\n  node " + lines[i]);
    identical += same ? 1 : 0;
  }
  std::cout << "quadsim -> node: " << identical << " of " << frames.size()
            << " frames parsed and re-serialized byte-identically\n";
}

void checkNegativeControl(const std::string& node) {
  // One flipped payload bit in the middle frame: both sides must drop exactly that frame.
  std::vector<Bytes> frames = ourFrames();
  Bytes& bad = frames[frames.size() / 2];
  bad[mav::kHeaderBytesV2] ^= 0x01;
  const auto lines = nodeEcho(node, frames);
  check(lines.size() == frames.size() && lines.back() == "crc_errors 1",
        "negative control: node drops the corrupted frame");
  mav::Parser parser;
  for (const Bytes& f : frames) parser.feed(f);
  for (mav::Frame frame; parser.poll(frame);) {
  }
  check(parser.counters().bad_crc == 1 && parser.counters().frames == frames.size() - 1,
        "negative control: our parser drops the corrupted frame");
  std::cout << "negative control: a flipped bit is a CRC error on both sides\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: mavlink_node_crosscheck NODE_SCRIPT\n";
    return 2;
  }
  const std::string node = std::string("node ") + argv[1];
  checkTables(node);
  checkNodeFramesDecodeHere(node);
  checkOurFramesDecodeInNode(node);
  checkNegativeControl(node);
  std::cout << (g_failures == 0 ? "PASS" : "FAILED") << " (" << g_failures << " failures)\n";
  return g_failures == 0 ? 0 : 1;
}
