// The `external` controller (DESIGN.md §4, §6): motor commands come from a flight controller
// in another process or on a board, over UDP or serial, in the raw, framed or ASCII
// protocol (docs/hil-protocol.md). It sits behind the Controller interface: the Simulation
// feeds it the truth and every sensor sample, and each update() is one exchange.
//
// Lockstep: update() sends the state and waits (wall clock) for the answer to it. The
// answer is a function of the states sent, so a lockstep run is as deterministic as a
// built-in one. No answer within timeout_s: the failsafe (hold the last command, or cut)
// applies for this period, the exchange counts as a timeout, and the next period sends
// the new state. No answer at all within startup_timeout_s, or (lockstep) no accepted
// answer for startup_timeout_s in a row after the first: RuntimeFailure (exit 3).
// Free-running (lockstep: false): update() sends the state and takes the newest answer
// already received; what the vehicle gets depends on wall-clock timing, so runs differ.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/control/controller.h"
#include "engine/core/body_state.h"
#include "engine/physics/vehicle_config.h"
#include "engine/sensors/sensors.h"
#include "hil/link_config.h"
#include "hil/link_counters.h"
#include "hil/quadsim_hil.h"
#include "hil/sequence_filter.h"
#include "hil/transport.h"

namespace quadsim {

class FaultSet;

class ExternalController : public Controller {
 public:
  /// Opens the link (throws RuntimeFailure when it cannot bind or open the device).
  ExternalController(const LinkConfig& config, const VehicleConfig& vehicle, double physics_rate_hz);
  /// Uses `transport` instead of opening one (tests).
  ExternalController(const LinkConfig& config, const VehicleConfig& vehicle, double physics_rate_hz,
                     std::unique_ptr<Transport> transport);

  /// Link faults (loss, delay, corrupt, duplicate) of this set apply to received messages,
  /// each decided by the answer's seq (raw: the exchange), not by its arrival order.
  void attachFaults(FaultSet* faults) { faults_ = faults; }

  /// Every physics tick, with the samples the flight software sees (after sensor faults):
  /// the framed state carries every IMU sample since the previous exchange.
  void observeSamples(int64_t tick, const SensorSamples& samples) override;
  /// Before update(), which runs only while the vehicle is armed: the true state and rotor
  /// speeds at `tick` (the state message carries them, and the armed flag).
  void observeTruth(int64_t tick, const BodyState& truth, std::span<const double> omega_radps) override;

  double rate_hz() const override { return config_.rate_hz; }
  void update(const Setpoint& setpoint, const Estimate& estimate, std::vector<double>* sigma) override;
  void reset() override {}

  /// Tells the peer the run is over (framed: a BYE message).
  void finish() override;

  /// link_failsafe (the failsafe begins), peer_lost, peer_recovered and a warning when every
  /// datagram the peer sends is refused (also printed on stderr as it happens, once).
  std::vector<ControllerEvent> takeEvents() override;
  std::optional<LinkTotals> linkTotals() const override;

  const LinkCounters& counters() const { return counters_; }
  const LinkConfig& config() const { return config_; }

 private:
  struct Delayed {
    int64_t release_tick;
    std::vector<uint8_t> bytes;
  };

  void buildState(const Setpoint& sp);
  void sendState();
  // Faults, then parse; returns true when `bytes` is an accepted answer to state seq_.
  bool handle(std::vector<uint8_t> bytes, bool injected);
  // Parses an answer; counts a rejection; on acceptance writes command_.
  bool accept(const std::vector<uint8_t>& bytes);
  // Whether an unaltered message answers the current state (for faults that remove it).
  bool answersCurrent(const std::vector<uint8_t>& bytes) const;
  // The key of a received message's link-fault decision (FaultSet::decidePacket).
  uint64_t faultKey(const std::vector<uint8_t>& bytes);
  void drainStale();
  // Puts this exchange on the failsafe; `why` is the link_failsafe event's detail when the
  // exchange before was not on it.
  void applyFailsafe(const std::string& why);
  // Counts a refused datagram (its size, the counter's name), false; warns once when all are.
  bool refuse(uint64_t* counter, size_t bytes, const char* reason);
  // What the refused datagrams look like: "16 bytes, expected 96: is the peer speaking raw?"
  std::string refusedText() const;
  // Lockstep: waits for the answer to the state just sent (the first: with resends).
  void awaitAnswer(std::chrono::steady_clock::time_point sent_at);
  // The exchange ended without an accepted answer within limit_s: the failsafe, the peer
  // given up for lost after startup_timeout_s of it; RuntimeFailure when it was the first.
  void noAnswer(bool first, bool removed_by_fault, double limit_s);
  // Free-running after the first answer: the failsafe on silence; `fresh`: an answer came.
  void freeRunning(bool fresh);
  std::string failsafeName() const;

  LinkConfig config_;
  size_t n_motors_;
  double dt_s_;
  uint32_t dt_ns_;
  std::unique_ptr<Transport> transport_;
  FaultSet* faults_ = nullptr;
  LinkCounters counters_;

  // State of the exchange.
  int64_t tick_ = 0;
  BodyState truth_;
  std::vector<double> omega_radps_;
  bool armed_ = false;
  uint32_t seq_ = 0;
  bool any_accepted_ = false;
  SequenceFilter sequence_;  // which sequenced answers are accepted
  bool waiting_ = false;  // lockstep: the current state is not answered yet
  std::vector<double> command_;  // the last accepted command
  std::vector<uint8_t> out_;     // the state message of this exchange
  qshl_state state_{};
  std::vector<qshl_imu> imu_batch_;
  uint8_t fresh_ = 0;
  std::deque<std::vector<uint8_t>> injected_copies_;  // duplicates made by a link fault
  std::deque<Delayed> delayed_;                       // answers held back by a delay fault
  uint32_t fault_key_id_ = 0;      // the id of the last message given a fault decision
  uint64_t fault_key_copies_ = 0;  // how many in a row had that id
  std::chrono::steady_clock::time_point last_answer_wall_;
  bool silent_ = false;  // free-running: the failsafe is on
  bool lost_ = false;    // lockstep: silent for startup_timeout_s, no longer waited for
  bool free_lost_ = false;  // free-running: silent for startup_timeout_s
  uint64_t seen_alive_ = 0;  // late + accepted answers when the peer was given up for lost

  // What the events say.
  std::vector<ControllerEvent> events_;  // not taken yet
  bool on_failsafe_ = false;             // the last exchange ended on the failsafe
  uint64_t lost_at_exchange_ = 0;        // the exchange the peer was given up for lost in
  uint64_t received_since_accept_ = 0;   // datagrams parsed since the last accepted answer
  uint64_t refused_since_accept_ = 0;    // of those, refused for their form
  size_t refused_bytes_ = 0;             // the size of the last refused one
  const char* refused_reason_ = "";      // and why (a LinkCounters dropped name)
  bool warned_refused_ = false;
  bool corrupted_ = false;  // accept() is reading a message a corrupt link fault altered
};

}  // namespace quadsim
