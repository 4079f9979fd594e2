#pragma once
/// \file
/// The tables and threshold validation of a finished campaign, built from runs.csv alone (so they
/// agree with it by construction, and can be rebuilt after a crash from what was flushed).
///
/// Definitions (per method, fault case and channel of the matrix):
/// - runs: rows of the cell; failed: status "error" (not flown); the others count as flown;
/// - detected: an alarm on the faulty channel while the fault was active; undetected = flown - detected;
/// - misisolated: the first alarm during the fault was on another channel;
/// - detection time: mean, sample standard deviation, min, max over the detected runs (s from onset);
/// - false alarms: alarms on channels without an active fault, summed over the cell's runs.
/// Fault-free evaluation runs give per residual channel the false-alarm count N over T hours of
/// flight, the rate N / T and its exact Poisson 95 % interval (Garwood):
///   lo = chi2_{0.025}(2N) / (2T), hi = chi2_{0.975}(2N + 2) / (2T).
/// Detection probability per magnitude with a Wilson 95 % interval; the minimum detectable fault of a
/// channel and type is the magnitude closest to no fault (0, or 1 for multiplicative) whose
/// detection probability is at least 0.9. ROC: the fault runs' peak statistic of the faulty channel
/// (positives) against the fault-free runs' peak statistic of the same channel (negatives), over
/// thresholds h: TPR(h) = P(peak_pos > h), FPR(h) = P(peak_neg > h).

#include <map>
#include <string>
#include <vector>

#include "campaign/campaign.h"
#include "fdi/monitor.h"

namespace helisim::campaign {

struct CellAggregate {
  std::string method, fault_case, type, channel, magnitude;
  long runs = 0, failed = 0, detected = 0, misisolated = 0, false_alarms = 0;
  std::vector<double> times;  ///< detection times of the detected runs, s
  std::vector<double> peaks;  ///< peak statistic of each flown run
  long undetected() const { return runs - failed - detected; }
  double mean_time() const;
  double std_time() const;  ///< sample standard deviation (0 with fewer than 2)
};

struct FalseAlarmAggregate {
  std::string method, channel;
  long runs = 0, alarms = 0;
  double hours = 0.0;
  std::vector<double> peaks;  ///< per fault-free run: the channel's peak statistic
  double rate() const { return hours > 0 ? alarms / hours : 0.0; }
  double rate_lo() const;  ///< 95 % Garwood interval, 1/h
  double rate_hi() const;
};

struct CampaignReport {
  long runs = 0;
  std::map<std::string, long> status_counts;
  std::vector<CellAggregate> cells;               ///< method, then cell order of the campaign
  std::vector<FalseAlarmAggregate> false_alarms;  ///< method, then residual channel (first-seen order)
  /// per method: channel -> calibrated threshold (empty without calibration)
  std::vector<std::map<std::string, double>> thresholds;
  /// log campaigns: the runs over labelled events (case "event"), in run order
  struct EventRun {
    long run = 0;
    std::string method, label, window, status, first_channel, channels;
    bool detected = false;
    double detection_time_s = -1;
  };
  std::vector<EventRun> events;
};

/// Quantile of the chi-square distribution with k degrees of freedom (k > 0), by bisection on the
/// regularized incomplete gamma function; for the Poisson interval.
double ChiSquareQuantile(double p, double k);
/// Wilson score interval for x successes in n trials (95 %).
std::pair<double, double> WilsonInterval(long x, long n);

/// Reads out_dir/runs.csv. Throws ScenarioError on a malformed file.
CampaignReport BuildCampaignReport(const Campaign& campaign, const std::string& out_dir,
                                   const std::vector<std::vector<fdi::ChannelThreshold>>& thresholds);

/// Writes tables.md, tables.csv, detection_probability.csv, false_alarm_rate.csv, roc.csv,
/// detection_times.csv into out_dir. `extra_json` is spliced into summary.json (runner figures).
void WriteCampaignTables(const Campaign& campaign, const CampaignReport& report, const std::string& out_dir);
void WriteCampaignSummary(const Campaign& campaign, const CampaignReport& report, const std::string& extra_json,
                          const std::string& out_dir);

/// ROC points of one channel (thresholds descending): (threshold, tpr, fpr).
struct RocPoint {
  double threshold, tpr, fpr;
};
std::vector<RocPoint> RocCurve(const std::vector<double>& positives, const std::vector<double>& negatives);

/// Detection-time histogram edges over [0, max] with `bins` bins.
std::vector<long> Histogram(const std::vector<double>& values, double max, int bins);

}  // namespace helisim::campaign
