// The external controller's acceptance of answers, over an in-memory transport, and
// quadsim-fc's (fc/flight_computer.h) of ASCII states.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "app/scenario/scenario.h"
#include "engine/core/errors.h"
#include "faults/fault_set.h"
#include "fc/flight_computer.h"
#include "fc/rejection_report.h"
#include "hil/external_controller.h"
#include "hil/quadsim_hil.h"
#include "tests/faults/fault_from.h"

namespace quadsim {
namespace {

using Messages = std::vector<std::vector<uint8_t>>;

/// A transport that answers each message sent with what `answer` returns, at once.
class FakeTransport : public Transport {
 public:
  explicit FakeTransport(std::function<Messages(const std::vector<uint8_t>&)> answer)
      : answer_(std::move(answer)) {}
  void send(const uint8_t* data, size_t n) override {
    for (auto& m : answer_(std::vector<uint8_t>(data, data + n))) queue_.push_back(std::move(m));
  }
  Received receive(std::vector<uint8_t>* msg, double /*timeout_s*/) override {
    if (queue_.empty()) return Received::kNothing;
    *msg = std::move(queue_.front());
    queue_.pop_front();
    return Received::kMessage;
  }
  std::string peerName() const override { return "fake"; }

 private:
  std::function<Messages(const std::vector<uint8_t>&)> answer_;
  std::deque<std::vector<uint8_t>> queue_;
};

VehicleConfig quad() {
  VehicleConfig v;
  v.name = "quad";
  v.rotors.resize(4);
  return v;
}

/// "$CMD,<seq_text>,s,s,s,s*CS\r\n"
std::vector<uint8_t> asciiCommand(const std::string& seq_text, double s) {
  char line[QSHL_ASCII_MAX_LINE];
  int n = std::snprintf(line, sizeof(line), "$CMD,%s,%.3f,%.3f,%.3f,%.3f", seq_text.c_str(), s, s, s, s);
  const size_t total = qshl_ascii_finish(line, static_cast<size_t>(n), sizeof(line));
  return std::vector<uint8_t>(line, line + total);
}

uint32_t asciiStateSeq(const std::vector<uint8_t>& m) {
  uint32_t seq = 0;
  double f[10];
  EXPECT_EQ(qshl_ascii_parse_seq(reinterpret_cast<const char*>(m.data()), m.size(), "STA", &seq, f, 10), QSHL_OK);
  return seq;
}

TEST(HilController, AsciiSequenceNumbersThatAreNotPlainU32AreMalformed) {
  LinkConfig cfg;
  cfg.transport = LinkTransport::kSerial;
  cfg.protocol = LinkProtocol::kAscii;
  cfg.device = "fake";
  cfg.startup_timeout_s = 0.2;
  cfg.timeout_s = 0.05;
  auto transport = std::make_unique<FakeTransport>([](const std::vector<uint8_t>& state) {
    const uint32_t seq = asciiStateSeq(state);
    // Before the right answer: a negative, a fractional (1.5 once read as 1) and a
    // too-large sequence number, each with other throttles.
    char fractional[32], plus[32], plain[32];
    std::snprintf(fractional, sizeof(fractional), "%u.5", static_cast<unsigned>(seq));
    std::snprintf(plus, sizeof(plus), "+%u", static_cast<unsigned>(seq));
    std::snprintf(plain, sizeof(plain), "%u", static_cast<unsigned>(seq));
    return Messages{asciiCommand("-5", 0.1), asciiCommand(fractional, 0.2), asciiCommand("4294967296", 0.3),
                    asciiCommand(plus, 0.4), asciiCommand(plain, 0.5)};
  });
  ExternalController ec(cfg, quad(), 1000, std::move(transport));
  for (int64_t tick = 0; tick < 6; tick += 2) {
    ec.observeTruth(tick, BodyState{}, std::vector<double>{0, 0, 0, 0});
    std::vector<double> sigma;
    ec.update(Setpoint{}, Estimate{}, &sigma);
    EXPECT_EQ(sigma, std::vector<double>(4, 0.5));
  }
  EXPECT_EQ(ec.counters().commands_accepted, 3u);
  EXPECT_EQ(ec.counters().bad_count, 12u);
  EXPECT_EQ(ec.counters().timeouts, 0u);
}

TEST(HilFlightComputer, AsciiStatesWhoseSeqIsNotAPlainU32AreRejected) {
  const ScenarioConfig sc = loadScenario(test::sourcePath("tests/hil/hover_external.yaml"));
  FlightComputer fc(sc, LinkProtocol::kAscii);
  auto state = [](const char* seq_text) {
    char line[QSHL_ASCII_MAX_LINE];
    const int n = std::snprintf(line, sizeof(line), "$STA,%s,0.002,0,0,0,0,0,0.1,0,0,0", seq_text);
    const size_t total = qshl_ascii_finish(line, static_cast<size_t>(n), sizeof(line));
    return std::vector<uint8_t>(line, line + total);
  };
  for (const char* bad : {"-5", "1.5", "4294967296", "+1"}) EXPECT_TRUE(fc.answer(state(bad)).empty()) << bad;
  EXPECT_EQ(fc.rejected(), 4u);
  const std::vector<uint8_t> answer = fc.answer(state("1"));
  EXPECT_EQ(std::string(answer.begin(), answer.end()).rfind("$CMD,1,", 0), 0u);
  EXPECT_EQ(fc.answered(), 1u);
}

TEST(HilFlightComputer, RejectionsAreSaidAtOnceThenAtMostOnceASecond) {
  RejectionReport report;
  // The first at once; more within the second are held; after it, one line with them all.
  EXPECT_EQ(report.update(0, "", 0.0, false), std::nullopt);
  EXPECT_EQ(report.update(1, "16 bytes, a", 10.0, false),
            "quadsim-fc: 1 message(s) rejected (1 in all), the last: 16 bytes, a");
  EXPECT_EQ(report.update(2, "16 bytes, b", 10.5, false), std::nullopt);
  EXPECT_EQ(report.update(40, "16 bytes, c", 10.99, false), std::nullopt);
  EXPECT_EQ(report.update(41, "16 bytes, d", 11.0, false),
            "quadsim-fc: 40 message(s) rejected (41 in all), the last: 16 bytes, d");
  EXPECT_EQ(report.update(41, "16 bytes, d", 13.0, false), std::nullopt);  // nothing new
  // At the end, whatever is left, however soon.
  EXPECT_EQ(report.update(43, "16 bytes, e", 13.1, false),
            "quadsim-fc: 2 message(s) rejected (43 in all), the last: 16 bytes, e");
  EXPECT_EQ(report.update(44, "16 bytes, f", 13.2, true),
            "quadsim-fc: 1 message(s) rejected (44 in all), the last: 16 bytes, f");
}

TEST(HilSequence, LockstepAcceptsEveryAnswerAcrossTheWrap) {
  SequenceFilter f;
  uint32_t current = 0xFFFFFFF0u;
  for (int i = 0; i < 40; ++i, ++current) {  // ... 0xFFFFFFFF, 0, 1, ... 23
    ASSERT_EQ(f.check(current, current, true, true), SeqVerdict::kAccept) << current;
    f.accept(current);
    // The same answer again, or the previous one's, is a duplicate; the next, never sent.
    EXPECT_EQ(f.check(current, current, true, false), SeqVerdict::kDuplicate) << current;
    if (i > 0) {
      EXPECT_EQ(f.check(current - 1, current, true, false), SeqVerdict::kDuplicate) << current;
    }
    EXPECT_EQ(f.check(current + 1, current, true, true), SeqVerdict::kReordered) << current;
  }
  EXPECT_EQ(f.check(0xFFFFFFFFu, 24, true, false), SeqVerdict::kDuplicate);
  EXPECT_EQ(f.check(0xFFFFFFFFu - 200, 24, true, true), SeqVerdict::kLate);  // beyond the window
}

TEST(HilSequence, FreeRunningTakesNewerAndRejectsOlderAcrossTheWrap) {
  SequenceFilter f;
  f.accept(0xFFFFFFFEu);
  EXPECT_EQ(f.check(1, 3, false, true), SeqVerdict::kAccept);  // newer: 0xFFFFFFFE + 3
  f.accept(1);
  EXPECT_EQ(f.check(0xFFFFFFFFu, 3, false, true), SeqVerdict::kReordered);  // older than 1
  EXPECT_EQ(f.check(0, 3, false, true), SeqVerdict::kReordered);
  EXPECT_EQ(f.check(1, 3, false, true), SeqVerdict::kDuplicate);
  EXPECT_EQ(f.check(3, 3, false, true), SeqVerdict::kAccept);
  EXPECT_EQ(f.check(4, 3, false, true), SeqVerdict::kReordered);  // never sent
}

TEST(HilSequence, SeqZeroIsNoDuplicateBeforeItWasAccepted) {
  // recent answers started zeroed: seq 0 looked accepted already.
  SequenceFilter f;
  f.accept(0xFFFFFFFFu);
  EXPECT_EQ(f.check(0, 0, true, true), SeqVerdict::kAccept);
  SequenceFilter g;
  g.accept(5);
  EXPECT_EQ(g.check(0, 6, false, true), SeqVerdict::kReordered);
}

/// Framed: answers the n-th state (n = 1, 2, ...) with 0.6 on every motor when
/// answers(n), otherwise stays silent.
std::unique_ptr<FakeTransport> answeringWhen(std::function<bool(int)> answers) {
  auto count = std::make_shared<int>(0);
  return std::make_unique<FakeTransport>([count, answers](const std::vector<uint8_t>& m) {
    qshl_state s;
    if (qshl_parse_state(m.data(), m.size(), &s) != QSHL_OK || !answers(++*count)) return Messages{};
    qshl_command c{};
    c.seq = s.seq;
    c.n_motors = 4;
    for (int i = 0; i < 4; ++i) c.sigma[i] = 0.6f;
    std::vector<uint8_t> out(qshl_command_bytes(4));
    qshl_pack_command(&c, out.data(), out.size());
    return Messages{out};
  });
}

/// Answers the first `answers` states, then nothing.
std::unique_ptr<FakeTransport> fallsSilentAfter(int answers) {
  return answeringWhen([answers](int n) { return n <= answers; });
}

TEST(HilController, ALockstepPeerSilentForTheStartupTimeoutIsGivenUpForLost) {
  LinkConfig cfg;
  cfg.protocol = LinkProtocol::kFramed;
  cfg.timeout_s = 0.01;
  cfg.startup_timeout_s = 0.1;
  ExternalController ec(cfg, quad(), 1000, fallsSilentAfter(3));
  // 1000 exchanges with a peer dead after 3: waiting out each would take 10 s.
  for (int exchange = 0; exchange < 1000; ++exchange) {
    ec.observeTruth(2 * exchange, BodyState{}, std::vector<double>{0, 0, 0, 0});
    std::vector<double> sigma;
    ec.update(Setpoint{}, Estimate{}, &sigma);  // never throws: silence is not fatal
  }
  const LinkCounters& c = ec.counters();
  EXPECT_EQ(c.commands_accepted, 3u);
  EXPECT_EQ(c.peer_lost, 1u);
  // At most 0.1 s / 0.01 s = 10 waited-out timeouts (each adds at least 0.01 s to the
  // silence, and 0.1 s of it is lost; fewer when the machine is slow), then the rest sent
  // without waiting.
  EXPECT_GT(c.lost_exchanges, 900u);
  EXPECT_GE(c.timeouts - c.lost_exchanges, 1u);
  EXPECT_LE(c.timeouts - c.lost_exchanges, 10u);
  EXPECT_EQ(c.timeouts, 997u);
  EXPECT_EQ(c.failsafe_applied, 997u);
}

TEST(HilController, ALostPeerThatAnswersAgainIsWaitedForAgain) {
  LinkConfig cfg;
  cfg.protocol = LinkProtocol::kFramed;
  cfg.timeout_s = 0.01;
  cfg.startup_timeout_s = 0.1;
  // Answers states 1-3, is silent for states 4-60 (past the 0.1 s: given up for lost), then
  // answers every state again.
  ExternalController ec(cfg, quad(), 1000, answeringWhen([](int n) { return n <= 3 || n > 60; }));
  for (int exchange = 0; exchange < 100; ++exchange) {
    ec.observeTruth(2 * exchange, BodyState{}, std::vector<double>{0, 0, 0, 0});
    std::vector<double> sigma;
    ec.update(Setpoint{}, Estimate{}, &sigma);
  }
  const LinkCounters& c = ec.counters();
  EXPECT_EQ(c.peer_lost, 1u);
  EXPECT_GT(c.lost_exchanges, 0u);
  // State 61's answer was not waited for (lost) and arrives late; from state 62 on,
  // lockstep waits again and every answer is accepted.
  EXPECT_EQ(c.late, 1u);
  EXPECT_EQ(c.commands_accepted, 3u + 39u);
}

std::vector<std::string> kinds(const std::vector<ControllerEvent>& events) {
  std::vector<std::string> out;
  for (const ControllerEvent& e : events) out.push_back(e.kind);
  return out;
}

TEST(HilControllerEvents, FailsafeLostAndRecoveredAreEventsWithTheirDetail) {
  LinkConfig cfg;
  cfg.protocol = LinkProtocol::kFramed;
  cfg.timeout_s = 0.01;
  cfg.startup_timeout_s = 0.1;
  // GIVEN a peer that answers states 1-3, is silent for 4-60 (given up for lost after
  // 0.1 s), then answers again.
  ExternalController ec(cfg, quad(), 1000, answeringWhen([](int n) { return n <= 3 || n > 60; }));
  std::vector<ControllerEvent> events;
  std::vector<int> at_exchange;
  for (int exchange = 1; exchange <= 100; ++exchange) {
    ec.observeTruth(2 * exchange, BodyState{}, std::vector<double>{0, 0, 0, 0});
    std::vector<double> sigma;
    ec.update(Setpoint{}, Estimate{}, &sigma);
    for (ControllerEvent& e : ec.takeEvents()) {
      events.push_back(std::move(e));
      at_exchange.push_back(exchange);
    }
  }
  // THEN one failsafe stretch (it goes on through the lost period), one loss, one recovery.
  ASSERT_EQ(kinds(events), (std::vector<std::string>{"link_failsafe", "peer_lost", "peer_recovered"}));
  EXPECT_EQ(at_exchange[0], 4);
  EXPECT_EQ(events[0].detail, "no answer to state 4 within 0.01 s: failsafe hold");
  EXPECT_TRUE(events[1].detail.find("peer fake sent no accepted answer for 0.1 s") == 0) << events[1].detail;
  EXPECT_NE(events[1].detail.find("on the failsafe (hold)"), std::string::npos) << events[1].detail;
  EXPECT_EQ(at_exchange[2], 62);  // the late answer to state 61 is read at the next exchange
  EXPECT_EQ(events[2].detail, "peer fake answers again, after " + std::to_string(ec.counters().lost_exchanges) +
                                  " exchanges given up for lost");
  // The totals the link metrics are made of: 42 answered, the other 58 on the failsafe.
  const std::optional<LinkTotals> totals = ec.linkTotals();
  ASSERT_TRUE(totals.has_value());
  EXPECT_EQ(totals->exchanges, 100u);
  EXPECT_EQ(totals->failsafe_exchanges, 58u);
  EXPECT_EQ(totals->timeouts, 58u);
}

TEST(HilControllerEvents, AFreeRunningPeerSilentForTheStartupTimeoutIsLostThenRecovered) {
  LinkConfig cfg;
  cfg.protocol = LinkProtocol::kFramed;
  cfg.lockstep = false;
  cfg.timeout_s = 0.001;
  cfg.startup_timeout_s = 0.02;
  // GIVEN a free-running peer that answers states 1-3, is silent for 4-30, then answers
  // again, and at least 2 ms between exchanges (so states 4-30 span at least 54 ms).
  ExternalController ec(cfg, quad(), 1000, answeringWhen([](int n) { return n <= 3 || n > 30; }));
  std::vector<ControllerEvent> events;
  for (int exchange = 1; exchange <= 40; ++exchange) {
    ec.observeTruth(2 * exchange, BodyState{}, std::vector<double>{0, 0, 0, 0});
    std::vector<double> sigma;
    ec.update(Setpoint{}, Estimate{}, &sigma);
    for (ControllerEvent& e : ec.takeEvents()) events.push_back(std::move(e));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  // THEN the failsafe at exchange 2 (free-running reads the answer to state 2 only at
  // exchange 3, 2 ms later, past timeout_s), then at the silence, the loss, the recovery.
  ASSERT_EQ(kinds(events),
            (std::vector<std::string>{"link_failsafe", "link_failsafe", "peer_lost", "peer_recovered"}));
  EXPECT_EQ(events[0].detail, "no answer for more than 0.001 s: failsafe hold");
  EXPECT_EQ(events[2].detail,
            "peer fake sent no accepted answer for 0.02 s (startup_timeout_s); on the failsafe (hold) until it answers");
  EXPECT_EQ(ec.counters().peer_lost, 1u);
  EXPECT_TRUE(events[3].detail.find("peer fake answers again, after ") == 0) << events[3].detail;
}

TEST(HilControllerEvents, EveryAnswerRefusedIsSaidOnceWithWhatArrived) {
  LinkConfig cfg;
  cfg.protocol = LinkProtocol::kFramed;
  cfg.startup_timeout_s = 0.3;
  // GIVEN a raw peer on a framed link: five 16-byte commands for every state it gets.
  ExternalController ec(cfg, quad(), 1000, std::make_unique<FakeTransport>([](const std::vector<uint8_t>&) {
                          return Messages(5, std::vector<uint8_t>(16, 0));
                        }));
  ec.observeTruth(0, BodyState{}, std::vector<double>{0, 0, 0, 0});
  std::vector<double> sigma;
  std::string error;
  try {
    ec.update(Setpoint{}, Estimate{}, &sigma);
  } catch (const RuntimeFailure& e) {
    error = e.what();
  }
  // THEN the run's error says what came instead of "never answered", and so did one
  // warning, as soon as five had been refused.
  const std::string framed = std::to_string(qshl_command_bytes(4));
  EXPECT_TRUE(error.find("HIL peer fake answers, but ") == 0) << error;
  EXPECT_NE(error.find("datagrams refused: 16 bytes, expected " + framed + " (truncated): is the peer speaking raw?"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("no answer accepted within 0.3 s"), std::string::npos) << error;
  const std::vector<ControllerEvent> events = ec.takeEvents();
  ASSERT_EQ(kinds(events), std::vector<std::string>{"warning"});
  EXPECT_EQ(events[0].detail,
            "peer fake answers, but 5 of 5 datagrams refused: 16 bytes, expected " + framed +
                " (truncated): is the peer speaking raw?");
}

/// Framed, each state answered with sigma = (seq % 100) / 100 on every motor; with
/// `stale_every` > 0, every stale_every-th state is preceded by a late copy of the answer
/// to the state before (as a slow peer or a start-up resend would make).
std::unique_ptr<FakeTransport> framedPeer(int stale_every) {
  auto previous = std::make_shared<std::vector<uint8_t>>();
  return std::make_unique<FakeTransport>([previous, stale_every](const std::vector<uint8_t>& m) {
    qshl_state s;
    if (qshl_parse_state(m.data(), m.size(), &s) != QSHL_OK) return Messages{};
    qshl_command c{};
    c.seq = s.seq;
    c.n_motors = 4;
    for (int i = 0; i < 4; ++i) c.sigma[i] = static_cast<float>(s.seq % 100) / 100.0f;
    std::vector<uint8_t> out(qshl_command_bytes(4));
    qshl_pack_command(&c, out.data(), out.size());
    Messages answers;
    if (stale_every > 0 && s.seq % static_cast<uint32_t>(stale_every) == 0 && !previous->empty())
      answers.push_back(*previous);
    answers.push_back(out);
    *previous = out;
    return answers;
  });
}

std::vector<double> commandsWithLinkFaults(int stale_every, LinkCounters* counters) {
  LinkConfig cfg;
  cfg.protocol = LinkProtocol::kFramed;
  cfg.timeout_s = 0.05;
  const VehicleConfig v = test::quadVehicle();
  FaultSet faults(v, 7, 0.001);
  faults.activate(test::faultFrom("{link: true, kind: loss, pct: 20}"), 0);
  faults.activate(test::faultFrom("{link: true, kind: corrupt, pct: 10}"), 0);
  ExternalController ec(cfg, v, 1000, framedPeer(stale_every));
  ec.attachFaults(&faults);
  std::vector<double> out;
  for (int64_t tick = 0; tick < 1000; tick += 2) {
    ec.observeTruth(tick, BodyState{}, std::vector<double>{0, 0, 0, 0});
    std::vector<double> sigma;
    ec.update(Setpoint{}, Estimate{}, &sigma);
    out.push_back(sigma[0]);
  }
  *counters = ec.counters();
  return out;
}

TEST(HilControllerEvents, AnswersRefusedBecauseAFaultCorruptedThemAreNoPeerWarning) {
  LinkConfig cfg;
  cfg.protocol = LinkProtocol::kFramed;
  cfg.timeout_s = 0.05;
  const VehicleConfig v = test::quadVehicle();
  FaultSet faults(v, 7, 0.001);
  // GIVEN every answer corrupted from tick 10 on (the scenario's fault, not the peer's).
  faults.activate(test::faultFrom("{link: true, kind: corrupt, pct: 100}"), 10);
  ExternalController ec(cfg, v, 1000, framedPeer(0));
  ec.attachFaults(&faults);
  std::vector<ControllerEvent> events;
  for (int64_t tick = 0; tick < 100; tick += 2) {
    ec.observeTruth(tick, BodyState{}, std::vector<double>{0, 0, 0, 0});
    std::vector<double> sigma;
    ec.update(Setpoint{}, Estimate{}, &sigma);
    for (ControllerEvent& e : ec.takeEvents()) events.push_back(std::move(e));
  }
  // THEN one failsafe stretch, said to be the fault's, and no "every datagram refused".
  EXPECT_EQ(ec.counters().injected_corrupt, 45u);
  ASSERT_EQ(kinds(events), std::vector<std::string>{"link_failsafe"});
  EXPECT_EQ(events[0].detail, "the answer to state 6 was removed by a link fault: failsafe hold");
}

TEST(HilController, LinkFaultsAreDecidedPerAnswerNotPerArrival) {
  // GIVEN the same lockstep exchanges with 20 % loss and 10 % corruption, once with and
  // once without stale extra answers arriving now and then (which wall-clock timing
  // decides in a real run), THEN the commands applied are the same.
  LinkCounters plain, with_stale;
  const std::vector<double> a = commandsWithLinkFaults(0, &plain);
  const std::vector<double> b = commandsWithLinkFaults(7, &with_stale);
  EXPECT_EQ(a, b);
  EXPECT_GT(plain.injected_loss, 50u);
  EXPECT_GT(plain.injected_corrupt, 10u);
  EXPECT_GT(with_stale.duplicate + with_stale.late + with_stale.injected_loss, plain.injected_loss);
}

}  // namespace
}  // namespace quadsim
