// The HIL link end to end: quadsim flying with quadsim-fc (UDP raw and framed, pty framed
// and ASCII), with an independent raw client written here, through injected loss and
// corruption, against a silent peer and against a peer that sends every kind of bad packet.
// Every socket binds port 0 (a free port), so the tests run in parallel.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "hil/quadsim_hil.h"
#include "tests/test_support.h"

extern char** environ;

namespace quadsim {
namespace {

using test::quadsim;
using test::readFile;
using test::TempDir;

const std::string kHover = "tests/hil/hover_external.yaml";
const std::string kRawHover = "tests/hil/raw_pd_hover.yaml";

/// A child process (quadsim-fc), killed if still running when the test ends. Nothing here
/// bounds how long it may take: quadsim-fc ends by itself (after quadsim's end-of-run
/// message, or --idle-exit-s of silence), and ctest's timeout is the guard against a hang.
class Child {
 public:
  /// With `stderr_path`, its stderr goes to that file.
  explicit Child(std::vector<std::string> args, const std::string& stderr_path = "") {
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (!stderr_path.empty())
      posix_spawn_file_actions_addopen(&actions, 2, stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Child() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  /// Its exit code (128 + signal if killed), waiting for it to end; -1 if it never started.
  int wait() {
    if (pid_ > 0) reap(0);
    return exit_code_;
  }
  /// Whether it has ended (reaping it if so).
  bool ended() {
    if (pid_ > 0) reap(WNOHANG);
    return pid_ <= 0;
  }
  bool started() const { return pid_ > 0 || exit_code_ != -1; }

 private:
  void reap(int options) {
    int status = 0;
    if (waitpid(pid_, &status, options) != pid_) return;
    pid_ = -1;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  pid_t pid_ = -1;
  int exit_code_ = -1;
};

/// The first line of `path` once `writer` has written it; "" if `writer` ended first.
std::string waitForFile(const std::string& path, Child& writer) {
  for (;;) {
    const bool ended = writer.ended();  // before the read: a last write is not missed
    std::string text = readFile(path);
    if (!text.empty()) return text.substr(0, text.find('\n'));  // written whole (renamed into place)
    if (ended) return "";
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

nlohmann::json summaryOf(const TempDir& dir) {
  return nlohmann::json::parse(readFile(dir.path() / "run" / "summary.json"));
}

/// Starts quadsim-fc for `scenario` over UDP or a pty; returns the port or pty path.
std::string startFc(const TempDir& dir, const std::string& scenario, const std::string& link,
                    bool pty, std::unique_ptr<Child>* fc) {
  std::vector<std::string> args = {QUADSIM_FC_BINARY, "--scenario",
                                   std::string(QUADSIM_SOURCE_DIR) + "/" + scenario, "--set",
                                   "controller=" + link, "--port-file", dir.str("port"), "--quiet"};
  if (pty) {
    args.push_back("--pty");
  } else {
    args.insert(args.end(), {"--bind", "127.0.0.1:0"});
  }
  *fc = std::make_unique<Child>(args);
  return waitForFile(dir.str("port"), **fc);
}

/// Flies `scenario` with quadsim-fc over UDP in `protocol`, extra --set assignments after.
test::Result flyWithFc(const TempDir& dir, const std::string& scenario, const std::string& protocol,
                       const std::vector<std::string>& sets = {}) {
  const std::string link = "{type: external, link: {protocol: " + protocol + ", peer: \"127.0.0.1:9\"}}";
  std::unique_ptr<Child> fc;
  const std::string port = startFc(dir, scenario, link, false, &fc);
  EXPECT_FALSE(port.empty()) << "quadsim-fc did not start";
  std::vector<std::string> args = {"run", scenario, "--quiet", "--out", dir.str("run"),
                                   "--set", "controller.link.protocol=" + protocol,
                                   "--set", "controller.link.peer=127.0.0.1:" + port};
  for (const std::string& s : sets) args.insert(args.end(), {"--set", s});
  const test::Result r = quadsim(args);
  EXPECT_EQ(fc->wait(), 0) << "quadsim-fc did not end cleanly";
  return r;
}

TEST(HilLink, QuadsimFcFliesTheHoverOverUdpFramed) {
  TempDir dir;
  const test::Result r = flyWithFc(dir, kHover, "framed");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json link = summaryOf(dir)["link"];
  // GIVEN a clean loopback link, THEN every exchange is answered, nothing dropped.
  EXPECT_EQ(link["timeouts"], 0);
  EXPECT_EQ(link["dropped_total"], 0);
  EXPECT_EQ(link["commands_accepted"], link["exchanges"]);
  EXPECT_GT(link["exchanges"].get<int>(), 7000);  // 500 Hz until disarmed after landing
}

TEST(HilLink, QuadsimFcFliesTheHoverOverUdpRawAndLockstepIsDeterministic) {
  TempDir a, b;
  const test::Result ra = flyWithFc(a, kHover, "raw");
  const test::Result rb = flyWithFc(b, kHover, "raw");
  EXPECT_EQ(ra.exit_code, 0) << ra.err;
  EXPECT_EQ(rb.exit_code, 0) << rb.err;
  EXPECT_EQ(readFile(a.path() / "run" / "log.csv"), readFile(b.path() / "run" / "log.csv"));
  EXPECT_EQ(readFile(a.path() / "run" / "events.csv"), readFile(b.path() / "run" / "events.csv"));
  EXPECT_EQ(summaryOf(a)["link"]["dropped_total"], 0);
}

void flyOverPty(const std::string& protocol) {
  TempDir dir;
  const std::string fc_link =
      "{type: external, link: {transport: serial, protocol: " + protocol + ", device: /dev/null}}";
  std::unique_ptr<Child> fc;
  const std::string pty = startFc(dir, kHover, fc_link, true, &fc);
  ASSERT_EQ(pty.rfind("/dev/pts/", 0), 0u) << pty;
  const test::Result r = quadsim(
      {"run", kHover, "--quiet", "--out", dir.str("run"), "--set",
       "controller={type: external, link: {transport: serial, protocol: " + protocol + ", device: \"" + pty +
           "\", baud: 921600, startup_timeout_s: 20, timeout_s: 2}}"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(fc->wait(), 0);
  const nlohmann::json link = summaryOf(dir)["link"];
  EXPECT_EQ(link["timeouts"], 0);
  EXPECT_EQ(link["dropped_total"], 0);
  EXPECT_EQ(link["garbage_bytes"], 0);
}

TEST(HilLink, QuadsimFcFliesTheHoverOverAPtyFramed) { flyOverPty("framed"); }
TEST(HilLink, QuadsimFcFliesTheHoverOverAPtyAscii) { flyOverPty("ascii"); }

// ---- A raw-protocol client that shares no code with quadsim ----

/// Reads the 9 little-endian float32 of the FlightGear rig's layout with plain memcpy
/// (the test machine is little-endian, checked below) and answers 4 float32 throttles.
/// Its PD: altitude (z, vz from differences) -> collective thrust; roll, pitch, yaw ->
/// torques; the fg_quad + frame map (vehicles/fg_quad.yaml: tau_x = l (F2 - F4),
/// tau_y = l (F3 - F1), tau_z = kappa (F1 - F2 + F3 - F4)) inverted for the four forces;
/// F = kf (1000 sigma)^2 inverted for sigma.
void rawPdClient(int fd, std::atomic<bool>* stop, std::atomic<int>* answered) {
  constexpr double m = 1.2, g = 9.80665, l = 0.25, kappa = 0.01, kf = 5.884e-6;
  constexpr double Ixx = 0.05, Iyy = 0.05, Izz = 0.1, z_ref = 2.0, dt = 1.0 / 500;
  double z_prev = 0;
  bool first = true;
  while (!stop->load()) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 50) <= 0) continue;
    unsigned char in[64];
    sockaddr_in from{};
    socklen_t len = sizeof(from);
    const ssize_t n = recvfrom(fd, in, sizeof(in), 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n != 36) continue;
    float s[9];
    std::memcpy(s, in, 36);
    const double roll = s[0], pitch = s[1], yaw = s[2], z = s[5], p_rate = s[6], q_rate = s[7], r_rate = s[8];
    const double vz = first ? 0 : (z - z_prev) / dt;
    z_prev = z;
    first = false;
    const double Fz = m * (g + 4.0 * (z_ref - z) - 4.0 * vz) / (std::cos(roll) * std::cos(pitch));
    const double tx = Ixx * (-36 * roll - 12 * p_rate);
    const double ty = Iyy * (-36 * pitch - 12 * q_rate);
    const double tz = Izz * (-4 * yaw - 4 * r_rate);
    const double a = Fz / 4;
    const double F[4] = {a - ty / (2 * l) + tz / (4 * kappa), a + tx / (2 * l) - tz / (4 * kappa),
                         a + ty / (2 * l) + tz / (4 * kappa), a - tx / (2 * l) - tz / (4 * kappa)};
    float sigma[4];
    for (int i = 0; i < 4; ++i)
      sigma[i] = static_cast<float>(std::clamp(std::sqrt(std::max(F[i], 0.0) / kf) / 1000, 0.0, 1.0));
    unsigned char out[16];
    std::memcpy(out, sigma, 16);
    sendto(fd, out, 16, 0, reinterpret_cast<sockaddr*>(&from), len);
    ++*answered;
  }
}

/// A UDP socket on 127.0.0.1 and a free port.
int boundSocket(uint16_t* port) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a));
  socklen_t len = sizeof(a);
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  *port = ntohs(a.sin_port);
  return fd;
}

TEST(HilLink, AnIndependentRawClientHoldsTwoMetres) {
  const uint32_t one = 1;
  unsigned char first_byte;
  std::memcpy(&first_byte, &one, 1);
  ASSERT_EQ(first_byte, 1) << "the client's memcpy decoding assumes a little-endian host";
  uint16_t port = 0;
  const int fd = boundSocket(&port);
  std::atomic<bool> stop{false};
  std::atomic<int> answered{0};
  std::thread client(rawPdClient, fd, &stop, &answered);
  TempDir dir;
  const test::Result r = quadsim({"run", kRawHover, "--quiet", "--out", dir.str("run"), "--set",
                                  "controller.link.peer=127.0.0.1:" + std::to_string(port)});
  stop = true;
  client.join();
  close(fd);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(answered.load(), 5001);  // 10 s at 500 Hz, both ends included
  // THEN the last log row is 2 m up, close above the start.
  const std::string log = readFile(dir.path() / "run" / "log.csv");
  const std::string last = log.substr(log.rfind('\n', log.size() - 2) + 1);
  std::vector<double> v;
  std::stringstream row(last);
  for (std::string cell; std::getline(row, cell, ',');) v.push_back(std::stod(cell));
  ASSERT_GE(v.size(), 4u);
  EXPECT_NEAR(v[3], 2.0, 0.05) << last;  // pos_z_m
  EXPECT_LT(std::hypot(v[1], v[2]), 0.2) << last;
}

TEST(HilLink, LossAndCorruptionAreCountedAsInjectedAndTheFlightCompletes) {
  TempDir dir;
  const test::Result r = flyWithFc(
      dir, kHover, "framed",
      {"timeline=[{at_s: 0, arm: true}, {at_s: 1, takeoff: {altitude_m: 3}}, {at_s: 10, land: {}},"
       " {at_s: 0, fault: {link: true, kind: loss, pct: 20}},"
       " {at_s: 0, fault: {link: true, kind: corrupt, pct: 1}}]"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json link = summaryOf(dir)["link"];
  const int exchanges = link["exchanges"], lost = link["injected"]["loss"], corrupt = link["injected"]["corrupt"];
  // 20 % of the answers lost, 1 % of the rest corrupted (binomial: 5 sigma bounds).
  EXPECT_NEAR(lost, 0.2 * exchanges, 5 * std::sqrt(0.16 * exchanges));
  EXPECT_NEAR(corrupt, 0.008 * exchanges, 5 * std::sqrt(0.008 * exchanges) + 1);
  EXPECT_GT(corrupt, 0);
  // Every corrupted answer was dropped: a bad CRC, or a bad length when the flipped byte
  // was the length field's; every lost or corrupted one ended its exchange on the
  // failsafe; the rest were accepted.
  const nlohmann::json d = link["dropped"];
  EXPECT_EQ(d["bad_crc"].get<int>() + d["truncated"].get<int>() + d["oversized"].get<int>(), corrupt);
  EXPECT_EQ(link["dropped_total"], corrupt);
  EXPECT_EQ(link["timeouts"], lost + corrupt);
  EXPECT_EQ(link["failsafe_applied"], lost + corrupt);
  EXPECT_EQ(link["commands_accepted"].get<int>(), exchanges - lost - corrupt);
}

TEST(HilLink, ALockstepFlightWithLossAndCorruptionIsByteIdenticalAcrossReruns) {
  const std::vector<std::string> faults = {
      "timeline=[{at_s: 0, arm: true}, {at_s: 1, takeoff: {altitude_m: 3}}, {at_s: 10, land: {}},"
      " {at_s: 0, fault: {link: true, kind: loss, pct: 20}},"
      " {at_s: 0, fault: {link: true, kind: corrupt, pct: 5}}]"};
  TempDir a, b;
  const test::Result ra = flyWithFc(a, kHover, "framed", faults);
  const test::Result rb = flyWithFc(b, kHover, "framed", faults);
  EXPECT_EQ(ra.exit_code, 0) << ra.err;
  EXPECT_EQ(rb.exit_code, 0) << rb.err;
  EXPECT_GT(summaryOf(a)["link"]["injected"]["loss"].get<int>(), 0);
  EXPECT_EQ(readFile(a.path() / "run" / "log.csv"), readFile(b.path() / "run" / "log.csv"));
  EXPECT_EQ(readFile(a.path() / "run" / "events.csv"), readFile(b.path() / "run" / "events.csv"));
}

TEST(HilLink, ASilentPeerEndsTheRunWithExit3WithinTheStartupTimeout) {
  uint16_t port = 0;
  const int fd = boundSocket(&port);  // bound, never answers
  TempDir dir;
  const test::Result r = quadsim({"run", kHover, "--quiet", "--out", dir.str("run"), "--set",
                                  "controller.link.peer=127.0.0.1:" + std::to_string(port), "--set",
                                  "controller.link.startup_timeout_s=0.5"});
  close(fd);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("HIL peer udp 127.0.0.1:" + std::to_string(port) + " never answered within 0.5 s"),
            std::string::npos)
      << r.err;
  // The outputs are written, as for a diverged run: the error and the link's counters.
  const nlohmann::json summary = summaryOf(dir);
  EXPECT_EQ(summary["exit_code"], 3);
  EXPECT_EQ(summary["status"], "error");
  EXPECT_NE(summary["error"].get<std::string>().find("never answered within 0.5 s"), std::string::npos);
  EXPECT_EQ(summary["link"]["exchanges"], 1);
  EXPECT_EQ(summary["link"]["commands_accepted"], 0);
  // What was waited for, counted: the first state and its start-up resends, one per 0.25 s
  // of silence (hil/external_controller.cc kStartupResend_s). Each resend comes at least
  // 0.25 s after the one before and only while less than 0.5 s has passed, so a wait that
  // ended at its 0.5 s sent at most 1 + 2 states; a longer wait would have sent more.
  EXPECT_GE(summary["link"]["states_sent"].get<int>(), 2);
  EXPECT_LE(summary["link"]["states_sent"].get<int>(), 3);
}

// ---- A peer that answers each state with every kind of bad packet, then the good one ----

void evilFramedPeer(int fd, std::atomic<bool>* stop, std::atomic<int>* states) {
  std::vector<uint8_t> previous;
  while (!stop->load()) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 50) <= 0) continue;
    uint8_t in[QSHL_MAX_MESSAGE_BYTES];
    sockaddr_in from{};
    socklen_t len = sizeof(from);
    const ssize_t n = recvfrom(fd, in, sizeof(in), 0, reinterpret_cast<sockaddr*>(&from), &len);
    qshl_state s;
    if (n <= 0 || qshl_parse_state(in, static_cast<size_t>(n), &s) != QSHL_OK) continue;
    ++*states;
    auto send = [&](const std::vector<uint8_t>& m) {
      sendto(fd, m.data(), m.size(), 0, reinterpret_cast<sockaddr*>(&from), len);
    };
    auto reCrc = [](std::vector<uint8_t> m) {
      uint8_t* end = m.data() + m.size() - 4;
      qshl_put_crc(m.data(), &end);
      return m;
    };
    qshl_command c{};
    c.seq = s.seq;
    c.n_motors = 4;
    for (int i = 0; i < 4; ++i) c.sigma[i] = 0.6f;
    std::vector<uint8_t> good(qshl_command_bytes(4));
    qshl_pack_command(&c, good.data(), good.size());

    send(std::vector<uint8_t>(good.begin(), good.begin() + 10));  // truncated
    std::vector<uint8_t> longer = good;
    longer.push_back(0);
    send(longer);                                                  // oversized (by a byte)
    send(std::vector<uint8_t>(3000, 0x55));                        // oversized datagram
    auto m = good; m[0] = 'X'; send(reCrc(m));                     // bad magic
    m = good; m[4] = 2; send(reCrc(m));                            // bad version
    m = good; m[25] ^= 1; send(m);                                 // bad CRC
    m = good; m[5] = QSHL_STATE; send(reCrc(m));                   // wrong type
    m = good; m[20] = 3; send(reCrc(m));                           // motor count vs length
    c.sigma[1] = NAN;
    std::vector<uint8_t> bad(good.size());
    qshl_pack_command(&c, bad.data(), bad.size());
    send(bad);                                                     // NaN
    c.sigma[1] = 2.0f;
    qshl_pack_command(&c, bad.data(), bad.size());
    send(bad);                                                     // out of range
    c.sigma[1] = 0.6f;
    c.seq = s.seq + 5;
    qshl_pack_command(&c, bad.data(), bad.size());
    send(bad);                                                     // from the future
    send(good);
    if (!previous.empty()) send(previous);                         // a duplicate, late
    previous = good;
  }
}

TEST(HilLink, BadPacketsOfEveryKindAreDroppedAndCounted) {
  uint16_t port = 0;
  const int fd = boundSocket(&port);
  std::atomic<bool> stop{false};
  std::atomic<int> states{0};
  std::thread peer(evilFramedPeer, fd, &stop, &states);
  TempDir dir;
  // Open-loop-like hover at 0.6 throttle: the run must only end, crash or not.
  const test::Result r = quadsim({"run", kHover, "--quiet", "--out", dir.str("run"), "--set",
                                  "controller.link.peer=127.0.0.1:" + std::to_string(port), "--set",
                                  "duration_s=1", "--set", "expect=[]"});
  stop = true;
  peer.join();
  close(fd);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json link = summaryOf(dir)["link"];
  const int n = link["exchanges"];
  EXPECT_EQ(n, 501);  // ticks 0, 2, ..., 1000
  EXPECT_EQ(link["commands_accepted"], n);
  EXPECT_EQ(link["timeouts"], 0);
  const nlohmann::json d = link["dropped"];
  EXPECT_EQ(d["truncated"], n);
  EXPECT_EQ(d["oversized"], 2 * n);
  EXPECT_EQ(d["bad_magic"], n);
  EXPECT_EQ(d["bad_version"], n);
  EXPECT_EQ(d["bad_crc"], n);
  EXPECT_EQ(d["bad_type"], n);
  EXPECT_EQ(d["bad_count"], n);
  EXPECT_EQ(d["nan"], n);
  EXPECT_EQ(d["out_of_range"], n);
  EXPECT_EQ(d["reordered"], n);
  // The previous answer, resent after the good one, is read at the next exchange (the
  // last one never is).
  EXPECT_EQ(d["duplicate"], n - 2);
  EXPECT_EQ(d["late"], 0);
}

TEST(HilLink, RawPeerSendingWrongSizesAndNaNNeverBreaksTheRun) {
  uint16_t port = 0;
  const int fd = boundSocket(&port);
  std::atomic<bool> stop{false};
  std::thread peer([&] {
    while (!stop.load()) {
      pollfd p{fd, POLLIN, 0};
      if (poll(&p, 1, 50) <= 0) continue;
      unsigned char in[64];
      sockaddr_in from{};
      socklen_t len = sizeof(from);
      if (recvfrom(fd, in, sizeof(in), 0, reinterpret_cast<sockaddr*>(&from), &len) != 36) continue;
      const float nan_cmd[4] = {0.5f, NAN, 0.5f, 0.5f};
      const float good[4] = {0.6f, 0.6f, 0.6f, 0.6f};
      unsigned char out[17] = {};
      std::memcpy(out, good, 16);
      sendto(fd, out, 12, 0, reinterpret_cast<sockaddr*>(&from), len);  // short
      sendto(fd, out, 17, 0, reinterpret_cast<sockaddr*>(&from), len);  // long
      std::memcpy(out, nan_cmd, 16);
      sendto(fd, out, 16, 0, reinterpret_cast<sockaddr*>(&from), len);  // NaN
      std::memcpy(out, good, 16);
      sendto(fd, out, 16, 0, reinterpret_cast<sockaddr*>(&from), len);
    }
  });
  TempDir dir;
  const test::Result r = quadsim({"run", kRawHover, "--quiet", "--out", dir.str("run"), "--set",
                                  "controller.link.peer=127.0.0.1:" + std::to_string(port), "--set",
                                  "duration_s=1"});
  stop = true;
  peer.join();
  close(fd);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json link = summaryOf(dir)["link"];
  EXPECT_EQ(link["commands_accepted"], 501);
  EXPECT_EQ(link["dropped"]["wrong_size"], 1002);
  EXPECT_EQ(link["dropped"]["nan"], 501);
}

// ---- Failsafe, the other link faults, free-running ----

/// Answers the first `answers` framed states with 0.6 on every motor, then falls silent.
void fallsSilentPeer(int fd, int answers, std::atomic<bool>* stop) {
  int n = 0;
  while (!stop->load()) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 20) <= 0) continue;
    uint8_t in[QSHL_MAX_MESSAGE_BYTES];
    sockaddr_in from{};
    socklen_t len = sizeof(from);
    const ssize_t got = recvfrom(fd, in, sizeof(in), 0, reinterpret_cast<sockaddr*>(&from), &len);
    qshl_state s;
    if (got <= 0 || qshl_parse_state(in, static_cast<size_t>(got), &s) != QSHL_OK) continue;
    if (n++ >= answers) continue;
    qshl_command c{};
    c.seq = s.seq;
    c.n_motors = 4;
    for (int i = 0; i < 4; ++i) c.sigma[i] = 0.6f;
    uint8_t out[64];
    const size_t m = qshl_pack_command(&c, out, sizeof(out));
    sendto(fd, out, m, 0, reinterpret_cast<sockaddr*>(&from), len);
  }
}

/// The throttle of channel 0 in the last row of a log.csv.
double lastCmd0(const std::string& log) {
  const test::Csv csv = test::parseCsv(log);
  return csv.rows.empty() ? NAN : csv.rows.back().at(csv.column("cmd0"));
}

void silentAfter50(const std::string& failsafe, double expected_cmd) {
  uint16_t port = 0;
  const int fd = boundSocket(&port);
  std::atomic<bool> stop{false};
  std::thread peer(fallsSilentPeer, fd, 50, &stop);
  TempDir dir;
  const test::Result r = quadsim({"run", kHover, "--quiet", "--out", dir.str("run"), "--set",
                                  "controller.link.peer=127.0.0.1:" + std::to_string(port), "--set",
                                  "controller.link.timeout_s=0.01", "--set", "controller.link.failsafe=" + failsafe,
                                  "--set", "duration_s=0.4", "--set", "expect=[]"});
  stop = true;
  peer.join();
  close(fd);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json link = summaryOf(dir)["link"];
  // (The silence, 151 x 10 ms, stays well below kHover's startup_timeout_s of 20 s, past
  // which the peer would be given up for lost and no longer waited for.)
  // GIVEN 201 exchanges (ticks 0, 2, ..., 400) of which the peer answers the first 50
  // (on a loaded machine one may come after its 10 ms and count as late),
  // THEN every other exchange ends on the failsafe, and the motors end where it puts them.
  EXPECT_EQ(link["exchanges"], 201);
  const int accepted = link["commands_accepted"];
  EXPECT_EQ(accepted + link["dropped"]["late"].get<int>(), 50);
  // How many of the 50 arrive within 10 ms is the machine's load, not the link's logic;
  // hold needs one accepted command to hold.
  EXPECT_GE(accepted, 1);
  EXPECT_EQ(link["timeouts"], 201 - accepted);
  EXPECT_EQ(link["failsafe_applied"], 201 - accepted);
  EXPECT_NEAR(lastCmd0(readFile(dir.path() / "run" / "log.csv")), expected_cmd, 1e-6);
}

TEST(HilLink, FailsafeHoldKeepsTheLastCommandWhenThePeerFallsSilent) { silentAfter50("hold", 0.6); }
TEST(HilLink, FailsafeCutStopsTheMotorsWhenThePeerFallsSilent) { silentAfter50("cut", 0.0); }

TEST(HilLink, ALockstepPeerThatFallsSilentIsGivenUpForLostNotWaitedFor) {
  uint16_t port = 0;
  const int fd = boundSocket(&port);
  std::atomic<bool> stop{false};
  std::thread peer(fallsSilentPeer, fd, 50, &stop);
  TempDir dir;
  // GIVEN a 20 s flight whose controller dies after 50 answers, with timeout_s 0.05:
  // waiting out every exchange would take 9950 x 0.05 s (8 minutes).
  const test::Result r = quadsim({"run", kHover, "--quiet", "--out", dir.str("run"), "--set",
                                  "controller.link.peer=127.0.0.1:" + std::to_string(port), "--set",
                                  "controller.link.timeout_s=0.05", "--set", "controller.link.startup_timeout_s=0.5"});
  stop = true;
  peer.join();
  close(fd);
  // THEN the flight is flown to its end on the failsafe (silence is never fatal: the
  // verdict is the expectations'), the peer given up for lost after 0.5 s of silence.
  EXPECT_NE(r.exit_code, 3) << r.err;
  EXPECT_NE(r.exit_code, 2) << r.err;
  const nlohmann::json summary = summaryOf(dir);
  const nlohmann::json link = summary["link"];
  EXPECT_EQ(link["peer_lost"], 1);
  // (On the failsafe's held command the vehicle does not stay up for the 20 s: the flight
  // ends at its crash, still thousands of exchanges after the silence began.)
  const int exchanges = link["exchanges"];
  EXPECT_GT(exchanges, 1000);
  // The 50 answers (on a loaded machine one may come after its 50 ms and count as late);
  // all the others are failsafe periods, nearly all of them not waited for.
  EXPECT_EQ(link["commands_accepted"].get<int>() + link["dropped"]["late"].get<int>(), 50);
  EXPECT_EQ(link["timeouts"].get<int>(), exchanges - link["commands_accepted"].get<int>());
  EXPECT_GT(link["lost_exchanges"].get<int>(), exchanges - 50 - 20);
  // What was waited for, counted (not timed): an exchange that timed out without the peer
  // being lost waited its full 0.05 s. After the last accepted answer each such wait adds
  // at least 0.05 s to the silence, and at 0.5 s of silence the peer is lost, so at most
  // 10 of them; before it, only the answers that came late. Any machine, however loaded.
  const int waited = link["timeouts"].get<int>() - link["lost_exchanges"].get<int>();
  EXPECT_GE(waited, 1);
  EXPECT_LE(waited, 10 + link["dropped"]["late"].get<int>());
  // AND the events say so: the failsafe began, then the peer was given up for lost (once).
  const std::string events = readFile(dir.path() / "run" / "events.csv");
  EXPECT_TRUE(test::contains(events, ",link_failsafe,")) << events;
  size_t lost = 0;
  for (const std::string& line : test::splitLines(events)) lost += test::contains(line, ",peer_lost,") ? 1 : 0;
  EXPECT_EQ(lost, 1u) << events;
  EXPECT_TRUE(test::contains(events, "sent no accepted answer for 0.5 s")) << events;
  EXPECT_TRUE(test::contains(r.err, "warning: the link was on failsafe for ")) << r.err;
}

// ---- Link trouble in the verdict: metrics, events, warnings ----

TEST(HilLinkVerdict, ALinkOnTheFailsafeFailsAnExpectationOnItAndWarns) {
  uint16_t port = 0;
  const int fd = boundSocket(&port);
  std::atomic<bool> stop{false};
  std::thread peer(fallsSilentPeer, fd, 50, &stop);
  TempDir dir;
  // GIVEN the 201 exchanges of silentAfter50, the peer answering the first 50, and an
  // expectation on the link.
  const test::Result r = quadsim({"run", kHover, "--quiet", "--out", dir.str("run"), "--set",
                                  "controller.link.peer=127.0.0.1:" + std::to_string(port), "--set",
                                  "controller.link.timeout_s=0.01", "--set", "duration_s=0.4", "--set",
                                  "expect=[{metric: link_failsafe_pct, below: 1}]"});
  stop = true;
  peer.join();
  close(fd);
  // THEN the expectation fails (exit 1), the metrics count the link's failsafe exchanges
  // and timeouts, the events say when the failsafe began, and stderr says it at the end.
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const nlohmann::json summary = summaryOf(dir);
  const nlohmann::json link = summary["link"];
  ASSERT_EQ(link["exchanges"], 201);
  const int failsafe = link["failsafe_applied"];
  EXPECT_GE(failsafe, 151);
  EXPECT_NEAR(summary["metrics"]["link_failsafe_pct"].get<double>(), 100.0 * failsafe / 201, 1e-9);
  EXPECT_EQ(summary["metrics"]["link_timeouts"], link["timeouts"]);
  EXPECT_EQ(summary["expectations"][0]["passed"], false);
  const std::string events = readFile(dir.path() / "run" / "events.csv");
  EXPECT_TRUE(test::contains(events, ",link_failsafe,")) << events;
  EXPECT_TRUE(test::contains(events, "within 0.01 s: failsafe hold")) << events;
  EXPECT_FALSE(test::contains(events, ",peer_lost,")) << events;  // 20 s startup_timeout_s
  char want[200];
  std::snprintf(want, sizeof(want), "warning: the link was on failsafe for %.1f%% of 201 exchanges (%d timeouts)\n",
                100.0 * failsafe / 201, link["timeouts"].get<int>());
  EXPECT_TRUE(test::contains(r.err, want)) << r.err;
  EXPECT_TRUE(test::contains(events, ",warning,")) << events;
}

TEST(HilLinkVerdict, AnExternalLinkNeverArmedWarnsThatNoStateWasSent) {
  TempDir dir;
  // GIVEN a timeline without `arm`: the link exchanges nothing (no peer is needed).
  const test::Result r = quadsim({"run", kHover, "--quiet", "--out", dir.str("run"), "--set", "timeline=[]",
                                  "--set", "duration_s=0.2", "--set", "expect=[]"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(test::contains(
      r.err, "warning: no state was sent: the vehicle was never armed; add `{at_s: 0, arm: true}` to the timeline\n"))
      << r.err;
  const nlohmann::json summary = summaryOf(dir);
  EXPECT_EQ(summary["link"]["exchanges"], 0);
  EXPECT_EQ(summary["metrics"]["link_failsafe_pct"], 0.0);
  EXPECT_EQ(summary["metrics"]["link_timeouts"], 0.0);
}

TEST(HilLinkVerdict, ARawPeerOnAFramedLinkIsToldApartFromASilentOne) {
  uint16_t port = 0;
  const int fd = boundSocket(&port);
  std::atomic<bool> stop{false};
  std::thread peer([&] {
    // Answers every datagram with five raw 16-byte commands.
    while (!stop.load()) {
      pollfd p{fd, POLLIN, 0};
      if (poll(&p, 1, 20) <= 0) continue;
      uint8_t in[QSHL_MAX_MESSAGE_BYTES];
      sockaddr_in from{};
      socklen_t len = sizeof(from);
      if (recvfrom(fd, in, sizeof(in), 0, reinterpret_cast<sockaddr*>(&from), &len) <= 0) continue;
      const float cmd[4] = {0.5f, 0.5f, 0.5f, 0.5f};
      for (int i = 0; i < 5; ++i) sendto(fd, cmd, 16, 0, reinterpret_cast<sockaddr*>(&from), len);
    }
  });
  TempDir dir;
  const test::Result r = quadsim({"run", kHover, "--quiet", "--out", dir.str("run"), "--set",
                                  "controller.link.peer=127.0.0.1:" + std::to_string(port), "--set",
                                  "controller.link.startup_timeout_s=0.5"});
  stop = true;
  peer.join();
  close(fd);
  // THEN it is said once, during the wait, and the run's error says the same, not "never
  // answered".
  EXPECT_EQ(r.exit_code, 3);
  const std::string framed = std::to_string(qshl_command_bytes(4));
  const std::string said = "quadsim: warning: peer udp 127.0.0.1:" + std::to_string(port) +
                           " answers, but 5 of 5 datagrams refused: 16 bytes, expected " + framed +
                           " (truncated): is the peer speaking raw?\n";
  EXPECT_TRUE(test::contains(r.err, said)) << r.err;
  EXPECT_EQ(r.err.find("quadsim: warning: peer"), r.err.rfind("quadsim: warning: peer")) << r.err;
  EXPECT_FALSE(test::contains(r.err, "never answered")) << r.err;
  EXPECT_TRUE(test::contains(summaryOf(dir)["error"].get<std::string>(), "is the peer speaking raw?"));
  EXPECT_TRUE(test::contains(readFile(dir.path() / "run" / "events.csv"), ",warning,"));
}

TEST(HilLinkVerdict, QuadsimFcSaysItsRejectionsAsTheyHappen) {
  TempDir dir;
  // GIVEN quadsim-fc on framed UDP, quiet, with a long idle exit: it ends only when killed.
  const std::string link = "{type: external, link: {protocol: framed, peer: \"127.0.0.1:9\"}}";
  Child fc({QUADSIM_FC_BINARY, "--scenario", std::string(QUADSIM_SOURCE_DIR) + "/" + kHover, "--set",
            "controller=" + link, "--port-file", dir.str("port"), "--quiet", "--bind", "127.0.0.1:0",
            "--idle-exit-s", "600"},
           dir.str("fc.err"));
  const std::string port = waitForFile(dir.str("port"), fc);
  ASSERT_FALSE(port.empty());
  // WHEN a raw state arrives (36 bytes, not a framed one)
  uint16_t mine = 0;
  const int fd = boundSocket(&mine);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  to.sin_port = htons(static_cast<uint16_t>(std::stoi(port)));
  const uint8_t raw[QSHL_RAW_STATE_BYTES] = {};
  sendto(fd, raw, sizeof(raw), 0, reinterpret_cast<sockaddr*>(&to), sizeof(to));
  close(fd);
  // THEN quadsim-fc says so while still running (it would exit only after 600 s idle).
  std::string err;
  bool ended_first = false;
  for (;;) {
    ended_first = fc.ended();  // before the read: a line read while it ran was said while it ran
    err = readFile(dir.path() / "fc.err");
    if (test::contains(err, "\n") || ended_first) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_FALSE(ended_first) << err;
  EXPECT_EQ(err, "quadsim-fc: 1 message(s) rejected (1 in all), the last: " + std::to_string(QSHL_RAW_STATE_BYTES) +
                     " bytes, not a framed state (oversized)\n");
}

TEST(HilLink, DuplicateAndDelayFaultsAreCountedAsInjected) {
  TempDir dir;
  const test::Result r = flyWithFc(
      dir, kHover, "framed",
      {"timeline=[{at_s: 0, arm: true}, {at_s: 1, takeoff: {altitude_m: 3}}, {at_s: 10, land: {}},"
       " {at_s: 0, fault: {link: true, kind: duplicate, pct: 10}},"
       " {at_s: 5, fault: {link: true, kind: delay, delay_s: 0.004, duration_s: 0.2}}]"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json link = summaryOf(dir)["link"];
  const int dup = link["injected"]["duplicate"], delayed = link["injected"]["delay"];
  EXPECT_GT(dup, 0);
  EXPECT_NEAR(delayed, 100, 1);  // 0.2 s of 500 Hz exchanges
  // Each copy is read at the next exchange as a duplicate (the very last one may not be).
  EXPECT_LE(dup - link["dropped"]["duplicate"].get<int>(), 1);
  EXPECT_GE(dup - link["dropped"]["duplicate"].get<int>(), 0);
  // Each delayed answer missed its exchange and came back late, 4 ticks on.
  EXPECT_EQ(link["dropped"]["late"], delayed);
  EXPECT_EQ(link["timeouts"], delayed);
}

TEST(HilLink, FreeRunningNeverWaitsAfterTheFirstAnswer) {
  TempDir dir;
  // Free-running: quadsim takes whatever answer has arrived; the run is not deterministic,
  // but it must end, with commands accepted and every exchange accounted for.
  const test::Result r = flyWithFc(dir, kHover, "framed",
                                   {"controller.link.lockstep=false", "duration_s=2", "expect=[]"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json link = summaryOf(dir)["link"];
  EXPECT_EQ(link["exchanges"], 1001);  // ticks 0, 2, ..., 2000
  EXPECT_GT(link["commands_accepted"].get<int>(), 0);
  EXPECT_TRUE(link["rtt_p50_us"].is_number());  // the first exchange waited
}

TEST(HilLink, ALinkOnABuiltInControllerIsBadInput) {
  TempDir dir;
  const test::Result r = quadsim({"run", kHover, "--out", dir.str("run"), "--set", "controller.type=pd"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("controller.link: only controller type external has a link"), std::string::npos) << r.err;
}

TEST(HilLink, ALinkRateThatDoesNotDivideThePhysicsRateIsBadInput) {
  TempDir dir;
  const test::Result r = quadsim({"run", kHover, "--out", dir.str("run"), "--set", "controller.link.rate_hz=300"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("controller.link.rate_hz: rate 300 Hz must divide the physics rate 1000 Hz"), std::string::npos)
      << r.err;
}

TEST(HilLink, AFramedLinkTooSlowForItsImuSamplesIsBadInput) {
  // IMU 1 kHz, exchanges at 50 Hz: 20 samples per state, and a state carries 16.
  TempDir dir;
  const std::string scenario = dir.str("slow.yaml");
  auto write = [&](const std::string& link) {
    test::writeFile(scenario, "name: slow\nvehicle: fg_quad\nduration_s: 1\ncontroller:\n  type: external\n"
                              "  link:\n" + link + "\n");
  };
  write("    protocol: framed\n    rate_hz: 50");
  const test::Result r = quadsim({"check", scenario});
  EXPECT_EQ(r.exit_code, 2);
  const std::string text = r.out + r.err;
  EXPECT_NE(text.find(scenario + ":8: controller.link.rate_hz: rate 50 Hz puts up to 20 IMU samples "
                      "(sensors.imu.rate_hz 1000 Hz) in a framed state, which carries at most 16: use at "
                      "least 62.5 Hz"),
            std::string::npos)
      << text;
  // 100 Hz (10 samples) is fine; raw carries no samples, any rate is.
  write("    protocol: framed\n    rate_hz: 100");
  EXPECT_EQ(quadsim({"check", scenario}).exit_code, 0);
  write("    protocol: raw\n    rate_hz: 50");
  EXPECT_EQ(quadsim({"check", scenario}).exit_code, 0);
}

TEST(HilLink, ASerialDeviceThatCannotBeOpenedIsARuntimeFailure) {
  TempDir dir;
  const test::Result r = quadsim({"run", kHover, "--out", dir.str("run"), "--set",
                                  "controller.link={transport: serial, device: /nonexistent/tty}"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("cannot open serial device /nonexistent/tty"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace quadsim
