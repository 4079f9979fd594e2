#pragma once
/// \file
/// One closed-loop run of a scenario: sim/loop.h flies it (the stages of the tick and their order
/// are documented there); Run is the driver that turns the loop's record into a RunResult. A run
/// is a pure function of its Scenario (which holds the seed): no clock, no global state.

#include <atomic>
#include <string>

#include "dynamics/trim.h"
#include "fdi/calibrate.h"
#include "fdi/outcome.h"
#include "sim/integrator.h"
#include "sim/log.h"
#include "sim/loop.h"
#include "sim/outcome.h"
#include "sim/scenario.h"

namespace helisim::sim {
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

/// Channels (sensors::Channel) that some fault of the scenario (or of the list) targets, in channel order.
std::vector<int> FaultyChannels(const Scenario& scenario);
std::vector<int> FaultyChannels(const std::vector<sensors::FaultSpec>& faults);

/// Flies the scenario. Simulated crashes, divergence and integrator failures are outcomes in the
/// result, not exceptions. Throws SetupError if trim or controller design fail, OutputError if the
/// log cannot be written.
RunResult Run(const Scenario& scenario, const RunOptions& options);

}  // namespace helisim::sim
