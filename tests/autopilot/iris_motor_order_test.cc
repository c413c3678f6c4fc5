// The iris against ArduPilot's copter-X mixer (shared/reference/autopilots.md, "quad motor
// order"): with the ardupilot controller's default channels [1, 2, 3, 4], servo output Mn
// drives the rotor ArduPilot puts there (M1 front-right CCW, M2 back-left CCW, M3 front-left
// CW, M4 back-right CW), all outputs equal do not yaw the vehicle, and raising the CCW pair
// yaws it clockwise seen from above (positive yaw in NED), as ArduPilot's yaw mixing expects.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "autopilot/ardupilot/ardupilot_config.h"
#include "tests/test_support.h"
#include "tests/test_vehicles.h"

namespace quadsim {
namespace {

struct XMotor {
  int servo;       // ArduPilot's Mn
  double x_sign;   // front +1, back -1 (body FLU)
  double y_sign;   // left +1, right -1
  Spin spin;
};

TEST(IrisMotorOrder, DefaultChannelsAreArduPilotsCopterX) {
  const VehicleConfig iris = test::shippedVehicle("iris");
  const ArduPilotConfig ap;  // channels {1, 2, 3, 4}
  ASSERT_EQ(iris.rotors.size(), ap.channels.size());
  const XMotor want[] = {{1, +1, -1, Spin::kCcw}, {2, -1, +1, Spin::kCcw}, {3, +1, +1, Spin::kCw}, {4, -1, -1, Spin::kCw}};
  for (const XMotor& m : want) {
    size_t rotor = 0;
    while (rotor < ap.channels.size() && ap.channels[rotor] != m.servo) ++rotor;
    ASSERT_LT(rotor, iris.rotors.size()) << "no rotor on M" << m.servo;
    const RotorConfig& r = iris.rotors[rotor];
    EXPECT_GT(r.p_BR_B.x() * m.x_sign, 0) << "M" << m.servo;
    EXPECT_GT(r.p_BR_B.y() * m.y_sign, 0) << "M" << m.servo;
    EXPECT_EQ(r.spin, m.spin) << "M" << m.servo;
  }
}

// The yaw rate r [rad/s, FLU: positive counter-clockwise from above] at the end of 2 s of
// open-loop flight on these throttles (channels in the iris's rotor order = M1..M4).
double finalYawRate(const std::string& motors) {
  test::TempDir dir;
  test::writeFile(dir.str("s.yaml"), "vehicle: iris\nduration_s: 2\ncontroller: {type: open_loop}\n"
                                     "initial: {position_m: [0, 0, 50]}\nend_on_crash: false\n"
                                     "timeline:\n  - {at_s: 0, motors: " + motors + "}\n");
  const test::Result r = test::quadsim({"run", dir.str("s.yaml"), "--quiet", "--out", dir.str("out")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string log = test::readFile(dir.str("out/log.csv"));
  const std::vector<std::string> head = test::splitCsv(log.substr(0, log.find('\n')));
  std::string last = log.substr(0, log.size() - 1);
  last = last.substr(last.rfind('\n') + 1);
  const std::vector<std::string> row = test::splitCsv(last);
  for (size_t i = 0; i < head.size(); ++i)
    if (head[i] == "r_radps") return std::stod(row[i]);
  ADD_FAILURE() << "no r_radps column";
  return NAN;
}

TEST(IrisMotorOrder, EqualOutputsDoNotYawAndTheCcwPairYawsClockwise) {
  EXPECT_NEAR(finalYawRate("[0.7, 0.7, 0.7, 0.7]"), 0.0, 1e-9);
  // M1 and M2 (CCW) up: their drag torque turns the body clockwise from above, r < 0 in FLU,
  // which is ArduPilot's positive (NED) yaw.
  EXPECT_LT(finalYawRate("[0.75, 0.75, 0.7, 0.7]"), -0.1);
  EXPECT_GT(finalYawRate("[0.7, 0.7, 0.75, 0.75]"), 0.1);
}

}  // namespace
}  // namespace quadsim
