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

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dynamics/linearize.h"
#include "dynamics/trim.h"
#include "dynamics/vehicle.h"
#include "sim/reference.h"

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

/// One design point of the controller: the gain, the flapping predictor and the feed-forward maps
/// designed at one trim (immutable, shared between runs: see DesignCache).
struct ControllerDesign {
  Eigen::Vector3d v_H = Eigen::Vector3d::Zero();  ///< m/s, the trim's velocity in the heading frame (fwd, right, down)
  dynamics::Controls u_trim;
  Eigen::Quaterniond q_trim0 = Eigen::Quaterniond::Identity();  ///< trim attitude at heading 0
  Eigen::Vector2d tilt_trim = Eigen::Vector2d::Zero();          ///< rad, roll and pitch of q_trim0
  Eigen::Vector2d flap_trim = Eigen::Vector2d::Zero();          ///< rad, a1, b1 at trim
  Eigen::MatrixXd K;                                            ///< 4 x 18: [pos vel att rate a1 b1 | 4 integrators]
  Eigen::MatrixXd flap_A;                                       ///< 2 x 14 discrete flapping rows
  Eigen::MatrixXd flap_B;                                       ///< 2 x 4
  /// Acceleration feed-forward: the accelerated trim of the linearization, [du (4); roll, pitch
  /// (body rotation, 2); a1, b1 (2)] per m/s^2 of acceleration in the trim's body axes.
  Eigen::Matrix<double, 8, 3> ff = Eigen::Matrix<double, 8, 3>::Zero();
  double spectral_radius = 0.0;  ///< largest closed-loop eigenvalue magnitude, full linearization
  double min_damping = 0.0;      ///< smallest damping ratio of the oscillatory closed-loop modes
};

/// Designs at one trim (steps 1-5 above, and the feed-forward map). Throws SetupError if the closed
/// loop is not stable on the full model (the margins check at this design point).
ControllerDesign DesignController(const ControllerParams& params, const dynamics::TrimResult& trim,
                                  const dynamics::LinearModel& linear, const dynamics::VehicleParams& vehicle,
                                  double dt);

/// Tracking limits of the controller (reference: in a scenario, with the trajectory's limits).
struct TrackingLimits {
  double max_pos_error = 5.0;        ///< m, each axis of the position error the gain sees is clamped to it
  double max_vel_error = 3.0;        ///< m/s, likewise the velocity error
  double max_command_tilt = 0.4363;  ///< rad (25 deg), the reference attitude's tilt (trim + feed-forward)
};

/// The grid of design points: forward, sideward and vertical speeds in the heading frame. The
/// controller interpolates (trilinearly) between the corners of the cell holding the reference's
/// velocity; beyond the grid the velocity is clamped to it.
struct GainGrid {
  std::vector<double> forward = {-12, -8, -4, 0, 4, 8, 12};  ///< m/s
  std::vector<double> lateral = {-8, -4, 0, 4, 8};           ///< m/s, to the right
  std::vector<double> down = {-2, 0, 2};                     ///< m/s, positive down
  /// The corners (i, j, k) and trilinear weights of v_H's cell; corners of zero weight are left out.
  void Corners(const Eigen::Vector3d& v_H, std::vector<std::array<int, 3>>* idx, std::vector<double>* w) const;
  Eigen::Vector3d NodeVelocity(const std::array<int, 3>& n) const { return {forward[n[0]], lateral[n[1]], down[n[2]]}; }
  int HoverIndex(int axis) const;
};

/// The design points a run needs, each designed once per process: the trim in still air at the
/// node's velocity (heading 0, at `altitude`), its linearization and DesignController, cached by
/// (controller weights, vehicle, environment, dt, altitude, node) so a campaign designs each once.
class GainSchedule {
 public:
  GainSchedule(const ControllerParams& params, const dynamics::VehicleParams& vehicle, const dynamics::Environment& env,
               double dt, double altitude, GainGrid grid = {});
  /// A schedule of one design point (at the grid's hover node): the hover-only controller.
  explicit GainSchedule(ControllerDesign hover);
  /// Designs (or takes from the cache) every corner of the cells the velocities (heading frame)
  /// fall in. Throws SetupError if a trim or a design fails.
  void Require(const std::vector<Eigen::Vector3d>& v_H);
  /// Designs every node of the grid (the start-up check of all margins, and the tests).
  void RequireAll();
  /// The design at a node that Require designed (null if not).
  const ControllerDesign* At(const std::array<int, 3>& n) const;
  const GainGrid& grid() const { return grid_; }
  /// Every design point held, in node order.
  std::vector<const ControllerDesign*> designs() const;

 private:
  static std::shared_ptr<const ControllerDesign> Design(const ControllerParams& params,
                                                        const dynamics::VehicleParams& vehicle,
                                                        const dynamics::Environment& env, double dt, double altitude,
                                                        const Eigen::Vector3d& v_H);
  ControllerParams params_;
  dynamics::VehicleParams vehicle_;
  dynamics::Environment env_;
  double dt_, altitude_;
  GainGrid grid_;
  std::map<std::array<int, 3>, std::shared_ptr<const ControllerDesign>> nodes_;
};

/// The flight controller: LQR with integral action about the trim at the reference's velocity,
/// its gain, trim controls, trim attitude and flapping predictor interpolated over the design
/// points of a GainSchedule (scheduled by the reference's velocity in the heading frame: the
/// vehicle has no air-data sensor, and in still air it is the airspeed), the reference's
/// acceleration fed forward as an accelerated trim, errors and the reference tilt limited,
/// integrators clamped and frozen while a control saturates (anti-windup) and rotated with the
/// heading. At the hover node with a still reference it computes exactly what the hover-only
/// controller did.
class FlightController {
 public:
  /// The schedule must hold the hover node (and every node the references will need).
  FlightController(const ControllerParams& params, const TrackingLimits& limits,
                   std::shared_ptr<const GainSchedule> schedule, const dynamics::VehicleParams& vehicle, double dt);

  /// Sets the integrators so that the first output equals `u_hold` (the trim the plant starts in,
  /// e.g. in a mean wind the design trim did not have), and the flapping prediction to its error
  /// (the state's flapping less the hover design trim's).
  void Initialize(const NavEstimate& nav, const ReferenceSample& ref, const dynamics::Controls& u_hold,
                  const Eigen::Vector2d& flap_error);
  /// Control for the interval [t, t + dt): trim + feed-forward + LQR feedback. Advances the
  /// integrators. Not saturated here: the vehicle model saturates at its control limits.
  dynamics::Controls Update(const NavEstimate& nav, const ReferenceSample& ref);

  /// Largest closed-loop eigenvalue magnitude over the design points (< 1: stable).
  double closed_loop_spectral_radius() const;
  /// Smallest damping ratio over the design points.
  double closed_loop_min_damping() const;
  int design_points() const { return static_cast<int>(schedule_->designs().size()); }
  const Eigen::MatrixXd& gain() const { return hover_->K; }
  Eigen::Vector4d integrators() const { return z_; }

 private:
  // The design in force for a reference (the node itself, or the blend into blend_).
  const ControllerDesign& Scheduled(const ReferenceSample& ref);
  Eigen::Matrix<double, 18, 1> ErrorVector(const NavEstimate& nav, const ReferenceSample& ref,
                                           const ControllerDesign& d, const Eigen::Matrix<double, 8, 1>& xff) const;

  ControllerParams params_;
  TrackingLimits limits_;
  std::shared_ptr<const GainSchedule> schedule_;
  const ControllerDesign* hover_;
  dynamics::VehicleParams params_vehicle_;
  double dt_;
  ControllerDesign blend_;
  std::vector<std::array<int, 3>> idx_;
  std::vector<double> w_;
  Eigen::Vector2d flap_ = Eigen::Vector2d::Zero();  // predicted flapping error (rad)
  Eigen::Vector4d z_ = Eigen::Vector4d::Zero();
  double last_heading_ = 0.0;
  bool started_ = false;
};

/// The hover-only controller: a FlightController on the one design point given, tracking a
/// Setpoint as p_W + v_W (t - t0) (kept for the tests and tools that design at one trim).
class HoverController {
 public:
  /// Designs the gain (throws SetupError if the closed loop is not stable on the full model).
  HoverController(const ControllerParams& params, const dynamics::TrimResult& trim, const dynamics::LinearModel& linear,
                  const dynamics::VehicleParams& vehicle, double dt);
  void Initialize(double t, const NavEstimate& nav, const Setpoint& sp, const dynamics::Controls& u_hold,
                  const Eigen::Vector2d& flap_error);
  dynamics::Controls Update(double t, const NavEstimate& nav, const Setpoint& sp);
  double closed_loop_spectral_radius() const { return flight_.closed_loop_spectral_radius(); }
  double closed_loop_min_damping() const { return flight_.closed_loop_min_damping(); }
  const Eigen::MatrixXd& gain() const { return flight_.gain(); }
  const FlightController& flight() const { return flight_; }

 private:
  static ReferenceSample At(double t, const Setpoint& sp);
  FlightController flight_;
};

/// Solves the discrete algebraic Riccati equation P = A'PA - A'PB (R + B'PB)^-1 B'PA + Q by the
/// structure-preserving doubling algorithm. Throws SetupError if it does not converge.
Eigen::MatrixXd SolveDare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                          const Eigen::MatrixXd& R);
/// Zero-order-hold discretization of (A, B) at step dt.
void DiscretizeZoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double dt, Eigen::MatrixXd* Ad,
                   Eigen::MatrixXd* Bd);

}  // namespace helisim::sim
