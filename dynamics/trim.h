#pragma once
/// \file
/// Steady straight-flight trim of the helicopter model: solve f(x, u) = 0 for the non-kinematic
/// derivatives with the position derivative equal to the requested ground velocity.

#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "dynamics/state.h"
#include "dynamics/vehicle.h"

namespace helisim::dynamics {

/// What to trim for. Ground velocity in W: v_W = (speed cos(heading), speed sin(heading), -climb_rate).
struct TrimRequest {
  double speed = 0.0;                                ///< m/s, horizontal ground speed along the heading; 0 = hover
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

}  // namespace helisim::dynamics
