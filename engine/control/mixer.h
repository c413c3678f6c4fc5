// Control allocation for any multirotor: the allocation matrix built from the rotor
// geometry, its pseudo-inverse, and saturation handled so that attitude wins over thrust.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "engine/physics/vehicle_config.h"

namespace quadsim {

/// Per-rotor values with at most kMaxRotors entries, held without heap allocation (the
/// mixer runs every controller tick).
using RotorVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxRotors, 1>;

class Mixer {
 public:
  /// Builds the 4 x N allocation matrix B with column i = [a_z; r x a - s kappa a] per unit
  /// thrust of rotor i (kappa = torque/thrust: km/kf, or c/a for the linear model), so that
  /// [thrust along body z; roll, pitch, yaw torque] = B f. Throws std::invalid_argument if
  /// B cannot produce independent thrust, roll, pitch and yaw (rank < 4).
  explicit Mixer(const VehicleConfig& vehicle);

  /// Throttle per rotor for a demanded body-z thrust [N] and body torque [N m], each rotor's
  /// thrust kept within [0, f_max]. Priority when the demand does not fit: roll and pitch
  /// torque first (scaled down only if no collective thrust makes them fit), then the
  /// collective thrust (shifted as little as possible), then yaw torque (scaled down).
  std::vector<double> mix(double thrust_N, const Eigen::Vector3d& tau_B) const;
  /// The same into *sigma (resized to the rotor count), for callers that reuse a buffer.
  void mix(double thrust_N, const Eigen::Vector3d& tau_B, std::vector<double>* sigma) const;

  /// Rotor thrusts [N] for the same demand (what mix() converts to throttle).
  RotorVector allocate(double thrust_N, const Eigen::Vector3d& tau_B) const;

  /// Takes failed rotors out of the allocation (available[i] false): their columns are
  /// removed and the pseudo-inverse rebuilt over the rest. Returns false (and keeps the
  /// previous allocation) if the remaining rotors cannot control thrust, roll, pitch and yaw.
  bool setAvailable(const std::vector<bool>& available);

  /// Throttle that makes rotor i produce thrust f_N in steady state.
  double throttleForThrust(size_t i, double f_N) const;

  const Eigen::MatrixXd& allocation() const { return B_; }
  const Eigen::VectorXd& maxThrust_N() const { return f_max_; }
  /// Body-z thrust with every rotor at full thrust.
  double maxCollectiveThrust_N() const;

 private:
  std::vector<MotorConfig> motors_;
  Eigen::MatrixXd B_;       // 4 x N
  Eigen::MatrixXd B_pinv_;  // N x 4
  // Thrust, roll and pitch are allocated with the pseudo-inverse of B's first three rows;
  // yaw acts in their null space (it cannot disturb them) along yaw_null_, yaw_gain_ = the
  // yaw torque per unit of it. With a rotor out, a hexarotor keeps thrust, roll and pitch
  // while its yaw gives way.
  Eigen::MatrixXd B3_pinv_;  // N x 3
  Eigen::VectorXd yaw_null_;
  double yaw_gain_ = 0;
  void rebuild(const Eigen::MatrixXd& B);
  Eigen::VectorXd f_max_;   // per rotor, 0 for a rotor taken out
  Eigen::VectorXd f_max_nominal_;
};

/// The rotor speeds [rad/s] at which the vehicle hovers level (the mixer's allocation of
/// thrust m g with no torque, each rotor at the speed its throttle settles to). Throws
/// std::invalid_argument for an airframe the Mixer rejects.
std::vector<double> hoverSpeeds_radps(const VehicleConfig& vehicle, double gravity_mps2);

}  // namespace quadsim
