#pragma once
/// \file
/// Steady straight-flight trim of the helicopter model: solve f(x, u) = 0 for the non-kinematic
/// derivatives with the position derivative equal to the requested ground velocity; and the hover
/// operating point a run starts from (HoverOperatingPoint), in the air or resting on the skids.

#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "dynamics/state.h"
#include "dynamics/vehicle.h"

namespace helisim::dynamics {

/// What to trim for. Ground velocity in W: v_W = (speed cos(heading), speed sin(heading), -climb_rate)
/// + lateral_speed (-sin(heading), cos(heading), 0) (sideward flight).
struct TrimRequest {
  double speed = 0.0;                                ///< m/s, horizontal ground speed along the heading; 0 = hover
  double lateral_speed = 0.0;                        ///< m/s, horizontal ground speed to the right of the heading
  double heading = 0.0;                              ///< rad, yaw angle psi (nose direction, from north towards east)
  double climb_rate = 0.0;                           ///< m/s, positive up
  Eigen::Vector3d wind_W = Eigen::Vector3d::Zero();  ///< m/s, steady wind (air-mass velocity, NED)
  double altitude = 10.0;                            ///< m, initial height: the trim state has pos_d = -altitude
};

/// The trimmed state and controls. `max_residual` is the largest |.| over the non-kinematic
/// derivatives (velocities, rates, flapping, rotor speed, governor), the quaternion derivative and
/// the difference between the position derivative and the requested ground velocity.
struct TrimResult {
  State x = State::Zero();
  Controls u;
  double max_residual = 0.0;
  int iterations = 0;  ///< Newton iterations summed over the continuation steps
  AuxOutputs aux;      ///< Derivatives() outputs at the solution
};

/// Thrown when the trim does not converge, needs controls beyond their limits, or the request is
/// not finite.
struct TrimError : std::runtime_error {
  explicit TrimError(const std::string& what) : std::runtime_error(what) {}
};

/// Trims for steady straight flight. Unknowns: col, lat, lon, ped, roll, pitch, a1, b1 and the
/// governor integrator gov_int (which sets the throttle); Omega = omega_nom (held by the
/// governor), body rates zero, yaw = heading, v_B = R_WB^T v_W. Residuals: v_B', w', a1', b1',
/// Omega' (9 equations, 9 unknowns). Newton with a central-difference Jacobian and a backtracking
/// line search, continued in the air speed from hover in steps of at most 4 m/s; converges to a
/// residual below 1e-10 or throws TrimError.
TrimResult Trim(const TrimRequest& req, const VehicleParams& p, const Environment& env);

/// Where a run starts. The dynamics knows no terrain: the caller looks up the ground below the
/// start point in its own world and passes its height.
struct HoverStart {
  double north = 0.0;                                ///< m, NED
  double east = 0.0;                                 ///< m, NED
  double altitude = 20.0;                            ///< m, above the ground below (north, east)
  double heading = 0.0;                              ///< rad, yaw angle psi
  double z_ground_W = 0.0;                           ///< m, NED down coordinate of the ground below the point
  Eigen::Vector3d wind_W = Eigen::Vector3d::Zero();  ///< m/s, steady wind at the start (air-mass velocity, NED)
};

/// A start with altitude <= skid_height + kOnGroundMargin (m) is on the ground.
inline constexpr double kOnGroundMargin = 0.05;
/// At an on-ground start the c.g. stands skid_height - kRestingSkidPenetration (m) above the
/// ground: the skids, if level, that far into it, a little less than the static deflection of the
/// default skids (about 5 mm), so the vehicle settles onto them (the trim's small roll and pitch
/// put the lowest skid point some mm deeper).
inline constexpr double kRestingSkidPenetration = 0.004;

/// The operating point a run starts from.
struct HoverPoint {
  TrimResult trim;           ///< hover trim at the start (see HoverOperatingPoint)
  State x0 = State::Zero();  ///< the initial state
  bool on_ground = false;    ///< the start is on the skids
};

/// The hover operating point of a start:
///   trim = Trim(hover at `heading` in `wind_W`, TrimRequest::altitude = altitude - z_ground_W);
///   x0 = trim.x with pos = (north, east, z_ground_W - altitude).
/// On the ground (altitude <= p.skid_height + kOnGroundMargin) the vehicle rests on its skids,
/// rotor at speed and controls at trim, ready to take off: pos_d = z_ground_W - p.skid_height +
/// kRestingSkidPenetration (the skid bottoms that far into flat ground), v_B = 0; attitude, rates,
/// flapping and rotor states stay those of the trim. Throws TrimError as Trim does.
HoverPoint HoverOperatingPoint(const HoverStart& start, const VehicleParams& p, const Environment& env);

}  // namespace helisim::dynamics
