// Stage 8 of the tick: the log row.
#include "sim/stages.h"

namespace helisim::sim {

LogStage::LogStage(const Scenario& scenario, LogSink* sink)
    : schema_(scenario), sink_(sink), row_(schema_.columns().size()) {}

}  // namespace helisim::sim
