#pragma once
/// \file
/// Flying a campaign: worker threads (--jobs N) and, under mpirun, MPI ranks; every finished run
/// is appended to DIR/journal.csv and flushed as it ends, so that after kill -9 or Ctrl-C `resume`
/// flies exactly the runs that are missing; runs.csv is then written from the journal sorted by
/// run, byte-identical whatever the number of jobs or ranks.
///
/// Journal format: line 1 `# helisim campaign journal fingerprint=<16 hex> runs=<N>` (a resume
/// against a changed campaign or scenario is refused), line 2 the runs.csv header, then one
/// runs.csv row per finished run in the order they finished. A torn last line (a kill during the
/// write) is dropped on resume. An interrupted run is not journaled (it is flown again).
///
/// Memory: the runner keeps one bit per run and, for sorting runs.csv, one file offset per run;
/// logs go to disk or nowhere.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "campaign/campaign.h"
#include "fdi/calibrate.h"
#include "sim/run.h"

namespace helisim::campaign {

/// One row of runs.csv.
struct RunRecord {
  long run = 0;
  uint64_t seed = 0;
  std::string method;
  std::string fault_case;           ///< CampaignCell::CaseName()
  std::string fault_channel;        ///< "" fault-free
  std::string fault_type;           ///< type label ("" fault-free)
  std::string magnitude;            ///< "" when the cell has none
  std::vector<std::string> values;  ///< one per Campaign::parameters ("" where it does not apply)
  std::string status;               ///< RunStatusName, or "error" (set-up failed, exception)
  std::string status_reason;
  double duration_flown = 0.0;     ///< s
  bool detected = false;           ///< an alarm on the faulty channel while the fault was active
  double detection_time_s = -1;    ///< s from onset to that alarm (-1: none)
  std::string isolated_channel;    ///< residual channel of the first alarm during the fault ("" none)
  double peak_statistic = 0.0;     ///< max persistent statistic of the faulty channel during the fault
  long false_alarms = 0;           ///< alarms on channels without an active fault
  std::string false_alarm_detail;  ///< "channel:count:peak_statistic;..." per residual channel
};

/// The runs.csv header: run,seed,method,case,fault_channel,fault_type,magnitude,<key paths...>,
/// status,status_reason,duration_flown,detected,detection_time_s,isolated_channel,peak_statistic,
/// false_alarms,false_alarm_detail
std::string RunsCsvHeader(const Campaign& campaign);
/// One CSV line (with '\n'); strings quoted where needed (common/csv.h), a line break inside one
/// written as a space, numbers in shortest round-trip form.
std::string FormatRunRow(const RunRecord& record);
/// Inverse of FormatRunRow (for tables and resume; fields split by common::SplitCsvLine). Throws
/// InputError-like ScenarioError on a malformed line.
RunRecord ParseRunRow(const Campaign& campaign, const std::string& line);

/// The record of a run from its plan (cell, values) and result.
RunRecord RecordOf(const Campaign& campaign, const RunPlan& plan, const sim::RunResult& result);
/// The record of a run that could not be flown (status "error").
RunRecord ErrorRecord(const Campaign& campaign, const RunPlan& plan, const std::string& reason);

/// What a run function gets besides its plan.
struct RunContext {
  /// Evaluation runs with calibration: the method's calibrated thresholds (else null: the
  /// scenario's own).
  const std::vector<fdi::ChannelThreshold>* thresholds = nullptr;
  /// Calibration runs: the run function creates a calibrator for the monitor's residual channels,
  /// feeds it the run's statistics (thresholds cleared for the run) and leaves it here.
  std::unique_ptr<fdi::ThresholdCalibrator>* calibrator = nullptr;
  const std::atomic<bool>* stop = nullptr;
  /// Training export: write the run's labelled time series to this CSV path ("" none).
  std::string training_csv;
  bool residuals = false;
};

/// Flies one run; never throws for a run's own failure (returns an error record).
using RunFunction = std::function<RunRecord(const Campaign&, const RunPlan&, const RunContext&)>;

/// The run's scenario as flown: LoadRunScenario, then the calibrated thresholds (evaluation runs)
/// or none (calibration runs) in place of the scenario's.
sim::Scenario PrepareCampaignScenario(const Campaign& campaign, const RunPlan& plan, const RunContext& context);

/// The real run function: LoadRunScenario, thresholds, sim::Run, RecordOf (campaign_fly.cpp).
RunRecord FlyCampaignRun(const Campaign& campaign, const RunPlan& plan, const RunContext& context);

/// Message passing between the processes of an MPI campaign (campaign_mpi.h implements it).
/// Only the thread that created it calls it.
class CampaignComm {
 public:
  virtual ~CampaignComm() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// From rank 0 to all.
  virtual void Broadcast(std::vector<double>* data) = 0;
  virtual void Broadcast(std::vector<long>* data) = 0;
  /// Every rank's vector, at rank 0 (in rank order); empty elsewhere.
  virtual std::vector<std::vector<double>> Gather(const std::vector<double>& data) = 0;
  /// A finished row from a rank > 0 to rank 0.
  virtual void SendRow(const std::string& row) = 0;
  /// A rank > 0 has no more rows.
  virtual void SendDone() = 0;
  /// Rank 0: a row or a done message, if one is waiting. Returns false if nothing is.
  virtual bool Poll(std::string* row, bool* done) = 0;
  virtual void Barrier() = 0;
};

struct CampaignProgress {
  long done = 0;  ///< runs finished (this session and before)
  long total = 0;
  long this_session = 0;
  double elapsed_s = 0.0;
  std::string stage;  ///< "calibration <method>" or "runs"
  std::string last_status;
};

struct CampaignRunOptions {
  std::string out_dir;
  int jobs = 1;
  bool resume = false;
  std::string training_dir;  ///< "" none; else per-run CSVs in training_dir/runs/
  const std::atomic<bool>* stop = nullptr;
  RunFunction fly = FlyCampaignRun;
  CampaignComm* comm = nullptr;                           ///< null: this process alone
  std::function<void(const CampaignProgress&)> progress;  ///< called on the calling thread
  long max_runs = -1;                                     ///< stop after this many runs this session (tests; -1 none)
};

struct CampaignRunSummary {
  long total = 0;
  long done = 0;       ///< journaled runs (all when complete)
  long flown_now = 0;  ///< runs flown in this session
  long resumed = 0;    ///< runs found in the journal at the start
  bool complete = false;
  bool interrupted = false;
  double wall_s = 0.0;
  std::vector<fdi::CalibrationReport> calibration;             ///< per method (when calibrated)
  std::vector<std::vector<fdi::ChannelThreshold>> thresholds;  ///< per method
};

/// Flies the campaign into out_dir: campaign.resolved.yaml, calibration_<method>.txt (resumable),
/// journal.csv, and on completion runs.csv (rank 0 writes; the others only fly). Throws
/// UsageError for a non-empty out_dir without resume, or a resume against another campaign.
CampaignRunSummary RunCampaign(const Campaign& campaign, const CampaignRunOptions& options);

/// The session's part of a campaign's summary.json: `"session"` (runs flown now and resumed, wall
/// time, jobs, ranks), `"calibration"` (per method: hours, runs, target, margin and each channel's
/// threshold) when calibrated, and `"training"` (the HDF5 export's path) when `training_h5` is not
/// empty; JSON members without the enclosing braces, for WriteCampaignSummary's `extra_json`.
std::string SessionSummaryJson(const Campaign& campaign, const CampaignRunSummary& summary, int jobs, int ranks,
                               const std::string& training_h5);

/// Writes runs.csv from journal.csv: the header and one row per run, sorted by run. Throws
/// OutputError; ScenarioError if a run is missing.
void WriteRunsCsv(const Campaign& campaign, const std::string& out_dir);

/// The method's calibrated thresholds from out_dir/calibration_<method>.txt (for --replay), or
/// nullopt-like empty vector when the campaign is not calibrated. Throws ScenarioError if the file
/// is missing.
std::vector<fdi::ChannelThreshold> ReadCalibratedThresholds(const Campaign& campaign, long method,
                                                            const std::string& out_dir);

/// Calibrates the campaign in memory (for --replay without a campaign directory).
std::vector<std::vector<fdi::ChannelThreshold>> CalibrateInMemory(const Campaign& campaign, int jobs,
                                                                  const RunFunction& fly = FlyCampaignRun);

/// A file-name-safe form of a method name.
std::string MethodFileName(const std::string& method);

}  // namespace helisim::campaign
