#pragma once
/// \file
/// The FDI monitor on a recorded log (`helisim fdi`, `helisim calibrate`): the seed paper's method of
/// recording flight data, reproducing a fault in it and detecting it. The log is a CSV with a uniform
/// time column `t` (a helisim log.csv, or an imported real flight log). Each row k is one sample
/// (u_k, y_k) exactly as in the loop, where row k of log.csv holds the input in force when the
/// samples of that row were taken; so a log of a run with navigation on truth gives the loop's
/// detections to the tick.
///
/// Faults (`inject`) are applied to the recorded channels first, row by row, by the simulator's own
/// FaultInjector (the scenario's `faults:` format), with the freshness flags `<group>_new` of the log
/// where present (every row is fresh otherwise).
/// The envelope is checked on the log's navigation estimate (est_vel_x/y/z, est_roll, est_pitch),
/// else on the true state columns (vel_x/y/z, roll, pitch), else not at all (reported).

#include <optional>
#include <string>
#include <vector>

#include "fdi/calibrate.h"
#include "fdi/monitor.h"
#include "logs/log_table.h"
#include "sensors/faults.h"
#include "sim/log.h"
#include "sim/run.h"

namespace helisim::campaign {

struct LogFdiOptions {
  std::vector<sensors::FaultSpec> inject;  ///< faults to reproduce in the recorded channels
  uint64_t seed = 1;                       ///< the injector's master seed (noise and spike faults)
  std::optional<double> from_s, to_s;      ///< rows of the log used (its column t)
  sim::LogSink* log = nullptr;  ///< output rows (inputs, channels after injection, labels, res_/stat_/alarm_)
  fdi::ThresholdCalibrator* calibrator = nullptr;  ///< fed every sample (fault-free calibration)
};

struct LogFdiResult {
  long samples = 0;
  double t_first = 0.0, t_last = 0.0;  ///< s, log time of the first and last used rows
  double dt = 0.0;                     ///< s
  std::string envelope_source;         ///< "navigation estimate", "true state" or "none (...)"
  std::vector<std::string> residual_channels;
  std::vector<sim::RunEvent> events;  ///< fault onsets/ends, warnings, alarms, ... in time order
  std::vector<sim::FaultOutcome> faults;
  std::vector<sim::ChannelFalseAlarms> false_alarms;
  double wall_s = 0.0;  ///< s spent in the monitor
};

/// Runs the monitor over the log. Throws fdi::InputError (missing column, NaN in a used column,
/// non-uniform t) naming the file, line and column; ScenarioError for a fault naming a channel the
/// log lacks.
LogFdiResult RunFdiOnLog(const logs::LogTable& log, const fdi::Bank& bank, const fdi::MonitorConfig& config,
                         const LogFdiOptions& options);

}  // namespace helisim::campaign
