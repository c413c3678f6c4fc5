// Fuzz target: the MAVLink 2 codec (autopilot/mavlink/mavlink.h): Parser::feed/poll/finish
// and decode<M> of every known message. Input: the first byte picks the chunk size the
// stream is fed in (1..256 bytes, as TCP reads cut it); the rest is the stream. Contract:
// only frames of known ids come out, each with its full-length payload, decoded by its
// struct and encoded again to a frame that parses to the same message; the parser keeps
// at most one frame's bytes (kMaxFrameBytes) between polls; finish() forgets everything, after which a
// good frame is delivered as sent.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "autopilot/mavlink/mavlink.h"
#include "fuzz/fuzz_support.h"

namespace {

namespace mav = quadsim::mavlink;
constexpr const char* kTarget = "mavlink";
using quadsim::fuzz::require;

// Parses one frame out of `bytes`, which must hold exactly one good frame.
mav::Frame parseOne(const std::vector<uint8_t>& bytes) {
  mav::Parser p;
  p.feed(bytes);
  mav::Frame f;
  require(p.poll(f), kTarget, "an encoded frame does not parse");
  mav::Frame extra;
  require(!p.poll(extra) && p.pending() == 0, kTarget, "an encoded frame parses to more than one");
  return f;
}

void checkFrame(const mav::Frame& f) {
  const mav::MessageInfo* info = mav::findMessage(f.msgid);
  require(info != nullptr, kTarget, "a frame of unknown id " + std::to_string(f.msgid));
  require(f.version == 1 || f.version == 2, kTarget, "frame version " + std::to_string(f.version));
  require(f.payload.size() == info->payload_bytes && f.wire_payload_bytes <= info->payload_bytes, kTarget,
          std::string(info->name) + ": payload of the wrong length");
  const bool known = mav::withMessageType(f.msgid, [&]<class M>(std::type_identity<M>) {
    const std::optional<M> m = mav::decode<M>(f);
    require(m.has_value(), kTarget, std::string(info->name) + " does not decode");
    mav::FrameHeader h;
    h.seq = f.seq;
    h.sysid = f.sysid;
    h.compid = f.compid;
    h.compat_flags = f.compat_flags;
    h.signature = f.signature;
    const mav::Frame again = parseOne(mav::encode(*m, h));
    require(again.msgid == f.msgid && again.payload == f.payload && again.seq == f.seq &&
                again.sysid == f.sysid && again.compid == f.compid && again.signature == f.signature,
            kTarget, std::string(info->name) + ": decode and encode give another frame");
  });
  require(known, kTarget, std::string(info->name) + " has no message struct");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const size_t chunk = 1 + data[0];
  const std::span<const uint8_t> stream(data + 1, size - 1);
  mav::Parser parser;
  mav::Frame f;
  uint64_t frames = 0;
  for (size_t at = 0; at < stream.size(); at += chunk) {
    parser.feed(stream.subspan(at, std::min(chunk, stream.size() - at)));
    while (parser.poll(f)) {
      checkFrame(f);
      ++frames;
    }
    require(parser.pending() <= mav::kMaxFrameBytes, kTarget,
            "the parser holds " + std::to_string(parser.pending()) + " bytes after a poll");
  }
  require(parser.counters().frames == frames, kTarget, "frames counted but not delivered");
  parser.finish();
  require(parser.pending() == 0, kTarget, "bytes left after finish()");

  mav::Heartbeat hb;
  hb.type = 2;
  hb.autopilot = 12;
  hb.base_mode = 0x81;
  parser.feed(mav::encode(hb));
  require(parser.poll(f) && f.msgid == mav::Heartbeat::kInfo.id, kTarget, "a good frame after finish() is lost");
  const std::optional<mav::Heartbeat> back = mav::decode<mav::Heartbeat>(f);
  require(back && back->type == 2 && back->autopilot == 12 && back->base_mode == 0x81, kTarget,
          "a good frame after finish() decodes to another message");
  return 0;
}
