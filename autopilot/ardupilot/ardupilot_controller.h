// The `ardupilot` controller (issue 13): quadsim is ArduPilot SITL's JSON physics backend
// (/work/shared/reference/autopilots.md). It sits behind the Controller interface like the
// HIL link (hil/external_controller.h), with the roles reversed: SITL sends, quadsim answers.
//
// Lockstep on the servo packets: every update() (one per servo frame, rate_hz = SITL's
// frame rate) first answers the frame received at the previous update() with the state
// of this tick, the physics having advanced by exactly one frame under that frame's PWM;
// then it waits (wall clock) for SITL's next frame, whose PWM drives the next step. SITL's
// clock is the answers' timestamp, so the run is as deterministic as SITL's output.
// No frame within timeout_s: the failsafe (hold the last PWM, or cut) for this frame,
// counted as a timeout. No first frame within startup_timeout_s: RuntimeFailure (exit 3).
// Silent for startup_timeout_s after the first: the peer is lost (counted, events), frames
// go on without waiting until SITL sends again.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "autopilot/ardupilot/ardupilot_config.h"
#include "autopilot/ardupilot/firmware_process.h"
#include "autopilot/ardupilot/json_backend.h"
#include "autopilot/mavlink/gcs_session.h"
#include "engine/control/controller.h"
#include "engine/core/body_state.h"
#include "engine/core/geodetic.h"
#include "engine/physics/vehicle_config.h"
#include "hil/link_counters.h"
#include "hil/transport.h"

namespace quadsim {

/// What the JSON link exchanged, beyond the HIL link's counts (summary.json `link`).
struct ArduPilotCounters {
  LinkCounters link;             // exchanges, timeouts, failsafe, lost, dropped by reason
  uint64_t servo_packets = 0;    // servo packets accepted (resends included)
  uint64_t resends = 0;          // a frame SITL sent again (it missed the answer): re-answered
  uint64_t answers_sent = 0;     // JSON state lines sent
  uint16_t frame_rate_hz = 0;    // as SITL's packets say
  uint32_t first_frame_count = 0;
  uint32_t last_frame_count = 0;
  int pwm_min_us = -1;           // over the mapped channels of every accepted packet
  int pwm_max_us = -1;
  uint64_t frames_unset = 0;     // frames with a mapped channel at 0 µs (SITL's outputs not up yet)
  uint64_t frames_above_idle = 0;  // frames with a mapped channel above 1000 µs (motors turning)
  uint64_t mavlink_bytes = 0;    // read from SITL's MAVLink port
  bool sitl_read_json = false;   // SITL printed "JSON received:" (when quadsim started it)
  nlohmann::json toJson() const;
};

class ArduPilotController : public Controller {
 public:
  /// Binds 127.0.0.1:9002 + 10 instance and, when config.firmware is set, starts SITL
  /// (home, heading for its --home). Throws RuntimeFailure when it cannot.
  ArduPilotController(const ArduPilotConfig& config, const VehicleConfig& vehicle, double physics_rate_hz,
                      const GeodeticPoint& home, double home_heading_deg);
  ~ArduPilotController() override;

  void observeSamples(int64_t tick, const SensorSamples& samples) override;
  void observeTruth(int64_t tick, const BodyState& truth, std::span<const double> omega_radps) override;
  double rate_hz() const override { return config_.rate_hz; }
  void update(const Setpoint& setpoint, const Estimate& estimate, std::vector<double>* sigma) override;
  void reset() override {}
  /// Stops SITL when quadsim started it.
  void finish() override;
  std::vector<ControllerEvent> takeEvents() override;
  std::optional<LinkTotals> linkTotals() const override;
  /// ArduPilot flies itself: the timeline's commands go to it over MAVLink (GUIDED mode,
  /// arm, takeoff, reposition, mode LAND, parameters), through the ground-station session.
  bool takesCommands() const override { return true; }
  void command(int64_t tick, const Command& command, const Estimate& estimate) override;

  const ArduPilotCounters& counters() const { return counters_; }
  /// The ground-station session (null with gcs: false).
  const mavlink::GcsSession* gcs() const { return gcs_.get(); }
  /// summary.json `link`: the JSON link's counters and the session's (`gcs`).
  nlohmann::json toJson() const;
  /// The state line the last answer carried (tests).
  const std::string& lastAnswer() const { return answer_; }

 private:
  void sendAnswer();
  // Waits up to limit_s for the next servo frame; true when one was accepted.
  bool awaitFrame(double limit_s);
  // Parses a datagram; returns true when it is a new frame (its PWM now commands).
  bool accept(const std::vector<uint8_t>& bytes);
  bool refuse(uint64_t* counter, size_t bytes, const char* reason);
  void noFrame(bool first);
  void applyFailsafe(const std::string& why);
  void pollWhileLost();
  // Moves the MAVLink bytes both ways and runs the session at this frame's sim time.
  void pumpGcs();

  ArduPilotConfig config_;
  double dt_s_;
  std::unique_ptr<UdpSocket> socket_;
  std::unique_ptr<FirmwareProcess> firmware_;  // the SITL process and/or its MAVLink connection
  std::unique_ptr<mavlink::GcsSession> gcs_;
  LocalEnuFrame enu_;                           // home: goto positions -> latitude, longitude
  std::vector<uint8_t> rx_;
  bool warned_gcs_lost_ = false;
  uint64_t refused_here_ = 0;  // commands refused before the session (gcs: false, sticks)
  ArduPilotCounters counters_;

  // State of the exchange.
  int64_t tick_ = 0;
  BodyState truth_;
  Eigen::Vector3d gyro_B_radps_ = Eigen::Vector3d::Zero();               // FLU, last IMU sample
  Eigen::Vector3d accel_B_mps2_ = Eigen::Vector3d(0, 0, 9.80665);        // FLU specific force
  bool any_frame_ = false;
  bool owed_ = false;  // the last accepted frame is not answered yet
  std::string answer_;
  std::vector<double> command_;
  std::chrono::steady_clock::time_point last_frame_wall_;
  bool lost_ = false;
  bool on_failsafe_ = false;
  uint64_t lost_at_exchange_ = 0;
  uint64_t refused_in_a_row_ = 0;
  bool warned_refused_ = false;
  std::vector<ControllerEvent> events_;
};

}  // namespace quadsim
