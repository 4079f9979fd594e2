#include "sim/fdi_outcome.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/yaml.h"
#include "sim/summary.h"

namespace helisim::sim {

int FdiTrace::NameIndex(const std::string& name) {
  for (size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return static_cast<int>(i);
  names_.push_back(name);
  return static_cast<int>(names_.size()) - 1;
}

void FdiTrace::Record(const fdi::FdiMonitor& monitor, const std::array<uint8_t, sensors::kNumChannels>& labels) {
  if (residuals_.empty()) {
    // the names a residual can isolate, looked up once: per sample only indices are stored
    residuals_ = monitor.residual_channels();
    alarm_.resize(residuals_.size());
    stat_.resize(residuals_.size());
    iso_.resize(residuals_.size());
    label_.resize(sensors::kNumChannels);
    for (const auto& name : monitor.output_names()) output_name_.push_back(static_cast<int16_t>(NameIndex(name)));
    for (const auto& name : residuals_) residual_name_.push_back(static_cast<int16_t>(NameIndex(name)));
    used_.assign(names_.size(), 0);
  }
  for (size_t r = 0; r < residuals_.size(); ++r) {
    alarm_[r].push_back(static_cast<uint8_t>(monitor.alarm()[r]));
    stat_[r].push_back(static_cast<float>(monitor.persistent_statistic()[static_cast<Eigen::Index>(r)]));
    const int o = monitor.isolated_output()[r];
    const int16_t idx = o >= 0 ? output_name_[static_cast<size_t>(o)] : residual_name_[r];
    iso_[r].push_back(idx);
    if (!used_[static_cast<size_t>(idx)]) {
      used_[static_cast<size_t>(idx)] = 1;
      use_order_.push_back(idx);
    }
  }
  for (int c = 0; c < sensors::kNumChannels; ++c) label_[c].push_back(labels[c]);
  ++samples_;
}

void FdiTrace::Outcomes(const std::vector<sensors::FaultSpec>& faults, double t0, double dt, double flown,
                        std::vector<FaultOutcome>* outcomes, std::vector<ChannelFalseAlarms>* false_alarms) const {
  constexpr auto kAlarm = static_cast<uint8_t>(fdi::AlarmLevel::kAlarm);
  const long n = samples_;
  const size_t nr = residuals_.size();
  auto name_index = [&](const std::string& ch) {  // -1: no residual names this channel
    for (size_t i = 0; i < names_.size(); ++i)
      if (names_[i] == ch) return static_cast<int>(i);
    return -1;
  };
  outcomes->clear();
  for (const auto& f : faults) {
    for (sensors::Channel c : sensors::ResolveTarget(f.target)) {
      FaultOutcome o;
      o.channel = sensors::ChannelName(c);
      o.type = sensors::FaultTypeName(f.type);
      o.onset_s = f.start;
      o.end_s = std::min(f.start + f.duration, flown);
      const int own = name_index(o.channel);
      const long k0 = std::max(0L, std::lround(std::ceil((f.start - t0) / dt - 1e-9)));
      for (long k = k0; k < n && t0 + static_cast<double>(k) * dt < f.start + f.duration - 1e-9; ++k) {
        for (size_t r = 0; r < nr; ++r) {
          const bool mine = own >= 0 && iso_[r][k] == own;
          if (mine && std::isfinite(stat_[r][k]) && residual_name_[r] == own)
            o.peak_statistic = std::max(o.peak_statistic, static_cast<double>(stat_[r][k]));
          // only alarms raised in the fault's window count: one still standing from before the
          // onset was raised for something else
          if (alarm_[r][k] != kAlarm || (k > 0 && alarm_[r][k - 1] == kAlarm)) continue;
          if (o.detected_by.empty()) o.detected_by = names_[static_cast<size_t>(iso_[r][k])];
          if (mine && !o.detected) {
            o.detected = true;
            // the first tick at or after the onset: never negative (rounding of k dt against start)
            o.detection_time_s = std::max(0.0, t0 + static_cast<double>(k) * dt - f.start);
          }
        }
      }
      outcomes->push_back(o);
    }
  }
  // the samples where a channel's alarm is not false: its faults plus the grace after each ends
  const long grace = std::lround(kFaultEndGrace / dt);
  std::vector<std::vector<uint8_t>> excused(sensors::kNumChannels);
  for (int c = 0; c < sensors::kNumChannels; ++c) {
    excused[c] = label_.empty() ? std::vector<uint8_t>() : label_[c];
    long since_end = -1;
    for (long k = 0; k < n; ++k) {
      if (label_[c][k]) {
        since_end = 0;
      } else if (since_end >= 0 && since_end < grace) {
        ++since_end;
        excused[c][k] = 1;
      }
    }
  }
  // one entry per channel some residual isolated, in the order they were first isolated
  false_alarms->clear();
  std::vector<int> slot(names_.size(), -1);
  for (int16_t idx : use_order_) {
    slot[static_cast<size_t>(idx)] = static_cast<int>(false_alarms->size());
    false_alarms->push_back({names_[static_cast<size_t>(idx)], 0, 0.0});
  }
  std::vector<int> channel_of(names_.size(), -1);  // sensors::Channel of each name, -1 if none
  for (size_t i = 0; i < names_.size(); ++i)
    if (const auto c = sensors::ParseChannel(names_[i])) channel_of[i] = *c;
  for (size_t r = 0; r < nr; ++r) {
    uint8_t prev = 0;
    for (long k = 0; k < n; ++k) {
      const int idx = iso_[r][k];
      const int c = channel_of[static_cast<size_t>(idx)];
      const uint8_t a = alarm_[r][k];
      if (!(c >= 0 && excused[c][k] != 0)) {
        ChannelFalseAlarms& fa = (*false_alarms)[static_cast<size_t>(slot[static_cast<size_t>(idx)])];
        if (a == kAlarm && prev != kAlarm) ++fa.count;
        if (std::isfinite(stat_[r][k]) && residual_name_[r] == idx)
          fa.peak_statistic = std::max(fa.peak_statistic, static_cast<double>(stat_[r][k]));
      }
      prev = a;
    }
  }
}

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
