#pragma once
/// \file
/// Numerical linearization of the helicopter model in a 16-element error state, and the maps
/// between full states and error states.
///
/// Error state dx (16): [pos N, E, D (m); vel u, v, w (m/s); dtheta (3, rad, body-frame small
/// rotation: q = q0 (x) exp(dtheta/2)); p, q, r (rad/s); a1, b1 (rad); Omega (rad/s); gov_int (rad)].
/// Inputs (4): [col, lat, lon, ped] (rad).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "dynamics/state.h"
#include "dynamics/vehicle.h"

namespace helisim::dynamics {

/// Number of error-state elements and of inputs.
constexpr int kNumErrorStates = 16;
constexpr int kNumInputs = 4;

/// The controls as the input vector of the linear models, (col, lat, lon, ped) in rad, and back.
Eigen::VectorXd ControlsToVector(const Controls& u);
Controls ControlsFromVector(const Eigen::VectorXd& v);

/// dx' = A dx + B du, continuous time. A: 16x16, B: 16x4.
struct LinearModel {
  Eigen::MatrixXd A, B;
  std::vector<std::string> state_names, input_names;  ///< 16 and 4 names
};

/// Linearizes about (x0, u0) with central differences (steps 1e-6 scaled by the state's size) in
/// the error state. The rotation-error rate is dtheta' = Jr^-1(dtheta) w (Jr: right Jacobian of
/// SO(3)), so A is exact to O(h^2) also away from equilibrium (e.g. in a turn). (x0, u0) need not be
/// a trim point; the affine term f(x0, u0) is then not part of the model. Controls at a limit give
/// one-sided (halved) columns of B.
LinearModel Linearize(const State& x0, const Controls& u0, const Wind& wind, const VehicleParams& p,
                      const Environment& env);

/// x0 (+) dx: adds the error (16-vector) to x0; the attitude is q0 (x) exp(dtheta/2), normalised.
State ApplyError(const State& x0, const Eigen::VectorXd& dx16);

/// x (-) x0: the 16-element error of x relative to x0 (rotation via the quaternion logarithm, on
/// the shortest path). ErrorBetween(x0, ApplyError(x0, dx)) = dx for |dtheta| < pi.
Eigen::VectorXd ErrorBetween(const State& x0, const State& x);

}  // namespace helisim::dynamics
