#pragma once
/// \file
/// Thresholds from fault-free data at a target false-alarm rate per hour of flight.
///
/// For each residual channel the calibrator sees the persistent statistic s~_k of FdiMonitor (a
/// detection is s~_k > h). A false alarm at level h starts at every up-crossing of h: a sample with
/// s~_{k-1} <= h < s~_k (counting up-crossings over-counts alarms that would have merged within
/// clear_s, so the thresholds err high). With N(h) up-crossings in T hours of data, the threshold for
/// a rate lambda is the smallest h with N(h) <= lambda T:
/// - "empirical" when lambda T >= min_tail_events (enough crossings to read it off the data);
/// - "tail" otherwise: the exceedance peaks above a high level u follow an exponential tail
///   N(h) = N(u) exp(-(h - u) / beta) (peaks over threshold, beta = mean excess), solved for
///   N(h) = lambda T (an extrapolation beyond the data, reported as such).
/// The threshold written is margin * h (margin >= 1, stated in the report).
///
/// Details (decided here):
/// - "Smallest h with N(h) <= lambda T" is read as the smallest h with N(h') <= lambda T for every
///   h' >= h (N is not monotone). The first finite s~ of every run counts as an up-crossing from
///   -inf (an alarm at the start of a run is a false alarm too).
/// - Add() skips a channel's sample (statistic and residual) when its s~ is NaN (warm-up, restart).
///   T counts the samples where at least one channel was finite.
/// - The tail level u is the empirical level at about max(30, 6 min_tail_events) crossings (fewer if
///   the data have fewer); beta = (1 / N(u)) integral_u^inf N(h) dh, the mean excess of the
///   exceedance peaks when every excursion above u has one peak.
/// - Bounded memory: the 4096 intervals with the largest upper ends are kept, so N(h) is exact for h
///   at or above the largest dropped upper end (the level is never set below it). Thresholds do not
///   depend on the order of Add runs and Merges; mean and stddev of R are sums, so only to rounding.
/// Memory: per channel, the few thousand largest up-crossing intervals (bounded, independent of the
/// amount of data), plus running moments of R for CUSUM/GLR standardization.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fdi/monitor.h"

namespace helisim::fdi {

struct CalibrationOptions {
  double false_alarms_per_hour = 1.0;  ///< lambda (> 0)
  double margin = 1.2;                 ///< threshold = margin * h(lambda), >= 1
  double min_tail_events = 5.0;        ///< below lambda T = this, the tail fit is used
};

struct ChannelCalibration {
  std::string channel;
  double threshold = 0.0;           ///< margin * level (what the monitor uses)
  double level = 0.0;               ///< h(lambda) before the margin
  std::string method;               ///< "empirical" or "tail"
  double mean = 0.0;                ///< of R on the data (CUSUM/GLR standardization)
  double stddev = 0.0;              ///< of R on the data
  double max_statistic = 0.0;       ///< largest s~ seen
  long crossings_at_threshold = 0;  ///< N(threshold) on the calibration data
  double expected_per_hour = 0.0;   ///< estimated false-alarm rate at `threshold` (tail model)
};

struct CalibrationReport {
  double hours = 0.0;  ///< T, hours of data after warm-up
  long runs = 0;       ///< logs or runs seen
  CalibrationOptions options;
  std::vector<ChannelCalibration> channels;
};

/// Accumulates fault-free statistics of one monitor configuration.
class ThresholdCalibrator {
 public:
  /// channels: FdiMonitor::residual_channels(); sample_dt: s per sample.
  ThresholdCalibrator(std::vector<std::string> channels, double sample_dt);

  void BeginRun();
  /// One sample: the monitor's persistent_statistic() and residual() (NaN entries are skipped, as
  /// during warm-up).
  void Add(const Eigen::VectorXd& persistent_statistic, const Eigen::VectorXd& residual);
  void EndRun();
  /// Adds another calibrator's data (same channels and dt). The result does not depend on the
  /// order of merges.
  void Merge(const ThresholdCalibrator& other);
  /// Flat form for sending between processes (MPI); Deserialize throws InputError on a bad vector.
  std::vector<double> Serialize() const;
  static ThresholdCalibrator Deserialize(const std::vector<double>& data);

  /// Throws InputError if there is no data or an option is out of range.
  CalibrationReport Calibrate(const CalibrationOptions& options) const;
  /// The report's thresholds in the monitor's form.
  static std::vector<ChannelThreshold> Thresholds(const CalibrationReport& report);

  const std::vector<std::string>& channels() const { return channels_; }
  double hours() const;

 private:
  struct Channel {
    std::vector<std::pair<double, double>> intervals;  // (s~_{k-1}, s~_k] of up-crossings, largest kept
    double sum = 0.0, sum_sq = 0.0;                    // of R
    long count = 0;
    double max_statistic = 0.0;
    double previous = 0.0;
    bool has_previous = false;
    double truncated_at = -std::numeric_limits<double>::infinity();  // largest upper end dropped
  };
  std::vector<std::string> channels_;
  double dt_;
  long samples_ = 0;
  long runs_ = 0;
  std::vector<Channel> data_;
};

}  // namespace helisim::fdi
