// ArduPilot's JSON interface as data: servo packets, PWM, frames, the state line, and the
// default channel map against the shipped iris.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "autopilot/ardupilot/ardupilot_config.h"
#include "autopilot/ardupilot/json_backend.h"
#include "engine/core/euler.h"
#include "tests/test_vehicles.h"

namespace quadsim {
namespace {

TEST(ArduPilotServoPacket, SixteenAndThirtyTwoChannelsRoundTrip) {
  for (size_t channels : {16u, 32u}) {
    ServoPacket p;
    p.frame_rate_hz = 1200;
    p.frame_count = 0x01020304;
    for (size_t i = 0; i < channels; ++i) p.pwm_us.push_back(static_cast<uint16_t>(1000 + i));
    const std::vector<uint8_t> b = packServoPacket(p);
    ASSERT_EQ(b.size(), channels == 16 ? kServoPacket16Bytes : kServoPacket32Bytes);
    EXPECT_EQ(b[0] | (b[1] << 8), channels == 16 ? 18458 : 29569);  // little-endian magic
    ServoPacket q;
    ASSERT_EQ(parseServoPacket(b, &q), ServoParse::kOk);
    EXPECT_EQ(q.frame_rate_hz, 1200);
    EXPECT_EQ(q.frame_count, 0x01020304u);
    EXPECT_EQ(q.pwm_us, p.pwm_us);
  }
}

TEST(ArduPilotServoPacket, ShortLongAndForeignDatagramsAreRefused) {
  ServoPacket p;
  p.pwm_us.assign(16, 1000);
  std::vector<uint8_t> b = packServoPacket(p);
  ServoPacket q;
  EXPECT_EQ(parseServoPacket(std::span(b.data(), 39), &q), ServoParse::kWrongSize);
  b.push_back(0);
  EXPECT_EQ(parseServoPacket(b, &q), ServoParse::kWrongSize);  // 41 bytes
  b.pop_back();
  b[0] ^= 0xFF;
  EXPECT_EQ(parseServoPacket(b, &q), ServoParse::kBadMagic);
  EXPECT_EQ(parseServoPacket(std::span(b.data(), 1), &q), ServoParse::kWrongSize);
}

TEST(ArduPilotPwm, OneThousandToTwoThousandMicrosecondsIsZeroToOne) {
  EXPECT_DOUBLE_EQ(throttleFromPwm(1000), 0.0);
  EXPECT_DOUBLE_EQ(throttleFromPwm(1500), 0.5);
  EXPECT_DOUBLE_EQ(throttleFromPwm(2000), 1.0);
  EXPECT_DOUBLE_EQ(throttleFromPwm(0), 0.0);  // a channel SITL does not drive
  EXPECT_DOUBLE_EQ(throttleFromPwm(900), 0.0);
  EXPECT_DOUBLE_EQ(throttleFromPwm(2200), 1.0);
}

TEST(ArduPilotFrames, VectorsGoFromEnuFluToNedFrd) {
  EXPECT_EQ(nedFromEnu({1, 2, 3}), Eigen::Vector3d(2, 1, -3));  // east 1, north 2, up 3
  EXPECT_EQ(frdFromFlu({1, 2, 3}), Eigen::Vector3d(1, -2, -3));
  // At rest, level: the specific force is up, +g in FLU, and reads (0, 0, -g) in FRD.
  EXPECT_EQ(frdFromFlu({0, 0, 9.81}), Eigen::Vector3d(0, 0, -9.81));
}

// GIVEN attitudes in quadsim's ENU/FLU Euler angles WHEN converted THEN ArduPilot's NED/FRD
// Euler angles are roll, -pitch, 90 deg - yaw (nose north = yaw 0 clockwise).
TEST(ArduPilotFrames, AttitudeGoesToRollMinusPitchAndHeadingClockwiseFromNorth) {
  const double deg = M_PI / 180;
  // Nose north, level: the identity body -> NED.
  const Eigen::Quaterniond north = qNedFrdFromEnuFlu(quatFromEuler(0, 0, 90 * deg));
  EXPECT_NEAR(north.angularDistance(Eigen::Quaterniond::Identity()), 0, 1e-12);
  EXPECT_GE(north.w(), 0);
  const double cases[][3] = {{0, 0, 0}, {10, 0, 0}, {0, 15, 0}, {20, -10, 30}, {-5, 25, 135}};
  for (const auto& c : cases) {
    const Eigen::Quaterniond q = qNedFrdFromEnuFlu(quatFromEuler(c[0] * deg, c[1] * deg, c[2] * deg));
    const Eigen::Vector3d rpy_NED = eulerFromQuat(q);
    EXPECT_NEAR(rpy_NED[0], c[0] * deg, 1e-9) << c[0] << " " << c[1] << " " << c[2];
    EXPECT_NEAR(rpy_NED[1], -c[1] * deg, 1e-9);
    EXPECT_NEAR(std::remainder(rpy_NED[2] - (90 - c[2]) * deg, 2 * M_PI), 0, 1e-9);
  }
}

// Cross-check: the converted quaternion rotates the FRD image of a body vector onto the
// NED image of its world direction.
TEST(ArduPilotFrames, QuaternionAgreesWithTheVectorMaps) {
  const Eigen::Quaterniond q_WB = quatFromEuler(0.3, -0.2, 1.1);
  const Eigen::Vector3d v_B(0.5, -1.5, 2.0);
  const Eigen::Vector3d expect = nedFromEnu(q_WB * v_B);
  EXPECT_LT((qNedFrdFromEnuFlu(q_WB) * frdFromFlu(v_B) - expect).norm(), 1e-12);
  // Negative control: the quaternion without the body flip does not.
  Eigen::Matrix3d R_NED_ENU;
  R_NED_ENU << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const Eigen::Quaterniond wrong(R_NED_ENU * q_WB.toRotationMatrix() * R_NED_ENU);
  EXPECT_GT((wrong * frdFromFlu(v_B) - expect).norm(), 0.1);
}

TEST(ArduPilotStateLine, IsOneLineBetweenNewlinesWithNoSpaceBeforeBrackets) {
  JsonState s;
  s.timestamp_s = 1.25;
  s.gyro_FRD_radps = {0.1, -0.2, 0.3};
  s.accel_FRD_mps2 = {0, 0, -9.80665};
  s.p_NED_m = {1, 2, -3};
  s.v_NED_mps = {0.5, 0, 0};
  const std::string line = formatJsonState(s);
  ASSERT_GE(line.size(), 4u);
  EXPECT_EQ(line.front(), '\n');
  EXPECT_EQ(line.back(), '\n');
  EXPECT_EQ(line.find('\n', 1), line.size() - 1);  // one line
  EXPECT_EQ(line.find(' '), std::string::npos);    // SITL's sscanf("[%f, ...") wants ":["
  for (const char* key : {"\"gyro\":[", "\"accel_body\":[", "\"position\":[", "\"velocity\":[", "\"quaternion\":["})
    EXPECT_NE(line.find(key), std::string::npos) << key;
  const nlohmann::json j = nlohmann::json::parse(line);
  EXPECT_DOUBLE_EQ(j["timestamp"].get<double>(), 1.25);
  EXPECT_DOUBLE_EQ(j["imu"]["accel_body"][2].get<double>(), -9.80665);
  EXPECT_DOUBLE_EQ(j["imu"]["gyro"][1].get<double>(), -0.2);
  EXPECT_DOUBLE_EQ(j["position"][2].get<double>(), -3);
  EXPECT_EQ(j["quaternion"], nlohmann::json::array({1, 0, 0, 0}));
}

// ArduPilot's X quad (AP_MotorsMatrix, autopilots.md): motor m+1 sits front or back, right
// or left, and spins so, seen from above.
struct ApMotor {
  bool front;
  bool right;
  Spin spin;
};
constexpr ApMotor kArduPilotX[4] = {
    {true, true, Spin::kCcw},    // M1 front right CCW
    {false, false, Spin::kCcw},  // M2 back left CCW
    {true, false, Spin::kCw},    // M3 front left CW
    {false, true, Spin::kCw},    // M4 back right CW
};

TEST(ArduPilotChannels, TheDefaultMapPutsEachXMotorOnTheIrisRotorAtItsPlace) {
  const VehicleConfig iris = test::shippedVehicle("iris");
  const std::vector<int> channels = ArduPilotConfig{}.channels;
  ASSERT_EQ(channels.size(), iris.rotors.size());
  for (size_t i = 0; i < channels.size(); ++i) {
    const ApMotor& m = kArduPilotX[channels[i] - 1];
    const Eigen::Vector3d& p_B = iris.rotors[i].p_BR_B;  // FLU: front x > 0, right y < 0
    EXPECT_EQ(p_B.x() > 0, m.front) << "rotor " << i;
    EXPECT_EQ(p_B.y() < 0, m.right) << "rotor " << i;
    EXPECT_EQ(iris.rotors[i].spin, m.spin) << "rotor " << i;
  }
  // Negative control: ArduPilot's plus-frame-ordered guess [3, 4, 1, 2] puts motors elsewhere.
  const std::vector<int> wrong = {3, 4, 1, 2};
  int misplaced = 0;
  for (size_t i = 0; i < wrong.size(); ++i)
    misplaced += (iris.rotors[i].p_BR_B.y() < 0) != kArduPilotX[wrong[i] - 1].right;
  EXPECT_GT(misplaced, 0);
}

}  // namespace
}  // namespace quadsim
