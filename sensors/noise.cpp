#include "sensors/noise.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sensors/errors.h"

namespace helisim::sensors {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kSrcPerChannel =
    "per channel: see DefaultChannelNoiseSource() and scenarios/sensors/default.yaml";

void PushU64(uint64_t w, std::vector<double>* out) {
  out->push_back(static_cast<double>(w >> 32));
  out->push_back(static_cast<double>(w & 0xffffffffULL));
}

uint64_t PopU64(const std::vector<double>& in, size_t* pos) {
  const auto hi = static_cast<uint64_t>(in[(*pos)++]);
  const auto lo = static_cast<uint64_t>(in[(*pos)++]);
  return (hi << 32) | lo;
}

}  // namespace

const std::vector<FieldSpec<ChannelNoise>>& ChannelNoiseSpecs() {
  using P = ChannelNoise;
  static const std::vector<FieldSpec<P>> specs = {
      {"noise_density", &P::noise_density, "unit/sqrt(Hz)", 0.0, 1e6, kSrcPerChannel,
       "white noise density N: per-sample sigma N/sqrt(dt_sample); Allan deviation N at 1 s"},
      {"noise_sigma", &P::noise_sigma, "unit", 0.0, 1e6, kSrcPerChannel,
       "extra white noise per sample (rms figure of a datasheet), independent of the rate"},
      {"bias_sigma", &P::bias_sigma, "unit", 0.0, 1e6, kSrcPerChannel,
       "stationary std of the Gauss-Markov bias; = datasheet bias-stability floor / 0.6174"},
      {"bias_tau", &P::bias_tau, "s", 1e-3, 1e9, kSrcPerChannel,
       "Gauss-Markov correlation time; Allan peak at 1.893 tau"},
      {"random_walk", &P::random_walk, "unit/s/sqrt(Hz)", 0.0, 1e6, kSrcPerChannel,
       "rate random walk K of the bias; Allan deviation K sqrt(T/3)"},
      {"turn_on_bias_sigma", &P::turn_on_bias_sigma, "unit", 0.0, 1e6, kSrcPerChannel,
       "std of the bias drawn once at switch-on"},
      {"constant_bias", &P::constant_bias, "unit", -1e6, 1e6, kSrcPerChannel, "fixed offset"},
      {"scale_factor", &P::scale_factor, "-", -0.5, 0.5, kSrcPerChannel, "scale factor error s: output (1 + s) x"},
      {"resolution", &P::resolution, "unit", 0.0, 1e6, kSrcPerChannel, "quantization step (0: none)"},
      {"range_min", &P::range_min, "unit", -kInf, kInf, kSrcPerChannel, "lowest output (saturation)"},
      {"range_max", &P::range_max, "unit", -kInf, kInf, kSrcPerChannel, "highest output (saturation)"},
  };
  return specs;
}

std::string ValidateChannelNoise(const ChannelNoise& p, const std::string& prefix) {
  std::string e = ValidateFields(p, ChannelNoiseSpecs());
  if (!e.empty()) return prefix + e;
  if (!(p.range_min < p.range_max)) {
    return prefix + "range_min = " + std::to_string(p.range_min) + ", " + prefix +
           "range_max = " + std::to_string(p.range_max) + ". Violated constraint: range_min < range_max";
  }
  return {};
}

double GaussMarkovAllanDeviation(double sigma_b, double tau, double T) {
  const double x = T / tau;
  const double avar = 2.0 * sigma_b * sigma_b / (x * x) * (x - 1.5 + 2.0 * std::exp(-x) - 0.5 * std::exp(-2.0 * x));
  return std::sqrt(std::max(0.0, avar));
}

double WhiteNoiseVariance(const ChannelNoise& p, double dt_sample) {
  return p.noise_density * p.noise_density / dt_sample + p.noise_sigma * p.noise_sigma;
}

double GaussMarkovTransition(const ChannelNoise& p, double dt_sample) { return std::exp(-dt_sample / p.bias_tau); }

ChannelNoiseModel::ChannelNoiseModel(const ChannelNoise& p, double dt_sample, Rng rng) : p_(p), rng_(rng) {
  if (!(dt_sample > 0.0) || !std::isfinite(dt_sample)) {
    throw SensorConfigError("ChannelNoiseModel: dt_sample = " + std::to_string(dt_sample) +
                            ". Violated constraint: dt_sample > 0");
  }
  sigma_d_ = std::sqrt(WhiteNoiseVariance(p, dt_sample));
  phi_ = GaussMarkovTransition(p, dt_sample);
  gm_drive_ = p.bias_sigma * std::sqrt(std::max(0.0, 1.0 - phi_ * phi_));
  rw_step_ = p.random_walk * std::sqrt(dt_sample);
  if (p.turn_on_bias_sigma > 0.0) turn_on_ = p.turn_on_bias_sigma * rng_.Normal();
  if (p.bias_sigma > 0.0) gm_ = p.bias_sigma * rng_.Normal();
}

double ChannelNoiseModel::Noise() {
  const double white = sigma_d_ > 0.0 ? sigma_d_ * rng_.Normal() : 0.0;
  // the output uses the bias at this sample, then the processes advance to the next one
  const double e = p_.constant_bias + turn_on_ + gm_ + rw_ + white;
  if (gm_drive_ > 0.0) gm_ = phi_ * gm_ + gm_drive_ * rng_.Normal();
  if (rw_step_ > 0.0) rw_ += rw_step_ * rng_.Normal();
  return e;
}

double ChannelNoiseModel::Sample(double x) {
  const double e = Noise();
  return QuantizeAndSaturate(p_, (1.0 + p_.scale_factor) * x + e);
}

void ChannelNoiseModel::Skip() { (void)Noise(); }

void ChannelNoiseModel::SaveState(std::vector<double>* out) const {
  out->push_back(turn_on_);
  out->push_back(gm_);
  out->push_back(rw_);
  const RngState s = rng_.GetState();
  for (uint64_t w : s.s) PushU64(w, out);
  out->push_back(s.has_spare ? 1.0 : 0.0);
  out->push_back(s.spare);
}

void ChannelNoiseModel::RestoreState(const std::vector<double>& in, size_t* pos) {
  if (*pos + kStateSize > in.size()) throw SensorConfigError("ChannelNoiseModel::RestoreState: state too short");
  turn_on_ = in[(*pos)++];
  gm_ = in[(*pos)++];
  rw_ = in[(*pos)++];
  RngState s;
  for (auto& w : s.s) w = PopU64(in, pos);
  s.has_spare = in[(*pos)++] != 0.0;
  s.spare = in[(*pos)++];
  rng_.SetState(s);
}

double QuantizeAndSaturate(const ChannelNoise& p, double v) {
  if (p.resolution > 0.0) v = p.resolution * std::nearbyint(v / p.resolution);
  return std::clamp(v, p.range_min, p.range_max);
}

}  // namespace helisim::sensors
