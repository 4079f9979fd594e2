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

void AppendFdiLogColumns(const std::vector<std::string>& residual_channels, bool with_statistic,
                         std::vector<LogColumn>* columns) {
  for (const auto& ch : residual_channels) {
    columns->push_back({"res_" + ch, "-", "FDI residual R_k (seed paper eq. 4.1) of the channel at t"});
    if (with_statistic)
      columns->push_back(
          {"stat_" + ch, "-", "FDI detector statistic of the channel at t (compared with its threshold)"});
    columns->push_back(
        {"alarm_" + ch, "0/1/2", "FDI state of the channel at t: 0 none, 1 warning (outside the envelope), 2 alarm"});
  }
  columns->push_back({"fdi_envelope", "0/1", "1 while the vehicle is inside the identification envelope"});
}

void WriteFdiLogValues(const fdi::FdiMonitor& monitor, bool with_statistic, std::vector<double>* row, size_t* i) {
  const bool have = monitor.samples() > 0;
  for (size_t r = 0; r < monitor.residual_channels().size(); ++r) {
    const auto e = static_cast<Eigen::Index>(r);
    (*row)[(*i)++] = have ? monitor.residual()[e] : std::nan("");
    if (with_statistic) (*row)[(*i)++] = have ? monitor.statistic()[e] : std::nan("");
    (*row)[(*i)++] = have ? static_cast<double>(monitor.alarm()[r]) : 0.0;
  }
  (*row)[(*i)++] = monitor.inside_envelope() ? 1.0 : 0.0;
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
