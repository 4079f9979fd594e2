#include "fdi/outcome.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace helisim::fdi {

DetectionTrace::DetectionTrace(std::vector<std::string> label_channels)
    : label_channels_(std::move(label_channels)), label_(label_channels_.size()) {}

int DetectionTrace::NameIndex(const std::string& name) {
  for (size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return static_cast<int>(i);
  names_.push_back(name);
  return static_cast<int>(names_.size()) - 1;
}

void DetectionTrace::Record(const FdiMonitor& monitor, const uint8_t* active) {
  if (residuals_.empty()) {
    // the names a residual can isolate, looked up once: per sample only indices are stored
    residuals_ = monitor.residual_channels();
    alarm_.resize(residuals_.size());
    stat_.resize(residuals_.size());
    iso_.resize(residuals_.size());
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
  for (size_t c = 0; c < label_.size(); ++c) label_[c].push_back(active[c]);
  ++samples_;
}

void DetectionTrace::Outcomes(const std::vector<FaultWindow>& faults, double t0, double dt, double flown,
                              std::vector<FaultOutcome>* outcomes,
                              std::vector<ChannelFalseAlarms>* false_alarms) const {
  constexpr auto kAlarm = static_cast<uint8_t>(AlarmLevel::kAlarm);
  const long n = samples_;
  const size_t nr = residuals_.size();
  auto name_index = [&](const std::string& ch) {  // -1: no residual names this channel
    for (size_t i = 0; i < names_.size(); ++i)
      if (names_[i] == ch) return static_cast<int>(i);
    return -1;
  };
  outcomes->clear();
  for (const auto& f : faults) {
    FaultOutcome o;
    o.channel = f.channel;
    o.type = f.type;
    o.onset_s = f.onset_s;
    o.end_s = std::min(f.end_s, flown);
    const int own = name_index(o.channel);
    const long k0 = std::max(0L, std::lround(std::ceil((f.onset_s - t0) / dt - 1e-9)));
    for (long k = k0; k < n && t0 + static_cast<double>(k) * dt < f.end_s - 1e-9; ++k) {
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
          // the first sample at or after the onset: never negative (rounding of k dt against onset)
          o.detection_time_s = std::max(0.0, t0 + static_cast<double>(k) * dt - f.onset_s);
        }
      }
    }
    outcomes->push_back(o);
  }
  // the samples where a channel's alarm is not false: its faults plus the grace after each ends
  const long grace = std::lround(kFaultEndGrace / dt);
  std::vector<std::vector<uint8_t>> excused(label_.size());
  for (size_t c = 0; c < label_.size(); ++c) {
    excused[c] = label_[c];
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
  std::vector<int> label_of(names_.size(), -1);  // index into label_channels_ of each name, -1 if none
  for (size_t i = 0; i < names_.size(); ++i)
    for (size_t c = 0; c < label_channels_.size(); ++c)
      if (label_channels_[c] == names_[i]) {
        label_of[i] = static_cast<int>(c);
        break;
      }
  for (size_t r = 0; r < nr; ++r) {
    uint8_t prev = 0;
    for (long k = 0; k < n; ++k) {
      const int idx = iso_[r][k];
      const int c = label_of[static_cast<size_t>(idx)];
      const uint8_t a = alarm_[r][k];
      if (!(c >= 0 && excused[static_cast<size_t>(c)][k] != 0)) {
        ChannelFalseAlarms& fa = (*false_alarms)[static_cast<size_t>(slot[static_cast<size_t>(idx)])];
        if (a == kAlarm && prev != kAlarm) ++fa.count;
        if (std::isfinite(stat_[r][k]) && residual_name_[r] == idx)
          fa.peak_statistic = std::max(fa.peak_statistic, static_cast<double>(stat_[r][k]));
      }
      prev = a;
    }
  }
}

}  // namespace helisim::fdi
