#pragma once
/// \file
/// One closed-loop run of a scenario. A run is a pure function of its Scenario (which holds the
/// seed): no clock, no global state.
///
/// One control tick k (t_k = k / control_rate), always in this order:
///   1. sensors sample the true state x_k (noise, then faults)
///   2. the navigation filter updates (or, with navigation.source: truth, the truth passes through)
///   3. the FDI bank steps on u_{k-1} and these samples                  [issue "Detect it"]
///   4. safety limits are checked on x_k (a breach ends the run with its status)
///   5. the controller and the manoeuvres set u_k; the wind model steps to the wind over [t_k, t_k+1)
///   6. the integrator integrates from t_k to t_{k+1} with u_k and that wind held
///   7. the logger writes row k: t_k, u_{k-1} (the input in force at t_k), x_k, the wind at t_k
/// The last tick (t_N = duration) does steps 1-4 and 7 only.

#include <atomic>
#include <string>

#include "dynamics/trim.h"
#include "fdi/calibrate.h"
#include "fdi/outcome.h"
#include "sim/integrator.h"
#include "sim/log.h"
#include "sim/scenario.h"

namespace helisim::sim {

enum class RunStatus { kCompleted, kCrashed, kDiverged, kIntegratorFailure, kInterrupted };
std::string RunStatusName(RunStatus status);

/// Wall time spent in each stage of the tick (s), for the bench mode.
struct StageTimes {
  double sensors = 0.0;
  double navigation = 0.0;
  double control = 0.0;
  double wind = 0.0;
  double integrate = 0.0;
  double log = 0.0;
  double fdi = 0.0;
  double other = 0.0;
};

/// A line of events.csv: fault onsets and ends, touchdowns and lift-offs, the final status.
struct RunEvent {
  double t = 0.0;
  std::string kind;
  std::string channel;
  std::string detail;
};

/// What the FDI monitor made of one injected fault and of each channel's false alarms
/// (summary.json `faults`, `false_alarms`): fdi/outcome.h.
using FaultOutcome = fdi::FaultOutcome;
using ChannelFalseAlarms = fdi::ChannelFalseAlarms;

struct RunResult {
  RunStatus status = RunStatus::kCompleted;
  double status_time = 0.0;     ///< s, when the status was decided (end time for completed)
  std::string status_reason;    ///< human-readable why
  double duration_flown = 0.0;  ///< s of simulated flight
  double wall_s = 0.0;          ///< s of wall-clock time for the loop
  long ticks = 0;               ///< control intervals integrated
  IntegratorStats integrator;
  dynamics::TrimResult trim;  ///< the initial hover trim
  double controller_spectral_radius = 0.0;
  double controller_min_damping = 0.0;           ///< smallest closed-loop damping ratio, full linearization
  StageTimes stage;                              ///< filled when profiling was asked for
  std::vector<RunEvent> events;                  ///< in time order
  std::string nav_stats;                         ///< accepted/rejected updates per sensor of the navigation filter
  bool fdi = false;                              ///< the scenario had an fdi: section
  std::vector<FaultOutcome> faults;              ///< one per injected fault and channel (with fdi)
  std::vector<ChannelFalseAlarms> false_alarms;  ///< one per residual channel (with fdi)

  double real_time_factor() const { return wall_s > 0 ? duration_flown / wall_s : 0.0; }
};

struct RunOptions {
  LogSink* log = nullptr;                   ///< where rows go (none: nothing logged)
  const std::atomic<bool>* stop = nullptr;  ///< set asynchronously (Ctrl-C) to end the run
  bool profile = false;                     ///< measure stage times
  /// With an fdi: section: receives every sample's persistent statistic and residual (threshold
  /// calibration from fault-free runs). Must have the monitor's residual channels.
  fdi::ThresholdCalibrator* calibrator = nullptr;
};

/// The columns of this scenario's log.csv: the state columns of LogColumns(), the sensor
/// readings, the fresh flags, the navigation estimate, and fault_<channel> for every faulty channel.
std::vector<LogColumn> LogColumnsFor(const Scenario& scenario);
/// Channels (sensors::Channel) that some fault of the scenario (or of the list) targets, in channel order.
std::vector<int> FaultyChannels(const Scenario& scenario);
std::vector<int> FaultyChannels(const std::vector<sensors::FaultSpec>& faults);

/// Flies the scenario. Simulated crashes, divergence and integrator failures are outcomes in the
/// result, not exceptions. Throws SetupError if trim or controller design fail, OutputError if the
/// log cannot be written.
RunResult Run(const Scenario& scenario, const RunOptions& options);

}  // namespace helisim::sim
