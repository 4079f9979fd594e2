#pragma once
/// \file
/// Thresholds file (YAML), written by `helisim calibrate` and read by the monitor's users. Strict like
/// the model files: unknown keys, missing required keys, wrong types and out-of-range values are
/// ThresholdFileError with file:line:column and the key path.
///
///   format_version: 1
///   structure: dedicated                 # dedicated | global | generalized
///   detector: {type: cusum, persistence: 1, cusum_drift: 0.5, glr_window: 50}
///   false_alarms_per_hour: 1             # lambda the thresholds were set for
///   margin: 1.2                          # threshold = margin * level
///   min_tail_events: 5                   # optional (default 5): below lambda T, the tail fit is used
///   hours: 2.5                           # h of fault-free data after warm-up
///   runs: 10                             # logs or runs seen
///   channels:
///     - {channel: gyro_x, threshold: 31.2, level: 26, method: empirical, mean: 1.01, stddev: 1.43,
///        max_statistic: 40.1, crossings_at_threshold: 1, expected_per_hour: 0.4}
///     - {channel: gyro_x.flat, ..., collapse_of: increment}   # collapse residuals: increment | error
///                                        # (in a file with no collapse_of at all, written before the
///                                        # key, the .flat channels were calibrated on error)
/// The detector and structure are those the statistics were computed with: a monitor using the
/// thresholds must use the same.

#include <string>
#include <vector>

#include "fdi/calibrate.h"
#include "fdi/errors.h"
#include "fdi/monitor.h"

namespace helisim::fdi {

/// A thresholds file is malformed (file, line:column and key path in the message).
struct ThresholdFileError : InputError {
  using InputError::InputError;
};

inline constexpr int kThresholdFormatVersion = 1;

/// Writes the report with the detector and structure of `config`. Throws ThresholdFileError.
void WriteThresholdFile(const std::string& path, const CalibrationReport& report, const MonitorConfig& config);
std::string ThresholdsToYaml(const CalibrationReport& report, const MonitorConfig& config);

struct ThresholdFile {
  BankStructure structure = BankStructure::kDedicated;
  DetectorParams detector;
  std::vector<ChannelThreshold> thresholds;  ///< ThresholdCalibrator::Thresholds(report)
  CalibrationReport report;
};

ThresholdFile ReadThresholdFile(const std::string& path);
/// `origin` names the text in error messages.
ThresholdFile ThresholdsFromYaml(const std::string& text, const std::string& origin);

}  // namespace helisim::fdi
