#pragma once
/// \file
/// What the FDI monitor made of a run or a log: per injected fault detected or not, by which
/// channel, how fast; per residual channel the false alarms. Shared by the loop (sim/run.cpp) and
/// `helisim fdi` on recorded logs, so both judge detections the same way.
///
/// A fault is active at the samples with t >= start and t < start + duration (sensors/faults.h).
/// detected: an alarm (level 2) on the fault's own channel at an active sample; detected_by: the
/// channel the first alarm at an active sample isolates (any channel, so a wrong isolation shows);
/// detection_time_s: from the onset to that first alarm on the own channel. A residual isolates the
/// monitor output FdiMonitor::isolated_output() names (its own name otherwise), so a channel's jump
/// residual (gyro_x) and its collapse residual (gyro_x.flat) both speak for gyro_x. A false alarm is
/// a rise to level 2 at a sample where the isolated channel had no active fault and none had ended
/// within kFaultEndGrace before (the observer's transient when a fault ends is the fault's doing);
/// false alarms are counted per isolated channel.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fdi/monitor.h"
#include "sensors/faults.h"
#include "sensors/measurement.h"
#include "sim/log.h"
#include "sim/run.h"

namespace helisim::sim {

/// s after the end of a fault on a channel during which an alarm on it is not a false alarm.
constexpr double kFaultEndGrace = 2.0;

class FdiTrace {
 public:
  /// One sample, after monitor.Step(); labels[c] = 1 where a fault is active on channel c.
  void Record(const fdi::FdiMonitor& monitor, const std::array<uint8_t, sensors::kNumChannels>& labels);
  /// The outcomes of `faults` (sample k at t0 + k dt, s; `flown`: the time of the end of the data,
  /// the end of a lasting fault).
  void Outcomes(const std::vector<sensors::FaultSpec>& faults, double t0, double dt, double flown,
                std::vector<FaultOutcome>* outcomes, std::vector<ChannelFalseAlarms>* false_alarms) const;
  long samples() const { return samples_; }

 private:
  int NameIndex(const std::string& name);
  std::vector<std::string> names_;         // isolated channel names, in first-seen order
  std::vector<std::vector<int16_t>> iso_;  // [residual][sample]: index into names_ (global: varies)
  std::vector<int16_t> output_name_;       // monitor output -> index into names_
  std::vector<int16_t> residual_name_;     // residual -> index into names_ of its own name
  std::vector<char> used_;                 // per name: isolated by some residual at some sample
  std::vector<int16_t> use_order_;         // names in the order they were first isolated
  std::vector<std::string> residuals_;
  std::vector<std::vector<uint8_t>> alarm_;  // [residual][sample]
  std::vector<std::vector<float>> stat_;     // [residual][sample], persistent statistic
  std::vector<std::vector<uint8_t>> label_;  // [channel][sample]
  long samples_ = 0;
};

/// The monitor's events since the last call, as lines of events.csv at time t (s): the text is made
/// here (fdi::EventKindName, EventChannel, EventDetail), not in the monitor's Step.
void TakeMonitorEvents(fdi::FdiMonitor* monitor, double t, std::vector<RunEvent>* events);

/// The FDI columns of a log, shared by the loop and `helisim fdi`: per residual channel res_<ch>,
/// stat_<ch> (with `with_statistic`, i.e. CUSUM or GLR) and alarm_<ch>; then fdi_envelope.
void AppendFdiLogColumns(const std::vector<std::string>& residual_channels, bool with_statistic,
                         std::vector<LogColumn>* columns);
/// Writes those columns' values after monitor.Step() into row[*i ...] and advances *i; before the
/// first Step() the residuals and statistics are NaN and the alarms 0.
void WriteFdiLogValues(const fdi::FdiMonitor& monitor, bool with_statistic, std::vector<double>* row, size_t* i);

/// The "faults" and "false_alarms" members of summary.json (two JSON members, no braces, indented
/// by two spaces, no trailing comma).
std::string FdiOutcomeJson(const std::vector<FaultOutcome>& faults,
                           const std::vector<ChannelFalseAlarms>& false_alarms);

}  // namespace helisim::sim
