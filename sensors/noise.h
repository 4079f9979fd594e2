#pragma once
/// \file
/// Error model of one sensor channel, applied once per sample (sample period dt_s = n * control_dt):
///
///   y = sat( quant( (1 + s) x + b_c + b_on + b_gm,k + b_rw,k + sigma_d w_k ) )
///
/// with x the ideal (already misaligned, for triads) value and
///  - white noise:  sigma_d = sqrt(N^2 / dt_s + sigma_w^2), N the noise density (unit/sqrt(Hz)),
///    sigma_w an extra per-sample sigma (for sensors specified by an rms figure: sonar, baro, GPS);
///  - bias instability: first-order Gauss-Markov b' = -b/tau + ..., stationary std sigma_b, exact
///    discretization b_k = phi b_{k-1} + sigma_b sqrt(1 - phi^2) w_k, phi = exp(-dt_s/tau), started
///    in its stationary distribution b_0 ~ N(0, sigma_b^2). (This is Maybeck 4-114 written with the
///    stationary std; RotorS/PX4 write sigma_b sqrt(tau/2) with sigma_b a driving-noise density.)
///  - random walk (rate random walk K, unit/s/sqrt(Hz)): b_rw,k = b_rw,k-1 + K sqrt(dt_s) w_k;
///  - turn-on bias: b_on ~ N(0, sigma_on^2), drawn once at construction; constant bias b_c;
///  - scale factor error s; resolution q: quant(v) = q round(v / q) (q = 0: none);
///  - saturation: clamp to [range_min, range_max].
///
/// Allan deviation of these terms (overlapping Allan deviation sigma_A(T) of the static output):
///  - white noise: sigma_A(T) = N / sqrt(T) (slope -1/2; N is read at T = 1 s);
///  - random walk: sigma_A(T) = K sqrt(T / 3) (slope +1/2; K is read at T = 3 s);
///  - Gauss-Markov (stationary std sigma_b, correlation time tau): sigma_A^2(T) =
///    (2 sigma_b^2 tau^2 / T^2) [T/tau - 3/2 + 2 e^{-T/tau} - e^{-2T/tau}/2], whose maximum is
///    0.6174 sigma_b at T = 1.893 tau (computed; the 0.62/1.89 of the literature).
///
/// CONVENTION used for defaults (and tested): a datasheet "in-run bias stability" S is taken to be
/// the value of the Allan-deviation floor, as Analog Devices quotes it for the ADIS parts, and the
/// Gauss-Markov process is sized so that its Allan peak equals it:
///     sigma_b = S / 0.6174,   tau = T_floor / 1.893
/// (T_floor = averaging time of the floor; where a datasheet gives none, tau is a stated
/// assumption). If a datasheet gives instead the IEEE Std 952 flicker coefficient B (the floor
/// divided by sqrt(2 ln 2 / pi) = 0.6643), the floor is 0.6643 B and sigma_b = 0.6643 B / 0.6174
/// = 1.076 B. One GM process reproduces the floor's level and position, not the flat flicker
/// shape around it.

#include <cstdint>
#include <limits>
#include <vector>

#include "dynamics/param_spec.h"
#include "sensors/rng.h"

namespace helisim::sensors {

/// Error parameters of one channel (units: those of the channel, see measurement.h). Every field
/// is a double so that one FieldSpec table covers it. All zero (and an infinite range) is an ideal
/// sensor.
struct ChannelNoise {
  double noise_density = 0.0;       ///< N, unit/sqrt(Hz): white noise density
  double noise_sigma = 0.0;         ///< sigma_w, unit: extra white noise per sample
  double bias_sigma = 0.0;          ///< sigma_b, unit: stationary std of the Gauss-Markov bias
  double bias_tau = 100.0;          ///< tau, s: its correlation time
  double random_walk = 0.0;         ///< K, unit/s/sqrt(Hz): rate random walk of the bias
  double turn_on_bias_sigma = 0.0;  ///< sigma_on, unit: std of the bias drawn once at switch-on
  double constant_bias = 0.0;       ///< b_c, unit: fixed offset (calibration residual)
  double scale_factor = 0.0;        ///< s, -: output = (1 + s) x
  double resolution = 0.0;          ///< q, unit: quantization step (0: continuous)
  double range_min = -std::numeric_limits<double>::infinity();  ///< unit: saturation (lowest output)
  double range_max = std::numeric_limits<double>::infinity();   ///< unit: saturation (highest output)
};

/// FieldSpec table of ChannelNoise (keys = field names). The per-channel default values and their
/// sources are in DefaultChannelNoise() / DefaultChannelNoiseSource() (suite.h).
const std::vector<FieldSpec<ChannelNoise>>& ChannelNoiseSpecs();

/// Checks ranges and consistency (range_min < range_max). Empty string when valid, else the
/// message of the first problem, keys prefixed by `prefix` (e.g. "noise.gyro_x.").
std::string ValidateChannelNoise(const ChannelNoise& p, const std::string& prefix);

/// Allan deviation of a first-order Gauss-Markov process with stationary std sigma_b and
/// correlation time tau at averaging time T (formula above). Units of sigma_b.
double GaussMarkovAllanDeviation(double sigma_b, double tau, double T);

/// Peak of GaussMarkovAllanDeviation: ratio sigma_A,max / sigma_b and position T_max / tau.
constexpr double kGmAllanPeakRatio = 0.6174;
constexpr double kGmAllanPeakTauRatio = 1.893;

/// Variance of the white term per sample, sigma_d^2 = N^2 / dt_sample + sigma_w^2 (unit^2).
double WhiteNoiseVariance(const ChannelNoise& p, double dt_sample);
/// Transition of the Gauss-Markov bias over one sample, phi = exp(-dt_sample / tau).
double GaussMarkovTransition(const ChannelNoise& p, double dt_sample);

/// The stateful error process of one channel. Draw order per sample (fixed, so that a stream is
/// reproducible): white, Gauss-Markov, random walk; a term whose coefficient is zero draws nothing.
/// The turn-on bias and the initial Gauss-Markov state are drawn at construction, in that order.
class ChannelNoiseModel {
 public:
  /// \param dt_sample  sample period (s), > 0.  \param rng  this channel's own generator.
  ChannelNoiseModel(const ChannelNoise& p, double dt_sample, Rng rng);

  /// One sample: returns y for the ideal value x and advances the bias processes.
  double Sample(double x);
  /// Advances the noise processes as for one sample without producing an output (draws the same
  /// numbers as Sample), e.g. when a sonar is out of range.
  void Skip();

  /// Current total bias b_c + b_on + b_gm + b_rw (unit).
  double bias() const { return p_.constant_bias + turn_on_ + gm_ + rw_; }
  const ChannelNoise& params() const { return p_; }

  /// Number of doubles of SaveState().
  static constexpr int kStateSize = 3 + 8 + 2;
  /// Appends the state (turn-on bias, GM, RW, RNG words as 32-bit halves, spare normal).
  void SaveState(std::vector<double>* out) const;
  /// Reads kStateSize doubles at `*pos` and advances it.
  void RestoreState(const std::vector<double>& in, size_t* pos);

 private:
  double Noise();  // draws and advances; returns the additive error

  ChannelNoise p_;
  Rng rng_;
  double sigma_d_ = 0.0;   // white std per sample
  double phi_ = 0.0;       // GM transition
  double gm_drive_ = 0.0;  // sigma_b sqrt(1 - phi^2)
  double rw_step_ = 0.0;   // K sqrt(dt)
  double turn_on_ = 0.0;
  double gm_ = 0.0;
  double rw_ = 0.0;
};

/// Applies resolution and saturation of `p` to v (the last two steps of the channel model).
double QuantizeAndSaturate(const ChannelNoise& p, double v);

}  // namespace helisim::sensors
