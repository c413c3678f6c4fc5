// MAVLink 2 codec written from the specification, for the messages PX4 SITL's simulator
// link and a ground-station link need: plain message structs, a frame encoder and a
// streaming parser fed arbitrary byte chunks (a TCP or UDP stream).
//
// Sources of the facts (no generated code is used): the MAVLink serialization spec
// (mavlink.io/en/guide/serialization.html) and message_definitions/v1.0/ common.xml, standard.xml
// and minimal.xml of github.com/mavlink/mavlink at de1e078a3a7c53c9262a95b7417959a0f8bf4150.
// Each CRC_EXTRA was computed from that XML as the spec describes (the reference ones equal
// mavgen's MAVLINK_MSG_ID_*_CRC, shared/reference/autopilots.md); each is cited at its struct.
//
// Wire order of a payload: the base fields sorted by the size of their type, largest first,
// stably (arrays by their element type), then the extension fields in XML order. All
// multi-byte values are little-endian whatever the host's byte order.
#ifndef QUADSIM_AUTOPILOT_MAVLINK_MAVLINK_H_
#define QUADSIM_AUTOPILOT_MAVLINK_MAVLINK_H_

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <type_traits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace quadsim::mavlink {

inline constexpr std::uint8_t kMagicV2 = 0xFD;
inline constexpr std::uint8_t kMagicV1 = 0xFE;
inline constexpr std::size_t kHeaderBytesV2 = 10;  // magic .. msgid
inline constexpr std::size_t kHeaderBytesV1 = 6;   // magic len seq sysid compid msgid
inline constexpr std::size_t kChecksumBytes = 2;
inline constexpr std::size_t kSignatureBytes = 13;  // link id 1, timestamp 6, signature 6
inline constexpr std::size_t kMaxPayloadBytes = 255;
inline constexpr std::size_t kMaxFrameBytes =
    kHeaderBytesV2 + kMaxPayloadBytes + kChecksumBytes + kSignatureBytes;
// incompat_flags bit: the frame carries a 13-byte signature after its checksum.
inline constexpr std::uint8_t kIncompatSigned = 0x01;

// CRC-16/MCRF4XX (the spec's "X.25" CRC: poly 0x1021 reflected, init 0xFFFF, no final
// xor), continued from `crc`. Check value: "123456789" gives 0x6F91.
std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc = 0xFFFF);

// What the codec knows of one message id.
struct MessageInfo {
  std::uint32_t id;
  std::string_view name;
  std::uint8_t crc_extra;
  std::size_t payload_bytes;  // all fields, extensions included
  std::size_t base_bytes;     // without the extensions (a MAVLink 1 payload)
};

// The known messages, by id; nullptr for an id this codec does not know.
const MessageInfo* findMessage(std::uint32_t msgid);
// Every known message, in id order.
std::span<const MessageInfo> knownMessages();

// The messages. Each struct's `wire(m, f)` calls f(name, field) on each field in wire order,
// the name as in the XML.

// HEARTBEAT (0), minimal.xml. CRC_EXTRA 50.
struct Heartbeat {
  static constexpr MessageInfo kInfo{0, "HEARTBEAT", 50, 9, 9};
  std::uint32_t custom_mode = 0;
  std::uint8_t type = 0;       // MAV_TYPE (2 quadrotor, 6 GCS)
  std::uint8_t autopilot = 0;  // MAV_AUTOPILOT (12 PX4, 3 ArduPilot, 8 invalid)
  std::uint8_t base_mode = 0;  // MAV_MODE_FLAG bits (0x80 armed, 0x01 custom mode)
  std::uint8_t system_status = 0;
  std::uint8_t mavlink_version = 3;
  template <class M, class F> static void wire(M& m, F&& f) {
    f("custom_mode", m.custom_mode), f("type", m.type), f("autopilot", m.autopilot),
    f("base_mode", m.base_mode), f("system_status", m.system_status),
    f("mavlink_version", m.mavlink_version);
  }
};

// SYSTEM_TIME (2), common.xml. CRC_EXTRA 137.
struct SystemTime {
  static constexpr MessageInfo kInfo{2, "SYSTEM_TIME", 137, 12, 12};
  std::uint64_t time_unix_usec = 0;  // UNIX epoch µs
  std::uint32_t time_boot_ms = 0;
  template <class M, class F> static void wire(M& m, F&& f) {
    f("time_unix_usec", m.time_unix_usec), f("time_boot_ms", m.time_boot_ms);
  }
};

// SET_MODE (11), common.xml. CRC_EXTRA 89.
struct SetMode {
  static constexpr MessageInfo kInfo{11, "SET_MODE", 89, 6, 6};
  std::uint32_t custom_mode = 0;
  std::uint8_t target_system = 0;
  std::uint8_t base_mode = 0;
  template <class M, class F> static void wire(M& m, F&& f) {
    f("custom_mode", m.custom_mode), f("target_system", m.target_system),
    f("base_mode", m.base_mode);
  }
};

// PARAM_VALUE (22), common.xml. CRC_EXTRA 220. The name is NUL-padded, not NUL-terminated
// when it fills all 16 characters (paramName()).
struct ParamValue {
  static constexpr MessageInfo kInfo{22, "PARAM_VALUE", 220, 25, 25};
  float param_value = 0;
  std::uint16_t param_count = 0;
  std::uint16_t param_index = 0;
  std::array<char, 16> param_id{};
  std::uint8_t param_type = 0;  // MAV_PARAM_TYPE (9 REAL32)
  template <class M, class F> static void wire(M& m, F&& f) {
    f("param_value", m.param_value), f("param_count", m.param_count),
    f("param_index", m.param_index), f("param_id", m.param_id), f("param_type", m.param_type);
  }
};

// PARAM_SET (23), common.xml. CRC_EXTRA 168.
struct ParamSet {
  static constexpr MessageInfo kInfo{23, "PARAM_SET", 168, 23, 23};
  float param_value = 0;
  std::uint8_t target_system = 0, target_component = 0;
  std::array<char, 16> param_id{};
  std::uint8_t param_type = 0;  // MAV_PARAM_TYPE (9 REAL32)
  template <class M, class F> static void wire(M& m, F&& f) {
    f("param_value", m.param_value), f("target_system", m.target_system),
    f("target_component", m.target_component), f("param_id", m.param_id),
    f("param_type", m.param_type);
  }
};

// A parameter name cut to 16 characters, NUL-padded; and back, up to its first NUL.
std::array<char, 16> paramId(std::string_view name);
std::string paramName(const std::array<char, 16>& id);

// GLOBAL_POSITION_INT (33), standard.xml. CRC_EXTRA 104.
struct GlobalPositionInt {
  static constexpr MessageInfo kInfo{33, "GLOBAL_POSITION_INT", 104, 28, 28};
  std::uint32_t time_boot_ms = 0;
  std::int32_t lat = 0, lon = 0;          // degE7
  std::int32_t alt = 0;                   // mm MSL
  std::int32_t relative_alt = 0;          // mm above home
  std::int16_t vx = 0, vy = 0, vz = 0;    // cm/s NED
  std::uint16_t hdg = 0;                  // cdeg, 65535 unknown
  template <class M, class F> static void wire(M& m, F&& f) {
    f("time_boot_ms", m.time_boot_ms), f("lat", m.lat), f("lon", m.lon), f("alt", m.alt),
    f("relative_alt", m.relative_alt), f("vx", m.vx), f("vy", m.vy), f("vz", m.vz),
    f("hdg", m.hdg);
  }
};

// COMMAND_INT (75), common.xml. CRC_EXTRA 158.
struct CommandInt {
  static constexpr MessageInfo kInfo{75, "COMMAND_INT", 158, 35, 35};
  float param1 = 0, param2 = 0, param3 = 0, param4 = 0;
  std::int32_t x = 0, y = 0;  // degE7 in a global frame
  float z = 0;
  std::uint16_t command = 0;  // MAV_CMD
  std::uint8_t target_system = 0, target_component = 0;
  std::uint8_t frame = 0;     // MAV_FRAME
  std::uint8_t current = 0, autocontinue = 0;
  template <class M, class F> static void wire(M& m, F&& f) {
    f("param1", m.param1), f("param2", m.param2), f("param3", m.param3), f("param4", m.param4),
    f("x", m.x), f("y", m.y), f("z", m.z), f("command", m.command),
    f("target_system", m.target_system), f("target_component", m.target_component),
    f("frame", m.frame), f("current", m.current), f("autocontinue", m.autocontinue);
  }
};

// COMMAND_LONG (76), common.xml. CRC_EXTRA 152.
struct CommandLong {
  static constexpr MessageInfo kInfo{76, "COMMAND_LONG", 152, 33, 33};
  float param1 = 0, param2 = 0, param3 = 0, param4 = 0, param5 = 0, param6 = 0, param7 = 0;
  std::uint16_t command = 0;  // MAV_CMD (400 arm, 22 takeoff, 21 land, 511 message interval)
  std::uint8_t target_system = 0, target_component = 0;
  std::uint8_t confirmation = 0;
  template <class M, class F> static void wire(M& m, F&& f) {
    f("param1", m.param1), f("param2", m.param2), f("param3", m.param3), f("param4", m.param4),
    f("param5", m.param5), f("param6", m.param6), f("param7", m.param7),
    f("command", m.command), f("target_system", m.target_system),
    f("target_component", m.target_component), f("confirmation", m.confirmation);
  }
};

// COMMAND_ACK (77), common.xml; extensions progress .. target_component. CRC_EXTRA 143.
struct CommandAck {
  static constexpr MessageInfo kInfo{77, "COMMAND_ACK", 143, 10, 3};
  std::uint16_t command = 0;
  std::uint8_t result = 0;  // MAV_RESULT (0 accepted)
  std::uint8_t progress = 0;
  std::int32_t result_param2 = 0;
  std::uint8_t target_system = 0, target_component = 0;
  template <class M, class F> static void wire(M& m, F&& f) {
    f("command", m.command), f("result", m.result), f("progress", m.progress),
    f("result_param2", m.result_param2), f("target_system", m.target_system),
    f("target_component", m.target_component);
  }
};

// HIL_ACTUATOR_CONTROLS (93), common.xml. CRC_EXTRA 47.
struct HilActuatorControls {
  static constexpr MessageInfo kInfo{93, "HIL_ACTUATOR_CONTROLS", 47, 81, 81};
  std::uint64_t time_usec = 0;
  std::uint64_t flags = 0;  // bit 0: lockstep
  std::array<float, 16> controls{};  // PX4: motors in [0, 1]
  std::uint8_t mode = 0;    // MAV_MODE_FLAG bits (0x80 armed)
  template <class M, class F> static void wire(M& m, F&& f) {
    f("time_usec", m.time_usec), f("flags", m.flags), f("controls", m.controls),
    f("mode", m.mode);
  }
};

// HIL_SENSOR (107), common.xml; extension id. CRC_EXTRA 108. Body FRD axes.
struct HilSensor {
  static constexpr MessageInfo kInfo{107, "HIL_SENSOR", 108, 65, 64};
  std::uint64_t time_usec = 0;
  float xacc = 0, yacc = 0, zacc = 0;     // m/s², specific force
  float xgyro = 0, ygyro = 0, zgyro = 0;  // rad/s
  float xmag = 0, ymag = 0, zmag = 0;     // gauss
  float abs_pressure = 0;                 // hPa
  float diff_pressure = 0;                // hPa
  float pressure_alt = 0;                 // m
  float temperature = 0;                  // °C
  std::uint32_t fields_updated = 0;       // HIL_SENSOR_UPDATED_FLAGS
  std::uint8_t id = 0;                    // sensor instance
  template <class M, class F> static void wire(M& m, F&& f) {
    f("time_usec", m.time_usec), f("xacc", m.xacc), f("yacc", m.yacc), f("zacc", m.zacc),
    f("xgyro", m.xgyro), f("ygyro", m.ygyro), f("zgyro", m.zgyro), f("xmag", m.xmag),
    f("ymag", m.ymag), f("zmag", m.zmag), f("abs_pressure", m.abs_pressure),
    f("diff_pressure", m.diff_pressure), f("pressure_alt", m.pressure_alt),
    f("temperature", m.temperature), f("fields_updated", m.fields_updated), f("id", m.id);
  }
};

// HIL_GPS (113), common.xml; extensions id and yaw. CRC_EXTRA 124.
struct HilGps {
  static constexpr MessageInfo kInfo{113, "HIL_GPS", 124, 39, 36};
  std::uint64_t time_usec = 0;
  std::int32_t lat = 0, lon = 0;         // degE7
  std::int32_t alt = 0;                  // mm MSL
  std::uint16_t eph = 0, epv = 0;        // PX4 reads accuracy in cm
  std::uint16_t vel = 0;                 // cm/s ground speed
  std::int16_t vn = 0, ve = 0, vd = 0;   // cm/s NED
  std::uint16_t cog = 0;                 // cdeg, 65535 unknown
  std::uint8_t fix_type = 0;             // 3 = 3D
  std::uint8_t satellites_visible = 0;
  std::uint8_t id = 0;
  std::uint16_t yaw = 0;                 // cdeg, 0 unknown
  template <class M, class F> static void wire(M& m, F&& f) {
    f("time_usec", m.time_usec), f("lat", m.lat), f("lon", m.lon), f("alt", m.alt),
    f("eph", m.eph), f("epv", m.epv), f("vel", m.vel), f("vn", m.vn), f("ve", m.ve),
    f("vd", m.vd), f("cog", m.cog), f("fix_type", m.fix_type),
    f("satellites_visible", m.satellites_visible), f("id", m.id), f("yaw", m.yaw);
  }
};

// HIL_STATE_QUATERNION (115), common.xml. CRC_EXTRA 4.
struct HilStateQuaternion {
  static constexpr MessageInfo kInfo{115, "HIL_STATE_QUATERNION", 4, 64, 64};
  std::uint64_t time_usec = 0;
  std::array<float, 4> attitude_quaternion{1, 0, 0, 0};  // w x y z, body FRD to NED
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;     // rad/s
  std::int32_t lat = 0, lon = 0;                         // degE7
  std::int32_t alt = 0;                                  // mm
  std::int16_t vx = 0, vy = 0, vz = 0;                   // cm/s NED
  std::uint16_t ind_airspeed = 0, true_airspeed = 0;     // cm/s
  std::int16_t xacc = 0, yacc = 0, zacc = 0;             // mG
  template <class M, class F> static void wire(M& m, F&& f) {
    f("time_usec", m.time_usec), f("attitude_quaternion", m.attitude_quaternion),
    f("rollspeed", m.rollspeed), f("pitchspeed", m.pitchspeed), f("yawspeed", m.yawspeed),
    f("lat", m.lat), f("lon", m.lon), f("alt", m.alt), f("vx", m.vx), f("vy", m.vy),
    f("vz", m.vz), f("ind_airspeed", m.ind_airspeed), f("true_airspeed", m.true_airspeed),
    f("xacc", m.xacc), f("yacc", m.yacc), f("zacc", m.zacc);
  }
};

// EXTENDED_SYS_STATE (245), common.xml. CRC_EXTRA 130.
struct ExtendedSysState {
  static constexpr MessageInfo kInfo{245, "EXTENDED_SYS_STATE", 130, 2, 2};
  std::uint8_t vtol_state = 0;
  std::uint8_t landed_state = 0;  // MAV_LANDED_STATE: 1 on ground, 2 in air, 3 takeoff, 4 landing
  template <class M, class F> static void wire(M& m, F&& f) {
    f("vtol_state", m.vtol_state), f("landed_state", m.landed_state);
  }
};

// STATUSTEXT (253), common.xml; extensions id and chunk_seq. CRC_EXTRA 83. The text is
// NUL-padded and not NUL-terminated when it fills all 50 characters (statusText()).
struct StatusText {
  static constexpr MessageInfo kInfo{253, "STATUSTEXT", 83, 54, 51};
  std::uint8_t severity = 0;  // MAV_SEVERITY (0 emergency .. 7 debug)
  std::array<char, 50> text{};
  std::uint16_t id = 0;
  std::uint8_t chunk_seq = 0;
  template <class M, class F> static void wire(M& m, F&& f) {
    f("severity", m.severity), f("text", m.text), f("id", m.id), f("chunk_seq", m.chunk_seq);
  }
};

// A STATUSTEXT with `text` cut to 50 characters.
StatusText makeStatusText(std::uint8_t severity, std::string_view text);
// The text of a STATUSTEXT, up to its first NUL.
std::string statusText(const StatusText& m);

// Frames.

// The header fields a sender chooses. With a signature the frame gets incompat bit 0x01
// and the 13 bytes verbatim after its checksum (this codec does not compute signatures).
struct FrameHeader {
  std::uint8_t seq = 0;
  std::uint8_t sysid = 1;
  std::uint8_t compid = 1;
  std::uint8_t compat_flags = 0;
  std::optional<std::array<std::uint8_t, kSignatureBytes>> signature;
};

// One frame as the parser delivers it. `payload` holds the message's full length
// (info->payload_bytes), the bytes the sender truncated filled with zeros.
struct Frame {
  int version = 2;  // 1 or 2
  std::uint8_t incompat_flags = 0, compat_flags = 0;
  std::uint8_t seq = 0, sysid = 0, compid = 0;
  std::uint32_t msgid = 0;
  std::size_t wire_payload_bytes = 0;  // the len field
  std::vector<std::uint8_t> payload;
  std::optional<std::array<std::uint8_t, kSignatureBytes>> signature;
};

// Appends one MAVLink 2 frame of message `info` with the given full-length payload.
// Trailing zero bytes are dropped but at least one payload byte is kept.
void appendFrame(std::vector<std::uint8_t>& out, const FrameHeader& header,
                 const MessageInfo& info, std::span<const std::uint8_t> payload);

namespace detail {
void put(std::uint8_t*& p, std::uint64_t v, std::size_t bytes);
std::uint64_t get(const std::uint8_t*& p, std::size_t bytes);

struct Writer {
  std::uint8_t* p;
  template <class T> void operator()(std::string_view, const T& v) { write(v); }
  template <class T> void write(const T& v) {
    if constexpr (std::is_same_v<T, float>) {
      put(p, std::bit_cast<std::uint32_t>(v), 4);
    } else if constexpr (std::is_integral_v<T>) {
      put(p, static_cast<std::uint64_t>(v), sizeof(T));
    } else {
      for (const auto& e : v) write(e);
    }
  }
};

struct Reader {
  const std::uint8_t* p;
  template <class T> void operator()(std::string_view, T& v) { read(v); }
  template <class T> void read(T& v) {
    if constexpr (std::is_same_v<T, float>) {
      v = std::bit_cast<float>(static_cast<std::uint32_t>(get(p, 4)));
    } else if constexpr (std::is_integral_v<T>) {
      v = static_cast<T>(get(p, sizeof(T)));
    } else {
      for (auto& e : v) read(e);
    }
  }
};
}  // namespace detail

// The full-length payload of a message, in wire order.
template <class M> std::array<std::uint8_t, M::kInfo.payload_bytes> packPayload(const M& m) {
  std::array<std::uint8_t, M::kInfo.payload_bytes> bytes{};
  detail::Writer w{bytes.data()};
  M::wire(m, w);
  return bytes;
}

// Appends `m` as one MAVLink 2 frame.
template <class M>
void appendFrame(std::vector<std::uint8_t>& out, const FrameHeader& header, const M& m) {
  const auto bytes = packPayload(m);
  appendFrame(out, header, M::kInfo, bytes);
}

// `m` as one MAVLink 2 frame.
template <class M> std::vector<std::uint8_t> encode(const M& m, const FrameHeader& header = {}) {
  std::vector<std::uint8_t> out;
  appendFrame(out, header, m);
  return out;
}

// The message a frame carries, or nullopt when the frame is of another message id.
template <class M> std::optional<M> decode(const Frame& frame) {
  if (frame.msgid != M::kInfo.id || frame.payload.size() != M::kInfo.payload_bytes) {
    return std::nullopt;
  }
  M m;
  detail::Reader r{frame.payload.data()};
  M::wire(m, r);
  return m;
}

// Calls f(std::type_identity<M>{}) with the message struct M of `msgid`; false (and no
// call) for an id this codec does not know.
template <class F> bool withMessageType(std::uint32_t msgid, F&& f) {
  const auto one = [&]<class M>(std::type_identity<M> type) {
    if (M::kInfo.id != msgid) return false;
    f(type);
    return true;
  };
  return (one(std::type_identity<Heartbeat>{}) || one(std::type_identity<SystemTime>{}) ||
          one(std::type_identity<SetMode>{}) || one(std::type_identity<ParamValue>{}) ||
          one(std::type_identity<ParamSet>{}) || one(std::type_identity<GlobalPositionInt>{}) ||
          one(std::type_identity<CommandInt>{}) || one(std::type_identity<CommandLong>{}) ||
          one(std::type_identity<CommandAck>{}) ||
          one(std::type_identity<HilActuatorControls>{}) ||
          one(std::type_identity<HilSensor>{}) || one(std::type_identity<HilGps>{}) ||
          one(std::type_identity<HilStateQuaternion>{}) ||
          one(std::type_identity<ExtendedSysState>{}) || one(std::type_identity<StatusText>{}));
}

// What the parser saw: the frames it delivered (with three "of which" counts), and each
// dropped frame or skipped byte under exactly one reason.
struct ParserCounters {
  std::uint64_t frames = 0;             // delivered (v1 and v2)
  std::uint64_t frames_v1 = 0;          // of which MAVLink 1
  std::uint64_t signed_frames = 0;      // of which carried a signature (skipped, unchecked)
  std::uint64_t zero_filled = 0;        // of which had a payload shorter than full length
  std::uint64_t garbage_bytes = 0;      // skipped looking for a start byte
  std::uint64_t bad_crc = 0;            // dropped: checksum mismatch
  std::uint64_t unknown_msgid = 0;      // skipped whole: a message id this codec lacks
  std::uint64_t oversize = 0;           // dropped: len above the message's full length
  std::uint64_t bad_incompat_flags = 0; // dropped: an incompat flag other than signing
  std::uint64_t truncated_at_end = 0;   // an incomplete frame left when finish() was called
};

// A streaming parser: feed() any chunks of a byte stream, then take the frames with
// poll(). After a dropped frame it resumes at the byte after the dropped start byte, so a
// good frame right behind garbage is still found. A frame of an unknown id (its checksum
// cannot be checked without its CRC_EXTRA) is skipped whole when a start byte follows it
// (or the stream ends with it); otherwise its start byte is taken for garbage, so that a
// false header in line noise does not swallow the good frames behind it.
class Parser {
 public:
  // Appends bytes to the ones not yet parsed.
  void feed(std::span<const std::uint8_t> bytes);
  // The next good frame into `out`; false when the bytes fed so far hold none.
  bool poll(Frame& out);
  // The end of the stream, once poll() returned false: counts what is left (an unknown
  // frame ending the stream, or an incomplete frame) and forgets it.
  void finish();
  // Bytes fed but not yet parsed (an incomplete frame, if any).
  std::size_t pending() const { return buffer_.size() - start_; }
  const ParserCounters& counters() const { return counters_; }

 private:
  enum class Step { kNeedMore, kDropByte, kSkip, kFrame };
  Step tryFrame(std::span<const std::uint8_t> bytes, Frame& out, std::size_t& used);
  Step tryFrameV1(std::span<const std::uint8_t> bytes, Frame& out, std::size_t& used);
  Step unknownFrame(std::span<const std::uint8_t> bytes, std::size_t used);
  void skipToStart();

  std::vector<std::uint8_t> buffer_;
  std::size_t start_ = 0;  // the first unparsed byte in buffer_
  bool ended_ = false;     // within finish(): no byte will follow
  ParserCounters counters_;
};

}  // namespace quadsim::mavlink

#endif  // QUADSIM_AUTOPILOT_MAVLINK_MAVLINK_H_
