#include "sim/run.h"

#include <chrono>

#include "sensors/faults.h"

namespace helisim::sim {

std::string RunStatusName(RunStatus status) {
  switch (status) {
    case RunStatus::kCompleted:
      return "completed";
    case RunStatus::kCrashed:
      return "crashed";
    case RunStatus::kDiverged:
      return "diverged";
    case RunStatus::kIntegratorFailure:
      return "integrator_failure";
    case RunStatus::kInterrupted:
      return "interrupted";
  }
  return "unknown";
}

std::vector<int> FaultyChannels(const Scenario& s) { return FaultyChannels(s.faults); }

std::vector<int> FaultyChannels(const std::vector<sensors::FaultSpec>& faults) {
  std::vector<bool> any(sensors::kNumChannels, false);
  for (const auto& f : faults)
    for (sensors::Channel c : sensors::ResolveTarget(f.target)) any[c] = true;
  std::vector<int> out;
  for (int i = 0; i < sensors::kNumChannels; ++i)
    if (any[i]) out.push_back(i);
  return out;
}

RunResult Run(const Scenario& s, const RunOptions& options) {
  ClosedLoop loop(s, {options.log, options.stop, options.calibrator, options.profile});
  const auto wall0 = std::chrono::steady_clock::now();
  while (loop.Tick()) {
  }
  loop.Finish();

  RunResult r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const RunRecorder& rec = loop.recorder();
  r.status = rec.status();
  r.status_time = rec.status_time();
  r.status_reason = rec.status_reason();
  r.duration_flown = loop.duration_flown();
  r.ticks = loop.ticks();
  r.integrator = loop.integrator_stats();
  r.trim = loop.trim();
  r.controller_spectral_radius = loop.controller().closed_loop_spectral_radius();
  r.controller_min_damping = loop.controller().closed_loop_min_damping();
  r.stage = loop.stage_times();
  r.events = rec.events();
  r.nav_stats = loop.navigation_stats();
  if (const FdiStage* fdi = loop.fdi()) {
    r.fdi = true;
    fdi->trace().Outcomes(s.faults, 0.0, s.dt(), r.duration_flown, &r.faults, &r.false_alarms);
  }
  return r;
}

}  // namespace helisim::sim
