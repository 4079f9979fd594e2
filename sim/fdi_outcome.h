#pragma once
/// \file
/// The FDI's outcome in the simulator's terms: the scoring itself is fdi::DetectionTrace
/// (fdi/outcome.h); here the loop's and `helisim fdi`'s faults (sensors::FaultSpec) become its
/// windows and their labels per sensor channel its labels. Also the summary.json members of the
/// outcome (the FDI log columns are declared in sim/log_schema.h).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fdi/monitor.h"
#include "fdi/outcome.h"
#include "sensors/faults.h"
#include "sensors/measurement.h"
#include "sim/log.h"
#include "sim/outcome.h"

namespace helisim::sim {

/// What the FDI monitor made of one injected fault and of each channel's false alarms
/// (summary.json `faults`, `false_alarms`): fdi/outcome.h.
using FaultOutcome = fdi::FaultOutcome;
using ChannelFalseAlarms = fdi::ChannelFalseAlarms;

/// One window per fault and channel it targets (ResolveTarget order): {channel, FaultTypeName,
/// start, start + duration}.
std::vector<fdi::FaultWindow> FaultWindows(const std::vector<sensors::FaultSpec>& faults);

/// fdi::DetectionTrace with labels per sensor channel (every channel, sensors::Channel order).
class FdiTrace {
 public:
  FdiTrace();
  /// One sample, after an accepted monitor.Step(); labels[c] = 1 where a fault is active on channel c.
  void Record(const fdi::FdiMonitor& monitor, const std::array<uint8_t, sensors::kNumChannels>& labels) {
    trace_.Record(monitor, labels.data());
  }
  /// The outcomes of `faults` (sample k at t0 + k dt, s; `flown`: the time of the end of the data,
  /// the end of a lasting fault).
  void Outcomes(const std::vector<sensors::FaultSpec>& faults, double t0, double dt, double flown,
                std::vector<FaultOutcome>* outcomes, std::vector<ChannelFalseAlarms>* false_alarms) const {
    trace_.Outcomes(FaultWindows(faults), t0, dt, flown, outcomes, false_alarms);
  }
  long samples() const { return trace_.samples(); }

 private:
  fdi::DetectionTrace trace_;
};

/// The monitor's events since the last call, as lines of events.csv at time t (s): the text is made
/// here (fdi::EventKindName, EventChannel, EventDetail), not in the monitor's Step.
void TakeMonitorEvents(fdi::FdiMonitor* monitor, double t, std::vector<RunEvent>* events);

/// The "faults" and "false_alarms" members of summary.json (two JSON members, no braces, indented
/// by two spaces, no trailing comma).
std::string FdiOutcomeJson(const std::vector<FaultOutcome>& faults,
                           const std::vector<ChannelFalseAlarms>& false_alarms);

}  // namespace helisim::sim
