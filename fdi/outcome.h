#pragma once
/// \file
/// What the FDI monitor made of a stream with known faults: per fault detected or not, by which
/// channel, how fast; per isolated channel the false alarms. The scoring the loop and the log replay
/// share, so both judge detections the same way. It knows the monitor and names only: faults come as
/// windows {channel, type, onset, end} and activity labels per named channel, whoever injected them.
///
/// Sample k of a trace is at t0 + k dt. A fault window is active at the samples with t >= onset_s
/// and t < end_s (end_s = inf: lasting). A residual isolates the monitor output
/// FdiMonitor::isolated_output() names (its own channel name otherwise), so a channel's jump residual
/// (gyro_x) and its collapse residual (gyro_x.flat) both speak for gyro_x.
/// - detected: an alarm (level 2) raised at an active sample by a residual isolating the fault's
///   channel; an alarm standing since before the onset was raised for something else and does not count;
/// - detected_by: the channel isolated by the first alarm raised at an active sample (any channel,
///   so a wrong isolation shows);
/// - detection_time_s: from the onset to the first sample of that alarm on the own channel (>= 0);
/// - peak_statistic: the largest persistent statistic at the active samples of the residual named
///   after the channel while it isolates the channel;
/// - a false alarm is a rise to level 2 at a sample where the isolated channel had no active label
///   and none had ended within kFaultEndGrace before (the observer's transient when a fault ends is
///   the fault's doing); counted per isolated channel, in the order the channels were first isolated.
///   A channel without labels (not in the trace's label channels) has every alarm counted.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fdi/monitor.h"

namespace helisim::fdi {

/// s after the end of a fault on a channel during which an alarm on it is not a false alarm.
inline constexpr double kFaultEndGrace = 2.0;

/// One injected fault on one channel.
struct FaultWindow {
  std::string channel;   ///< the faulty channel (a monitor output name)
  std::string type;      ///< what to call it in the outcome (stuck, drift, ...)
  double onset_s = 0.0;  ///< s, first active time
  double end_s = 0.0;    ///< s, first inactive time (onset + duration; inf: lasting)
};

/// What the FDI monitor made of one injected fault (summary.json `faults`).
struct FaultOutcome {
  std::string channel;             ///< the faulty channel
  std::string type;                ///< stuck, drift, multiplicative, ...
  double onset_s = 0.0;            ///< s
  double end_s = 0.0;              ///< s (the end of the data when the fault lasts)
  bool detected = false;           ///< an alarm (level 2) on `channel` raised in [onset, end]
  std::string detected_by;         ///< channel isolated by the first alarm raised in [onset, end] ("" if
                                   ///< none); an alarm standing since before the onset does not count
  double detection_time_s = -1.0;  ///< s from onset to the first alarm on `channel` (-1 if none)
  double peak_statistic = 0.0;     ///< max persistent statistic of `channel` in [onset, end] (ROC)
};

/// Alarms on a channel while it had no active fault (summary.json `false_alarms`).
struct ChannelFalseAlarms {
  std::string channel;
  int count = 0;
  double peak_statistic = 0.0;  ///< max persistent statistic while the channel had no active fault
};

/// Records, sample by sample, each residual's alarm level, persistent statistic and isolated
/// channel, and the fault-activity labels; then scores them (Outcomes).
class DetectionTrace {
 public:
  /// label_channels: the channels Record()'s labels are given for, by name (the monitor's
  /// output_names(), or every sensor channel of a simulator).
  explicit DetectionTrace(std::vector<std::string> label_channels);

  /// One sample, after an accepted monitor.Step(); active[i] != 0 where a fault is active on
  /// label_channels[i] (label_channels.size() entries).
  void Record(const FdiMonitor& monitor, const uint8_t* active);
  /// The outcome of each window (in order) and the false alarms. Sample k is at t0 + k dt (s);
  /// `flown`: the time of the end of the data (the end_s of a window that lasts beyond it).
  void Outcomes(const std::vector<FaultWindow>& faults, double t0, double dt, double flown,
                std::vector<FaultOutcome>* outcomes, std::vector<ChannelFalseAlarms>* false_alarms) const;
  long samples() const { return samples_; }
  const std::vector<std::string>& label_channels() const { return label_channels_; }

 private:
  int NameIndex(const std::string& name);
  std::vector<std::string> label_channels_;
  std::vector<std::string> names_;           // isolated channel names, in first-seen order
  std::vector<std::vector<int16_t>> iso_;    // [residual][sample]: index into names_ (global: varies)
  std::vector<int16_t> output_name_;         // monitor output -> index into names_
  std::vector<int16_t> residual_name_;       // residual -> index into names_ of its own name
  std::vector<char> used_;                   // per name: isolated by some residual at some sample
  std::vector<int16_t> use_order_;           // names in the order they were first isolated
  std::vector<std::string> residuals_;       // the monitor's residual channels (set at the first Record)
  std::vector<std::vector<uint8_t>> alarm_;  // [residual][sample]
  std::vector<std::vector<float>> stat_;     // [residual][sample], persistent statistic
  std::vector<std::vector<uint8_t>> label_;  // [label channel][sample]
  long samples_ = 0;
};

}  // namespace helisim::fdi
