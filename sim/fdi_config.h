#pragma once
/// \file
/// Reading the fdi: section of a scenario (documented at FdiSection in sim/scenario.h), or the same
/// mapping as a stand-alone file (`helisim fdi --config`). Errors are ScenarioErrors naming the file,
/// line, key path and constraint.

#include <optional>
#include <string>

#include "common/yaml.h"
#include "sim/scenario.h"

namespace helisim::sim {

/// fdi::ReadModelOrBankFile, remembered: a file read once is not parsed again while its size and
/// modification time stay the same (a campaign loads its scenario, and so its bank, for every run).
/// Thread-safe. Throws what ReadModelOrBankFile throws; failed reads are not remembered.
fdi::Bank CachedModelOrBankFile(const std::string& path);

/// Reads the section into `out` (enabled = true). `sample_dt` (s) is the rate the monitor runs at
/// (the control tick); the monitor is built once to check the configuration against the bank.
/// `require_bank`: false for a stand-alone config file whose bank comes from the command line.
void ReadFdiSection(common::YamlMap m, double sample_dt, FdiSection* out, const fdi::Bank* bank_override = nullptr);

/// The section from a stand-alone YAML file (keys as in a scenario's fdi: except `bank`). With
/// `explicit_detector`, tells whether the file set fdi.detector (a thresholds file applied later
/// must then agree with it, see ApplyThresholdFile).
FdiSection LoadFdiConfigFile(const std::string& path, const fdi::Bank& bank, double sample_dt,
                             bool* explicit_detector = nullptr);

/// Applies a thresholds file (helisim calibrate) to a monitor configuration: its thresholds, and its
/// detector and structure, which must agree with a detector/structure the configuration set
/// explicitly (`explicit_detector`). Throws ScenarioError naming the file on a mismatch.
void ApplyThresholdFile(const std::string& path, bool explicit_detector, fdi::MonitorConfig* config);

}  // namespace helisim::sim
