// A MAVLink ground-station session (issue 13 item 3): what quadsim says to an autopilot's GCS
// port, and what it reads back, with no socket of its own. Bytes go in with receive() and
// come out of takeOutput(); time is the caller's (sim time, seconds), so the session is as
// deterministic as the bytes it is fed. ArduPilot feeds it from TCP 5760, PX4 from UDP.
//
// Our identity: sysid 255, compid 190 (MAV_COMP_ID_MISSIONPLANNER), a HEARTBEAT of type GCS
// every heartbeat_period_s. Commands are queued and sent one at a time, in order: the next
// leaves only when the one before has its final answer. Each is a COMMAND_LONG or COMMAND_INT
// (or a PARAM_SET) tracked until its COMMAND_ACK (or PARAM_VALUE echo):
//   ACCEPTED                       -> command_ack, done
//   IN_PROGRESS                    -> command_ack, waits for the final ack (no resend)
//   TEMPORARILY_REJECTED           -> sent again every retry_period_s until ready_timeout_s
//                                     after it was first sent, then command_refused
//   FAILED, for arm                -> the same (ArduPilot answers FAILED to an arm its
//                                     pre-arm checks refuse: "Arm: Need Position Estimate";
//                                     GcsConfig::arm_not_ready_results)
//   any other result               -> command_refused
//   no answer within ack_timeout_s -> sent again, up to `retries` times, then command_timeout
// Facts (command numbers, modes) are in shared/reference/autopilots.md and the per-firmware
// tables below; sources named there.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "autopilot/mavlink/mavlink.h"

namespace quadsim::mavlink {

enum class Firmware { kArduCopter, kPx4 };

/// A flight mode by name and the custom_mode its HEARTBEAT carries. ArduCopter: the mode
/// number (ArduCopter/mode.h). PX4: (main_mode << 16) | (sub_mode << 24) (px4_custom_mode.h).
struct FlightMode {
  std::string_view name;
  std::uint32_t custom_mode;
};
std::span<const FlightMode> flightModes(Firmware firmware);
std::optional<std::uint32_t> customModeOf(Firmware firmware, std::string_view name);
/// The mode's name, or "custom mode N" for one the table lacks.
std::string modeName(Firmware firmware, std::uint32_t custom_mode);
/// The names of a firmware's modes, "A, B, C" (messages).
std::string modeNames(Firmware firmware);
/// MAV_RESULT as text (ACCEPTED, TEMPORARILY_REJECTED, ...; "RESULT_N" otherwise).
std::string resultName(std::uint8_t result);
/// MAV_LANDED_STATE as text (undefined, on_ground, in_air, takeoff, landing).
std::string landedStateName(std::uint8_t state);

// MAV_CMD numbers used (common.xml).
inline constexpr std::uint16_t kCmdNavLand = 21;
inline constexpr std::uint16_t kCmdNavTakeoff = 22;
inline constexpr std::uint16_t kCmdDoSetMode = 176;
inline constexpr std::uint16_t kCmdDoReposition = 192;
inline constexpr std::uint16_t kCmdComponentArmDisarm = 400;
inline constexpr std::uint16_t kCmdSetMessageInterval = 511;

struct GcsConfig {
  Firmware firmware = Firmware::kArduCopter;
  std::uint8_t sysid = 255, compid = 190;
  std::uint8_t target_system = 1, target_component = 1;
  double heartbeat_period_s = 1;
  double ack_timeout_s = 1.5;   // for a COMMAND_ACK (PARAM_VALUE) before the command is sent again
  int retries = 3;              // resends after the first send before command_timeout
  double retry_period_s = 1;    // a command not yet possible is sent again after this
  double ready_timeout_s = 120; // ... for this long after its first send, then command_refused
  double home_amsl_m = 0;       // PX4 takes AMSL altitudes (takeoff, reposition)
  // Commands wait for a STATUSTEXT containing this ("" = none: only for the first
  // HEARTBEAT). ArduCopter: "ArduPilot Ready" -- it resets its mode to STABILIZE at that
  // moment, so a mode set before it is lost.
  std::string ready_text;
  // A STATUSTEXT repeated within this long of its last report is counted, not an event
  // (ArduPilot repeats each failing pre-arm check with every refused arm).
  double text_repeat_s = 10;
  // The answers to an arm that mean "not ready yet" (retried like TEMPORARILY_REJECTED):
  // ArduCopter answers FAILED while a pre-arm check fails.
  std::vector<std::uint8_t> arm_not_ready_results = {1, 4};  // TEMPORARILY_REJECTED, FAILED
};

/// One thing that happened, for events.csv: autopilot_command, command_ack, command_refused,
/// command_timeout, autopilot_connected, autopilot_ready, autopilot_mode, autopilot_armed, autopilot_disarmed,
/// autopilot_landed_state, autopilot_text, param_set.
struct GcsEvent {
  std::string kind;
  std::string detail;
};

struct GcsCounters {
  std::uint64_t commands = 0;         // queued commands that were sent (each once here)
  std::uint64_t sends = 0;            // COMMAND_LONG/INT and PARAM_SET frames, resends included
  std::uint64_t resends = 0;          // of those, sent again (no answer, or not yet possible)
  std::uint64_t accepted = 0;
  std::uint64_t refused = 0;          // a final answer other than ACCEPTED (or a parameter kept)
  std::uint64_t timeouts = 0;         // no answer after every resend
  std::uint64_t acks = 0;             // COMMAND_ACKs for the command in flight
  std::uint64_t stray_acks = 0;       // COMMAND_ACKs for no command in flight
  std::uint64_t heartbeats_sent = 0;
  std::uint64_t heartbeats_received = 0;
  std::uint64_t status_texts = 0;
  std::uint64_t status_texts_repeated = 0;  // of those, not raised again (text_repeat_s)
  std::uint64_t other_system_frames = 0;  // from another system or a non-autopilot component
  std::uint64_t bytes_in = 0, bytes_out = 0;
};

class GcsSession {
 public:
  explicit GcsSession(GcsConfig config);

  /// Bytes from the autopilot (any chunking) at sim time t_s.
  void receive(std::span<const std::uint8_t> bytes, double t_s);
  /// Advances to t_s: our heartbeat, resends and timeouts, the next queued command.
  void update(double t_s);
  /// What to send to the autopilot, since the last call.
  std::vector<std::uint8_t> takeOutput();
  /// What happened since the last call, in order.
  std::vector<GcsEvent> takeEvents();

  // Commands (queued; sent one at a time once ready(): its first HEARTBEAT came, and
  // ready_text when there is one).
  void arm();
  void disarm();
  /// Climb to altitude_m above home (ArduCopter: in GUIDED; PX4: AMSL from home_amsl_m).
  void takeoff(double altitude_m);
  /// ArduCopter: mode LAND; PX4: MAV_CMD_NAV_LAND here.
  void land();
  /// Fly to lat/lon at alt_m above home (MAV_CMD_DO_REPOSITION as COMMAND_INT), yaw
  /// clockwise from north or keep.
  void reposition(double lat_deg, double lon_deg, double alt_m, std::optional<double> yaw_deg);
  /// Stay where it is (given as the current position): ArduCopter repositions there (in
  /// GUIDED); PX4 switches to AUTO.LOITER.
  void hold(double lat_deg, double lon_deg, double alt_m);
  /// MAV_CMD_DO_SET_MODE to a mode of flightModes(); false (nothing queued) for another name.
  bool setMode(std::string_view name);
  /// PARAM_SET (REAL32), confirmed by the PARAM_VALUE the autopilot answers with.
  void setParam(std::string_view name, float value);
  /// MAV_CMD_SET_MESSAGE_INTERVAL: ask the autopilot to stream message `msgid`.
  void requestMessage(std::uint32_t msgid, double rate_hz);

  // What the autopilot said.
  bool connected() const { return connected_; }
  /// Connected, and ready_text seen when there is one: commands go.
  bool ready() const { return connected_ && ready_; }
  bool armed() const { return armed_; }
  std::uint32_t customMode() const { return custom_mode_; }
  std::string mode() const { return modeName(config_.firmware, custom_mode_); }
  std::uint8_t landedState() const { return landed_state_; }
  /// Nothing queued and nothing waiting for its answer.
  bool idle() const { return queue_.empty() && !in_flight_; }
  /// Commands still queued or in flight (their names), e.g. at the end of a run.
  std::vector<std::string> pending() const;
  const GcsCounters& counters() const { return counters_; }
  const ParserCounters& parserCounters() const { return parser_.counters(); }
  const GcsConfig& config() const { return config_; }

 private:
  struct Pending {
    std::string what;  // "arm", "takeoff 5 m", "mode GUIDED", "param SIM_GPS_GLITCH_X = 1"
    enum class Type { kLong, kInt, kParam } type = Type::kLong;
    CommandLong long_cmd;
    CommandInt int_cmd;
    ParamSet param;
    bool retry_when_failed = false;  // arm: FAILED means "not ready yet"
    double first_sent_s = 0, last_sent_s = 0;
    bool started = false;    // sent at least once (its autopilot_command event raised)
    int sends = 0;           // sends since the last answer (for the timeout)
    int total_sends = 0;
    bool told_not_yet = false;  // the first "not yet" answer was an event
    bool in_progress = false;
    bool waiting_retry = false;  // answered "not yet": sent again at last_sent_s + retry_period_s
  };

  void queue(Pending p);
  void send(Pending& p, double t_s);
  void handle(const Frame& frame, double t_s);
  void onAck(const CommandAck& ack, double t_s);
  void onParamValue(const ParamValue& value, double t_s);
  void finishInFlight();
  void event(std::string kind, std::string detail);
  std::uint16_t commandOf(const Pending& p) const;
  template <class M> void emit(const M& m);

  GcsConfig config_;
  Parser parser_;
  std::vector<std::uint8_t> out_;
  std::vector<GcsEvent> events_;
  std::deque<Pending> queue_;
  std::optional<Pending> in_flight_;
  GcsCounters counters_;
  std::uint8_t seq_ = 0;
  double now_s_ = 0;
  std::optional<double> last_heartbeat_s_;
  bool connected_ = false;
  bool armed_ = false;
  std::uint32_t custom_mode_ = 0;
  bool mode_known_ = false;
  std::uint8_t landed_state_ = 0;
  bool ready_ = false;
  std::map<std::string, double> text_reported_s_;  // each STATUSTEXT's last report
};

}  // namespace quadsim::mavlink
