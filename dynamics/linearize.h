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

/// The central-difference step of error element j (0..15) at x0: 1e-6 max(1, |element of x0|) for
/// the position, velocity and the rate, flapping, rotor-speed and governor elements (j < 6, j >= 9),
/// 1e-6 for the rotation (6 <= j < 9). Linearize's and the Kalman baseline's output Jacobian's.
double ErrorStateStep(const State& x0, int j);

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

/// Number of wind inputs of the linear models: d = [dv_W (3, m/s, NED); dw_B (3, rad/s)], the two
/// parts of Wind.
constexpr int kNumWindInputs = 6;
using WindVector = Eigen::Matrix<double, kNumWindInputs, 1>;

/// w + d: v_W += d[0..2], w_B += d[3..5].
Wind WindPlus(const Wind& w, const WindVector& d);

/// The central-difference step of wind input i (0..5) about w: 1e-6 max(1, |v_W,i|) for the
/// velocity (i < 3), 1e-6 for the rates.
double WindStep(const Wind& w, int i);

/// The wind-input matrix E of dx' = A dx + B du + E dwind at (x0, u0, wind): 16 x 6, central
/// differences with WindStep, evaluated at x0 itself (the kinematic rows, position and rotation,
/// are zero: they do not see the wind).
Eigen::MatrixXd LinearizeWind(const State& x0, const Controls& u0, const Wind& wind, const VehicleParams& p,
                              const Environment& env);

/// x0 (+) dx: adds the error (16-vector) to x0; the attitude is q0 (x) exp(dtheta/2), normalised.
State ApplyError(const State& x0, const Eigen::VectorXd& dx16);

/// x (-) x0: the 16-element error of x relative to x0 (rotation via the quaternion logarithm, on
/// the shortest path). ErrorBetween(x0, ApplyError(x0, dx)) = dx for |dtheta| < pi.
Eigen::VectorXd ErrorBetween(const State& x0, const State& x);

}  // namespace helisim::dynamics
