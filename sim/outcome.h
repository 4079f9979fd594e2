#pragma once
/// \file
/// What a run records besides its log: the events (events.csv) and how it stopped. A stop is
/// recorded in one place, RunRecorder::Stop, by whichever stage finds it (safety limits, a hard
/// touchdown, an integrator failure, an interrupt); the first stop of a run is the one that counts.

#include <string>
#include <vector>

namespace helisim::sim {

enum class RunStatus { kCompleted, kCrashed, kDiverged, kIntegratorFailure, kInterrupted };
std::string RunStatusName(RunStatus status);

/// A line of events.csv: fault onsets and ends, touchdowns and lift-offs, FDI warnings and alarms,
/// reconfigurations, the final status.
struct RunEvent {
  double t = 0.0;  ///< s
  std::string kind;
  std::string channel;
  std::string detail;
};

class RunRecorder {
 public:
  void Event(double t, std::string kind, std::string channel, std::string detail) {
    events_.push_back({t, std::move(kind), std::move(channel), std::move(detail)});
  }
  /// Records the stop: status, when (s) and why. Later calls are ignored (the first stop counts).
  void Stop(RunStatus status, double t, std::string reason) {
    if (stopped_) return;
    stopped_ = true;
    status_ = status;
    status_time_ = t;
    status_reason_ = std::move(reason);
  }
  /// At the end of a run that did not stop: completed at t (s).
  void Complete(double t) {
    if (stopped_) return;
    status_time_ = t;
    status_reason_ = "flew the whole scenario";
  }
  bool stopped() const { return stopped_; }
  RunStatus status() const { return status_; }
  double status_time() const { return status_time_; }
  const std::string& status_reason() const { return status_reason_; }
  std::vector<RunEvent>& events() { return events_; }
  const std::vector<RunEvent>& events() const { return events_; }

 private:
  bool stopped_ = false;
  RunStatus status_ = RunStatus::kCompleted;
  double status_time_ = 0.0;
  std::string status_reason_;
  std::vector<RunEvent> events_;
};

}  // namespace helisim::sim
