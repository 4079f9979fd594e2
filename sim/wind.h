#pragma once
/// \file
/// Wind at the vehicle: a constant mean wind, Dryden turbulence (MIL-F-8785C, low-altitude model)
/// with the three linear components u, v, w and the three angular components p, q, r, and
/// discrete "1-cosine" gusts. Everything is in SI units; altitudes are converted to feet only
/// inside the MIL-spec scale formulas.
///
/// ## Mean wind
/// v_mean_W = [-S cos(psi_from), -S sin(psi_from), D]: S = mean_speed (m/s), psi_from =
/// mean_direction, the direction the wind blows FROM, clockwise from north (rad, meteorological
/// convention: 0 = from the north, the air moves south), D = mean_down (m/s, + = downdraft).
///
/// ## Dryden turbulence, MIL-F-8785C low altitude (h in feet, W20 = wind at 20 ft)
///   L_w = h,  L_u = L_v = h / (0.177 + 0.000823 h)^1.2,
///   sigma_w = 0.1 W20,  sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4,
/// with h clamped to [min_altitude, 1000 ft], min_altitude >= 10 ft (default 10 ft): the
/// low-altitude model is specified for 10 ft <= h <= 1000 ft; below the floor (and on the ground)
/// the statistics of the floor are used, above 1000 ft those of 1000 ft (the medium/high-altitude
/// model is not implemented).
/// Shaping filters, driven by white noise of unit one-sided intensity, so that
/// var = integral_0^inf |H(j omega)|^2 d omega (V = airspeed, b = rotor diameter):
///   H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + (L_u/V) s)
///   H_v(s) = sigma_v sqrt(L_v / (pi V)) (1 + (sqrt(3) L_v/V) s) / (1 + (L_v/V) s)^2
///   H_w(s) = sigma_w sqrt(L_w / (pi V)) (1 + (sqrt(3) L_w/V) s) / (1 + (L_w/V) s)^2
///   H_p(s) = sigma_w sqrt(0.8/V) (pi/(4b))^(1/6) / (L_w^(1/3) (1 + (4b/(pi V)) s))
///   H_q(s) = -(s/V) / (1 + (4b/(pi V)) s) H_w(s)
///   H_r(s) = +(s/V) / (1 + (3b/(pi V)) s) H_v(s)
/// Their autocorrelations: R_u(tau) = sigma_u^2 exp(-V tau / L_u), R_v(tau) = sigma_v^2
/// (1 - V tau / (2 L_v)) exp(-V tau / L_v) (w likewise), R_p(tau) = sigma_p^2 exp(-pi V tau/(4b))
/// with sigma_p^2 = 0.1 pi^2 sigma_w^2 (pi/(4b))^(1/3) / (b L_w^(2/3)) (independent of V).
/// Sign of q and r (the "+-" of the spec): w_B is the equivalent rigid-body rotation rate of the
/// air mass in FRD axes for a frozen field swept past at speed V along x, q_g = -dw_g/dx and
/// r_g = +dv_g/dx (a vertical gust growing ahead of the nose is an air mass rotating nose-down).
/// p is independent of u, v, w; q is driven by the same noise as w, r by the same as v; u, v, w
/// are mutually independent.
///
/// ## Axes of the turbulence
/// The turbulence frame T is horizontal: x_T along `heading_rad` (clockwise from north), y_T to
/// the right, z_T down; u, v, w are along x_T, y_T, z_T and p, q, r about them. Current() rotates
/// u, v, w into W with the heading of the last Step() and returns p, q, r unrotated as w_B: exact
/// for a level vehicle whose yaw is that heading, a small-angle approximation otherwise (the same
/// approximation the spectra themselves make). Pass the vehicle's yaw (or, in fast flight, the
/// direction of its air-relative velocity) as the heading.
///
/// ## Hover (V -> 0): airspeed floor
/// The filters convert the spatial (frozen-field) spectra to time with Taylor's hypothesis, time
/// scale T = L / V. As V -> 0 the time scales diverge while the variances stay fixed, and the
/// hypothesis itself fails: in hover the turbulence is carried past the vehicle by the mean wind
/// (already part of |V_air| when the caller passes the speed relative to the mean air mass) and
/// evolves by eddy decay, whose time scale is of order L / (turbulence velocity), not infinite.
/// helisim therefore drives the filters with V = max(|V_air|, v_floor), v_floor = 5 m/s by default
/// (about 1-2 sigma_u at moderate intensity): in hover the correlation times are L / v_floor
/// (about 12 s for u at 30 ft) and the variances are those of the spec at every V. Pass as
/// `airspeed_mps` the vehicle's speed relative to the mean air mass (ground velocity minus mean
/// wind), not including the turbulence, so that the turbulence does not feed back into its own
/// time scale.
///
/// ## Discretization
/// Each filter is realized as a normalized state-space model in its own dimensionless time
/// theta = t / T (T = L_u/V, L_v/V, L_w/V, 4b/(pi V)) whose stationary covariance does not depend
/// on V (and, for u and p, on nothing): the state is advanced with the exact transition matrix
/// Phi = exp(A dt/T) and exact process-noise covariance Qd = integral_0^(dt/T) e^(A s) B B'
/// e^(A' s) ds (Van Loan's method; for steps longer than the filter's time scale Qd = P - Phi P
/// Phi' with P the stationary covariance). The samples therefore have exactly the continuous
/// process's variance and autocorrelation at any dt (no Euler error, no 1/sqrt(dt) scaling), and a
/// change of V or h changes the time scales and the scale factors sigma without a transient. The
/// states start from the stationary distribution at the first Step().
///
/// The v/r and w/q groups' matrices (a 6x6 matrix exponential each) depend on h = dt/T and rho,
/// which move with the altitude and the airspeed every tick. They are computed at h and rho
/// rounded to a logarithmic grid of relative spacing kDrydenGrid (0.5%) and cached, so that they
/// are recomputed only when the altitude or the airspeed has moved by about 0.5%: the time scales
/// used are within 0.25% of the exact ones, the variances stay exact (the stationary covariance
/// of the normalized filters depends on neither), and the scale factors sigma are exact. The
/// rounding is a function of the inputs alone, so a restored checkpoint continues bit for bit.
///
/// ## Discrete 1-cosine gusts
/// With tau = t - start, T_r = ramp, T_h = hold and amplitude V_m (a vector in W, m/s):
///   v(t) = (V_m/2)(1 - cos(pi tau / T_r))              for 0 <= tau < T_r
///        = V_m                                           for T_r <= tau < T_r + T_h
///        = (V_m/2)(1 + cos(pi (tau - T_r - T_h) / T_r))  for T_r + T_h <= tau < 2 T_r + T_h
///        = 0 otherwise.
/// Gusts add to the mean wind and the turbulence; several may overlap.
///
/// YAML (as loaded by the scenario loader; angles in the file may be in degrees, SI here):
/// \code
///   wind:
///     mean_speed: 3.0          # m/s
///     mean_direction: 4.71     # rad, FROM (west wind)
///     mean_down: 0.0           # m/s
///     turbulence_enabled: 1
///     w20: 15.43               # m/s (30 kt, moderate)
///     v_floor: 5.0             # m/s
///     min_altitude: 3.048      # m
///     rates_enabled: 1
///     rotor_diameter: 1.55     # m
///     gusts: [{start: 10, ramp: 1.5, hold: 2, v_W: [0, 4, 0]}]
/// \endcode

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dynamics/param_spec.h"
#include "dynamics/state.h"
#include "sensors/rng.h"

namespace helisim::sim {

/// Invalid wind parameters, gusts, Step() inputs or checkpoint.
struct WindError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Relative spacing of the grid on which the Dryden filters are discretized (see the file comment).
constexpr double kDrydenGrid = 0.005;

/// Metres per second in one knot (exactly 1852 m / 3600 s).
constexpr double kMpsPerKnot = 1852.0 / 3600.0;
/// Metres in one foot (exact).
constexpr double kMetresPerFoot = 0.3048;

/// MIL-F-8785C turbulence intensities: W20 = 15, 30, 45 kt.
enum class TurbulenceIntensity { kLight, kModerate, kSevere };

/// W20 of a named intensity (m/s): 15 kt = 7.7167 m/s, 30 kt = 15.433 m/s, 45 kt = 23.150 m/s.
constexpr double W20Of(TurbulenceIntensity intensity) {
  return (intensity == TurbulenceIntensity::kLight      ? 15.0
          : intensity == TurbulenceIntensity::kModerate ? 30.0
                                                        : 45.0) *
         kMpsPerKnot;
}

/// Wind parameters. Every field is a double so that one FieldSpec table (WindParamSpecs()) covers
/// them all; the two switches are 0 or 1.
struct WindParams {
  double mean_speed = 0.0;                          ///< mean horizontal wind speed S (m/s)
  double mean_direction = 0.0;                      ///< direction the mean wind blows FROM, clockwise from north (rad)
  double mean_down = 0.0;                           ///< vertical mean wind, NED down component (m/s); + = downdraft
  double turbulence_enabled = 0.0;                  ///< 1 = Dryden turbulence on, 0 = off (-)
  double w20 = W20Of(TurbulenceIntensity::kLight);  ///< W20, wind at 20 ft: sets sigma (m/s)
  double v_floor = 5.0;                             ///< floor of the speed V in the shaping filters (m/s)
  double min_altitude = 10.0 * kMetresPerFoot;      ///< altitude floor of the scale formulas (m), >= 10 ft
  double rates_enabled = 1.0;                       ///< 1 = angular components p, q, r on, 0 = off (-)
  double rotor_diameter = 1.55;                     ///< b in H_p, H_q, H_r: main rotor diameter (m)
};

/// Field table of WindParams (keys, units, ranges, sources). Validated by ValidateWind().
const std::vector<FieldSpec<WindParams>>& WindParamSpecs();

/// Empty when `params` are valid, else the first violation ("key = v. Violated constraint: ...").
/// Beyond the ranges of the table, the switches must be exactly 0 or 1.
std::string ValidateWind(const WindParams& params);

/// One discrete 1-cosine gust (see the file comment for the shape).
struct GustParams {
  double start = 0.0;                             ///< onset time (s)
  double ramp = 1.0;                              ///< T_r, ramp-up time = ramp-down time (s), > 0
  double hold = 0.0;                              ///< T_h, time at full amplitude between the ramps (s), >= 0
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< amplitude V_m, air velocity in W (m/s)
};

/// Field table of the scalar fields of GustParams (start, ramp, hold); v_W is a 3-vector.
const std::vector<FieldSpec<GustParams>>& GustParamSpecs();

/// Empty when `gust` is valid (table ranges, ramp > 0, finite v_W), else the first violation.
std::string ValidateGust(const GustParams& gust);

/// Air velocity of one gust at time t (m/s, W).
Eigen::Vector3d GustVelocity_W(const GustParams& gust, double t);

/// Turbulence scales of the MIL-F-8785C low-altitude model at one altitude.
struct DrydenScales {
  double h_ft = 0.0;     ///< altitude used, after clamping to [floor, 1000 ft] (ft)
  double L_u = 0.0;      ///< longitudinal scale length (m); L_v = L_u
  double L_w = 0.0;      ///< vertical scale length (m)
  double sigma_u = 0.0;  ///< longitudinal and lateral intensity (m/s); sigma_v = sigma_u
  double sigma_w = 0.0;  ///< vertical intensity (m/s)
};

/// Scales at `altitude_m` above ground for a given W20 (m/s); h clamped to
/// [min_altitude_m, 304.8 m] (at most 1000 ft). Throws WindError on non-finite input.
DrydenScales LowAltitudeDryden(double altitude_m, double w20_mps, double min_altitude_m);

/// RMS of the turbulence roll rate (rad/s): sigma_p = sigma_w pi sqrt(0.1 / (b L_w^(2/3)))
/// (pi/(4b))^(1/6), the integral of |H_p|^2 (L_w, b in m, sigma_w in m/s).
double DrydenSigmaP(double sigma_w, double L_w, double b);

/// Mean wind plus Dryden turbulence plus gusts at the vehicle. Owns its RNG; the whole mutable
/// state is readable and writable as one flat vector (checkpoints).
class WindModel {
 public:
  /// Throws WindError if `params` or a gust are invalid. `seed`: the wind's own seed, normally
  /// DeriveSeed(master_seed, "wind").
  WindModel(const WindParams& params, std::vector<GustParams> gusts, uint64_t seed);

  /// Advances the turbulence filters by dt (s, > 0; once per control tick) with the statistics at
  /// `altitude_m` (m above ground, any finite value; clamped as in LowAltitudeDryden) and the time
  /// scales of V = max(airspeed_mps, v_floor) (airspeed_mps >= 0: speed relative to the mean air
  /// mass); `heading_rad` sets the axes of the turbulence frame T. The first call draws the states
  /// from their stationary distribution, then advances them. Does nothing when the turbulence is
  /// disabled. Throws WindError on non-finite or out-of-range inputs.
  void Step(double dt, double altitude_m, double airspeed_mps, double heading_rad);

  /// Wind at the vehicle at time t (s): v_W = mean + R_WT(heading) [u v w]_T + sum of gusts(t);
  /// w_B = [p q r] (rad/s, T axes, see the file comment). The turbulence is the value of the last
  /// Step(), held over the tick (zero before the first Step()); the gusts are evaluated at t.
  dynamics::Wind Current(double t) const;

  /// Turbulence of the last Step() in T axes: [u v w] (m/s), [p q r] (rad/s).
  Eigen::Vector3d TurbulenceVelocity_T() const { return uvw_T_; }
  Eigen::Vector3d TurbulenceRates_T() const { return pqr_T_; }

  /// Mean wind in W (m/s), see the file comment.
  Eigen::Vector3d MeanWind_W() const { return mean_W_; }

  /// Flat mutable state (filter states, last outputs and heading, RNG): kStateSize doubles.
  std::vector<double> SaveState() const;
  /// Restores a SaveState() of a model built with the same parameters. Throws WindError on a wrong
  /// size, version tag or non-finite entry.
  void RestoreState(const std::vector<double>& state);
  static constexpr int kStateSize = 27;

  const WindParams& params() const { return params_; }
  const std::vector<GustParams>& gusts() const { return gusts_; }

 private:
  /// Exact discretization of one 3-state (2 for v or w, 1 for the rate filter) group, at one
  /// grid point (h, rho).
  struct Discretization {
    double key_h = -1.0, key_rho = -1.0;  // step in theta units, rate/linear ratio (on the grid)
    Eigen::Matrix3d phi = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d chol_q = Eigen::Matrix3d::Zero();  // lower Cholesky factor of Qd
  };
  /// The last few grid points' discretizations of one group (a pure cache: not part of the state).
  struct Group3 {
    static constexpr int kSlots = 4;
    Discretization slot[kSlots];
    int next = 0;
  };
  /// The discretization of a group at (h, rho) rounded to the grid (see the file comment).
  const Discretization& Discretize(Group3& g, double h, double rho) const;
  void DrawStationary(double rho_v, double rho_w);

  WindParams params_;
  std::vector<GustParams> gusts_;
  Eigen::Vector3d mean_W_ = Eigen::Vector3d::Zero();
  Rng rng_;

  // normalized filter states (unit-variance outputs)
  bool initialized_ = false;
  double x_u_ = 0.0, x_p_ = 0.0;
  Eigen::Vector3d x_vr_ = Eigen::Vector3d::Zero();  // [x1, x2, z] of v and r
  Eigen::Vector3d x_wq_ = Eigen::Vector3d::Zero();  // [x1, x2, z] of w and q
  Eigen::Vector3d uvw_T_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d pqr_T_ = Eigen::Vector3d::Zero();
  double heading_ = 0.0;
  Group3 g_vr_, g_wq_;
};

}  // namespace helisim::sim
