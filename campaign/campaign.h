#pragma once
/// \file
/// Monte Carlo campaigns: a base scenario, distributions over any of its values by key path, a
/// fault matrix, a threshold-calibration stage and the methods to compare. The run plan is a pure
/// function of (campaign file, run index): `--jobs 1`, `--jobs N` and `mpirun -np N` fly the same
/// runs with the same seeds.
///
/// \code{.yaml}
/// format_version: 1
/// name: gyro_faults
/// scenario: ../default.yaml        # the base scenario (relative to this file); it has an fdi: section
/// seed: 42                         # campaign seed: every run's seed and samples derive from it
/// duration: 30                     # optional: s of flight of every run (overrides the scenario's)
/// parameters:                      # by key path into the scenario, its vehicle and sensor files
///   vehicle.mass: {dist: normal, mean: 8.2, stddev: 0.2, min: 7.5, max: 9.0}   # min/max: truncation
///   sensors.gyro.noise_density: {dist: log_uniform, min: 1.0e-4, max: 1.0e-3}
///   wind.turbulence.w20: {dist: uniform, min: 0, max: 4}
///   faults[0].start: {dist: uniform, min: 10, max: 15}          # the matrix's fault (fault runs only)
///   fdi.detector.type: {dist: choice, values: [threshold, cusum], weights: [3, 1]}
///   initial.heading_deg: {dist: list, values: [0, 90, 180, 270]} # run s takes values[s mod 4]
///   environment.air_density: 1.2                                 # a fixed value
/// faults:                          # the fault matrix: channels x types x magnitudes x runs_per_cell
///   channels: [gyro_x, gyro_y, gyro_z]
///   start: 12                      # s (every cell; a faults[0].* parameter varies it)
///   duration: 10                   # optional, s (default: to the end of the run)
///   types:
///     - {type: stuck}                                   # holds the last value
///     - {type: stuck, value: 0, label: stuck_zero}      # fixed keys of the fault entry
///     - {type: drift, fraction: true, reference_from: ../banks/okid.yaml, magnitudes: [0.5, 0.25]}
///     - {type: multiplicative, magnitudes: [0.5, 0.1]}  # the magnitude key of each type: stuck
///                                                       # value, drift offset, multiplicative factor,
///                                                       # noise sigma, spikes size, delay delay
///   runs_per_cell: 10
/// fault_free_runs: 20              # evaluation runs without a fault (false-alarm rate)
/// calibration:                     # thresholds from fault-free runs with seeds of their own
///   runs: 20
///   false_alarms_per_hour: 1.0
///   margin: 1.2
///   min_tail_events: 5
/// methods:                         # optional: the Table 5 comparison; each method gets its own
///   - {name: OKID, bank: ../banks/okid.yaml}          #   calibration and every run of the matrix,
///   - {name: ARX, bank: ../banks/arx.yaml}            #   with the same seeds (paired)
///   - {name: Kalman-20%, bank: ../banks/kalman_error20.yaml, set: {fdi.structure: dedicated}}
/// outputs:
///   plots: true                    # PNG of the threshold validation
///   table5: true                   # the method comparison table (default: true with 2+ methods)
///   residuals: false               # --export-training: add res_<channel> columns
///   histogram_bins: 20
/// \endcode
///
/// Run numbering: for each method m (in file order), the fault-free runs, then the cells in the
/// order channels (outer) x types x magnitudes (inner), runs_per_cell each. The sample index s
/// (position within the method) sets the seed DeriveSeed(seed, "run.<s>") >> 1 and the parameter
/// draws, so every method flies the same conditions. Calibration run i of every method has the
/// seed DeriveSeed(seed, "calibration.<i>") >> 1 (disjoint streams from the evaluation runs; LoadCampaign
/// checks that no seed repeats). faults[*] parameters apply to fault runs only.

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sim/scenario.h"

namespace helisim::campaign {

constexpr int kCampaignFormatVersion = 1;

enum class DistributionKind { kFixed, kUniform, kNormal, kLogUniform, kChoice, kList };
/// "fixed", "uniform", "normal", "log_uniform", "choice", "list".
std::string DistributionKindName(DistributionKind kind);

/// A distribution over one value of the scenario, by key path.
struct ParameterDistribution {
  std::string key_path;  ///< e.g. "vehicle.mass", "faults[0].start"
  DistributionKind kind = DistributionKind::kFixed;
  double a = 0.0;  ///< uniform, log_uniform: lower bound; normal: mean
  double b = 0.0;  ///< uniform, log_uniform: upper bound; normal: standard deviation
  double lo = -std::numeric_limits<double>::infinity();  ///< normal: truncation (resampled outside)
  double hi = std::numeric_limits<double>::infinity();
  std::vector<std::string> values;  ///< fixed (one), choice, list: YAML text of each value
  std::vector<double> weights;      ///< choice: relative weights (empty: equal)
  std::string where;                ///< file:line:col of its entry in the campaign file
  bool fault_only() const { return key_path.rfind("faults", 0) == 0; }
};

/// One fault type of the matrix, with its magnitudes.
struct FaultTypeSpec {
  std::string label;               ///< column and table name ("stuck", "stuck_zero", "drift")
  std::string type;                ///< the scenario's fault type
  std::string magnitude_key;       ///< value / offset / factor / sigma / size / delay ("" if none)
  std::vector<double> magnitudes;  ///< empty: one cell without a magnitude
  std::vector<std::pair<std::string, std::string>> fixed;  ///< other keys of the entry (YAML text)
  std::string where;
};

/// One cell of the matrix (or the fault-free cell).
struct CampaignCell {
  std::string channel;     ///< "" for the fault-free cell
  std::string type_label;  ///< "" for the fault-free cell
  std::optional<double> magnitude;
  long runs = 0;
  std::string faults_yaml;  ///< the override of the scenario's `faults` ("[]" fault-free)
  std::string where;
  bool fault_free() const { return channel.empty(); }
  /// "fault_free", or "<type_label>" / "<type_label>=<magnitude>": the fault case (a table).
  std::string CaseName() const;
};

struct CampaignMethod {
  std::string name;                                            ///< "default" when the campaign names no methods
  std::vector<std::pair<std::string, std::string>> overrides;  ///< fdi.bank and `set:` (YAML text)
  std::string where;
};

struct CalibrationStage {
  bool enabled = false;
  long runs = 0;
  double false_alarms_per_hour = 1.0;
  double margin = 1.2;
  double min_tail_events = 5.0;
};

struct CampaignOutputs {
  bool plots = true;
  bool table5 = false;
  bool residuals = false;
  int histogram_bins = 20;
};

/// A log campaign's log (log_campaign.h): a helisim CSV, a ULog or a folder of per-topic CSV files.
struct LogFileSpec {
  std::string name;    ///< the key under logs.files
  std::string path;    ///< resolved relative to the working directory
  std::string map;     ///< map file ("" : chosen from logs.maps like `helisim import`)
  double rate_hz = 0;  ///< import grid rate (0: the map's default)
  std::string where;   ///< file:line:col of its entry
};

/// A time window of one log: [from_s, to_s] in s of the log's clock (t_log for imported logs, t for
/// a helisim CSV), or the first airborne segment clipped to from/to.
struct LogWindowSpec {
  std::string log;  ///< a LogFileSpec name
  double from_s = 0, to_s = 0;
  bool airborne = false;     ///< the window is the log's first airborne segment (within from/to if given)
  std::string label;         ///< events: the label column whose 0 -> 1 is the event
  std::string key;           ///< e.g. "logs.test[1]"
  std::string where;         ///< file:line:col of the entry
  std::string Name() const;  ///< "<log>:<from>-<to>" (runs.csv's log_window)
};

/// The base of a log campaign: recorded logs instead of a scenario.
struct LogBase {
  std::string maps_dir;  ///< log maps (default: scenarios/maps of the source tree, as `helisim import`)
  std::vector<LogFileSpec> files;
  std::vector<LogWindowSpec> identification, calibration, test, events;
  std::string bank_file;                     ///< given bank ("" : identified on the identification windows)
  std::vector<std::string> inputs, outputs;  ///< identification: channels (per-output bank)
  int markov_parameters = 20;
  std::string monitor_file;  ///< the fdi: keys except bank ("" : defaults)
  bool allow_overlap = false;
  double warmup_s = 1.0;          ///< earliest onset after a test window's start, s
  double onset_margin_s = 1.0;    ///< latest onset before a test window's end, s
  std::optional<double> onset_s;  ///< faults.start given: onset this long after each window's start
  std::string onset_where;        ///< file:line:col of faults.start
  double event_pre_s = 0.2;       ///< events: alarms from this long before the label count as detections
  std::string where;
};

struct Campaign {
  std::string file;  ///< the campaign file
  std::string name;
  std::string scenario_file;        ///< resolved relative to the working directory ("" for a log campaign)
  std::optional<LogBase> log_base;  ///< a log campaign (`logs:` instead of `scenario:`)
  uint64_t seed = 1;
  std::optional<double> duration;
  std::vector<ParameterDistribution> parameters;  ///< file order
  std::vector<std::string> channels;              ///< the matrix's channels (file order)
  std::vector<FaultTypeSpec> types;
  std::vector<CampaignCell> cells;      ///< [0] fault-free (possibly 0 runs), then the matrix
  std::vector<CampaignMethod> methods;  ///< at least one
  CalibrationStage calibration;
  CampaignOutputs outputs;
  std::string resolved_yaml;  ///< the campaign with every default filled in
  uint64_t fingerprint = 0;   ///< FNV-1a of resolved_yaml and the base scenario's resolved text

  long runs_per_method() const;
  long total_runs() const { return runs_per_method() * static_cast<long>(methods.size()); }
};

/// One run of the campaign: everything its scenario is a pure function of.
struct RunPlan {
  long index = 0;  ///< run number (evaluation) or calibration run number
  bool calibration = false;
  long method = 0;
  long cell = 0;       ///< index into Campaign::cells (0 for calibration runs)
  long replicate = 0;  ///< within the cell
  long sample = 0;     ///< position within the method: seed and draws
  uint64_t seed = 0;
  std::vector<std::pair<std::string, std::string>> values;  ///< sampled key path -> YAML text
  sim::ScenarioOverrides overrides;                         ///< everything LoadScenario gets
};

/// Loads and checks a campaign file with the scenario loader's strictness (file:line:col, key
/// path, value, constraint), then validates the scenario under every cell, method and the extreme
/// values of every distribution, so that a bad file fails before any run starts. Throws
/// ScenarioError.
Campaign LoadCampaign(const std::string& path);

/// Evaluation run `index` (0 <= index < total_runs()). Throws UsageError outside.
RunPlan PlanRun(const Campaign& campaign, long index);
/// Calibration run `index` (0 <= index < calibration.runs) of `method`.
RunPlan PlanCalibrationRun(const Campaign& campaign, long method, long index);

/// The value of a distribution for sample `sample` of stream `stream` ("run" or "calibration"),
/// as YAML text (numbers in shortest round-trip form). Pure function of its arguments.
std::string SampleParameter(const ParameterDistribution& p, uint64_t campaign_seed, const std::string& stream,
                            long sample);

/// LoadScenario(campaign.scenario_file, plan.overrides).
sim::Scenario LoadRunScenario(const Campaign& campaign, const RunPlan& plan);

/// Splits a campaign run index range among `size` workers: the indices i of `pending` at
/// positions k with k % size == rank.
std::vector<long> ShareOf(const std::vector<long>& pending, int rank, int size);

}  // namespace helisim::campaign
