// The ardupilot controller against a fake SITL in the test: a UDP client that sends servo
// packets to 127.0.0.1:9002 + 10 instance and reads the JSON answers, as arducopter does.
// Each test has its own instance (ctest runs them in parallel). Nothing here bounds wall time:
// counts are what was waited for.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <thread>

#include "autopilot/ardupilot/ardupilot_controller.h"
#include "engine/core/errors.h"
#include "engine/core/euler.h"
#include "tests/test_support.h"
#include "tests/test_vehicles.h"

namespace quadsim {
namespace {

constexpr double kPhysicsHz = 1200;

// SITL's side: an unbound UDP socket that sends to the physics port, answers read back.
class FakeSitl {
 public:
  explicit FakeSitl(int instance) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    to_.sin_family = AF_INET;
    to_.sin_port = htons(static_cast<uint16_t>(9002 + 10 * instance));
    to_.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    timeval tv{5, 0};  // a lost answer fails the test instead of hanging it
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  }
  ~FakeSitl() { ::close(fd_); }
  void sendBytes(const std::vector<uint8_t>& b) {
    ::sendto(fd_, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&to_), sizeof(to_));
  }
  void sendFrame(uint32_t frame, std::vector<uint16_t> pwm = std::vector<uint16_t>(16, 1000), uint16_t rate = 1200) {
    ServoPacket p;
    p.frame_rate_hz = rate;
    p.frame_count = frame;
    p.pwm_us = std::move(pwm);
    sendBytes(packServoPacket(p));
  }
  std::string receive() {
    char buf[65536];
    const ssize_t n = ::recv(fd_, buf, sizeof(buf), 0);
    return n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string();
  }

 private:
  int fd_;
  sockaddr_in to_{};
};

ArduPilotConfig config(int instance) {
  ArduPilotConfig c;
  c.instance = instance;
  c.timeout_s = 2;  // generous: a loaded machine must not turn a late frame into a timeout
  c.startup_timeout_s = 5;
  c.firmware.clear();
  c.gcs = false;  // the fake SITL here speaks only the JSON link (gcs_session_test.cc has the MAVLink side)
  return c;
}

// The vehicle level at rest, nose north (ENU yaw 90 deg), 1 m east and 2 m north of home.
struct Rig {
  explicit Rig(const ArduPilotConfig& c)
      : controller(c, test::shippedVehicle("iris"), kPhysicsHz, GeodeticPoint{}, 0), sigma(4, 0.0) {
    truth.p_WB = {1, 2, 0.1};
    truth.q_WB = quatFromEuler(0, 0, M_PI / 2);
    samples.imu.fresh = true;
    samples.imu.accel_B_mps2 = {0, 0, 9.80665};
    samples.imu.gyro_B_radps = {0.01, 0.02, 0.03};
  }
  // One frame: the tick the controller is at, then its update.
  void frame(int64_t tick) {
    controller.observeSamples(tick, samples);
    controller.observeTruth(tick, truth, {});
    controller.update(Setpoint{}, Estimate{}, &sigma);
  }
  ArduPilotController controller;
  BodyState truth;
  SensorSamples samples;
  std::vector<double> sigma;
};

nlohmann::json parseAnswer(const std::string& line) {
  EXPECT_EQ(line.front(), '\n');
  EXPECT_EQ(line.back(), '\n');
  return nlohmann::json::parse(line);
}

// GIVEN a SITL that sends M frames, each after the answer to the one before WHEN the
// controller runs M + 1 frames THEN every frame was one exchange, each answer carries the
// state one frame later, in NED/FRD.
TEST(ArduPilotController, LockstepAnswersEachFrameWithTheStateOneFrameLater) {
  constexpr int kFrames = 50;
  Rig rig(config(61));
  std::vector<std::string> answers;
  std::thread sitl([&] {
    FakeSitl f(61);
    for (uint32_t n = 0; n < kFrames; ++n) {
      f.sendFrame(n);
      answers.push_back(f.receive());
    }
    f.sendFrame(kFrames);
  });
  for (int64_t k = 0; k <= kFrames; ++k) rig.frame(k);
  sitl.join();
  const ArduPilotCounters& c = rig.controller.counters();
  EXPECT_EQ(c.link.exchanges, kFrames + 1u);
  EXPECT_EQ(c.servo_packets, kFrames + 1u);
  EXPECT_EQ(c.answers_sent, static_cast<uint64_t>(kFrames));
  EXPECT_EQ(c.link.timeouts, 0u);
  EXPECT_EQ(c.last_frame_count, static_cast<uint32_t>(kFrames));
  ASSERT_EQ(answers.size(), static_cast<size_t>(kFrames));
  for (size_t n = 0; n < answers.size(); ++n) {
    const nlohmann::json j = parseAnswer(answers[n]);
    EXPECT_NEAR(j["timestamp"].get<double>(), static_cast<double>(n + 1) / kPhysicsHz, 1e-12);  // %.12f
  }
  const nlohmann::json j = parseAnswer(answers.back());
  EXPECT_EQ(j["imu"]["accel_body"], nlohmann::json::array({0, 0, -9.80665}));
  EXPECT_EQ(j["imu"]["gyro"], nlohmann::json::array({0.01, -0.02, -0.03}));
  EXPECT_EQ(j["position"], nlohmann::json::array({2, 1, -0.1}));
  for (int i = 0; i < 4; ++i)  // nose north, level: the identity
    EXPECT_NEAR(j["quaternion"][i].get<double>(), i == 0 ? 1 : 0, 1e-9);
  EXPECT_EQ(rig.sigma, std::vector<double>(4, 0.0));  // 1000 µs: idle
}

TEST(ArduPilotController, PwmDrivesTheRotorsThroughTheChannelMap) {
  ArduPilotConfig c = config(62);
  c.channels = {4, 3, 2, 1};
  Rig rig(c);
  std::thread sitl([] {
    FakeSitl f(62);
    std::vector<uint16_t> pwm(16, 0);
    pwm[0] = 1100, pwm[1] = 1200, pwm[2] = 1300, pwm[3] = 1400, pwm[4] = 2000;
    f.sendFrame(0, pwm);
  });
  rig.frame(0);
  sitl.join();
  ASSERT_EQ(rig.sigma.size(), 4u);
  EXPECT_NEAR(rig.sigma[0], 0.4, 1e-12);
  EXPECT_NEAR(rig.sigma[1], 0.3, 1e-12);
  EXPECT_NEAR(rig.sigma[2], 0.2, 1e-12);
  EXPECT_NEAR(rig.sigma[3], 0.1, 1e-12);
  EXPECT_EQ(rig.controller.counters().pwm_max_us, 1400);
  EXPECT_EQ(rig.controller.counters().frames_above_idle, 1u);
}

TEST(ArduPilotController, GarbageAndShortPacketsAreCountedAndIgnored) {
  Rig rig(config(63));
  std::thread sitl([] {
    FakeSitl f(63);
    f.sendBytes({0x1A, 0x48, 3});                 // short, with the 40-byte magic (18458)
    std::vector<uint8_t> foreign(40, 0x55);        // right size, wrong magic
    f.sendBytes(foreign);
    ServoPacket p;
    p.pwm_us.assign(16, 1500);
    std::vector<uint8_t> longer = packServoPacket(p);
    longer.push_back(0);                           // 41 bytes with the 40-byte magic
    f.sendBytes(longer);
    f.sendFrame(0, std::vector<uint16_t>(16, 1250));
  });
  rig.frame(0);
  sitl.join();
  const ArduPilotCounters& c = rig.controller.counters();
  EXPECT_EQ(c.link.wrong_size, 2u);
  EXPECT_EQ(c.link.bad_magic, 1u);
  EXPECT_EQ(c.servo_packets, 1u);
  EXPECT_NEAR(rig.sigma[0], 0.25, 1e-12);  // the good packet's, not the refused 1500
}

TEST(ArduPilotController, AResentFrameGetsTheSameAnswerAgain) {
  Rig rig(config(64));
  std::string first, second;
  std::thread sitl([&] {
    FakeSitl f(64);
    f.sendFrame(0);
    first = f.receive();
    f.sendFrame(0);  // as if the answer had been lost
    second = f.receive();
    f.sendFrame(1);
  });
  rig.frame(0);
  rig.frame(1);
  sitl.join();
  EXPECT_EQ(first, second);
  EXPECT_EQ(rig.controller.counters().resends, 1u);
  EXPECT_EQ(rig.controller.counters().last_frame_count, 1u);
  EXPECT_EQ(rig.controller.counters().link.timeouts, 0u);
}

TEST(ArduPilotController, AFrameRateOtherThanRateHzIsAClearFailure) {
  Rig rig(config(65));
  std::thread sitl([] { FakeSitl(65).sendFrame(0, std::vector<uint16_t>(16, 1000), 400); });
  try {
    rig.frame(0);
    ADD_FAILURE() << "no RuntimeFailure";
  } catch (const RuntimeFailure& e) {
    EXPECT_TRUE(test::contains(e.what(), "SITL steps at 400 Hz")) << e.what();
    EXPECT_TRUE(test::contains(e.what(), "controller.rate_hz is 1200 Hz")) << e.what();
  }
  sitl.join();
}

TEST(ArduPilotController, APeerThatNeverSendsIsAFailureAfterTheStartupTimeout) {
  ArduPilotConfig c = config(66);
  c.startup_timeout_s = 0.1;
  Rig rig(c);
  try {
    rig.frame(0);
    ADD_FAILURE() << "no RuntimeFailure";
  } catch (const RuntimeFailure& e) {
    EXPECT_TRUE(test::contains(e.what(), "no servo packet on udp 127.0.0.1:9662 within 0.1 s")) << e.what();
    EXPECT_TRUE(test::contains(e.what(), "--model JSON:127.0.0.1 -I66")) << e.what();
  }
}

// GIVEN a SITL that sends 3 frames and goes silent WHEN 6 more frames run THEN each is a
// timeout on the failsafe (hold: the last PWM), said once as link_failsafe.
TEST(ArduPilotController, APeerThatGoesSilentPutsEveryFrameOnTheFailsafe) {
  ArduPilotConfig c67 = config(67);
  c67.timeout_s = 0.5;  // 6 silent frames stay within startup_timeout_s: not yet lost
  Rig rig(c67);
  std::thread sitl([] {
    FakeSitl f(67);
    for (uint32_t n = 0; n < 3; ++n) {
      f.sendFrame(n, std::vector<uint16_t>(16, 1300));
      if (n < 2) f.receive();
    }
  });
  for (int64_t k = 0; k < 3; ++k) rig.frame(k);
  sitl.join();
  for (int64_t k = 3; k < 9; ++k) rig.frame(k);
  const ArduPilotCounters& c = rig.controller.counters();
  EXPECT_EQ(c.link.exchanges, 9u);
  EXPECT_EQ(c.link.timeouts, 6u);
  EXPECT_EQ(c.link.failsafe_applied, 6u);
  EXPECT_EQ(rig.controller.linkTotals()->failsafe_exchanges, 6u);
  EXPECT_NEAR(rig.sigma[0], 0.3, 1e-12);  // held
  const std::vector<ControllerEvent> events = rig.controller.takeEvents();
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.front().kind, "link_failsafe");
  EXPECT_TRUE(test::contains(events.front().detail, "no servo packet for frame 4 within 0.5 s: failsafe hold"))
      << events.front().detail;
}

// Through the CLI: nothing on the port -> exit 3 with the reason, every output written.
TEST(ArduPilotRun, NoSitlEndsTheRunWithExit3) {
  ::unsetenv("QUADSIM_ARDUPILOT_DIR");  // quadsim must not start a firmware here
  const std::string out = ::testing::TempDir() + "/ardupilot-no-sitl";
  const test::Result r = test::quadsim({"run", "tests/autopilot/ardupilot_ground.yaml", "--quiet", "--set",
                                        "controller.instance=68", "--set", "controller.startup_timeout_s=0.2",
                                        "--out", out});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_TRUE(test::contains(r.err, "nothing accepted a MAVLink connection on TCP 127.0.0.1:6440 within 0.2 s")) << r.err;
  // Without the ground-station link quadsim waits for the servo packets alone.
  const test::Result r2 = test::quadsim({"run", "tests/autopilot/ardupilot_ground.yaml", "--quiet", "--set",
                                         "controller.instance=68", "--set", "controller.startup_timeout_s=0.2", "--set",
                                         "controller.gcs=false", "--out", out});
  EXPECT_EQ(r2.exit_code, 3) << r2.err;
  EXPECT_TRUE(test::contains(r2.err, "no servo packet on udp 127.0.0.1:9682 within 0.2 s")) << r2.err;
  const nlohmann::json s = nlohmann::json::parse(test::readFile(out + "/summary.json"));
  EXPECT_EQ(s["link"]["servo_packets"], 0);
}

}  // namespace
}  // namespace quadsim

namespace quadsim {
namespace {

// A "firmware" that prints its command line and exits: quadsim says so with its output, exit 3.
TEST(ArduPilotRun, AFirmwareThatExitsAtOnceIsExit3WithItsOutput) {
  test::TempDir dir;
  const std::string fake = dir.str("arducopter");
  test::writeFile(fake, "#!/bin/sh\necho \"fake sitl: $*\"\nexit 1\n");
  ASSERT_EQ(std::system(("chmod +x " + test::shellQuote(fake)).c_str()), 0);
  const test::Result r = test::quadsim({"run", "tests/autopilot/ardupilot_ground.yaml", "--quiet", "--set",
                                        "controller.instance=69", "--set", "controller.firmware=" + fake, "--out",
                                        dir.str("out")});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_TRUE(test::contains(r.err, "exited before it accepted a MAVLink connection on TCP 6450")) << r.err;
  // The command line of the reference: JSON model, instance, wiped parameters, X frame, home, speedup.
  EXPECT_TRUE(test::contains(r.err, "fake sitl: --model JSON:127.0.0.1 -I69 -w --defaults " + dir.str("copter.parm") +
                                        "," + dir.str("copter-X.parm") + " --home 37.618900000,-122.375000000,4.000,90.0"
                                        " --speedup 10"))
      << r.err;
}

}  // namespace
}  // namespace quadsim

namespace quadsim {
namespace {

// GIVEN a SITL silent for startup_timeout_s after two frames WHEN it sends again THEN it was
// given up for lost once (frames then did not wait) and is back: peer_lost, peer_recovered.
// The frames are sent before each update, so no thread is needed.
TEST(ArduPilotController, ALostPeerThatSendsAgainIsRecovered) {
  ArduPilotConfig c = config(60);
  c.timeout_s = 0.05;
  c.startup_timeout_s = 0.2;
  Rig rig(c);
  FakeSitl sitl(60);
  int64_t k = 0;
  for (uint32_t n = 0; n < 2; ++n, ++k) {
    sitl.sendFrame(n);
    rig.frame(k);
  }
  for (int i = 0; i < 1000 && rig.controller.counters().link.peer_lost == 0; ++i, ++k) rig.frame(k);
  ASSERT_EQ(rig.controller.counters().link.peer_lost, 1u);
  const uint64_t timeouts = rig.controller.counters().link.timeouts;
  rig.frame(k++);  // lost: no wait, a timeout on the failsafe
  EXPECT_EQ(rig.controller.counters().link.lost_exchanges, 1u);
  EXPECT_EQ(rig.controller.counters().link.timeouts, timeouts + 1);
  sitl.sendFrame(2, std::vector<uint16_t>(16, 1500));
  // The datagram is on the loopback already; a lost peer is only polled, so give it frames.
  for (int i = 0; i < 1000 && rig.controller.counters().servo_packets < 3; ++i) rig.frame(k++);
  EXPECT_EQ(rig.controller.counters().servo_packets, 3u);
  EXPECT_NEAR(rig.sigma[0], 0.5, 1e-12);
  std::vector<std::string> kinds;
  for (const ControllerEvent& e : rig.controller.takeEvents()) kinds.push_back(e.kind);
  EXPECT_EQ(kinds, (std::vector<std::string>{"link_failsafe", "peer_lost", "peer_recovered"}));
}

}  // namespace
}  // namespace quadsim

namespace quadsim {
namespace {

// The autopilot's ground-station side, on the TCP port quadsim connects to: a listening
// socket (quadsim's connect succeeds from the backlog), then bytes both ways.
class FakeGcsPort {
 public:
  explicit FakeGcsPort(int instance) {
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    const int one = 1;
    ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(5760 + 10 * instance));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&a), sizeof(a)), 0);
    EXPECT_EQ(::listen(listen_fd_, 1), 0);
  }
  ~FakeGcsPort() {
    if (fd_ >= 0) ::close(fd_);
    ::close(listen_fd_);
  }
  void accept() {
    fd_ = ::accept(listen_fd_, nullptr, nullptr);
    ASSERT_GE(fd_, 0);
  }
  void send(const std::vector<uint8_t>& b) { ASSERT_EQ(::send(fd_, b.data(), b.size(), 0), static_cast<ssize_t>(b.size())); }
  // What quadsim sent so far, as frames.
  std::vector<mavlink::Frame> frames() {
    uint8_t buf[4096];
    for (ssize_t n; (n = ::recv(fd_, buf, sizeof(buf), MSG_DONTWAIT)) > 0;)
      parser_.feed(std::span<const uint8_t>(buf, static_cast<size_t>(n)));
    std::vector<mavlink::Frame> out;
    for (mavlink::Frame f; parser_.poll(f);) out.push_back(f);
    return out;
  }

 private:
  int listen_fd_ = -1, fd_ = -1;
  mavlink::Parser parser_;
};

// GIVEN a fake SITL on both ports that says it is ready and accepts everything WHEN the
// timeline gives a goto and a hold THEN quadsim sets FLTMODE_CH, asks for the landed state,
// and sends each as a DO_REPOSITION with latitude/longitude about home, altitude above home
// and the ENU yaw as a heading; the answers come out as events; nothing is refused.
TEST(ArduPilotController, TimelineCommandsGoOverTheGcsLinkAsRepositions) {
  constexpr int kInstance = 59;
  constexpr int kFrames = 240;  // 0.2 s of sim time
  FakeGcsPort port(kInstance);
  ArduPilotConfig c = config(kInstance);
  c.gcs = true;
  Rig rig(c);
  port.accept();
  mavlink::FrameHeader ap;  // the autopilot: system 1, component 1
  ap.sysid = 1;
  ap.compid = 1;
  port.send(mavlink::encode(mavlink::Heartbeat{.custom_mode = 4, .type = 2, .autopilot = 3, .base_mode = 1}, ap));
  port.send(mavlink::encode(mavlink::makeStatusText(6, "ArduPilot Ready"), ap));
  Command go;
  go.kind = Command::Kind::kGoto;
  go.position_m = {10, 20, 5};  // 10 m east, 20 m north
  go.yaw_rad = 0;               // facing east
  go.speed_mps = 3;             // not sent: a warning says so
  rig.controller.command(0, go, Estimate{});
  Command hold;
  hold.kind = Command::Kind::kHold;
  Estimate here;
  here.p_WB = {-3, 0, 2};
  rig.controller.command(0, hold, here);
  std::thread sitl([&] {
    FakeSitl f(kInstance);
    for (uint32_t n = 0; n < kFrames; ++n) {
      f.sendFrame(n);
      f.receive();
    }
    f.sendFrame(kFrames);
  });
  std::vector<mavlink::CommandInt> repositions;
  std::vector<std::string> params;
  std::vector<std::string> events;
  for (int64_t k = 0; k <= kFrames; ++k) {
    rig.frame(k);
    for (const ControllerEvent& e : rig.controller.takeEvents()) events.push_back(e.kind + " " + e.detail);
    for (const mavlink::Frame& f : port.frames()) {
      if (const auto cl = mavlink::decode<mavlink::CommandLong>(f)) {
        port.send(mavlink::encode(mavlink::CommandAck{.command = cl->command, .result = 0, .target_system = 255}, ap));
      } else if (const auto ci = mavlink::decode<mavlink::CommandInt>(f)) {
        repositions.push_back(*ci);
        port.send(mavlink::encode(mavlink::CommandAck{.command = ci->command, .result = 0, .target_system = 255}, ap));
      } else if (const auto ps = mavlink::decode<mavlink::ParamSet>(f)) {
        params.push_back(mavlink::paramName(ps->param_id));
        port.send(mavlink::encode(mavlink::ParamValue{.param_value = ps->param_value, .param_id = ps->param_id,
                                                      .param_type = 9},
                                  ap));
      }
    }
  }
  sitl.join();
  EXPECT_EQ(params, std::vector<std::string>{"FLTMODE_CH"});
  ASSERT_EQ(repositions.size(), 2u);
  const mavlink::CommandInt& g = repositions[0];
  EXPECT_EQ(g.command, mavlink::kCmdDoReposition);
  EXPECT_EQ(g.frame, 6);  // above home
  EXPECT_EQ(g.z, 5.0f);
  EXPECT_EQ(g.param4, 90.0f);  // east is heading 90
  // Home (0, 0): 20 m north = 20 / 110574 deg, 10 m east = 10 / 111320 deg (WGS-84 at the equator).
  EXPECT_NEAR(g.x, 20.0 / 110574.0 * 1e7, 2);
  EXPECT_NEAR(g.y, 10.0 / 111319.5 * 1e7, 2);
  const mavlink::CommandInt& h = repositions[1];
  EXPECT_NEAR(h.x, 0, 1);
  EXPECT_NEAR(h.y, -3.0 / 111319.5 * 1e7, 2);
  EXPECT_EQ(h.z, 2.0f);
  EXPECT_TRUE(std::isnan(h.param4));  // hold keeps the yaw
  const auto has = [&](const std::string& text) {
    return std::find(events.begin(), events.end(), text) != events.end();
  };
  EXPECT_TRUE(has("autopilot_ready \"ArduPilot Ready\": commands go from now on"));
  EXPECT_TRUE(has("autopilot_mode GUIDED"));
  EXPECT_TRUE(has("param_set FLTMODE_CH = 0"));
  EXPECT_TRUE(has("warning goto speed_mps is not sent to ArduPilot: it flies at its own WPNAV_SPEED (cm/s; set it "
                  "with param)"));
  EXPECT_EQ(std::count_if(events.begin(), events.end(),
                          [](const std::string& e) { return e.rfind("command_ack reposition", 0) == 0 ||
                                                            e.rfind("command_ack hold", 0) == 0; }),
            2);
  EXPECT_EQ(rig.controller.linkTotals()->commands_refused, 0u);
  const nlohmann::json j = rig.controller.toJson();
  EXPECT_EQ(j["gcs"]["accepted"], 4);  // stream request, FLTMODE_CH, goto, hold
  EXPECT_EQ(j["gcs"]["pending"], nlohmann::json::array());
}

}  // namespace
}  // namespace quadsim
