#pragma once
/// \file
/// Plots of the FDI monitor in the shape of the seed paper's Figures 5-8.

#include <string>
#include <vector>

#include "fdi/monitor.h"
#include "sim/log.h"
#include "sim/run.h"

namespace helisim::tools {

/// For every channel with an injected fault or a false alarm, fdi_<channel>.png: (a) its detector
/// statistic (the residual R for the threshold detector) against the threshold, log scale, with the
/// fault window shaded and the onset and the detection marked; (b) the alarm state below (0 none, 1
/// warning, 2 alarm) and the envelope flag. And fdi_overview.png: every residual divided by its
/// threshold. `log` holds the columns t, res_/stat_/alarm_<channel> and fdi_envelope. Returns the
/// paths written; throws plot::PlotError.
std::vector<std::string> WriteFdiPlots(const sim::MemoryLog& log, const std::vector<std::string>& channels,
                                       const std::vector<fdi::ChannelThreshold>& thresholds,
                                       const std::vector<sim::FaultOutcome>& faults,
                                       const std::vector<sim::ChannelFalseAlarms>& false_alarms, const std::string& dir,
                                       const std::string& tag);

/// Prints the outcomes to stdout: one line per fault (detected, by which channel, how fast) and the
/// false alarms per channel.
void PrintFdiReport(const std::vector<sim::FaultOutcome>& faults,
                    const std::vector<sim::ChannelFalseAlarms>& false_alarms);

}  // namespace helisim::tools
