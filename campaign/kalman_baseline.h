#pragma once
/// \file
/// The Kalman-filter baseline of the seed paper's Table 5: for one sensor channel, the linear
/// Gaussian model of the helicopter + Dryden turbulence + that sensor at the run's hover trim, built
/// from the simulator's own equations, and from it the steady-state Kalman predictor in model-file
/// form (fdi::KalmanPredictorModel), so that it runs on the same residual and detector chain as an
/// OKID bank. With error_fraction e > 0 every vehicle parameter and every noise / covariance
/// parameter is off by e (the paper's "Kalman filter with 20% error parameter estimation").
///
/// ## The model of one channel (sample period T = N dt, dt = control period, N = ticks per sample)
/// Built at the control tick, then lifted to T:
///  1. Plant: the 16-element error state dx of dynamics/linearize.h about the run's initial state
///     (dynamics::HoverOperatingPoint of sim::HoverStartOf, the point sim::Run starts from: hover
///     trim in the mean wind at the initial heading and altitude, or, for a start on the ground,
///     resting on the skids; the ground contact itself is not modelled), with the 4 controls and the 6 wind components
///     [dv_W (m/s); dw_B (rad/s)] held over each tick (zero-order hold, matrix exponential): dx_{k+1} = Ad dx_k + Bd
///     du_k + Ed dwind_k.
///  2. Turbulence: the 8-state Dryden shaping filters of sim/wind.h (u: 1, v+r: 3, w+q: 3, p: 1),
///     in real time x_w' = (A_n / T_i) x_w + e_1 sqrt(c / T_i) n (c = 2 for the first-order u and p
///     filters, 1 for the 3-state groups; n unit white noise), T_i = L_i / V, V = max(airspeed at
///     trim = 0, v_floor), scales at the initial altitude; dwind = [R_WT(heading) uvw_T; pqr_T].
///     Discretized exactly over dt (Van Loan): the simulator steps the same process with the same
///     exact transition and holds each sample over the tick, so this part is exact.
///  3. Log pairing: a log row k holds y_k (sampled at t_k) with v_k = u_{k-1}, the input in force
///     at t_k. The state is xi_k = [dx_{k-1}; x_w,{k-1}] so that
///       xi_{k+1} = F xi_k + G v_k + w_k,   y_k = H xi_k + J v_k,
///     H = [Cx Ad, (Cx Ed + Dw) Cw], J = Cx Bd + Du, with Cx, Du, Dw the derivatives of the
///     noise-free measurement (sensors::IdealReadings, the suite's own equations: mount rotation,
///     misalignment, lever arm, Earth field, soft/hard iron, GPS antenna) in state, input and wind
///     (accelerometers: through the specific force and the angular acceleration).
///  4. GPS latency of L ticks (L >= 1): a delay line of L - 1 scalar states carries the antenna
///     value, y_k = m_{k-L}.
///  5. Lifted to the sensor period: F_T = F^N, G_T = sum_{i<N} F^i G (the input of the sample is
///     held over the N ticks before the next one: exact when the input changes only at samples),
///     Q_T = sum_{i<N} F^i Q F^i'.
///  6. Sensor error states at T (sensors/noise.h): the Gauss-Markov bias b+ = phi b + w,
///     var w = sigma_b^2 (1 - phi^2); one random-walk state carrying the rate random walk
///     (var K^2 T per sample) and the turn-on bias. The turn-on bias is a constant of unknown value
///     (prior sigma_on); a steady-state predictor cannot carry a noise-free undamped mode (the DARE
///     has no stabilizing solution), so it is modelled as a slow random walk whose variance reaches
///     sigma_on^2 over the scenario's duration D: var per sample sigma_on^2 T / D. A Gauss-Markov
///     bias with tau > D (gyro 1000 s, accelerometer 300 s) is over the flight an unknown constant
///     plus a random walk of intensity 2 sigma_b^2 / tau, and is folded into the random-walk state
///     the same way (var per sample T (2 sigma_b^2 / tau + sigma_b^2 / D)): two near-unit modes seen
///     only through their sum would be numerically unobservable and the Riccati recursion would
///     need ~tau / T steps.
///  7. Output: y = (1 + s) (h(trim) + H xi + J v) + b_c + b_gm + b_rw + e, e white with
///     R = N_d^2 / T + sigma_w^2 + q^2 / 12 (noise density, per-sample sigma, quantization step q).
///     Offsets: inputs = trim controls, output = (1 + s) h(trim) + b_c (GPS at the initial
///     position; baro 0, it is zeroed at the first sample). Saturation is not modelled.
///
/// What the "correctly tuned" filter knows: the true vehicle parameters, environment, mean wind,
/// Dryden parameters, sensor geometry and noise parameters. What it does not know: the turn-on
/// bias values drawn by the run (modelled as above), the nonlinearity, the closed loop (the
/// inputs are measured), the discrete gusts (not modelled), and the variation of the input within
/// a slow sensor's period.
///
/// Channels: every channel except sonar is modelled (the sonar's out-of-range output is not linear).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fdi/kalman.h"
#include "fdi/model.h"
#include "sensors/measurement.h"
#include "sim/scenario.h"
#include "sim/wind.h"

namespace helisim::campaign {

/// Continuous-time Dryden turbulence as a linear system driven by unit white noise n (4 inputs):
///   x' = A x + B n,   [u v w]_T (m/s); [p q r]_T (rad/s) = C x.
/// States (8): x_u; x_v1, x_v2, z_v (v and r); x_w1, x_w2, z_w (w and q); x_p (the normalized
/// states of sim/wind.cpp, each output of unit variance before its sigma). Noise inputs:
/// n_u, n_v (drives v and r), n_w (w and q), n_p. Shapes: A 8x8, B 8x4, C 6x8. With rates
/// disabled the last three rows of C are zero. Throws WindError on non-finite input.
struct DrydenStateSpace {
  Eigen::MatrixXd A, B, C;
};
DrydenStateSpace DrydenContinuousModel(const sim::WindParams& wind, double altitude_m, double airspeed_mps);

/// A copy of `s` with every VehicleParams field (VehicleParamSpecs() order), the Dryden
/// parameters w20, v_floor and rotor_diameter, and every noise parameter of every channel
/// (noise_density, noise_sigma, bias_sigma, bias_tau, random_walk, turn_on_bias_sigma,
/// constant_bias, scale_factor, resolution; channel order) multiplied by (1 + e) or (1 - e),
/// the sign of each from Rng::ForComponent(error_seed, "kalman_baseline.parameter_errors") in that
/// fixed order (Uniform() < 0.5: minus). Not perturbed: the operating point (initial point,
/// heading, mean wind, environment), the sensor geometry and Earth field, rates and latency.
/// error_fraction = 0 returns `s` unchanged. Throws UsageError unless 0 <= e < 1.
sim::Scenario PerturbedScenario(const sim::Scenario& s, double error_fraction, uint64_t error_seed);

/// The discrete linear Gaussian model of channel `channel` at its own sample period (see the file
/// comment). inputs = {u_col, u_lat, u_lon, u_ped} (rad), outputs = {ChannelName(channel)}, A n x n,
/// B n x 4, C 1 x n, D 1 x 4, Q n x n, R 1 x 1, S empty. With error_fraction > 0 it is built from
/// PerturbedScenario(s, error_fraction, error_seed), trim and linearization included.
/// States that have no path to the output in the graph of the exact nonzeros of (A, C) (e.g. the
/// position for every channel but GPS and baro) are removed: exact, since they influence neither
/// the output nor the kept states; the numerical observable part is left to
/// fdi::KalmanPredictorModel. `state_names`, if given, receives the kept states' names:
/// pos_n ... gov_int (the error state at the previous tick), dryden_u, dryden_v1, dryden_v2,
/// dryden_vr, dryden_w1, dryden_w2, dryden_wq, dryden_p, gps_delay_<i>, bias_gm, bias_rw.
/// Throws SetupError if the (perturbed) vehicle cannot be trimmed (with the reason), UsageError for
/// the sonar channel or a bad error_fraction.
fdi::LinearGaussianSystem LinearSensorSystem(const sim::Scenario& s, sensors::Channel channel, double error_fraction,
                                             uint64_t error_seed, std::vector<std::string>* state_names = nullptr);

/// Removes the modes of `system` with a real eigenvalue within 1e-6 of 1 whose eigenvector v
/// (unit norm) gives |C v| <= tol |C|: the neutral modes a channel cannot see. The main one is the
/// heading symmetry in a mean wind (yaw by d psi with the ground speed along the body x changed
/// by |wind| d psi leaves the air-relative velocity, hence every force, unchanged: eigenvalue 1,
/// invisible to gyros and accelerometers, seen at 1e-9 by finite-difference noise). span{v} is
/// invariant and in ker C, so the quotient z = T' x (T: orthonormal complement of v) is exact:
/// A_r = T' A T, B_r = T' B, C_r = C T, Q_r = T' Q T. Repeats until none is left.
fdi::LinearGaussianSystem RemoveUnobservableUnitModes(const fdi::LinearGaussianSystem& system, double tol = 1e-6);

/// "kalman" for error_fraction = 0, else "kalman_error_<100 e>" (e.g. "kalman_error_20").
std::string KalmanBaselineMethodName(double error_fraction);

/// One fdi::KalmanPredictorModel(RemoveUnobservableUnitModes(LinearSensorSystem(s, c, e, seed)),
/// tol = 1e-7) per channel name in `outputs` (in that order; the rank tolerance 1e-7 because at
/// 100 Hz the observability staircase's singular values below ~1e-8 are numerical noise), model.method =
/// KalmanBaselineMethodName(e), dt = the channel's period. Throws UsageError for an unknown channel name or an empty
/// list (the message lists the known names), and what LinearSensorSystem and KalmanPredictorModel throw.
fdi::Bank KalmanBaselineBank(const sim::Scenario& s, const std::vector<std::string>& outputs, double error_fraction,
                             uint64_t error_seed);

}  // namespace helisim::campaign
