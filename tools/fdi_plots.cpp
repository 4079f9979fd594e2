#include "tools/fdi_plots.h"

#include <algorithm>
#include <cmath>

#include "common/format.h"
#include "sim/log_schema.h"
#include "tools/plot.h"

namespace helisim::tools {
namespace {

// Plots draw a frozen-sensor statistic at most this many times its threshold.
constexpr double kFlatPlotCap = 1000.0;

// Clips finite values above cap to cap; true if any was clipped.
bool ClipAt(std::vector<double>* y, double cap) {
  bool any = false;
  for (double& v : *y)
    if (v > cap) {
      v = cap;
      any = true;
    }
  return any;
}

double ThresholdOf(const std::vector<fdi::ChannelThreshold>& thresholds, const std::string& ch) {
  for (const auto& t : thresholds)
    if (t.channel == ch) return t.threshold;
  return std::nan("");
}

std::string StatColumn(const sim::MemoryLog& log, const std::string& ch) {
  return log.Has(sim::logcol::Statistic(ch)) ? sim::logcol::Statistic(ch) : sim::logcol::Residual(ch);
}

}  // namespace

std::vector<std::string> WriteFdiPlots(const sim::MemoryLog& log, const std::vector<std::string>& channels,
                                       const std::vector<fdi::ChannelThreshold>& thresholds,
                                       const std::vector<sim::FaultOutcome>& faults,
                                       const std::vector<sim::ChannelFalseAlarms>& false_alarms, const std::string& dir,
                                       const std::string& tag) {
  std::vector<std::string> paths;
  if (log.rows() == 0 || channels.empty()) return paths;
  const std::vector<double>& t = log.Column(sim::logcol::kTime);
  for (const auto& ch : channels) {
    if (fdi::IsCollapseResidual(ch)) continue;  // drawn with its channel
    std::vector<const sim::FaultOutcome*> mine;
    for (const auto& f : faults)
      if (f.channel == ch) mine.push_back(&f);
    int fa = 0;
    for (const auto& f : false_alarms)
      if (f.channel == ch) fa = f.count;
    if (mine.empty() && fa == 0) continue;
    const std::string col = StatColumn(log, ch);
    const bool is_stat = col == sim::logcol::Statistic(ch);
    plot::Figure fig;
    fig.title = "FDI on " + ch + tag;
    plot::Panel a;
    a.title = "(a) " + std::string(is_stat ? "detector statistic" : "residual R = sum m (c - c^)^2") + " of " + ch;
    a.xlabel = "t (s)";
    a.ylabel = is_stat ? "statistic (-)" : "R (-)";
    a.log_y = true;
    plot::Series s;
    s.label = is_stat ? "statistic" : "residual";
    s.x = t;
    s.y = log.Column(col);
    a.series.push_back(s);
    const double h = ThresholdOf(thresholds, ch);
    if (std::isfinite(h)) a.hlines.push_back({h, "threshold", 1, true});
    plot::Panel b;
    b.title = "(b) detection flag: 0 none, 1 warning (outside the envelope), 2 alarm";
    b.xlabel = "t (s)";
    b.ylabel = "state (-)";
    plot::Series flag;
    flag.label = sim::logcol::Alarm(ch);
    flag.x = t;
    flag.y = log.Column(sim::logcol::Alarm(ch));
    flag.style = plot::Style::kStep;
    flag.color = 3;
    b.series.push_back(flag);
    if (log.Has(sim::logcol::kFdiEnvelope)) {
      plot::Series env;
      env.label = "inside envelope";
      env.x = t;
      env.y = log.Column(sim::logcol::kFdiEnvelope);
      env.style = plot::Style::kStep;
      env.color = 2;
      env.dashed = true;
      b.series.push_back(env);
    }
    for (const auto* f : mine) {
      a.shades.push_back({f->onset_s, f->end_s, a.shades.empty() ? "fault active" : ""});
      a.vlines.push_back({f->onset_s, f->type + " onset", 4});
      b.vlines.push_back({f->onset_s, "", 4});
      if (f->detected) {
        a.vlines.push_back({f->onset_s + f->detection_time_s,
                            "detected after " + common::FormatFixed(f->detection_time_s, 2, nullptr) + " s", 1});
        b.vlines.push_back({f->onset_s + f->detection_time_s, "", 1});
      }
      b.shades.push_back({f->onset_s, f->end_s, ""});
    }
    fig.panels = {a, b};
    // the channel's frozen-sensor twin, when the monitor has one
    const std::string flat = ch + fdi::kCollapseSuffix;
    if (log.Has(sim::logcol::Residual(flat))) {
      plot::Panel c;
      c.title = "(c) frozen-sensor residual " + flat + ": 1 / (energy averaged over the collapse window)";
      const double hf = ThresholdOf(thresholds, flat);
      c.xlabel = "t (s)";
      c.ylabel = "1 / mean energy (-)";
      c.log_y = true;
      plot::Series flat_stat;
      flat_stat.label = flat;
      flat_stat.x = t;
      flat_stat.y = log.Column(StatColumn(log, flat));
      // a stuck sensor's energy is exactly 0 (the statistic 1e300): drawn at the cap, so that the
      // fault-free part stays readable
      if (std::isfinite(hf) && ClipAt(&flat_stat.y, kFlatPlotCap * hf))
        c.title += " (clipped at " + std::to_string(static_cast<int>(kFlatPlotCap)) + " x threshold)";
      flat_stat.color = 5;
      c.series.push_back(flat_stat);
      if (std::isfinite(hf)) c.hlines.push_back({hf, "threshold", 1, true});
      c.shades = b.shades;
      c.vlines = b.vlines;
      fig.panels.push_back(c);
      plot::Series flat_alarm;
      flat_alarm.label = sim::logcol::Alarm(flat);
      flat_alarm.x = t;
      flat_alarm.y = log.Column(sim::logcol::Alarm(flat));
      flat_alarm.style = plot::Style::kStep;
      flat_alarm.color = 5;
      flat_alarm.dashed = true;
      fig.panels[1].series.push_back(flat_alarm);
    }
    paths.push_back(dir + "/fdi_" + ch + ".png");
    plot::SavePng(fig, paths.back());
  }
  {
    plot::Figure fig;
    fig.title = "FDI residuals over their thresholds" + tag;
    fig.panel_height = 420;
    for (int flat = 0; flat < 2; ++flat) {
      plot::Panel p;
      p.title = flat ? "frozen-sensor residuals <channel>.flat: statistic / threshold"
                     : "residuals: statistic / threshold of every channel (an alarm needs > 1 inside the envelope)";
      p.xlabel = "t (s)";
      p.ylabel = "statistic / threshold (-)";
      p.log_y = true;
      int color = 0;
      bool clipped = false;
      for (const auto& ch : channels) {
        if (fdi::IsCollapseResidual(ch) != (flat == 1)) continue;
        const double h = ThresholdOf(thresholds, ch);
        if (!std::isfinite(h) || h <= 0) continue;
        plot::Series s;
        s.label = ch;
        s.x = t;
        s.y = log.Column(StatColumn(log, ch));
        for (double& v : s.y) v /= h;
        if (flat == 1 && ClipAt(&s.y, kFlatPlotCap)) clipped = true;
        s.color = color++;
        p.series.push_back(s);
      }
      if (clipped) p.title += " (clipped at " + std::to_string(static_cast<int>(kFlatPlotCap)) + ")";
      p.hlines.push_back({1.0, "threshold", -1, true});
      for (const auto& f : faults) p.shades.push_back({f.onset_s, f.end_s, p.shades.empty() ? "fault active" : ""});
      if (!p.series.empty()) fig.panels.push_back(p);
    }
    if (!fig.panels.empty()) {
      paths.push_back(dir + "/fdi_overview.png");
      plot::SavePng(fig, paths.back());
    }
  }
  return paths;
}

void PrintFdiReport(const std::vector<sim::FaultOutcome>& faults,
                    const std::vector<sim::ChannelFalseAlarms>& false_alarms) {
  for (const auto& f : faults) {
    if (f.detected)
      std::printf("fault %s on %s at %.2f s: detected after %.2f s%s\n", f.type.c_str(), f.channel.c_str(), f.onset_s,
                  f.detection_time_s,
                  f.detected_by == f.channel ? "" : (" (first alarm on " + f.detected_by + ")").c_str());
    else
      std::printf("fault %s on %s at %.2f s: NOT detected%s\n", f.type.c_str(), f.channel.c_str(), f.onset_s,
                  f.detected_by.empty() ? "" : (" (alarm on " + f.detected_by + " instead)").c_str());
  }
  int total = 0;
  std::string list;
  for (const auto& f : false_alarms) {
    total += f.count;
    if (f.count) list += (list.empty() ? "" : ", ") + f.channel + " " + std::to_string(f.count);
  }
  std::printf("false alarms: %d%s%s%s\n", total, list.empty() ? "" : " (", list.c_str(), list.empty() ? "" : ")");
}

}  // namespace helisim::tools
