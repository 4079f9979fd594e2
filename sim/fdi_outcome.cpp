#include "sim/fdi_outcome.h"

#include <cmath>
#include <sstream>

#include "common/yaml.h"
#include "sim/summary.h"

namespace helisim::sim {

std::vector<fdi::FaultWindow> FaultWindows(const std::vector<sensors::FaultSpec>& faults) {
  std::vector<fdi::FaultWindow> windows;
  for (const auto& f : faults)
    for (sensors::Channel c : sensors::ResolveTarget(f.target))
      windows.push_back({sensors::ChannelName(c), sensors::FaultTypeName(f.type), f.start, f.start + f.duration});
  return windows;
}

namespace {
std::vector<std::string> SensorChannelNames() {
  std::vector<std::string> names;
  for (int c = 0; c < sensors::kNumChannels; ++c)
    names.push_back(sensors::ChannelName(static_cast<sensors::Channel>(c)));
  return names;
}
}  // namespace

FdiTrace::FdiTrace() : trace_(SensorChannelNames()) {}

void TakeMonitorEvents(fdi::FdiMonitor* monitor, double t, std::vector<RunEvent>* events) {
  for (std::size_t i = 0; i < monitor->event_count(); ++i) {
    const fdi::MonitorEvent& e = monitor->event(i);
    events->push_back({t, fdi::EventKindName(e.kind), fdi::EventChannel(e, *monitor), fdi::EventDetail(e, *monitor)});
  }
  monitor->ClearEvents();
}

std::string FdiOutcomeJson(const std::vector<FaultOutcome>& faults,
                           const std::vector<ChannelFalseAlarms>& false_alarms) {
  auto num = [](double v) { return std::isfinite(v) ? common::FormatDouble(v) : std::string("null"); };
  std::ostringstream o;
  o << "  \"faults\": [";
  for (size_t i = 0; i < faults.size(); ++i) {
    const auto& f = faults[i];
    o << (i ? ",\n" : "\n") << "    {\"channel\": " << common::JsonString(f.channel)
      << ", \"type\": " << common::JsonString(f.type) << ", \"onset_s\": " << num(f.onset_s)
      << ", \"end_s\": " << num(f.end_s) << ", \"detected\": " << (f.detected ? "true" : "false")
      << ", \"detected_by\": " << (f.detected_by.empty() ? std::string("null") : common::JsonString(f.detected_by))
      << ", \"detection_time_s\": " << (f.detected ? num(f.detection_time_s) : std::string("null"))
      << ", \"peak_statistic\": " << num(f.peak_statistic) << "}";
  }
  o << (faults.empty() ? "],\n" : "\n  ],\n");
  o << "  \"false_alarms\": {";
  for (size_t i = 0; i < false_alarms.size(); ++i)
    o << (i ? ", " : "") << common::JsonString(false_alarms[i].channel) << ": " << false_alarms[i].count;
  o << "}";
  return o.str();
}

}  // namespace helisim::sim
