#pragma once
/// \file
/// summary.json of a run: status, timing and integrator statistics (format_version 1).

#include <string>

#include "sim/run.h"
#include "sim/scenario.h"

namespace helisim::sim {

constexpr int kSummaryFormatVersion = 1;

/// JSON text of the run summary.
std::string SummaryJson(const Scenario& scenario, const RunResult& result, const std::string& helisim_version);

/// events.csv: a header `t,kind,channel,detail`, then one line per event in time order.
std::string EventsCsv(const RunResult& result);

}  // namespace helisim::sim
