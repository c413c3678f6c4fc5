// The ground-station session (autopilot/mavlink/gcs_session.h) against a fake autopilot written
// here: bytes in, bytes out, no socket, sim time given by the test. Accepted, refused, never
// answered (resends counted, then a timeout), "not ready yet" answers retried until accepted
// or until ready_timeout_s, modes by name for both firmwares, parameters checked against
// their echo, and a stream with garbage, a wrong CRC and a truncated frame.
#include "autopilot/mavlink/gcs_session.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace quadsim::mavlink {
namespace {

using Bytes = std::vector<std::uint8_t>;

// An autopilot (system 1, component 1) that reads what the session sends and answers each
// command with what `answer` says (nullopt: no answer).
class FakeAutopilot {
 public:
  std::function<std::optional<std::uint8_t>(std::uint16_t command, int nth)> answer =
      [](std::uint16_t, int) { return std::optional<std::uint8_t>(0); };
  std::vector<CommandLong> longs;
  std::vector<CommandInt> ints;
  std::vector<ParamSet> params;
  int heartbeats = 0;
  bool echo_params = true;
  float param_kept = std::nanf("");  // echo this value instead of the one asked for

  // Feeds the session's output; returns the autopilot's answers.
  Bytes consume(const Bytes& from_gcs) {
    parser_.feed(from_gcs);
    Bytes out;
    Frame f;
    while (parser_.poll(f)) {
      EXPECT_EQ(f.sysid, 255);
      EXPECT_EQ(f.compid, 190);
      if (decode<Heartbeat>(f)) {
        ++heartbeats;
      } else if (const auto c = decode<CommandLong>(f)) {
        EXPECT_EQ(c->target_system, 1);
        EXPECT_EQ(c->target_component, 1);
        longs.push_back(*c);
        ackOr(c->command, &out);
      } else if (const auto ci = decode<CommandInt>(f)) {
        ints.push_back(*ci);
        ackOr(ci->command, &out);
      } else if (const auto p = decode<ParamSet>(f)) {
        params.push_back(*p);
        if (echo_params) {
          ParamValue v{.param_value = std::isnan(param_kept) ? p->param_value : param_kept,
                       .param_count = 900, .param_index = 12, .param_id = p->param_id, .param_type = 9};
          appendFrame(out, header(), v);
        }
      }
    }
    return out;
  }
  static FrameHeader header() {
    FrameHeader h;
    h.sysid = 1;
    h.compid = 1;
    return h;
  }
  static Bytes heartbeat(std::uint32_t custom_mode, bool armed) {
    Heartbeat hb{.custom_mode = custom_mode, .type = 2, .autopilot = 3,
                 .base_mode = static_cast<std::uint8_t>(0x01 | (armed ? 0x80 : 0)), .system_status = 3};
    return encode(hb, header());
  }

 private:
  void ackOr(std::uint16_t command, Bytes* out) {
    const int nth = count_[command]++;
    if (const auto r = answer(command, nth)) {
      CommandAck a{.command = command, .result = *r, .target_system = 255, .target_component = 190};
      appendFrame(*out, header(), a);
    }
  }
  Parser parser_;
  std::map<std::uint16_t, int> count_;
};

// Runs session and autopilot in steps of dt_s from t0 to t1; returns the events.
std::vector<GcsEvent> run(GcsSession& s, FakeAutopilot& ap, double t0, double t1, double dt = 0.01) {
  std::vector<GcsEvent> events;
  const int n = static_cast<int>(std::llround((t1 - t0) / dt));
  for (int i = 0; i <= n; ++i) {
    const double t = t0 + i * dt;
    s.update(t);
    const Bytes answer = ap.consume(s.takeOutput());
    s.receive(answer, t);
    for (GcsEvent& e : s.takeEvents()) events.push_back(std::move(e));
  }
  return events;
}

std::vector<std::string> kinds(const std::vector<GcsEvent>& events, const std::string& kind) {
  std::vector<std::string> out;
  for (const GcsEvent& e : events)
    if (e.kind == kind) out.push_back(e.detail);
  return out;
}

GcsSession connected(FakeAutopilot& ap, GcsConfig c = {}) {
  GcsSession s(c);
  s.receive(FakeAutopilot::heartbeat(0, false), 0);
  EXPECT_TRUE(s.connected());
  (void)ap;
  return s;
}

TEST(GcsSession, HeartbeatAtOneHertzOfSimTimeAndNothingElseBeforeTheAutopilotIsHeard) {
  GcsSession s({});
  FakeAutopilot ap;
  s.arm();
  const auto events = run(s, ap, 0, 9.995);
  EXPECT_EQ(ap.heartbeats, 10);  // t = 0, 1, ..., 9
  EXPECT_TRUE(ap.longs.empty());
  EXPECT_FALSE(s.connected());
  EXPECT_TRUE(events.empty());
  EXPECT_EQ(s.pending(), std::vector<std::string>{"arm"});
}

TEST(GcsSession, CommandsWaitForTheReadyText) {
  FakeAutopilot ap;
  GcsConfig c;
  c.ready_text = "ArduPilot Ready";
  GcsSession s(c);
  s.setMode("GUIDED");
  s.receive(FakeAutopilot::heartbeat(0, false), 0);
  auto events = run(s, ap, 0, 2);
  EXPECT_TRUE(ap.longs.empty());  // connected, not ready: ArduCopter would reset the mode
  EXPECT_FALSE(s.ready());
  s.receive(encode(makeStatusText(6, "ArduPilot Ready"), FakeAutopilot::header()), 2.05);
  events = run(s, ap, 2.1, 2.5);
  EXPECT_TRUE(s.ready());
  ASSERT_EQ(ap.longs.size(), 1u);
  EXPECT_EQ(ap.longs[0].command, kCmdDoSetMode);
}

TEST(GcsSession, ARepeatedTextIsCountedNotRaisedAgainWithinTenSeconds) {
  FakeAutopilot ap;
  GcsSession s = connected(ap);
  s.takeEvents();
  const Bytes text = encode(makeStatusText(2, "Arm: Need Position Estimate"), FakeAutopilot::header());
  for (int i = 0; i < 12; ++i) s.receive(text, i);  // t = 0 .. 11
  EXPECT_EQ(kinds(s.takeEvents(), "autopilot_text"),
            (std::vector<std::string>{"CRITICAL: Arm: Need Position Estimate", "CRITICAL: Arm: Need Position Estimate"}));
  EXPECT_EQ(s.counters().status_texts, 12u);
  EXPECT_EQ(s.counters().status_texts_repeated, 10u);
}

TEST(GcsSession, AcceptedArmThenArmedHeartbeat) {
  FakeAutopilot ap;
  GcsSession s = connected(ap);
  s.arm();
  auto events = run(s, ap, 0, 0.5);
  ASSERT_EQ(ap.longs.size(), 1u);
  EXPECT_EQ(ap.longs[0].command, kCmdComponentArmDisarm);
  EXPECT_EQ(ap.longs[0].param1, 1.0f);
  EXPECT_EQ(kinds(events, "autopilot_command"), std::vector<std::string>{"arm"});
  EXPECT_EQ(kinds(events, "command_ack"), std::vector<std::string>{"arm: ACCEPTED"});
  s.receive(FakeAutopilot::heartbeat(4, true), 0.6);
  events = s.takeEvents();
  EXPECT_EQ(kinds(events, "autopilot_mode"), std::vector<std::string>{"GUIDED"});
  EXPECT_EQ(kinds(events, "autopilot_armed"), std::vector<std::string>{"in GUIDED"});
  EXPECT_TRUE(s.armed());
  EXPECT_TRUE(s.idle());
  EXPECT_EQ(s.counters().accepted, 1u);
  EXPECT_EQ(s.counters().resends, 0u);
}

TEST(GcsSession, RefusedCommandIsAnEventAndTheNextOneGoes) {
  FakeAutopilot ap;
  ap.answer = [](std::uint16_t c, int) { return std::optional<std::uint8_t>(c == kCmdNavTakeoff ? 2 : 0); };
  GcsSession s = connected(ap);
  s.takeoff(5);
  s.disarm();
  const auto events = run(s, ap, 0, 1);
  ASSERT_EQ(ap.longs.size(), 2u);
  EXPECT_EQ(ap.longs[0].command, kCmdNavTakeoff);
  EXPECT_EQ(ap.longs[0].param7, 5.0f);  // ArduCopter: above home
  EXPECT_EQ(ap.longs[1].param1, 0.0f);  // disarm
  EXPECT_EQ(kinds(events, "command_refused"), std::vector<std::string>{"takeoff 5 m: DENIED"});
  EXPECT_EQ(kinds(events, "command_ack"), std::vector<std::string>{"disarm: ACCEPTED"});
  EXPECT_EQ(s.counters().refused, 1u);
  EXPECT_EQ(s.counters().accepted, 1u);
}

TEST(GcsSession, NeverAnsweredIsSentAgainThenTimesOut) {
  FakeAutopilot ap;
  ap.answer = [](std::uint16_t, int) { return std::optional<std::uint8_t>(); };
  GcsConfig c;
  c.ack_timeout_s = 1.5;
  c.retries = 3;
  GcsSession s = connected(ap, c);
  s.disarm();
  s.arm();
  auto events = run(s, ap, 0, 5.9);
  EXPECT_EQ(ap.longs.size(), 4u);  // t = 0, 1.5, 3, 4.5
  EXPECT_TRUE(kinds(events, "command_timeout").empty());
  events = run(s, ap, 6, 6.5);
  EXPECT_EQ(kinds(events, "command_timeout"),
            std::vector<std::string>{"disarm: no answer to 4 sends, 1.5 s apart"});
  EXPECT_EQ(ap.longs.size(), 5u);  // then the arm went
  EXPECT_EQ(ap.longs.back().param1, 1.0f);
  EXPECT_EQ(s.counters().timeouts, 1u);
  EXPECT_EQ(s.counters().resends, 3u);
  EXPECT_EQ(s.counters().sends, 5u);
  EXPECT_EQ(s.pending(), std::vector<std::string>{"arm"});
}

TEST(GcsSession, ArmNotReadyIsRetriedUntilAccepted) {
  FakeAutopilot ap;
  // ArduPilot: FAILED while its pre-arm checks fail; ready at the 6th try.
  ap.answer = [](std::uint16_t c, int nth) {
    return std::optional<std::uint8_t>(c == kCmdComponentArmDisarm && nth < 5 ? 4 : 0);
  };
  GcsSession s = connected(ap);
  s.arm();
  s.takeoff(3);
  const auto events = run(s, ap, 0, 8);
  EXPECT_EQ(ap.longs.size(), 7u);  // 6 arms (t = 0..5), then the takeoff
  const auto acks = kinds(events, "command_ack");
  ASSERT_EQ(acks.size(), 3u);
  EXPECT_EQ(acks[0], "arm: FAILED (sent again every 1 s, for up to 120 s)");
  EXPECT_EQ(acks[1], "arm: ACCEPTED (sent 6 times over 5 s)");
  EXPECT_EQ(acks[2], "takeoff 3 m: ACCEPTED");
  EXPECT_EQ(s.counters().refused, 0u);
}

TEST(GcsSession, NotReadyForLongerThanReadyTimeoutIsRefused) {
  FakeAutopilot ap;
  ap.answer = [](std::uint16_t, int) { return std::optional<std::uint8_t>(1); };  // TEMPORARILY_REJECTED
  GcsConfig c;
  c.ready_timeout_s = 4;
  GcsSession s = connected(ap, c);
  s.takeoff(2);
  const auto events = run(s, ap, 0, 10);
  EXPECT_EQ(ap.longs.size(), 5u);  // t = 0..4
  EXPECT_EQ(kinds(events, "command_refused"),
            std::vector<std::string>{"takeoff 2 m: TEMPORARILY_REJECTED for 4 s (ready_timeout_s)"});
  EXPECT_EQ(s.counters().refused, 1u);
  EXPECT_TRUE(s.idle());
}

TEST(GcsSession, FailedIsFinalForAnythingButArm) {
  FakeAutopilot ap;
  ap.answer = [](std::uint16_t, int) { return std::optional<std::uint8_t>(4); };
  GcsSession s = connected(ap);
  s.setMode("LAND");
  const auto events = run(s, ap, 0, 3);
  EXPECT_EQ(ap.longs.size(), 1u);
  EXPECT_EQ(kinds(events, "command_refused"), std::vector<std::string>{"mode LAND: FAILED"});
}

TEST(GcsSession, ModesByNameForBothFirmwares) {
  FakeAutopilot ap;
  GcsSession s = connected(ap);
  EXPECT_TRUE(s.setMode("GUIDED"));
  EXPECT_FALSE(s.setMode("AUTO.LOITER"));  // a PX4 name
  s.land();                                // ArduCopter: mode LAND
  run(s, ap, 0, 1);
  ASSERT_EQ(ap.longs.size(), 2u);
  EXPECT_EQ(ap.longs[0].command, kCmdDoSetMode);
  EXPECT_EQ(ap.longs[0].param1, 1.0f);
  EXPECT_EQ(ap.longs[0].param2, 4.0f);
  EXPECT_EQ(ap.longs[1].param2, 9.0f);

  FakeAutopilot px;
  GcsConfig c;
  c.firmware = Firmware::kPx4;
  c.home_amsl_m = 488;
  GcsSession p = connected(px, c);
  EXPECT_TRUE(p.setMode("AUTO.LOITER"));
  p.takeoff(2.5);
  p.land();
  run(p, px, 0, 1);
  ASSERT_EQ(px.longs.size(), 3u);
  EXPECT_EQ(px.longs[0].param2, 4.0f);  // main mode AUTO
  EXPECT_EQ(px.longs[0].param3, 3.0f);  // sub mode LOITER
  EXPECT_EQ(px.longs[1].param7, 490.5f);  // AMSL
  EXPECT_EQ(px.longs[2].command, kCmdNavLand);
  EXPECT_EQ(modeName(Firmware::kPx4, (4u << 16) | (6u << 24)), "AUTO.LAND");
  EXPECT_EQ(modeName(Firmware::kPx4, 3u << 16), "POSCTL");
  EXPECT_EQ(modeName(Firmware::kArduCopter, 99), "custom mode 99");
  EXPECT_EQ(resultName(1), "TEMPORARILY_REJECTED");
  EXPECT_EQ(resultName(5), "IN_PROGRESS");
}

TEST(GcsSession, RepositionIsACommandIntInTheFirmwaresFrame) {
  FakeAutopilot ap;
  GcsSession s = connected(ap);
  s.reposition(-35.3632621, 149.1652374, 10, 90.0);
  s.hold(-35.36, 149.16, 4);
  run(s, ap, 0, 1);
  ASSERT_EQ(ap.ints.size(), 2u);
  EXPECT_EQ(ap.ints[0].command, kCmdDoReposition);
  EXPECT_EQ(ap.ints[0].frame, 6);  // GLOBAL_RELATIVE_ALT_INT
  EXPECT_EQ(ap.ints[0].x, -353632621);
  EXPECT_EQ(ap.ints[0].y, 1491652374);
  EXPECT_EQ(ap.ints[0].z, 10.0f);
  EXPECT_EQ(ap.ints[0].param4, 90.0f);
  EXPECT_TRUE(std::isnan(ap.ints[1].param4));
  EXPECT_EQ(s.counters().accepted, 2u);
}

TEST(GcsSession, ParameterCheckedAgainstItsEcho) {
  FakeAutopilot ap;
  GcsSession s = connected(ap);
  s.setParam("SIM_GPS_GLITCH_X", 0.0001f);
  auto events = run(s, ap, 0, 0.5);
  ASSERT_EQ(ap.params.size(), 1u);
  EXPECT_EQ(paramName(ap.params[0].param_id), "SIM_GPS_GLITCH_X");
  EXPECT_EQ(ap.params[0].param_type, 9);
  EXPECT_EQ(kinds(events, "param_set"), std::vector<std::string>{"SIM_GPS_GLITCH_X = 0.0001"});

  ap.param_kept = 3;
  s.setParam("DISARM_DELAY", 0);
  events = run(s, ap, 1, 1.5);
  EXPECT_EQ(kinds(events, "command_refused"), std::vector<std::string>{"param DISARM_DELAY = 0: the autopilot kept 3"});

  ap.echo_params = false;
  s.setParam("NO_SUCH_PARAM", 1);
  events = run(s, ap, 2, 9);
  ASSERT_EQ(kinds(events, "command_timeout").size(), 1u);
  EXPECT_NE(kinds(events, "command_timeout")[0].find("is it a parameter of this firmware?"), std::string::npos);
}

TEST(GcsSession, GarbageWrongCrcAndTruncatedFramesAroundAGoodAck) {
  FakeAutopilot ap;
  ap.answer = [](std::uint16_t, int) { return std::optional<std::uint8_t>(); };  // the test answers
  GcsSession s = connected(ap);
  s.arm();
  s.update(0);
  ap.consume(s.takeOutput());
  CommandAck ack{.command = kCmdComponentArmDisarm, .result = 0, .target_system = 255, .target_component = 190};
  Bytes bad = encode(ack, FakeAutopilot::header());
  bad[bad.size() - 1] ^= 0x5A;  // wrong CRC
  Bytes stream = {0x00, 0x13, 0xFD, 0x02, 0x55, 0x7E};  // noise, with a false start byte
  stream.insert(stream.end(), bad.begin(), bad.end());
  const Bytes text = encode(makeStatusText(6, "ArduPilot Ready"), FakeAutopilot::header());
  stream.insert(stream.end(), text.begin(), text.end());
  const Bytes good = encode(ack, FakeAutopilot::header());
  stream.insert(stream.end(), good.begin(), good.end());
  const Bytes truncated(good.begin(), good.begin() + 7);  // a frame cut short: waits for more
  stream.insert(stream.end(), truncated.begin(), truncated.end());
  for (std::size_t i = 0; i < stream.size(); i += 3)  // in 3-byte chunks
    s.receive(std::span(stream).subspan(i, std::min<std::size_t>(3, stream.size() - i)), 0.2);
  const auto events = s.takeEvents();
  EXPECT_EQ(kinds(events, "autopilot_text"), std::vector<std::string>{"INFO: ArduPilot Ready"});
  EXPECT_EQ(kinds(events, "command_ack"), std::vector<std::string>{"arm: ACCEPTED"});
  EXPECT_EQ(kinds(events, "command_refused").size(), 0u);
  EXPECT_EQ(s.parserCounters().bad_crc, 1u);
  EXPECT_GE(s.parserCounters().garbage_bytes, 4u);
  EXPECT_GT(s.parserCounters().frames, 0u);
  EXPECT_TRUE(s.idle());
  // The cut frame's ack never completes; a second one would be stray (nothing in flight).
  s.receive(good, 0.3);
  EXPECT_EQ(s.counters().stray_acks, 1u);
}

TEST(GcsSession, AcksForOtherCommandsOrGroundStationsAreNotOurs) {
  FakeAutopilot ap;
  ap.answer = [](std::uint16_t, int) { return std::optional<std::uint8_t>(); };
  GcsSession s = connected(ap);
  s.arm();
  s.update(0);
  ap.consume(s.takeOutput());
  CommandAck other_cmd{.command = kCmdNavTakeoff, .result = 0, .target_system = 255};
  CommandAck other_gcs{.command = kCmdComponentArmDisarm, .result = 0, .target_system = 200};
  s.receive(encode(other_cmd, FakeAutopilot::header()), 0.1);
  s.receive(encode(other_gcs, FakeAutopilot::header()), 0.1);
  FrameHeader camera = FakeAutopilot::header();
  camera.compid = 100;
  s.receive(encode(CommandAck{.command = kCmdComponentArmDisarm, .result = 0}, camera), 0.1);
  EXPECT_EQ(s.counters().stray_acks, 2u);
  EXPECT_EQ(s.counters().other_system_frames, 1u);
  EXPECT_EQ(s.pending(), std::vector<std::string>{"arm"});
}

TEST(GcsSession, LandedStateAndDisarmFromTheAutopilot) {
  FakeAutopilot ap;
  GcsSession s = connected(ap);
  s.takeEvents();
  s.receive(FakeAutopilot::heartbeat(4, true), 1);
  s.receive(encode(ExtendedSysState{.landed_state = 2}, FakeAutopilot::header()), 1);
  s.receive(FakeAutopilot::heartbeat(9, true), 2);
  s.receive(encode(ExtendedSysState{.landed_state = 1}, FakeAutopilot::header()), 3);
  s.receive(FakeAutopilot::heartbeat(9, false), 3);
  std::vector<std::string> seen;
  for (const GcsEvent& e : s.takeEvents()) seen.push_back(e.kind + " " + e.detail);
  EXPECT_EQ(seen, (std::vector<std::string>{"autopilot_mode GUIDED", "autopilot_armed in GUIDED",
                                            "autopilot_landed_state in_air", "autopilot_mode LAND",
                                            "autopilot_landed_state on_ground", "autopilot_disarmed in LAND"}));
}

}  // namespace
}  // namespace quadsim::mavlink
