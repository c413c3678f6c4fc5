// FlightGear native-fdm output (realtime/fg_net_fdm, realtime/flightgear_state, the run's
// --flightgear stream and `quadsim replay`): packets received on loopback are decoded here
// byte by byte, with this file's own offsets and byte order, and checked against log.csv.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "realtime/fg_net_fdm.h"
#include "realtime/flightgear_state.h"
#include "tests/realtime/realtime_test_support.h"
#include "tests/test_support.h"

namespace quadsim {
namespace {
namespace fs = std::filesystem;
using test::Csv;
using test::parseCsv;
using test::quadsim;
using test::readFile;
using test::Result;
using test::TempDir;
using test::UdpReceiver;
using test::writeFile;

constexpr double kPi = 3.14159265358979323846;
constexpr double kFt = 0.3048;  // m per international foot

// ----- An independent decoder: big-endian reads at the offsets of the reference table.
uint32_t beU32(const std::vector<uint8_t>& d, size_t at) {
  return (uint32_t{d.at(at)} << 24) | (uint32_t{d.at(at + 1)} << 16) | (uint32_t{d.at(at + 2)} << 8) |
         uint32_t{d.at(at + 3)};
}
float beF32(const std::vector<uint8_t>& d, size_t at) {
  const uint32_t u = beU32(d, at);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
double beF64(const std::vector<uint8_t>& d, size_t at) {
  const uint64_t u = (uint64_t{beU32(d, at)} << 32) | beU32(d, at + 4);
  double v;
  std::memcpy(&v, &u, 8);
  return v;
}

struct Decoded {
  uint32_t version, padding;
  double lon, lat, alt;
  float agl, phi, theta, psi, alpha, beta, phidot, thetadot, psidot, vcas, climb;
  float vn, ve, vd, vu, vv, vw, ax, ay, az, stall, slip;
  uint32_t num_engines, eng_state[4];
  float rpm[4];
  float engine_rest[32];  // fuel_flow .. oil_px, 8 x 4
  uint32_t num_tanks;
  float fuel[4];
  uint32_t num_wheels, wow[3];
  float gear[9];
  uint32_t cur_time;
  int32_t warp;
  float visibility, surfaces[10];
};

Decoded decode(const std::vector<uint8_t>& d) {
  Decoded x{};
  x.version = beU32(d, 0);
  x.padding = beU32(d, 4);
  x.lon = beF64(d, 8);
  x.lat = beF64(d, 16);
  x.alt = beF64(d, 24);
  x.agl = beF32(d, 32);
  x.phi = beF32(d, 36);
  x.theta = beF32(d, 40);
  x.psi = beF32(d, 44);
  x.alpha = beF32(d, 48);
  x.beta = beF32(d, 52);
  x.phidot = beF32(d, 56);
  x.thetadot = beF32(d, 60);
  x.psidot = beF32(d, 64);
  x.vcas = beF32(d, 68);
  x.climb = beF32(d, 72);
  x.vn = beF32(d, 76);
  x.ve = beF32(d, 80);
  x.vd = beF32(d, 84);
  x.vu = beF32(d, 88);
  x.vv = beF32(d, 92);
  x.vw = beF32(d, 96);
  x.ax = beF32(d, 100);
  x.ay = beF32(d, 104);
  x.az = beF32(d, 108);
  x.stall = beF32(d, 112);
  x.slip = beF32(d, 116);
  x.num_engines = beU32(d, 120);
  for (int i = 0; i < 4; ++i) x.eng_state[i] = beU32(d, 124 + 4 * i);
  for (int i = 0; i < 4; ++i) x.rpm[i] = beF32(d, 140 + 4 * i);
  for (int i = 0; i < 32; ++i) x.engine_rest[i] = beF32(d, 156 + 4 * i);
  x.num_tanks = beU32(d, 284);
  for (int i = 0; i < 4; ++i) x.fuel[i] = beF32(d, 288 + 4 * i);
  x.num_wheels = beU32(d, 304);
  for (int i = 0; i < 3; ++i) x.wow[i] = beU32(d, 308 + 4 * i);
  for (int i = 0; i < 9; ++i) x.gear[i] = beF32(d, 320 + 4 * i);
  x.cur_time = beU32(d, 356);
  x.warp = static_cast<int32_t>(beU32(d, 360));
  x.visibility = beF32(d, 364);
  for (int i = 0; i < 10; ++i) x.surfaces[i] = beF32(d, 368 + 4 * i);
  return x;
}

double deg(double rad) { return rad * 180 / kPi; }
double rad(double d) { return d * kPi / 180; }
// Angle difference wrapped to (-180, 180].
double angleDiffDeg(double a, double b) { return std::remainder(a - b, 360.0); }

TEST(FgNetFdm, EncoderPutsEveryFieldAtItsOffsetBigEndian) {
  FgNetFdm f;
  f.longitude_rad = -2.756;
  f.latitude_rad = 0.372;
  f.altitude_m = 123.25;
  f.agl_m = 7.5f;
  f.phi_rad = 0.1f;
  f.theta_rad = -0.2f;
  f.psi_rad = 3.0f;
  f.vcas_kt = 12.5f;
  f.v_down_ftps = -3.25f;
  f.a_z_pilot_ftps2 = -32.174f;
  f.num_engines = 4;
  f.eng_state = {2, 2, 0, 1};
  f.rpm = {7000, 7100, 7200, 7300};
  f.oil_px[3] = 9.5f;
  f.num_tanks = 3;
  f.fuel_quantity = {1.5f, 2.5f, 3.5f, 4.5f};
  f.num_wheels = 1;
  f.wow[0] = 1;
  f.gear_compression[2] = 0.5f;
  f.cur_time = 77;
  f.warp = -5;
  f.visibility_m = 20000;
  f.spoilers = 0.25f;
  const auto bytes = encodeFgNetFdm(f);
  const std::vector<uint8_t> d(bytes.begin(), bytes.end());
  ASSERT_EQ(d.size(), 408u);
  // Network byte order, checked on raw bytes: version 24 is 00 00 00 18.
  EXPECT_EQ(d[0], 0);
  EXPECT_EQ(d[3], 24);
  const Decoded x = decode(d);
  EXPECT_EQ(x.version, 24u);
  EXPECT_EQ(x.padding, 0u);
  EXPECT_EQ(x.lon, -2.756);
  EXPECT_EQ(x.lat, 0.372);
  EXPECT_EQ(x.alt, 123.25);
  EXPECT_EQ(x.agl, 7.5f);
  EXPECT_EQ(x.phi, 0.1f);
  EXPECT_EQ(x.theta, -0.2f);
  EXPECT_EQ(x.psi, 3.0f);
  EXPECT_EQ(x.vcas, 12.5f);
  EXPECT_EQ(x.vd, -3.25f);
  EXPECT_EQ(x.az, -32.174f);
  EXPECT_EQ(x.num_engines, 4u);
  EXPECT_EQ(x.eng_state[0], 2u);
  EXPECT_EQ(x.eng_state[2], 0u);
  EXPECT_EQ(x.eng_state[3], 1u);
  EXPECT_EQ(x.rpm[3], 7300.0f);
  EXPECT_EQ(x.engine_rest[31], 9.5f);  // oil_px[3], the last engine float
  EXPECT_EQ(x.num_tanks, 3u);
  EXPECT_EQ(x.fuel[0], 1.5f);
  EXPECT_EQ(x.fuel[3], 4.5f);
  EXPECT_EQ(x.num_wheels, 1u);
  EXPECT_EQ(x.wow[0], 1u);
  EXPECT_EQ(x.gear[8], 0.5f);  // gear_compression[2]
  EXPECT_EQ(x.cur_time, 77u);
  EXPECT_EQ(x.warp, -5);
  EXPECT_EQ(x.visibility, 20000.0f);
  EXPECT_EQ(x.surfaces[9], 0.25f);
}

TEST(FgNetFdm, HeadingIsClockwiseFromNorth) {
  // ENU yaw 0 faces east (heading 90), yaw 90 deg faces north (0), yaw -90 south (180).
  EXPECT_NEAR(deg(headingFromEnuYaw(0)), 90, 1e-12);
  EXPECT_NEAR(deg(headingFromEnuYaw(rad(90))), 0, 1e-12);
  EXPECT_NEAR(deg(headingFromEnuYaw(rad(-90))), 180, 1e-12);
  EXPECT_NEAR(deg(headingFromEnuYaw(rad(180))), 270, 1e-12);
  EXPECT_NEAR(deg(headingFromEnuYaw(rad(135))), 315, 1e-12);
}

TEST(FgNetFdm, NoseUpIsPositiveThetaAndRightWingDownPositivePhi) {
  // A body pitched so its nose (body +x) points up, and one rolled so its left wing (+y)
  // rises: FlightGear must read theta > 0 and phi > 0.
  FgVehicleState s;
  const LocalEnuFrame frame(GeodeticPoint{21.3187, -157.9225, 4});
  // Rotation about body y (left) by -10 deg lifts the nose.
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(rad(-10), Eigen::Vector3d::UnitY()));
  ASSERT_GT((s.q_WB * Eigen::Vector3d::UnitX()).z(), 0);
  EXPECT_NEAR(deg(fgNetFdmFromState(s, frame).theta_rad), 10, 1e-4);
  // Rotation about body x (forward) by +10 deg lifts the left wing: right wing down.
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(rad(10), Eigen::Vector3d::UnitX()));
  ASSERT_GT((s.q_WB * Eigen::Vector3d::UnitY()).z(), 0);
  EXPECT_NEAR(deg(fgNetFdmFromState(s, frame).phi_rad), 10, 1e-4);
}

TEST(FgNetFdm, FourTanksOfTenGallonsSoNoTankReadsEmpty) {
  // FlightGear's native-fdm input writes fuel_quantity[i] to
  // /consumables/fuel/tank[i]/level-gal_us for i < num_tanks, and aircraft scripts (the
  // default c172p's "Out of fuel!") read it: every packet fills all four, at rest or not.
  const LocalEnuFrame frame(GeodeticPoint{21.3187, -157.9225, 4});
  FgVehicleState s;
  for (const bool on_ground : {true, false}) {
    s.on_ground = on_ground;
    s.omega_radps = on_ground ? std::vector<double>{0, 0, 0, 0} : std::vector<double>{800, 810, 820, 830};
    const auto bytes = encodeFgNetFdm(fgNetFdmFromState(s, frame));
    const std::vector<uint8_t> d(bytes.begin(), bytes.end());
    // num_tanks at 284, then four big-endian floats; 10.0f is 41 20 00 00
    EXPECT_EQ(beU32(d, 284), 4u);
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(d[288 + 4 * i], 0x41);
      EXPECT_EQ(d[289 + 4 * i], 0x20);
      EXPECT_EQ(beF32(d, 288 + 4 * i), 10.0f);
    }
    // and no engine reads a fuel flow: quadsim has none to tell
    const Decoded x = decode(d);
    for (float v : x.engine_rest) EXPECT_EQ(v, 0.0f);
    EXPECT_EQ(x.num_engines, 4u);
  }
}

// A short flight over PHNL that climbs, turns to face north-west and moves.
const char* kFlight =
    "name: fg_flight\n"
    "vehicle: iris\n"
    "duration_s: 4\n"
    "seed: 3\n"
    "world: {home: {lat_deg: 21.3187, lon_deg: -157.9225, alt_m: 4}}\n"
    "controller: {type: cascaded, estimator: truth}\n"
    "outputs: {flightgear: {peer: \"127.0.0.1:9\", rate_hz: 50}}\n"
    "timeline:\n"
    "  - {at_s: 0.2, takeoff: {altitude_m: 3}}\n"
    "  - {at_s: 1.5, goto: {position_m: [2, 3, 4], yaw_deg: 135, speed_mps: 3}}\n";

// Local ENU offset -> geodetic, flat-earth about home with the WGS-84 radii of curvature
// (exact to ~1e-12 rad over a few metres): the test's own geodesy, not engine/geodetic.
void flatEarth(double lat0_deg, double lon0_deg, double h0, double x, double y, double* lat, double* lon) {
  const double a = 6378137.0, f = 1 / 298.257223563, e2 = f * (2 - f);
  const double s = std::sin(rad(lat0_deg));
  const double N = a / std::sqrt(1 - e2 * s * s);
  const double M = a * (1 - e2) / std::pow(1 - e2 * s * s, 1.5);
  *lat = rad(lat0_deg) + y / (M + h0);
  *lon = rad(lon0_deg) + x / ((N + h0) * std::cos(rad(lat0_deg)));
}

TEST(FlightGearStream, EveryPacketDecodesToTheLoggedState) {
  // GIVEN a listener on a free loopback port and a 4 s flight streaming to it at 50 Hz
  TempDir dir;
  UdpReceiver rx;
  writeFile(dir.path() / "fg.yaml", kFlight);
  const Result r = quadsim({"run", dir.str("fg.yaml"), "--out", dir.str("out"), "--quiet", "--flightgear", rx.address()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto packets = rx.drain();
  const Csv log = parseCsv(readFile(dir.path() / "out" / "log.csv"));
  const nlohmann::json summary = nlohmann::json::parse(readFile(dir.path() / "out" / "summary.json"));

  // THEN one packet per 1/50 s of simulated time, both ends included, and none lost
  ASSERT_EQ(packets.size(), 4u * 50 + 1);
  EXPECT_EQ(summary["flightgear_packets"], 201);
  EXPECT_EQ(summary["home"]["lat_deg"], 21.3187);
  bool saw_flight = false, saw_turn = false;
  for (size_t j = 0; j < packets.size(); ++j) {
    SCOPED_TRACE("packet " + std::to_string(j));
    ASSERT_EQ(packets[j].size(), 408u);
    const Decoded x = decode(packets[j]);
    const size_t row = 2 * j;  // the log runs at 100 Hz
    ASSERT_NEAR(log.at(row, "t_s"), 0.02 * static_cast<double>(j), 1e-9);
    const double px = log.at(row, "pos_x_m"), py = log.at(row, "pos_y_m"), pz = log.at(row, "pos_z_m");
    const double vx = log.at(row, "vel_x_mps"), vy = log.at(row, "vel_y_mps"), vz = log.at(row, "vel_z_mps");
    const double roll = log.at(row, "roll_deg"), pitch = log.at(row, "pitch_deg"), yaw = log.at(row, "yaw_deg");
    EXPECT_EQ(x.version, 24u);
    EXPECT_EQ(x.padding, 0u);
    // Position over home.
    double lat = 0, lon = 0;
    flatEarth(21.3187, -157.9225, 4, px, py, &lat, &lon);
    EXPECT_NEAR(x.lat, lat, 2e-9);  // ~1 cm
    EXPECT_NEAR(x.lon, lon, 2e-9);
    EXPECT_NEAR(x.alt, 4 + pz, 0.01);
    EXPECT_NEAR(x.agl, pz, 1e-4);
    // Attitude: roll unchanged, pitch negated (nose up positive), heading = 90 - yaw.
    EXPECT_NEAR(deg(x.phi), roll, 2e-3);
    EXPECT_NEAR(deg(x.theta), -pitch, 2e-3);
    EXPECT_NEAR(angleDiffDeg(deg(x.psi), 90 - yaw), 0, 2e-3);
    EXPECT_GE(x.psi, 0);
    EXPECT_LT(x.psi, 2 * kPi);
    // Velocities in ft/s: NED, climb rate, and the body components of the same vector.
    EXPECT_NEAR(x.vn * kFt, vy, 1e-5);
    EXPECT_NEAR(x.ve * kFt, vx, 1e-5);
    EXPECT_NEAR(x.vd * kFt, -vz, 1e-5);
    EXPECT_NEAR(x.climb * kFt, vz, 1e-5);
    const double speed = std::sqrt(vx * vx + vy * vy + vz * vz);
    EXPECT_NEAR(std::hypot(x.vu, x.vv, x.vw) * kFt, speed, 1e-4);
    // Forward body speed: the velocity along the nose, the nose from the logged angles
    // (ENU, Z-Y-X: nose = (cos p cos y, cos p sin y, -sin p)).
    const double cp = std::cos(rad(pitch));
    const double forward = vx * cp * std::cos(rad(yaw)) + vy * cp * std::sin(rad(yaw)) - vz * std::sin(rad(pitch));
    EXPECT_NEAR(x.vu * kFt, forward, 1e-3);
    EXPECT_NEAR(x.vcas * 1852.0 / 3600.0, speed, 1e-4);  // no wind: airspeed = ground speed
    // Euler rates (NED) from the logged body rates (FLU -> FRD: q, r negated).
    const double p = log.at(row, "p_radps"), q = -log.at(row, "q_radps"), rr = -log.at(row, "r_radps");
    const double ph = rad(roll), th = rad(-pitch);
    EXPECT_NEAR(x.phidot, p + (q * std::sin(ph) + rr * std::cos(ph)) * std::tan(th), 1e-4);
    EXPECT_NEAR(x.thetadot, q * std::cos(ph) - rr * std::sin(ph), 1e-4);
    EXPECT_NEAR(x.psidot, (q * std::sin(ph) + rr * std::cos(ph)) / std::cos(th), 1e-4);
    // Rotors as running engines with their rpm.
    EXPECT_EQ(x.num_engines, 4u);
    for (int i = 0; i < 4; ++i) {
      const double omega = log.at(row, "omega" + std::to_string(i) + "_radps");
      EXPECT_NEAR(x.rpm[i], omega * 60 / (2 * kPi), 0.01);
      EXPECT_EQ(x.eng_state[i], omega > 1 ? 2u : 0u);
    }
    // Specific force: -1 g on z (FRD) while at rest on the ground.
    if (j < 5) {
      // (within the contact's settling: a few mm/s^2)
      EXPECT_NEAR(x.az * kFt, -9.80665, 0.02);
      EXPECT_NEAR(x.ax * kFt, 0, 0.02);
      EXPECT_NEAR(x.ay * kFt, 0, 0.02);
      EXPECT_EQ(x.wow[0], 1u);
    }
    if (pz > 1) {
      saw_flight = true;
      EXPECT_EQ(x.wow[0], 0u);
      EXPECT_LT(x.az * kFt, -5);  // thrust holds it up: specific force along -z (FRD)
    }
    if (angleDiffDeg(deg(x.psi), 315) < 1 && angleDiffDeg(deg(x.psi), 315) > -1) saw_turn = true;
    EXPECT_EQ(x.num_wheels, 1u);
    EXPECT_EQ(x.cur_time, static_cast<uint32_t>(std::floor(0.02 * static_cast<double>(j) + 1e-9)));
    EXPECT_EQ(x.warp, 0);
    EXPECT_EQ(x.visibility, 20000.0f);
    EXPECT_EQ(x.num_tanks, 4u);
    for (float v : x.fuel) EXPECT_EQ(v, 10.0f);
    for (float v : x.engine_rest) EXPECT_EQ(v, 0.0f);
    for (float v : x.surfaces) EXPECT_EQ(v, 0.0f);
    EXPECT_EQ(x.stall, 0.0f);
  }
  EXPECT_TRUE(saw_flight);
  EXPECT_TRUE(saw_turn) << "yaw 135 deg (ENU) should show as heading 315";
}

TEST(FlightGearStream, EulerRatesMatchTheAnglesChange) {
  // The rates sent are the derivatives of the angles sent (central differences).
  TempDir dir;
  UdpReceiver rx;
  writeFile(dir.path() / "fg.yaml", kFlight);
  const Result r = quadsim({"run", dir.str("fg.yaml"), "--out", dir.str("out"), "--quiet", "--flightgear", rx.address()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto packets = rx.drain();
  ASSERT_EQ(packets.size(), 201u);
  const double h = 0.02;
  double worst = 0, largest = 0;
  for (size_t j = 1; j + 1 < packets.size(); ++j) {
    const Decoded a = decode(packets[j - 1]), b = decode(packets[j]), c = decode(packets[j + 1]);
    worst = std::max(worst, std::abs((c.phi - a.phi) / (2 * h) - b.phidot));
    worst = std::max(worst, std::abs((c.theta - a.theta) / (2 * h) - b.thetadot));
    worst = std::max(worst, std::abs(std::remainder(c.psi - a.psi, 2 * kPi) / (2 * h) - b.psidot));
    largest = std::max({largest, std::abs(double{b.phidot}), std::abs(double{b.thetadot}), std::abs(double{b.psidot})});
  }
  // The turn and the climb make rates of about 1 rad/s; a sign or axis mix-up would err by
  // that much, the central difference over 20 ms by a few percent of it.
  EXPECT_GT(largest, 0.5);
  EXPECT_LT(worst, 0.2 * largest) << "largest rate " << largest;
}

TEST(FlightGearStream, DefaultThirtyHertzOnAThousandHertzPhysics) {
  // 30 Hz does not divide 1000 Hz: packet j goes at the first tick at or after j / 30 s.
  TempDir dir;
  UdpReceiver rx;
  const Result r = quadsim({"run", "scenarios/open_loop_hop.yaml", "--out", dir.str("out"), "--quiet", "--set",
                            "duration_s=2", "--set", "expect=[]", "--flightgear", rx.address()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto packets = rx.drain();
  EXPECT_EQ(packets.size(), 61u);  // 0, 1/30, ..., 2 s
  for (const auto& p : packets) EXPECT_EQ(decode(p).version, 24u);
}

TEST(FlightGearStream, BadPeerOrRateIsBadInput) {
  TempDir dir;
  writeFile(dir.path() / "fg.yaml", kFlight);
  Result r = quadsim({"run", dir.str("fg.yaml"), "--out", dir.str("out"), "--quiet", "--flightgear", "localhost"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--flightgear: expected host:port"), std::string::npos) << r.err;
  std::string text = kFlight;
  text.replace(text.find("rate_hz: 50"), 11, "rate_hz: 2000");
  writeFile(dir.path() / "bad.yaml", text);
  r = quadsim({"run", dir.str("bad.yaml"), "--out", dir.str("out"), "--quiet"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.yaml:7: outputs.flightgear.rate_hz: rate 2000 Hz must be at most the physics rate 1000 Hz"),
            std::string::npos)
      << r.err;
}

TEST(FlightGearReplay, ReplayedLogSendsWhatTheLiveRunSent) {
  // GIVEN a flight streamed live, and its log replayed at 8x to a second listener
  TempDir dir;
  UdpReceiver live_rx, replay_rx;
  writeFile(dir.path() / "fg.yaml", kFlight);
  Result r = quadsim({"run", dir.str("fg.yaml"), "--out", dir.str("out"), "--quiet", "--flightgear", live_rx.address()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto live = live_rx.drain();
  const auto t0 = std::chrono::steady_clock::now();
  r = quadsim({"replay", dir.str("out/log.csv"), "--flightgear", replay_rx.address(), "--speed", "8", "--rate-hz", "50"});
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("201 packets to " + replay_rx.address()), std::string::npos) << r.out;
  const auto replayed = replay_rx.drain();

  // THEN it took at least 4 s / 8 and sent the same states (to the log's precision)
  EXPECT_GE(wall_s, 0.5);
  ASSERT_EQ(live.size(), 201u);
  ASSERT_EQ(replayed.size(), live.size());
  for (size_t j = 0; j < live.size(); ++j) {
    SCOPED_TRACE("packet " + std::to_string(j));
    const Decoded a = decode(live[j]), b = decode(replayed[j]);
    EXPECT_EQ(b.version, 24u);
    EXPECT_NEAR(b.lat, a.lat, 1e-10);
    EXPECT_NEAR(b.lon, a.lon, 1e-10);
    EXPECT_NEAR(b.alt, a.alt, 1e-5);
    EXPECT_NEAR(deg(b.phi), deg(a.phi), 1e-3);
    EXPECT_NEAR(deg(b.theta), deg(a.theta), 1e-3);
    EXPECT_NEAR(angleDiffDeg(deg(b.psi), deg(a.psi)), 0, 1e-3);
    EXPECT_NEAR(b.vn, a.vn, 1e-4);
    EXPECT_NEAR(b.vd, a.vd, 1e-4);
    EXPECT_NEAR(b.psidot, a.psidot, 1e-3);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(b.rpm[i], a.rpm[i], 0.05);
    // Acceleration differenced over 10 ms log rows instead of 1 ms ticks: close, not equal
    // (the climb's thrust changes make up to ~3 ft/s^2 of difference).
    EXPECT_NEAR(b.az, a.az, 5.0);
  }
}

TEST(FlightGearReplay, HomeFromTheCommandLineWhenNoSummary) {
  TempDir dir;
  UdpReceiver rx;
  writeFile(dir.path() / "fg.yaml", kFlight);
  ASSERT_EQ(quadsim({"run", dir.str("fg.yaml"), "--out", dir.str("out"), "--quiet", "--set", "duration_s=0.5"}).exit_code, 0);
  fs::remove(dir.path() / "out" / "summary.json");
  Result r = quadsim({"replay", dir.str("out/log.csv"), "--flightgear", rx.address(), "--speed", "20"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("home: no summary.json with a home beside the log: give --home LAT,LON,ALT"), std::string::npos)
      << r.err;
  r = quadsim({"replay", dir.str("out/log.csv"), "--flightgear", rx.address(), "--speed", "20", "--rate-hz", "10",
               "--home", "64.13,-21.94,10"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto packets = rx.drain();
  ASSERT_EQ(packets.size(), 6u);  // 0, 0.1, ..., 0.5 s
  EXPECT_NEAR(deg(decode(packets[0]).lat), 64.13, 1e-6);
  EXPECT_NEAR(deg(decode(packets[0]).lon), -21.94, 1e-6);
}

}  // namespace
}  // namespace quadsim
