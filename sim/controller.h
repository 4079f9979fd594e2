#pragma once
/// \file
/// Hover and low-speed flight controller: a discrete LQR with integral action, designed on the
/// numerical linearization of the nonlinear model about hover trim.
///
/// Design (done once, in the constructor):
/// 1. Linearize about hover trim (16 error states, dynamics/linearize.h).
/// 2. Rotor speed and governor are left to the governor (truncated). That leaves 14 states:
///    position, velocity (body), attitude error (body rotation vector), rates and the flapping a1, b1.
///    No navigation filter measures flapping, so the controller predicts it with the discretized
///    flapping rows of the model from the measured states and its own (saturated) inputs: the
///    flapping is stable (tau_e = 0.12 s), so the prediction converges from any start. (Designing on
///    the 12 rigid-body states alone, flapping residualized, left the roll-flap mode nearly
///    undamped on the full model: measured, see the test.)
/// 3. Four integrators are appended: north, east, down position error (in the heading frame) and the
///    yaw error, for zero steady-state error in wind.
/// 4. The 16-state model is discretized at the control rate (zero-order hold) and the discrete
///    algebraic Riccati equation is solved by the structure-preserving doubling algorithm.
/// 5. The resulting controller (gain, integrators and flapping predictor) is checked on the FULL
///    16-state linearization (rotor speed and governor included) in closed loop: every eigenvalue
///    must lie inside the unit circle, or the design fails.
///
/// Running: errors are expressed in the heading frame (world rotated by the set-point heading), so
/// one gain holds at any heading. The controller sees only a NavEstimate (never the truth), so a
/// navigation filter can sit in front of it.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dynamics/linearize.h"
#include "dynamics/trim.h"
#include "dynamics/vehicle.h"

namespace helisim::sim {

/// What the navigation filter (or the truth, for comparison) tells the controller.
struct NavEstimate {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< position, NED (m)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< velocity, NED (m/s)
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();  ///< body rates (rad/s)
};

/// The commanded flight: p_ref(t) = p_W + v_W (t - t0); heading held.
struct Setpoint {
  double t0 = 0.0;                                ///< s, time the set point takes effect
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< NED (m)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< NED (m/s), feed-forward and reference motion
  double heading = 0.0;                           ///< rad
};

/// LQR weights (Bryson's rule: the largest acceptable excursion of each) and limits.
struct ControllerParams {
  double max_pos_error = 1.0;       ///< m
  double max_vel_error = 1.0;       ///< m/s
  double max_att_error = 0.1;       ///< rad
  double max_rate_error = 0.5;      ///< rad/s
  double max_int_pos_error = 2.0;   ///< m s
  double max_int_yaw_error = 0.5;   ///< rad s
  double max_col_action = 0.05;     ///< rad
  double max_cyclic_action = 0.03;  ///< rad
  double max_ped_action = 0.1;      ///< rad
  double max_int_pos = 5.0;         ///< m s, integrator clamp (anti-windup)
  double max_int_yaw = 1.0;         ///< rad s
};
const std::vector<FieldSpec<ControllerParams>>& ControllerParamSpecs();

class HoverController {
 public:
  /// Designs the gain (throws SetupError if the closed loop is not stable on the full model).
  HoverController(const ControllerParams& params, const dynamics::TrimResult& trim, const dynamics::LinearModel& linear,
                  const dynamics::VehicleParams& vehicle, double dt);

  /// Sets the integrators so that the first output equals `u_hold` (the trim the plant starts in,
  /// e.g. in a mean wind the design trim did not have), and the flapping prediction to its error.
  void Initialize(double t, const NavEstimate& nav, const Setpoint& sp, const dynamics::Controls& u_hold,
                  const Eigen::Vector2d& flap_error);

  /// Control for the interval [t, t + dt): trim + LQR feedback. Advances the integrators.
  /// The result is not saturated here: the vehicle model saturates at its control limits.
  dynamics::Controls Update(double t, const NavEstimate& nav, const Setpoint& sp);

  /// Largest closed-loop eigenvalue magnitude on the full linearization (< 1: stable).
  double closed_loop_spectral_radius() const { return spectral_radius_; }
  /// Smallest damping ratio of the oscillatory closed-loop modes (continuous equivalent).
  double closed_loop_min_damping() const { return min_damping_; }
  const Eigen::MatrixXd& gain() const { return K_; }
  /// Flat mutable state (integrators), for checkpointing.
  Eigen::Vector4d integrators() const { return z_; }

 private:
  Eigen::Matrix<double, 18, 1> ErrorVector(double t, const NavEstimate& nav, const Setpoint& sp) const;

  ControllerParams params_;
  dynamics::VehicleParams params_vehicle_;
  double dt_;
  dynamics::Controls u_trim_;
  Eigen::Quaterniond q_trim0_;                      // trim attitude at heading 0
  Eigen::MatrixXd K_;                               // 4 x 18: [pos vel att rate a1 b1 | 4 integrators]
  Eigen::MatrixXd flap_A_;                          // 2 x 14 discrete flapping rows
  Eigen::MatrixXd flap_B_;                          // 2 x 4
  Eigen::Vector2d flap_ = Eigen::Vector2d::Zero();  // predicted flapping error (rad)
  Eigen::Vector4d z_ = Eigen::Vector4d::Zero();
  double spectral_radius_ = 0.0;
  double min_damping_ = 0.0;
};

/// Solves the discrete algebraic Riccati equation P = A'PA - A'PB (R + B'PB)^-1 B'PA + Q by the
/// structure-preserving doubling algorithm. Throws SetupError if it does not converge.
Eigen::MatrixXd SolveDare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                          const Eigen::MatrixXd& R);
/// Zero-order-hold discretization of (A, B) at step dt.
void DiscretizeZoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double dt, Eigen::MatrixXd* Ad,
                   Eigen::MatrixXd* Bd);

}  // namespace helisim::sim
