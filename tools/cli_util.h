#pragma once
/// \file
/// Small helpers shared by the sub-commands.

#include <string>

namespace helisim::tools {

/// Creates `dir`, or accepts it if empty; a non-empty one needs `force` (then the files helisim
/// writes there are removed first: log.csv, summary.json, events.csv, the resolved scenario and the
/// PNG plots). Throws sim::UsageError (non-empty without force) or sim::OutputError.
void PrepareOutDir(const std::string& dir, bool force);

}  // namespace helisim::tools
