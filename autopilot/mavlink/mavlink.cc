#include "autopilot/mavlink/mavlink.h"

#include <algorithm>

namespace quadsim::mavlink {
namespace {

constexpr std::array<MessageInfo, 15> kMessages{
    Heartbeat::kInfo,          SystemTime::kInfo,          SetMode::kInfo,
    ParamValue::kInfo,         ParamSet::kInfo,
    GlobalPositionInt::kInfo,  CommandInt::kInfo,          CommandLong::kInfo,
    CommandAck::kInfo,         HilActuatorControls::kInfo, HilSensor::kInfo,
    HilGps::kInfo,             HilStateQuaternion::kInfo,  ExtendedSysState::kInfo,
    StatusText::kInfo};

constexpr bool sortedById() {
  for (std::size_t i = 1; i < kMessages.size(); ++i) {
    if (kMessages[i - 1].id >= kMessages[i].id) return false;
  }
  return true;
}
static_assert(sortedById());

// The checksum of a frame: over `covered` (len .. payload as on the wire) then CRC_EXTRA.
std::uint16_t frameCrc(std::span<const std::uint8_t> covered, std::uint8_t crc_extra) {
  const std::uint8_t extra[1] = {crc_extra};
  return crc16(extra, crc16(covered));
}

bool isStart(std::uint8_t b) { return b == kMagicV2 || b == kMagicV1; }

}  // namespace

std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc) {
  // The byte-wise form of the reflected CCITT polynomial given by the MAVLink spec.
  for (const std::uint8_t b : bytes) {
    std::uint8_t t = static_cast<std::uint8_t>(b ^ (crc & 0xFF));
    t = static_cast<std::uint8_t>(t ^ (t << 4));
    crc = static_cast<std::uint16_t>((crc >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4));
  }
  return crc;
}

const MessageInfo* findMessage(std::uint32_t msgid) {
  const auto it = std::lower_bound(kMessages.begin(), kMessages.end(), msgid,
                                   [](const MessageInfo& m, std::uint32_t id) { return m.id < id; });
  return it != kMessages.end() && it->id == msgid ? &*it : nullptr;
}

std::span<const MessageInfo> knownMessages() { return kMessages; }

StatusText makeStatusText(std::uint8_t severity, std::string_view text) {
  StatusText m;
  m.severity = severity;
  std::copy_n(text.begin(), std::min(text.size(), m.text.size()), m.text.begin());
  return m;
}

std::string statusText(const StatusText& m) {
  const auto end = std::find(m.text.begin(), m.text.end(), '\0');
  return std::string(m.text.begin(), end);
}

std::array<char, 16> paramId(std::string_view name) {
  std::array<char, 16> id{};
  std::copy_n(name.begin(), std::min(name.size(), id.size()), id.begin());
  return id;
}

std::string paramName(const std::array<char, 16>& id) {
  const auto end = std::find(id.begin(), id.end(), '\0');
  return std::string(id.begin(), end);
}

namespace detail {
void put(std::uint8_t*& p, std::uint64_t v, std::size_t bytes) {
  for (std::size_t i = 0; i < bytes; ++i) *p++ = static_cast<std::uint8_t>(v >> (8 * i));
}

std::uint64_t get(const std::uint8_t*& p, std::size_t bytes) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < bytes; ++i) v |= std::uint64_t{*p++} << (8 * i);
  return v;
}
}  // namespace detail

void appendFrame(std::vector<std::uint8_t>& out, const FrameHeader& header,
                 const MessageInfo& info, std::span<const std::uint8_t> payload) {
  // Payload truncation (MAVLink 2 only): drop trailing zeros, keep at least one byte.
  std::size_t len = std::min(payload.size(), kMaxPayloadBytes);
  while (len > 1 && payload[len - 1] == 0) --len;
  const std::size_t first = out.size();
  out.push_back(kMagicV2);
  out.push_back(static_cast<std::uint8_t>(len));
  out.push_back(header.signature ? kIncompatSigned : 0);
  out.push_back(header.compat_flags);
  out.push_back(header.seq);
  out.push_back(header.sysid);
  out.push_back(header.compid);
  for (int i = 0; i < 3; ++i) out.push_back(static_cast<std::uint8_t>(info.id >> (8 * i)));
  out.insert(out.end(), payload.begin(), payload.begin() + static_cast<std::ptrdiff_t>(len));
  const std::span<const std::uint8_t> covered(out.data() + first + 1, out.size() - first - 1);
  const std::uint16_t crc = frameCrc(covered, info.crc_extra);
  out.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  out.push_back(static_cast<std::uint8_t>(crc >> 8));
  if (header.signature) out.insert(out.end(), header.signature->begin(), header.signature->end());
}

void Parser::feed(std::span<const std::uint8_t> bytes) {
  // Forget the parsed bytes before growing the buffer, so it stays about one frame long.
  if (start_ > 0 && start_ == buffer_.size()) {
    buffer_.clear();
    start_ = 0;
  } else if (start_ > kMaxFrameBytes) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
}

void Parser::skipToStart() {
  const auto from = buffer_.begin() + static_cast<std::ptrdiff_t>(start_);
  const auto it = std::find_if(from, buffer_.end(), isStart);
  counters_.garbage_bytes += static_cast<std::uint64_t>(it - from);
  start_ = static_cast<std::size_t>(it - buffer_.begin());
}

bool Parser::poll(Frame& out) {
  for (;;) {
    skipToStart();
    if (start_ == buffer_.size()) return false;
    const std::span<const std::uint8_t> rest(buffer_.data() + start_, buffer_.size() - start_);
    std::size_t used = 0;
    const Step step = rest[0] == kMagicV2 ? tryFrame(rest, out, used) : tryFrameV1(rest, out, used);
    switch (step) {
      case Step::kNeedMore:
        return false;
      case Step::kDropByte:
        ++start_;
        break;
      case Step::kSkip:
        start_ += used;
        break;
      case Step::kFrame:
        start_ += used;
        ++counters_.frames;
        return true;
    }
  }
}

// A frame of an unknown id cannot be checked. A real one is followed by the next frame's
// start byte or ends the stream: skip it whole. A false header in garbage rarely is: drop
// only its start byte, so that it does not swallow a good frame. Until the byte after it
// comes there is no telling.
Parser::Step Parser::unknownFrame(std::span<const std::uint8_t> bytes, std::size_t used) {
  if (bytes.size() == used && !ended_) return Step::kNeedMore;
  if (bytes.size() > used && !isStart(bytes[used])) {
    ++counters_.garbage_bytes;
    return Step::kDropByte;
  }
  ++counters_.unknown_msgid;
  return Step::kSkip;
}

// Fills `out` from a checked frame: header fields, payload zero-filled to full length.
static void fillFrame(Frame& out, const MessageInfo& info, std::span<const std::uint8_t> wire) {
  out.payload.assign(info.payload_bytes, 0);
  std::copy(wire.begin(), wire.end(), out.payload.begin());
  out.wire_payload_bytes = wire.size();
}

Parser::Step Parser::tryFrame(std::span<const std::uint8_t> bytes, Frame& out,
                              std::size_t& used) {
  if (bytes.size() < kHeaderBytesV2) return Step::kNeedMore;
  const std::size_t len = bytes[1];
  const std::uint8_t incompat = bytes[2];
  const std::uint32_t msgid = bytes[7] | (bytes[8] << 8) | (std::uint32_t{bytes[9]} << 16);
  if ((incompat & ~kIncompatSigned) != 0) {
    ++counters_.bad_incompat_flags;
    return Step::kDropByte;
  }
  const MessageInfo* info = findMessage(msgid);
  if (info != nullptr && len > info->payload_bytes) {
    ++counters_.oversize;
    return Step::kDropByte;
  }
  const std::size_t signature = (incompat & kIncompatSigned) ? kSignatureBytes : 0;
  used = kHeaderBytesV2 + len + kChecksumBytes + signature;
  if (bytes.size() < used) return Step::kNeedMore;
  if (info == nullptr) return unknownFrame(bytes, used);
  const std::size_t crc_at = kHeaderBytesV2 + len;
  const std::uint16_t crc = bytes[crc_at] | (bytes[crc_at + 1] << 8);
  if (crc != frameCrc(bytes.subspan(1, crc_at - 1), info->crc_extra)) {
    ++counters_.bad_crc;
    return Step::kDropByte;
  }
  out.version = 2;
  out.incompat_flags = incompat;
  out.compat_flags = bytes[3];
  out.seq = bytes[4];
  out.sysid = bytes[5];
  out.compid = bytes[6];
  out.msgid = msgid;
  fillFrame(out, *info, bytes.subspan(kHeaderBytesV2, len));
  out.signature.reset();
  if (signature != 0) {
    out.signature.emplace();
    std::copy_n(bytes.begin() + static_cast<std::ptrdiff_t>(crc_at + kChecksumBytes),
                kSignatureBytes, out.signature->begin());
    ++counters_.signed_frames;
  }
  if (len < info->payload_bytes) ++counters_.zero_filled;
  return Step::kFrame;
}

// MAVLink 1: no flags, an 8-bit message id, and a payload of the base fields only.
Parser::Step Parser::tryFrameV1(std::span<const std::uint8_t> bytes, Frame& out,
                                std::size_t& used) {
  if (bytes.size() < kHeaderBytesV1) return Step::kNeedMore;
  const std::size_t len = bytes[1];
  const MessageInfo* info = findMessage(bytes[5]);
  if (info != nullptr && len > info->payload_bytes) {
    ++counters_.oversize;
    return Step::kDropByte;
  }
  used = kHeaderBytesV1 + len + kChecksumBytes;
  if (bytes.size() < used) return Step::kNeedMore;
  if (info == nullptr) return unknownFrame(bytes, used);
  const std::size_t crc_at = kHeaderBytesV1 + len;
  const std::uint16_t crc = bytes[crc_at] | (bytes[crc_at + 1] << 8);
  if (crc != frameCrc(bytes.subspan(1, crc_at - 1), info->crc_extra)) {
    ++counters_.bad_crc;
    return Step::kDropByte;
  }
  out.version = 1;
  out.incompat_flags = out.compat_flags = 0;
  out.seq = bytes[2];
  out.sysid = bytes[3];
  out.compid = bytes[4];
  out.msgid = bytes[5];
  fillFrame(out, *info, bytes.subspan(kHeaderBytesV1, len));
  out.signature.reset();
  ++counters_.frames_v1;
  if (len < info->payload_bytes) ++counters_.zero_filled;
  return Step::kFrame;
}

void Parser::finish() {
  ended_ = true;
  for (Frame ignored; poll(ignored);) {
  }
  ended_ = false;
  if (pending() > 0) ++counters_.truncated_at_end;
  buffer_.clear();
  start_ = 0;
}

}  // namespace quadsim::mavlink
