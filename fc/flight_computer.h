// The flight software of quadsim-fc: turns one state message of the HIL link into one
// command message (docs/hil-protocol.md). It flies quadsim's own cascaded controller.
//
//   framed  runs its own Estimator on the raw IMU/baro/mag/GPS samples of each message
//           (the simulator's, set up the same way: app/scenario/flight_software.h), and
//           follows the set point the simulator's commander puts in each message;
//   raw     gets only the 9-float state (attitude, position, body rates): it takes the
//   ascii   velocity as the difference of successive positions, and runs its own commander
//           on the scenario's timeline (arm, takeoff, hold, goto, land, sticks at their
//           at_s), counting time as one exchange period per message.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/scenario/scenario.h"
#include "engine/control/controller.h"
#include "engine/control/commander.h"
#include "engine/estimation/estimator.h"
#include "hil/link_config.h"
#include "hil/quadsim_hil.h"

namespace quadsim {

class FlightComputer {
 public:
  FlightComputer(const ScenarioConfig& scenario, LinkProtocol protocol);

  /// The answer to one received message; empty when there is none to send (a bad message,
  /// or the end of the run, after which done() is true).
  std::vector<uint8_t> answer(const std::vector<uint8_t>& message);

  bool done() const { return done_; }
  uint64_t answered() const { return answered_; }
  uint64_t rejected() const { return rejected_; }
  /// Why the last rejected message was: "16 bytes, expected a 36-byte raw state".
  const std::string& lastRejection() const { return last_rejection_; }

 private:
  std::vector<uint8_t> answerFramed(const std::vector<uint8_t>& message);
  std::vector<uint8_t> answerRaw(const float state[9], uint32_t seq, double t_s);
  void replaySamples(const qshl_state& s);
  // Counts a rejected message of `bytes` bytes and says why; returns no answer.
  std::vector<uint8_t> reject(size_t bytes, const std::string& why);

  ScenarioConfig scenario_;
  LinkProtocol protocol_;
  double control_dt_s_;
  std::unique_ptr<Controller> controller_;  // quadsim's cascaded controller at the link rate
  std::unique_ptr<Estimator> estimator_;  // framed, unless the scenario says estimator: truth
  Commander commander_;                   // raw and ascii
  size_t next_entry_ = 0;
  std::vector<double> sigma_;

  // raw/ascii: the previous position, for the velocity.
  bool has_previous_ = false;
  Eigen::Vector3d previous_p_W_ = Eigen::Vector3d::Zero();
  uint64_t raw_messages_ = 0;

  // A resent state (same seq) gets the same answer, without a second controller step.
  bool has_last_ = false;
  uint32_t last_seq_ = 0;
  std::vector<uint8_t> last_answer_;

  bool done_ = false;
  uint64_t answered_ = 0;
  uint64_t rejected_ = 0;
  std::string last_rejection_;
};

}  // namespace quadsim
