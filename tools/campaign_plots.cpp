#include "tools/campaign_plots.h"

#include <algorithm>
#include <cmath>

#include "campaign/runner.h"
#include "tools/plot.h"

namespace helisim::tools {

std::vector<std::string> WriteCampaignPlots(const campaign::Campaign& c, const campaign::CampaignReport& rep,
                                            const std::string& dir) {
  std::vector<std::string> out;
  std::vector<std::string> cases;
  for (size_t k = 1; k < c.cells.size(); ++k)
    if (std::find(cases.begin(), cases.end(), c.cells[k].CaseName()) == cases.end())
      cases.push_back(c.cells[k].CaseName());
  double tmax = 0;
  for (const auto& a : rep.cells)
    for (double t : a.times) tmax = std::max(tmax, t);
  if (!(tmax > 0)) tmax = 1.0;
  const int bins = c.outputs.histogram_bins;

  for (const auto& m : c.methods) {
    const std::string tag = campaign::MethodFileName(m.name);
    // detection probability against magnitude, a panel per fault type with magnitudes
    {
      plot::Figure fig;
      fig.title = "Detection probability against fault magnitude (" + m.name + ", calibrated thresholds)";
      for (const auto& t : c.types) {
        if (t.magnitudes.size() < 1) continue;
        plot::Panel p;
        p.title = t.label;
        p.xlabel = t.magnitude_key + " (fault magnitude)";
        p.ylabel = "P(detected)";
        for (const auto& ch : c.channels) {
          plot::Series s;
          s.label = ch;
          s.style = plot::Style::kLine;
          std::vector<std::pair<double, double>> pts;
          for (const auto& a : rep.cells) {
            if (a.method != m.name || a.type != t.label || a.channel != ch) continue;
            const long n = a.runs - a.failed;
            if (n > 0)
              pts.emplace_back(std::stod(a.magnitude), static_cast<double>(a.detected) / static_cast<double>(n));
          }
          std::sort(pts.begin(), pts.end());
          for (const auto& [x, y] : pts) {
            s.x.push_back(x);
            s.y.push_back(y);
          }
          if (!s.x.empty()) p.series.push_back(s);
        }
        p.hlines.push_back({0.9, "0.9", -1, true});
        if (!p.series.empty()) fig.panels.push_back(p);
      }
      if (!fig.panels.empty()) {
        out.push_back(dir + "/detection_probability_" + tag + ".png");
        plot::SavePng(fig, out.back());
      }
    }
    // ROC and detection-time histograms, a panel per fault case
    plot::Figure roc, hist;
    roc.title = "ROC from the peak statistic (" + m.name + "): faulty channel in fault runs vs fault-free runs";
    hist.title = "Detection times (" + m.name + ")";
    for (const auto& cs : cases) {
      plot::Panel pr, ph;
      pr.title = cs;
      pr.xlabel = "false-positive rate (fault-free runs)";
      pr.ylabel = "true-positive rate";
      ph.title = cs;
      ph.xlabel = "detection time (s from onset)";
      ph.ylabel = "runs";
      for (const auto& a : rep.cells) {
        if (a.method != m.name || a.fault_case != cs) continue;
        std::vector<double> neg;
        for (const auto& f : rep.false_alarms)
          if (f.method == a.method && f.channel == a.channel) neg = f.peaks;
        plot::Series s;
        s.label = a.channel;
        for (const auto& pt : campaign::RocCurve(a.peaks, neg)) {
          s.x.push_back(pt.fpr);
          s.y.push_back(pt.tpr);
        }
        if (!s.x.empty()) pr.series.push_back(s);
        if (!a.times.empty()) {
          plot::Series h;
          h.label = a.channel;
          h.style = plot::Style::kStep;
          const auto counts = campaign::Histogram(a.times, tmax, bins);
          for (int b = 0; b < bins; ++b) {
            h.x.push_back(tmax * b / bins);
            h.y.push_back(static_cast<double>(counts[static_cast<size_t>(b)]));
          }
          h.x.push_back(tmax);
          h.y.push_back(h.y.back());
          ph.series.push_back(h);
        }
      }
      if (!pr.series.empty()) roc.panels.push_back(pr);
      if (!ph.series.empty()) hist.panels.push_back(ph);
    }
    if (!roc.panels.empty()) {
      out.push_back(dir + "/roc_" + tag + ".png");
      plot::SavePng(roc, out.back());
    }
    if (!hist.panels.empty()) {
      out.push_back(dir + "/detection_times_" + tag + ".png");
      plot::SavePng(hist, out.back());
    }
    // false-alarm rate per channel with its interval
    {
      plot::Figure fig;
      fig.title = "False-alarm rate on fault-free runs with 95 % interval (" + m.name + "); channel index on x";
      plot::Panel p;
      p.xlabel = "residual channel (index, order of false_alarm_rate.csv)";
      p.ylabel = "false alarms per hour";
      plot::Series rate, lo, hi;
      rate.label = "rate";
      rate.style = plot::Style::kMarkers;
      lo.label = "95 % low";
      lo.style = plot::Style::kMarkers;
      hi.label = "95 % high";
      hi.style = plot::Style::kMarkers;
      double k = 0;
      for (const auto& f : rep.false_alarms) {
        if (f.method != m.name) continue;
        rate.x.push_back(k);
        rate.y.push_back(f.rate());
        lo.x.push_back(k);
        lo.y.push_back(f.rate_lo());
        hi.x.push_back(k);
        hi.y.push_back(std::isfinite(f.rate_hi()) ? f.rate_hi() : 0.0);
        k += 1;
      }
      if (!rate.x.empty()) {
        p.series = {rate, lo, hi};
        if (c.calibration.enabled) p.hlines.push_back({c.calibration.false_alarms_per_hour, "target", -1, true});
        fig.panels.push_back(p);
        out.push_back(dir + "/false_alarm_rate_" + tag + ".png");
        plot::SavePng(fig, out.back());
      }
    }
  }
  return out;
}

}  // namespace helisim::tools
