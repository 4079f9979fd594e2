#pragma once
/// \file
/// The PNG plots of one run: control inputs (like the seed paper's Figure 4b), velocities (its
/// Figure 3), attitude and rates, position, with the manoeuvre windows shaded.

#include <string>
#include <vector>

#include "sim/log.h"
#include "sim/scenario.h"

namespace helisim::tools {

/// Writes inputs.png, velocities.png, attitude.png, position.png into `dir`; returns their paths.
std::vector<std::string> WriteRunPlots(const sim::Scenario& scenario, const sim::MemoryLog& log,
                                       const std::string& dir);

}  // namespace helisim::tools
