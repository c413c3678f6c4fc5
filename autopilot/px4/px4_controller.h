// The `px4` controller (issue 13): quadsim is the simulator PX4 SITL's simulator_mavlink
// module connects to (reference: /work/shared/reference/autopilots.md, "PX4 SITL"). It sits
// behind the Controller interface like the HIL link and the ArduPilot backend.
//
// Every update() (rate_hz, 250 Hz by default) sends one HIL_SENSOR with time_usec = this
// tick's time (PX4's whole clock), preceded by a HIL_GPS when the GPS made a new fix. The
// samples are quadsim's own sensor models with their noise and faults. Lockstep: once PX4's
// first HIL_ACTUATOR_CONTROLS has arrived, each HIL_SENSOR waits (wall clock, timeout_s)
// for the answer carrying its time_usec, whose controls[channel - 1] are the rotors'
// throttle from this tick on; no answer: the failsafe (hold or cut), counted as a timeout.
// Before the first answer (PX4's modules starting, ~0.3 s of its time) the exchanges are
// paced at about real time and not waited for, as PX4 needs; until PX4's ground-station
// link is heard (its startup script starts it last, in wall time) they keep to about real
// time too. PX4 closing the connection (it never reconnects): peer lost, the failsafe for
// the rest of the run. PX4 silent for startup_timeout_s in lockstep: given up for lost
// (counted, an event), the exchanges go on without waiting, on the failsafe, until it
// answers again (peer_recovered).
//
// The timeline's commands (arm, takeoff, goto, hold, land, disarm, mode, param) go to PX4 over
// its MAVLink offboard/API port (UDP 14540 + instance <- 14580 + instance), through a
// ground-station session pumped once per exchange on the sim clock (gcs_session.h).
//
// With config.firmware set, quadsim starts PX4 itself (autopilot/px4/px4_process.h) in the
// run folder; otherwise it waits startup_timeout_s for a PX4 started by hand.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "autopilot/mavlink/mavlink.h"
#include "autopilot/px4/px4_config.h"
#include "autopilot/common/child_process.h"
#include "autopilot/mavlink/gcs_session.h"
#include "autopilot/px4/px4_process.h"
#include "autopilot/px4/tcp_server.h"
#include "engine/control/controller.h"
#include "engine/core/geodetic.h"
#include "engine/physics/vehicle_config.h"
#include "hil/link_counters.h"
#include "hil/transport.h"

namespace quadsim {

/// What the simulator link exchanged, beyond the HIL link's counts (summary.json `link`).
struct Px4Counters {
  LinkCounters link;                 // exchanges, timeouts, failsafe, lost, rtt_us
  uint64_t hil_sensor_sent = 0;
  uint64_t hil_gps_sent = 0;
  uint64_t actuator_messages = 0;    // HIL_ACTUATOR_CONTROLS received
  uint64_t lockstep_answers = 0;     // of which answered the HIL_SENSOR waited for
  uint64_t unpaired = 0;             // of which carried another time_usec (skipped)
  uint64_t other_messages = 0;       // frames of other messages from PX4 (HEARTBEAT, COMMAND_LONG...)
  double first_answer_t_s = -1;      // sim time of the first actuator message (-1: none)
  double armed_t_s = -1;             // sim time PX4 first reported armed outputs (mode 0x80)
  float control_max = 0;             // largest mapped control received
  double wait_wall_s = 0;            // wall clock spent waiting for PX4 (lockstep and pacing)
  // quadsim's own share of each lockstep exchange: wall clock from PX4's answer to the next
  // HIL_SENSOR sent (the physics ticks, sensors, logging and encoding between them).
  double own_wall_s = 0;
  uint64_t own_exchanges = 0;
  mavlink::ParserCounters parser;    // bytes and frames the MAVLink parser refused
  nlohmann::json toJson() const;
};

class Px4Controller : public Controller {
 public:
  /// Listens on 127.0.0.1:4560 + instance, binds the ground-station port (config.gcs) and,
  /// when config.firmware is set, starts PX4 with its working directory in run_dir/px4 and
  /// its console in run_dir/autopilot.log. `home` is the world frame's origin (goto
  /// positions, AMSL altitudes). Throws RuntimeFailure when it cannot.
  Px4Controller(const Px4Config& config, const VehicleConfig& vehicle, double physics_rate_hz,
                const std::string& run_dir, const GeodeticPoint& home = kKsfoHome);
  ~Px4Controller() override;

  void observeSamples(int64_t tick, const SensorSamples& samples) override;
  void observeTruth(int64_t tick, const BodyState& truth, std::span<const double> omega_radps) override;
  double rate_hz() const override { return config_.rate_hz; }
  void update(const Setpoint& setpoint, const Estimate& estimate, std::vector<double>* sigma) override;
  void reset() override {}
  /// Stops PX4 when quadsim started it.
  void finish() override;
  std::vector<ControllerEvent> takeEvents() override;
  std::optional<LinkTotals> linkTotals() const override;
  /// PX4 flies itself: the timeline's commands go to it over MAVLink.
  bool takesCommands() const override { return true; }
  void command(int64_t tick, const Command& command, const Estimate& estimate) override;

  const Px4Counters& counters() const { return counters_; }
  /// summary.json `link`: the counters, and the ground-station session's as `gcs`.
  nlohmann::json toJson() const;
  /// The ground-station session (null with gcs: false).
  const mavlink::GcsSession* gcs() const { return gcs_.get(); }

 private:
  uint64_t timeUsec() const;
  void connect();
  void sendSensors();
  // Reads and parses what PX4 sent within timeout_s; true when the HIL_ACTUATOR_CONTROLS
  // for time_usec `wanted` (0: any) was among it.
  bool readFrames(double timeout_s, uint64_t wanted);
  void handleFrame(const mavlink::Frame& frame, uint64_t wanted, bool* answered);
  bool awaitAnswer(uint64_t wanted);
  void pace();
  bool booting() const;
  void paceLockstep();
  std::chrono::steady_clock::time_point paceTarget() const;
  void applyFailsafe(const std::string& why);
  void peerLost();
  void giveUpSilent();
  void pollWhileSilent();
  void pumpGcs();

  Px4Config config_;
  double dt_s_;
  std::string run_dir_;
  std::unique_ptr<TcpServer> server_;
  std::unique_ptr<ChildProcess> firmware_;
  LocalEnuFrame enu_;                         // home: goto positions -> latitude, longitude
  std::unique_ptr<UdpSocket> gcs_socket_;     // 127.0.0.1:14540 + instance
  std::unique_ptr<mavlink::GcsSession> gcs_;
  Px4Counters counters_;
  mavlink::Parser parser_;
  uint8_t seq_ = 0;

  // State of the exchange.
  int64_t tick_ = 0;
  SensorSamples samples_;
  bool mag_fresh_ = false, baro_fresh_ = false, gps_fresh_ = false;
  bool lockstep_ = false;  // PX4's first actuator message has arrived
  bool lost_ = false;    // PX4 closed the connection
  bool silent_ = false;  // PX4 given up for lost after startup_timeout_s without an answer
  std::chrono::steady_clock::time_point last_answer_wall_;
  bool on_failsafe_ = false;
  std::vector<double> command_;
  std::chrono::steady_clock::time_point pace_start_wall_;
  std::optional<std::chrono::steady_clock::time_point> answered_at_;  // the last answer's arrival
  int64_t pace_start_tick_ = -1;
  std::vector<uint8_t> rx_;
  std::vector<ControllerEvent> events_;
  uint64_t refused_here_ = 0;  // commands refused before the session (commands_refused)
};

}  // namespace quadsim
