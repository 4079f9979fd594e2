#pragma once
/// \file
/// Navigation filter: an error-state (multiplicative) extended Kalman filter that estimates the
/// helicopter's position, velocity and attitude from a strapdown IMU aided by GPS, magnetometer,
/// barometer and sonar, for the controller (sim/controller.h consumes its NavEstimate).
///
/// Nominal state x = (p_W, v_W, q_WB, b_g, b_a): NED position (m) and velocity (m/s), attitude
/// (body FRD to world NED), gyro bias (rad/s) and accelerometer bias (m/s^2), both in body axes.
/// Error state (15): dx = [dp, dv, dtheta, db_g, db_a] (indices kErrPos.. below), with
///   p = p_hat + dp, v = v_hat + dv, q = q_hat (x) Exp(dtheta) (dtheta in BODY axes), b = b_hat + db.
///
/// Propagation, once per Update at the control rate dt, with the trapezoidal mean of the previous and
/// the current IMU sample (w = mean(gyro) - b_g, a = mean(acc) - b_a, g = (0, 0, +9.80665) NED):
///   q_k = q_{k-1} (x) Exp(w dt),  a_W = R(q_{k-1} (x) Exp(w dt / 2)) a + g,
///   p_k = p_{k-1} + v_{k-1} dt + a_W dt^2 / 2,  v_k = v_{k-1} + a_W dt.
/// Error dynamics (continuous): dp' = dv; dv' = -R [a]x dtheta - R db_a - R n_a;
///   dtheta' = -[w]x dtheta - db_g - n_g; db_g' = n_bg; db_a' = n_ba. Discretized to first order
///   (F_thth = Exp(w dt)^T); Q_d = diag(0, N_a^2 dt, N_g^2 dt, N_bg^2 dt, N_ba^2 dt) from the noise
///   densities (N_a, N_g) and bias random walks (N_ba, N_bg).
///
/// Measurement updates (each only when its sensor has a fresh sample; Joseph form; every one gated
/// by its normalized innovation squared NIS = y' S^-1 y against a chi-square threshold, with
/// accepted/rejected/skipped counters per sensor; the error is injected into the nominal state and
/// the covariance reset by G = I - [dtheta/2]x):
/// - GPS position (antenna at r_gps_B): z = p + R r_gps_B. GPS velocity: z = v + R (w x r_gps_B).
///   Two 3-D updates, position first. The GPS error is treated as white (a Gauss-Markov GPS error
///   makes the filter somewhat optimistic: raise gps_pos_sigma_* to cover it).
/// - Latency: a GPS sample that arrives at tick k measured the state at t_k - gps_latency
///   (rounded to the nearest tick, d = round(latency / dt)). The filter keeps a ring buffer of the
///   last d + 1 ticks (nominal state, covariance and that tick's inputs); it rewinds to tick k - d,
///   applies the GPS update to that delayed state and covariance, and re-propagates through the
///   stored IMU samples to tick k, re-applying the stored magnetometer, baro and sonar samples. This
///   is exact for the EKF (same result as if the sample had arrived on time) up to the rounding of
///   the latency to a tick. Counters count each sample once (the first time it is processed).
///   Cost: d extra propagations per GPS sample. Until d ticks have been buffered (start-up), a
///   delayed sample is applied at the oldest buffered tick.
/// - Magnetometer, heading only: the measured field is levelled with the estimated roll and pitch,
///   m_L = R_y(theta) R_x(phi) m_B, and psi_m = delta - atan2(m_L,y, m_L,x), delta = atan2(m_W,y,
///   m_W,x) the declination of the known field. Scalar update y = psi_m - psi_hat with
///   H_dtheta = (d psi_m / d m_B) [R^T m_W]x: its yaw part is [0, sin(phi), cos(phi)] / cos(theta),
///   its tilt part the inclination coupling (a tilt error shifts the levelled heading by about
///   tan(inclination) times itself; leaving it out made the filter inconsistent, 1-2 deg heading
///   errors, measured). The field's dip is never used: a disturbance of the vertical field leaves
///   psi_m unchanged at the true tilt (tested). A sample whose norm differs from |m_W| by more than
///   mag_norm_tolerance (fraction) is rejected before the gate (field disturbance).
/// - Barometer: z = -p_D - c (height, up, m). The datum c is unknown (the sensors report height
///   above the start point, not above the world origin): c is the mean of -p_D_hat - baro_alt over
///   the samples of the first baro_datum_time seconds (not fused meanwhile, counted as skipped),
///   then fixed. The baro then constrains height changes, GPS the absolute height. When Update
///   initializes from the samples, the first baro sample sets the height instead (c = 0).
/// - Sonar (ray along +z_B from r_sonar_B, flat ground at D = 0): z = h / cos(tilt),
///   h = -(p_D + (R r_sonar_B)_D), cos(tilt) = R_33. Skipped (not counted as rejected) when the
///   sensor says out of range or the tilt exceeds sonar_max_tilt. Over non-flat terrain the gate
///   rejects the inconsistent ranges.
///
/// Initialization: Initialize(NavEstimate) (e.g. from the trim state; velocity and attitude taken
/// as given, covariance from the init_* sigmas), or, if Update is called first, from the samples:
/// roll and pitch from the first accelerometer sample (levelling), heading from the first
/// magnetometer sample (yaw reset; until then yaw = 0 and mag updates are alignment, not fusion),
/// position and velocity reset to the first GPS sample (until then p = (0, 0, -baro) or 0).
/// Resets: if every GPS position sample is rejected for gps_reset_timeout seconds, position and
/// velocity are reset to GPS (counted in gps_resets()): recovers from a wrong estimate that the
/// gate would otherwise lock out forever.

#include <array>
#include <deque>
#include <limits>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dynamics/param_spec.h"
#include "sim/controller.h"

namespace helisim::sim {

/// Bad use of the navigation filter: invalid parameters, non-finite input, inconsistent time step,
/// a state vector that does not belong to this filter.
struct NavError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Error-state indices (blocks of 3).
enum NavErrorIndex : int {
  kErrPos = 0,
  kErrVel = 3,
  kErrAtt = 6,
  kErrGyroBias = 9,
  kErrAccelBias = 12,
  kNavErrStates = 15
};

/// Navigation filter parameters. YAML (scenario `navigation:` node), e.g.
/// \code
///   navigation: { gyro_noise_density: 3.39e-4, gps_pos_sigma_ne: 0.05, gps_latency: 0.1 }
/// \endcode
/// Defaults: IMU figures of the ADIS16448 class (RotorS / PX4 Gazebo), carrier-phase DGPS class GPS.
struct NavParams {
  // IMU process noise
  double gyro_noise_density = 3.39e-4;     ///< rad/s/sqrt(Hz), angle random walk N_g
  double accel_noise_density = 4.0e-3;     ///< m/s^2/sqrt(Hz), velocity random walk N_a
  double gyro_bias_random_walk = 3.88e-5;  ///< rad/s^2/sqrt(Hz), N_bg
  double accel_bias_random_walk = 6.0e-3;  ///< m/s^3/sqrt(Hz), N_ba
  // GPS
  double gps_pos_sigma_ne = 0.05;  ///< m, horizontal position noise (1 sigma)
  double gps_pos_sigma_d = 0.10;   ///< m, vertical position noise
  double gps_vel_sigma_ne = 0.05;  ///< m/s
  double gps_vel_sigma_d = 0.10;   ///< m/s
  double gps_lever_x = 0.0;        ///< m, antenna position r_gps_B from the c.g., body x
  double gps_lever_y = 0.0;        ///< m, body y
  double gps_lever_z = 0.0;        ///< m, body z (negative: above the c.g.)
  double gps_latency = 0.0;        ///< s, age of a GPS sample when it arrives
  double gps_reset_timeout = 5.0;  ///< s, all GPS position samples rejected this long -> reset
  // magnetometer
  double mag_heading_sigma = 0.03;  ///< rad, heading noise of one magnetometer sample
  double mag_norm_tolerance = 0.3;  ///< -, reject if | |m_B| / |m_W| - 1 | exceeds this
  // barometer
  double baro_sigma = 0.5;       ///< m
  double baro_datum_time = 5.0;  ///< s, the baro datum is averaged this long before fusion
  // sonar
  double sonar_sigma = 0.03;    ///< m
  double sonar_max_tilt = 0.5;  ///< rad, no sonar update beyond this tilt
  double sonar_lever_x = 0.0;   ///< m, sonar position r_sonar_B, body x
  double sonar_lever_y = 0.0;   ///< m
  double sonar_lever_z = 0.0;   ///< m
  // innovation gates (chi-square thresholds on the NIS); defaults: probability 0.999
  double gate_gps_pos = 16.27;  ///< -, 3 degrees of freedom
  double gate_gps_vel = 16.27;  ///< -, 3 dof
  double gate_mag = 10.83;      ///< -, 1 dof
  double gate_baro = 10.83;     ///< -, 1 dof
  double gate_sonar = 10.83;    ///< -, 1 dof
  // initial uncertainty (1 sigma)
  double init_pos_sigma = 1.0;           ///< m
  double init_vel_sigma = 0.5;           ///< m/s
  double init_tilt_sigma = 0.05;         ///< rad, roll and pitch
  double init_yaw_sigma = 0.2;           ///< rad
  double init_gyro_bias_sigma = 0.0087;  ///< rad/s (0.5 deg/s turn-on bias)
  double init_accel_bias_sigma = 0.196;  ///< m/s^2 (20 mg turn-on bias)

  Eigen::Vector3d r_gps_B() const { return {gps_lever_x, gps_lever_y, gps_lever_z}; }
  Eigen::Vector3d r_sonar_B() const { return {sonar_lever_x, sonar_lever_y, sonar_lever_z}; }
};
/// Key, unit, range, source and meaning of every NavParams field.
const std::vector<FieldSpec<NavParams>>& NavParamSpecs();

/// What the flight software holds at one control tick. A flag false: that sensor has no fresh
/// sample at this tick and its value is ignored.
struct NavInputs {
  double t = 0.0;                                    ///< s, time of this tick (after propagation)
  Eigen::Vector3d gyro_B = Eigen::Vector3d::Zero();  ///< rad/s, body angular rate + bias + noise
  Eigen::Vector3d acc_B = Eigen::Vector3d::Zero();   ///< m/s^2, specific force R^T (a - g), body
  bool gps_new = false;
  Eigen::Vector3d gps_p_W = Eigen::Vector3d::Zero();  ///< m, antenna position, NED
  Eigen::Vector3d gps_v_W = Eigen::Vector3d::Zero();  ///< m/s, antenna velocity, NED
  bool mag_new = false;
  Eigen::Vector3d mag_B = Eigen::Vector3d::Zero();  ///< body field, same unit as mag_field_W
  bool baro_new = false;
  double baro_alt = 0.0;  ///< m, barometric height, up (any datum: the filter fixes the offset)
  bool sonar_new = false;
  double sonar_range = 0.0;  ///< m, along +z_B
  bool sonar_valid = false;  ///< false: out of range (the value is ignored)
};

/// Sensors whose updates are counted.
enum class NavSensor : int { kGpsPos = 0, kGpsVel, kMag, kBaro, kSonar, kCount };

/// Update statistics of one sensor.
struct NavSensorStats {
  int accepted = 0;       ///< updates applied
  int rejected = 0;       ///< failed the gate (or, magnetometer, the norm check)
  int skipped = 0;        ///< not applicable (sonar out of range / too tilted, baro while its datum is averaged)
  double last_nis = 0.0;  ///< NIS of the last gated sample (accepted or rejected)
};

class NavigationFilter {
 public:
  /// `mag_field_W`: the Earth field in NED (any unit, the unit of NavInputs::mag_B; non-zero
  /// horizontal component). `dt`: control period (s), the time between Update calls.
  /// Throws NavError on invalid parameters.
  NavigationFilter(const NavParams& params, const Eigen::Vector3d& mag_field_W, double dt);

  /// Sets the estimate (position, velocity, attitude; w_B ignored; biases zero) and the covariance
  /// from the init_* sigmas. The state is the state one tick before the next Update's in.t.
  void Initialize(const NavEstimate& initial);

  /// Propagates by dt with the IMU sample, applies the fresh measurements, returns the estimate at
  /// in.t with w_B = gyro_B - b_g. If Initialize was not called, the first call initializes from the
  /// samples (see the file comment). Throws NavError on non-finite inputs or if in.t is not the
  /// previous in.t + dt (within 1% of dt).
  NavEstimate Update(const NavInputs& in);

  /// The current estimate (as last returned by Update, or the initial one).
  NavEstimate estimate() const;
  /// 15 x 15 error-state covariance (order kErrPos, kErrVel, kErrAtt, kErrGyroBias, kErrAccelBias).
  Eigen::Matrix<double, 15, 15> covariance() const;
  Eigen::Vector3d gyro_bias() const;   ///< rad/s, body
  Eigen::Vector3d accel_bias() const;  ///< m/s^2, body
  const NavSensorStats& stats(NavSensor s) const { return stats_[static_cast<int>(s)]; }
  int accepted(NavSensor s) const { return stats(s).accepted; }
  int rejected(NavSensor s) const { return stats(s).rejected; }
  int gps_resets() const { return gps_resets_; }
  bool initialized() const { return initialized_; }
  /// Heading and position have been aligned (by Initialize or by the first mag and GPS samples).
  bool aligned() const { return initialized_ && buf_.back().yaw_aligned && buf_.back().pos_aligned; }
  /// GPS latency in ticks, d = round(gps_latency / dt).
  int latency_ticks() const { return delay_ticks_; }

  /// Everything mutable (state, covariance, counters, the latency buffer) as a flat vector, for
  /// checkpoints; RestoreState on a filter built with the same parameters continues bit-identically.
  std::vector<double> SaveState() const;
  /// Throws NavError if `state` is not a SaveState() of a filter with this dt and latency.
  void RestoreState(const std::vector<double>& state);

 private:
  struct Nominal {
    Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
    Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
    Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
    Eigen::Vector3d b_g = Eigen::Vector3d::Zero();
    Eigen::Vector3d b_a = Eigen::Vector3d::Zero();
  };
  using Mat15 = Eigen::Matrix<double, 15, 15>;
  /// One tick: the state and covariance after that tick's updates, and its inputs.
  struct Entry {
    double t = 0.0;
    Nominal x;
    Mat15 P = Mat15::Zero();
    NavInputs in;
    bool has_imu = false;      // false for the entry written by Initialize
    bool yaw_aligned = false;  // alignment travels with the state (a rewind restores it)
    bool pos_aligned = false;
  };

  void Propagate(const Entry& prev, const NavInputs& in, Entry* next) const;
  void ApplyLocal(Entry* e, bool count);  // mag, baro, sonar of e->in
  void ApplyGps(Entry* e, const NavInputs& gps, bool count);
  template <int M>
  bool GatedUpdate(Entry* e, const Eigen::Matrix<double, M, 1>& y, const Eigen::Matrix<double, M, 15>& H,
                   const Eigen::Matrix<double, M, M>& R, double gate, NavSensor s, bool count);
  void InitializeFromSamples(const NavInputs& in);
  void ResetYaw(Entry* e, double yaw) const;
  void ResetPosVel(Entry* e, const NavInputs& gps) const;
  Mat15 InitialCovariance() const;
  void CheckInputs(const NavInputs& in) const;

  NavParams params_;
  Eigen::Vector3d mag_field_W_;
  double dt_;
  int delay_ticks_;
  bool initialized_ = false;
  std::deque<Entry> buf_;  // oldest first; back() is the current state; at most delay_ticks_ + 1
  std::array<NavSensorStats, static_cast<int>(NavSensor::kCount)> stats_{};
  int gps_resets_ = 0;
  double baro_offset_ = std::numeric_limits<double>::quiet_NaN();  // m, baro datum; NaN: not yet fixed
  double baro_sum_ = 0.0;  // m, sum of -p_D_hat - baro_alt while averaging the datum
  int baro_n_ = 0;
  double baro_t0_ = 0.0;                                                // s, time of the first baro sample
  double gps_reject_since_ = std::numeric_limits<double>::quiet_NaN();  // s, measurement time of the
                                                                        // first of consecutive rejections; NaN: none
};

}  // namespace helisim::sim
