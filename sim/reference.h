#pragma once
/// \file
/// The reference trajectory the controller tracks: position, velocity, acceleration and heading as
/// pure functions of time, planned once at set-up from the scenario's set-points or its mission.
///
/// Every motion is a jerk-limited S-curve (the acceleration ramps at the jerk limit to at most the
/// acceleration limit, the speed to at most the leg's speed), so the loop never sees a step: a
/// set-point step of 200 m becomes a flight at the cruise speed with limited tilt, and the
/// trajectory's acceleration is fed forward by the controller. Straight legs are flown one after
/// the other, each from rest to rest: heading changes happen at the corners, in hover, at the yaw
/// rate and yaw acceleration limits. A leg's speed along its line is the smaller of the horizontal
/// speed asked for over the horizontal part and the climb rate over the vertical part, and likewise
/// for its acceleration and jerk.
///
/// Set-points keep their meaning (p + v (t - t0) from t0, heading held): at t0 the reference
/// decelerates from the velocity in force to rest, flies to p, turns to the heading, then
/// accelerates to v. A set-point that asks for no motion (the initial hover) leaves the reference
/// constant: a pure hover scenario flies exactly the same reference as before trajectories existed.
///
/// Missions (a list of items flown in turn from `start`):
///
/// \code{.yaml}
/// mission:
///   start: 5                                  # s
///   items:
///     - {type: waypoint, north: 60, east: 0, altitude: 20, heading_deg: 0, speed: 10, hold: 2}
///     - {type: forward_backward, distance: 60, speed: 8, hold: 3, repeat: 2}
///     - {type: up_down, height: 10, climb_rate: 1.5, hold: 3, repeat: 1}
/// \endcode
///
/// A waypoint without heading_deg points the nose along its leg (or keeps the heading for a
/// vertical or zero-length leg); forward_backward flies `distance` along the current heading and
/// back, nose held (the second leg is backward flight); up_down climbs `height` and descends back.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace helisim::sim {

/// Limits of the reference (reference: in a scenario).
struct ReferenceLimits {
  double max_speed = 5.0;          ///< m/s, horizontal speed of a set-point move (missions give their own)
  double max_climb_rate = 2.0;     ///< m/s
  double max_acceleration = 2.0;   ///< m/s^2, horizontal
  double max_jerk = 2.0;           ///< m/s^3, horizontal
  double max_vertical_acc = 1.0;   ///< m/s^2
  double max_vertical_jerk = 2.0;  ///< m/s^3
  double max_yaw_rate = 0.5;       ///< rad/s
  double max_yaw_acc = 0.5;        ///< rad/s^2
  double max_yaw_jerk = 1.0;       ///< rad/s^3
};

/// The reference at one time.
struct ReferenceSample {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< m, NED
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< m/s
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();  ///< m/s^2
  double heading = 0.0;                           ///< rad
  double yaw_rate = 0.0;                          ///< rad/s
};

enum class MissionItemType { kWaypoint, kForwardBackward, kUpDown };

struct MissionItem {
  MissionItemType type = MissionItemType::kWaypoint;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< waypoint, NED (altitude above the start point's ground)
  bool has_heading = false;                       ///< waypoint: heading given (else along the leg)
  double heading = 0.0;                           ///< rad
  double speed = 5.0;                             ///< m/s, horizontal (waypoint, forward_backward)
  double distance = 0.0;                          ///< m (forward_backward)
  double height = 0.0;                            ///< m (up_down)
  double climb_rate = 1.0;                        ///< m/s (up_down; waypoint: at most the limit)
  double hold = 0.0;                              ///< s, hover after each leg
  int repeat = 1;                                 ///< forward_backward, up_down
};

struct Mission {
  double start = 0.0;  ///< s
  std::vector<MissionItem> items;
  bool empty() const { return items.empty(); }
};

/// One leg's rest-to-rest S-curve along a distance: jerk +J, (0), -J to the cruise speed, cruise,
/// and the mirror image down to rest. Pure; exposed for the tests.
class SCurve {
 public:
  SCurve() = default;
  /// distance >= 0; v, a, j > 0 the limits (the cruise speed and acceleration are lowered when the
  /// distance is too short to reach them).
  SCurve(double distance, double v, double a, double j);
  double duration() const { return 2.0 * t_acc_ + t_cruise_; }
  double distance() const { return d_; }
  /// Distance, speed and acceleration along the leg at tau s after its start (clamped to [0, T]).
  void Sample(double tau, double* s, double* v, double* a) const;

  /// The speed-change phase from 0 to v at acceleration limit a, jerk j: its duration and state.
  static double AccelDuration(double v, double a, double j);
  static void AccelSample(double v, double a, double j, double tau, double* s, double* vel, double* acc);

 private:
  double d_ = 0.0, v_ = 0.0, a_ = 0.0, j_ = 0.0, t_acc_ = 0.0, t_cruise_ = 0.0;
};

/// The planned trajectory: a sequence of timed pieces (moves, turns, speed changes, holds).
class ReferenceTrajectory {
 public:
  /// Constant at (p0, heading0): a pure hover.
  ReferenceTrajectory(const Eigen::Vector3d& p0, double heading0);

  /// Appends the set-point (t0, p, v, heading) as described above; t0 at or after the last piece's
  /// start. A set-point equal to the reference in force with no velocity adds nothing.
  void AddSetpoint(double t0, const Eigen::Vector3d& p, const Eigen::Vector3d& v, double heading,
                   const ReferenceLimits& limits);
  /// Appends the mission's items, flown from mission.start.
  void AddMission(const Mission& mission, const ReferenceLimits& limits);

  ReferenceSample Sample(double t) const;
  /// True if the reference never moves (one constant piece).
  bool constant() const { return pieces_.size() == 1; }
  /// s, the time after which the reference is at rest for good (or cruises at constant velocity).
  double end_time() const;
  /// The waypoints the mission passes (NED), for the plan view.
  const std::vector<Eigen::Vector3d>& waypoints() const { return waypoints_; }

 private:
  enum class Kind { kHold, kMove, kTurn, kVelocity, kCruise };
  struct Piece {
    Kind kind = Kind::kHold;
    double t0 = 0.0;
    Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
    Eigen::Vector3d dir = Eigen::Vector3d::Zero();  // move: unit direction; velocity/cruise: v0
    Eigen::Vector3d dv = Eigen::Vector3d::Zero();   // velocity change: unit direction of the change
    double h0 = 0.0;                                // heading at the start
    double dh = 0.0;                                // turn: signed change (rad)
    SCurve curve;                                   // move, turn: the profile
    double dv_mag = 0.0, a = 0.0, j = 0.0;          // velocity change
    double duration = 0.0;
  };
  // End state of the last piece (at rest or cruising).
  Eigen::Vector3d EndPosition() const;
  Eigen::Vector3d EndVelocity() const;
  double EndTime() const;
  double EndHeading() const;
  void Push(const Piece& p);
  void Move(double t0, const Eigen::Vector3d& to, double speed, double climb_rate, const ReferenceLimits& l);
  void Turn(double t0, double heading, const ReferenceLimits& l);
  void ChangeVelocity(double t0, const Eigen::Vector3d& v1, const ReferenceLimits& l);

  std::vector<Piece> pieces_;
  std::vector<Eigen::Vector3d> waypoints_;
};

}  // namespace helisim::sim
