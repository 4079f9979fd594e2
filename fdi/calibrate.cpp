#include "fdi/calibrate.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fdi/errors.h"

namespace helisim::fdi {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kMaxIntervals = 4096;  // kept per channel (largest upper ends)
constexpr double kSerialMagic = 7310.0;      // first entry of Serialize()
constexpr double kSerialVersion = 1.0;

// Larger upper end first; ties by the lower end, so the kept set is a function of the multiset.
bool Larger(const std::pair<double, double>& x, const std::pair<double, double>& y) {
  return x.second != y.second ? x.second > y.second : x.first > y.first;
}

// Keeps the kMaxIntervals largest; returns the largest upper end dropped (-inf if none).
double Prune(std::vector<std::pair<double, double>>& v) {
  if (v.size() <= kMaxIntervals) return -kInf;
  std::nth_element(v.begin(), v.begin() + kMaxIntervals, v.end(), Larger);
  double dropped = -kInf;
  for (std::size_t i = kMaxIntervals; i < v.size(); ++i) dropped = std::max(dropped, v[i].second);
  v.resize(kMaxIntervals);
  return dropped;
}

// N(h) = #{a <= h < b} as a step function over the sorted breakpoints.
struct CrossingCurve {
  std::vector<double> x;  // breakpoints, ascending
  std::vector<long> n;    // n[i] = N(h) for h in [x[i], x[i+1]) (n.back() = 0 after the last)

  explicit CrossingCurve(const std::vector<std::pair<double, double>>& iv) {
    std::vector<std::pair<double, int>> ev;
    ev.reserve(2 * iv.size());
    for (const auto& [a, b] : iv) {
      ev.push_back({a, +1});
      ev.push_back({b, -1});
    }
    std::sort(ev.begin(), ev.end());
    long count = 0;
    for (std::size_t i = 0; i < ev.size();) {
      const double v = ev[i].first;
      while (i < ev.size() && ev[i].first == v) count += ev[i++].second;
      x.push_back(v);
      n.push_back(count);
    }
  }
  long At(double h) const {
    const auto it = std::upper_bound(x.begin(), x.end(), h);
    if (it == x.begin()) return 0;
    return n[static_cast<std::size_t>(it - x.begin()) - 1];
  }
  long Max() const { return n.empty() ? 0 : *std::max_element(n.begin(), n.end()); }
  // Smallest h with N(h') <= target for every h' >= h.
  double Level(double target) const {
    for (std::size_t i = n.size(); i-- > 0;)
      if (static_cast<double>(n[i]) > target) return i + 1 < x.size() ? x[i + 1] : kInf;
    return x.empty() ? 0.0 : x.front();
  }
  // Integral of N(h) over [u, inf).
  double IntegralAbove(double u) const {
    double s = 0.0;
    for (std::size_t i = 0; i + 1 < x.size(); ++i) {
      const double lo = std::max(x[i], u), hi = x[i + 1];
      if (hi > lo && std::isfinite(lo)) s += static_cast<double>(n[i]) * (hi - lo);
    }
    return s;
  }
};

}  // namespace

ThresholdCalibrator::ThresholdCalibrator(std::vector<std::string> channels, double sample_dt)
    : channels_(std::move(channels)), dt_(sample_dt), data_(channels_.size()) {
  if (!(sample_dt > 0.0) || !std::isfinite(sample_dt)) throw InputError("calibrator: sample_dt must be > 0");
  if (channels_.empty()) throw InputError("calibrator: no channel");
}

void ThresholdCalibrator::BeginRun() {
  for (auto& c : data_) c.has_previous = false;
}

void ThresholdCalibrator::EndRun() {
  ++runs_;
  for (auto& c : data_) c.has_previous = false;
}

void ThresholdCalibrator::Add(const Eigen::VectorXd& persistent_statistic, const Eigen::VectorXd& residual) {
  const Eigen::Index nc = static_cast<Eigen::Index>(channels_.size());
  if (persistent_statistic.size() != nc || residual.size() != nc)
    throw InputError("calibrator: expected " + std::to_string(nc) + " channels per sample");
  bool any = false;
  for (Eigen::Index i = 0; i < nc; ++i) {
    const double s = persistent_statistic(i);
    if (!std::isfinite(s)) continue;  // warm-up (or a restarting detector): not a sample
    any = true;
    Channel& c = data_[static_cast<std::size_t>(i)];
    const double R = residual(i);
    if (std::isfinite(R)) {
      c.sum += R;
      c.sum_sq += R * R;
      ++c.count;
    }
    c.max_statistic = std::max(c.max_statistic, s);
    const double a = c.has_previous ? c.previous : -kInf;  // the first sample of a run may start an alarm
    if (s > a) {
      c.intervals.push_back({a, s});
      if (c.intervals.size() >= 2 * kMaxIntervals) c.truncated_at = std::max(c.truncated_at, Prune(c.intervals));
    }
    c.previous = s;
    c.has_previous = true;
  }
  if (any) ++samples_;
}

void ThresholdCalibrator::Merge(const ThresholdCalibrator& other) {
  if (other.channels_ != channels_ || other.dt_ != dt_)
    throw InputError("calibrator: cannot merge calibrators of different channels or sample_dt");
  samples_ += other.samples_;
  runs_ += other.runs_;
  for (std::size_t i = 0; i < data_.size(); ++i) {
    Channel& c = data_[i];
    const Channel& o = other.data_[i];
    c.intervals.insert(c.intervals.end(), o.intervals.begin(), o.intervals.end());
    c.truncated_at = std::max({c.truncated_at, o.truncated_at, Prune(c.intervals)});
    c.sum += o.sum;
    c.sum_sq += o.sum_sq;
    c.count += o.count;
    c.max_statistic = std::max(c.max_statistic, o.max_statistic);
  }
}

double ThresholdCalibrator::hours() const { return static_cast<double>(samples_) * dt_ / 3600.0; }

std::vector<double> ThresholdCalibrator::Serialize() const {
  std::vector<double> out{kSerialMagic,
                          kSerialVersion,
                          static_cast<double>(channels_.size()),
                          dt_,
                          static_cast<double>(samples_),
                          static_cast<double>(runs_)};
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    out.push_back(static_cast<double>(channels_[i].size()));
    for (unsigned char ch : channels_[i]) out.push_back(static_cast<double>(ch));
    std::vector<std::pair<double, double>> iv = data_[i].intervals;
    const double dropped = Prune(iv);
    const Channel& c = data_[i];
    out.insert(out.end(),
               {c.sum, c.sum_sq, static_cast<double>(c.count), c.max_statistic, c.previous, c.has_previous ? 1.0 : 0.0,
                std::max(c.truncated_at, dropped), static_cast<double>(iv.size())});
    for (const auto& [a, b] : iv) {
      out.push_back(a);
      out.push_back(b);
    }
  }
  return out;
}

ThresholdCalibrator ThresholdCalibrator::Deserialize(const std::vector<double>& data) {
  std::size_t pos = 0;
  auto next = [&]() {
    if (pos >= data.size()) throw InputError("calibrator: serialized data ends early");
    return data[pos++];
  };
  auto count = [&](double limit) {
    const double v = next();
    if (!(v >= 0.0) || v > limit || v != std::floor(v)) throw InputError("calibrator: bad count in serialized data");
    return static_cast<long>(v);
  };
  if (next() != kSerialMagic) throw InputError("calibrator: not serialized calibrator data");
  if (next() != kSerialVersion) throw InputError("calibrator: unsupported serialization version");
  const long nc = count(1e6);
  const double dt = next();
  const long samples = count(9e15), runs = count(9e15);
  std::vector<std::string> names;
  std::vector<Channel> chans(static_cast<std::size_t>(nc));
  for (long i = 0; i < nc; ++i) {
    const long len = count(1e5);
    std::string s;
    for (long j = 0; j < len; ++j) s.push_back(static_cast<char>(count(255)));
    names.push_back(s);
    Channel& c = chans[static_cast<std::size_t>(i)];
    c.sum = next();
    c.sum_sq = next();
    c.count = count(9e15);
    c.max_statistic = next();
    c.previous = next();
    c.has_previous = next() != 0.0;
    c.truncated_at = next();
    const long ni = count(static_cast<double>(kMaxIntervals));
    for (long j = 0; j < ni; ++j) {
      const double a = next(), b = next();
      if (!(b > a)) throw InputError("calibrator: bad interval in serialized data");
      c.intervals.push_back({a, b});
    }
  }
  if (pos != data.size()) throw InputError("calibrator: trailing entries in serialized data");
  ThresholdCalibrator cal(names, dt);
  cal.samples_ = samples;
  cal.runs_ = runs;
  cal.data_ = std::move(chans);
  return cal;
}

CalibrationReport ThresholdCalibrator::Calibrate(const CalibrationOptions& options) const {
  if (!(options.false_alarms_per_hour > 0.0) || !std::isfinite(options.false_alarms_per_hour))
    throw InputError("calibrate: the false-alarm rate must be > 0 per hour");
  if (!(options.margin >= 1.0) || !std::isfinite(options.margin)) throw InputError("calibrate: margin must be >= 1");
  if (!(options.min_tail_events > 0.0) || !std::isfinite(options.min_tail_events))
    throw InputError("calibrate: min_tail_events must be > 0");
  if (samples_ == 0) throw InputError("calibrate: no data (every sample was in the warm-up)");
  CalibrationReport rep;
  rep.hours = hours();
  rep.runs = runs_;
  rep.options = options;
  const double target = options.false_alarms_per_hour * rep.hours;  // lambda T
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const Channel& c = data_[i];
    ChannelCalibration cc;
    cc.channel = channels_[i];
    if (c.count > 0) {
      cc.mean = c.sum / static_cast<double>(c.count);
      cc.stddev = std::sqrt(std::max(0.0, c.sum_sq / static_cast<double>(c.count) - cc.mean * cc.mean));
    }
    cc.max_statistic = c.max_statistic;
    std::vector<std::pair<double, double>> kept = c.intervals;  // the K largest, whatever the merge order
    const double truncated_at = std::max(c.truncated_at, Prune(kept));
    const CrossingCurve curve(kept);
    if (curve.x.empty()) throw InputError("calibrate: no data for channel '" + cc.channel + "'");
    // tail model above u: u at about max(30, 6 min_tail_events) crossings
    const double tail_count = std::min(std::max(30.0, 6.0 * options.min_tail_events), static_cast<double>(curve.Max()));
    double u = curve.Level(tail_count - 0.5);
    if (!std::isfinite(u)) u = curve.Level(curve.Max() - 0.5);
    const double Nu = static_cast<double>(curve.At(u));
    const double beta = Nu > 0 ? curve.IntegralAbove(u) / Nu : 0.0;
    auto tail = [&](double h) { return Nu * std::exp(-(h - u) / beta); };
    const bool tail_ok = Nu > 0 && beta > 0.0 && std::isfinite(u);
    if (target >= options.min_tail_events || !tail_ok) {
      cc.method = "empirical";
      cc.level = curve.Level(target);
    } else {
      cc.method = "tail";
      cc.level = u + beta * std::log(Nu / target);
    }
    cc.level = std::max(cc.level, truncated_at);  // N(h) is exact only at or above truncated_at
    // never below the empirical level: a tail fit that allows fewer crossings than the data show
    // is contradicted by them (with lambda T < 1, not even one is allowed: the largest value seen)
    cc.level = std::max(cc.level, curve.Level(target));
    if (target < 1.0) cc.level = std::max(cc.level, c.max_statistic);
    if (!(cc.level > 0.0)) cc.level = std::max(1e-12, 1e-6 * std::abs(c.max_statistic));
    cc.threshold = options.margin * cc.level;
    cc.crossings_at_threshold = curve.At(cc.threshold);
    const double n_thr =
        (tail_ok && cc.threshold >= u) ? tail(cc.threshold) : static_cast<double>(cc.crossings_at_threshold);
    cc.expected_per_hour = rep.hours > 0 ? n_thr / rep.hours : 0.0;
    rep.channels.push_back(cc);
  }
  return rep;
}

std::vector<ChannelThreshold> ThresholdCalibrator::Thresholds(const CalibrationReport& report) {
  std::vector<ChannelThreshold> out;
  for (const auto& c : report.channels)
    out.push_back({c.channel, c.threshold, c.mean, c.stddev > 0.0 ? c.stddev : 1.0, std::nullopt});
  return out;
}

}  // namespace helisim::fdi
