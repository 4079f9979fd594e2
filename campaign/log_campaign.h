#pragma once
/// \file
/// Log campaigns: a campaign whose base is recorded logs instead of a scenario. Logs (helisim CSV,
/// ULog, folders of per-topic CSV files, imported through their maps) are grouped into
/// identification, calibration and test windows; the bank is identified on the identification
/// windows (or given); thresholds are calibrated on the calibration windows at the target rate (one
/// calibration run per window); the fault matrix is injected into the test windows by the
/// simulator's own injector (RunFdiOnLog), each fault run on test window `sample mod W` with its
/// onset drawn uniformly in [from + warmup, to - onset_margin] (or at faults.start after the window's
/// start); the fault-free runs are the test windows themselves; labelled events in the logs (an
/// `events:` window with a label column, e.g. RflyMAD's fault_motor1) are scored too. The runs are
/// ordinary RunPlans flown by the ordinary runner (journal, --jobs, MPI, --resume) and reported by
/// the ordinary report.
///
/// \code{.yaml}
/// format_version: 1
/// name: rflymad
/// seed: 7
/// logs:
///   maps: ../maps                    # optional: the import maps (default: scenarios/maps)
///   files:                           # name: {path, map (optional), rate (optional, Hz)}
///     tc1: {path: ../../tests/data/rflymad-hil/TestCase_1_cut.ulg}
///     tc2: {path: ../../tests/data/rflymad-hil/TestCase_2_cut.ulg}
///   identification: [{log: tc1, from: 10, to: 14.5}]   # s of the log's clock (t_log; t for a helisim CSV)
///   calibration: [{log: tc2, from: 10, to: 18.9}]
///   test: [{log: tc1, from: 14.5, to: 18.9}]           # or {log: tc1, airborne: true}
///   events: [{log: tc1, from: 14.5, to: 21.4, label: fault_motor1}]
///   allow_overlap: false             # identification/calibration windows overlapping a test window
///   warmup: 1.0                      # s: earliest onset after a test window's start
///   onset_margin: 1.0                # s: latest onset before a test window's end
///   event_pre: 0.2                   # s: alarms this long before a label count as its detection
/// identify: {inputs: [u_motor1, u_motor2, u_motor3, u_motor4], outputs: [gyro_x, gyro_y], markov_parameters: 20}
/// # or bank: FILE (a given bank)
/// monitor: ../banks/monitor.yaml     # the fdi: keys except bank (optional)
/// faults: {channels: [gyro_x], types: [{type: stuck}], runs_per_cell: 4}   # start: optional
/// calibration: {false_alarms_per_hour: 1, margin: 1.2}   # runs = the calibration windows
/// \endcode
///
/// runs.csv has two value columns: log_window ("tc1:14.5-18.9") and faults[0].start (the onset, s of
/// the window's clock). A labelled event's row: fault_case "event", fault_channel the label, detected
/// when any residual alarmed from event_pre before the label on, detection_time_s from the label to
/// the first such alarm (negative: before the label), isolated_channel the residual of that alarm,
/// false_alarms the alarms before, false_alarm_detail every residual that alarmed from then on
/// (channel:alarms:peak, the peak of its persistent statistic over the whole window).

#include <memory>
#include <string>
#include <vector>

#include "campaign/campaign.h"
#include "campaign/runner.h"
#include "common/yaml.h"
#include "fdi/monitor.h"
#include "logs/log_table.h"

namespace helisim::campaign {

/// Reads the keys of a log campaign (logs, identify, bank, monitor) from the campaign's top map.
/// Throws common::InputError (file:line:col, key) for a malformed entry.
LogBase ReadLogBase(common::YamlMap& top);

/// One log of the campaign as the monitor reads it.
struct LoadedLog {
  std::string name;
  logs::LogTable table;
  double clock_offset = 0.0;           ///< window clock - table t (t_log - t for imported logs)
  double t_first = 0.0, t_last = 0.0;  ///< window clock of the first and last rows
};

/// What every run of a log campaign shares: the logs, the bank and the monitor configuration.
struct LogCampaignData {
  std::vector<LoadedLog> logs;
  fdi::Bank bank;
  fdi::MonitorConfig config;  ///< without thresholds
  double dt = 0.0;
  std::string identification;  ///< how the bank was obtained (printed, summary)
  const LoadedLog& Log(const std::string& name) const;
};

/// The logs loaded and the bank identified (or read) once per process and campaign fingerprint;
/// pure function of the campaign. Throws ScenarioError / InputError naming the file, line and key.
std::shared_ptr<const LogCampaignData> LogData(const Campaign& campaign);

/// Checks a log campaign's windows against its logs: inside the log, the bank's channels present,
/// no identification or calibration window overlapping a test window of the same log (unless
/// allow_overlap), room for an onset in every test window. Throws ScenarioError "file:line:col: key:
/// ...".
void ValidateLogCampaign(const Campaign& campaign);

/// The run function of a log campaign (FlyCampaignRun hands log campaigns to it).
RunRecord RunLogCampaignRun(const Campaign& campaign, const RunPlan& plan, const RunContext& context);

/// Fills a log campaign's plan: its window and onset (values), pure function of (campaign, sample).
void PlanLogRun(const Campaign& campaign, RunPlan* plan);

}  // namespace helisim::campaign
