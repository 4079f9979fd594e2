#include "campaign/report.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "campaign/runner.h"
#include "common/file.h"
#include "common/format.h"
#include "sim/errors.h"
#include "sim/summary.h"

namespace helisim::campaign {
namespace {

/// Regularized lower incomplete gamma P(a, x): series for x < a + 1, continued fraction otherwise.
double GammaP(double a, double x) {
  if (x <= 0) return 0.0;
  const double gln = std::lgamma(a);
  if (x < a + 1.0) {
    double ap = a, sum = 1.0 / a, del = sum;
    for (int n = 0; n < 10000; ++n) {
      ap += 1.0;
      del *= x / ap;
      sum += del;
      if (std::abs(del) < std::abs(sum) * 1e-15) break;
    }
    return sum * std::exp(-x + a * std::log(x) - gln);
  }
  // Lentz's continued fraction for Q(a, x)
  double b = x + 1.0 - a, c = 1e300, d = 1.0 / b, h = d;
  for (int i = 1; i < 10000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < 1e-300) d = 1e-300;
    c = b + an / c;
    if (std::abs(c) < 1e-300) c = 1e-300;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-15) break;
  }
  return 1.0 - std::exp(-x + a * std::log(x) - gln) * h;
}

std::string Upper(std::string s) {
  for (auto& ch : s) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return s;
}

double Neutral(const std::string& type) { return type == "multiplicative" ? 1.0 : 0.0; }

std::string TypeOfLabel(const Campaign& c, const std::string& label) {
  for (const auto& t : c.types)
    if (t.label == label) return t.type;
  return label;
}

}  // namespace

double CellAggregate::mean_time() const {
  if (times.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0;
  for (double t : times) s += t;
  return s / static_cast<double>(times.size());
}

double CellAggregate::std_time() const {
  if (times.size() < 2) return times.empty() ? std::numeric_limits<double>::quiet_NaN() : 0.0;
  const double m = mean_time();
  double s = 0;
  for (double t : times) s += (t - m) * (t - m);
  return std::sqrt(s / static_cast<double>(times.size() - 1));
}

double ChiSquareQuantile(double p, double k) {
  if (p <= 0) return 0.0;
  double lo = 0.0, hi = std::max(1.0, k);
  while (GammaP(k / 2.0, hi / 2.0) < p) hi *= 2.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (GammaP(k / 2.0, mid / 2.0) < p)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

double FalseAlarmAggregate::rate_lo() const {
  if (hours <= 0 || alarms == 0) return 0.0;
  return ChiSquareQuantile(0.025, 2.0 * static_cast<double>(alarms)) / (2.0 * hours);
}

double FalseAlarmAggregate::rate_hi() const {
  if (hours <= 0) return std::numeric_limits<double>::infinity();
  return ChiSquareQuantile(0.975, 2.0 * static_cast<double>(alarms) + 2.0) / (2.0 * hours);
}

std::pair<double, double> WilsonInterval(long x, long n) {
  if (n <= 0) return {0.0, 1.0};
  const double z = 1.959963984540054, nn = static_cast<double>(n), ph = static_cast<double>(x) / nn;
  const double den = 1 + z * z / nn;
  const double centre = (ph + z * z / (2 * nn)) / den;
  const double half = z * std::sqrt(ph * (1 - ph) / nn + z * z / (4 * nn * nn)) / den;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::vector<RocPoint> RocCurve(const std::vector<double>& pos, const std::vector<double>& neg) {
  std::vector<double> all = pos;
  all.insert(all.end(), neg.begin(), neg.end());
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  // at most ~100 thresholds (quantiles of the pooled values), plus the ends
  std::vector<double> hs;
  if (!all.empty()) {
    const size_t step = std::max<size_t>(1, all.size() / 100);
    for (size_t i = 0; i < all.size(); i += step) hs.push_back(all[i]);
    hs.push_back(all.back());
    hs.push_back(all.front() - 1.0);  // every run above: (1, 1)
  }
  std::sort(hs.begin(), hs.end(), std::greater<double>());
  hs.erase(std::unique(hs.begin(), hs.end()), hs.end());
  std::vector<RocPoint> out;
  auto frac = [](const std::vector<double>& v, double h) {
    if (v.empty()) return 0.0;
    long n = 0;
    for (double x : v) n += x > h;
    return static_cast<double>(n) / static_cast<double>(v.size());
  };
  for (double h : hs) out.push_back({h, frac(pos, h), frac(neg, h)});
  return out;
}

std::vector<long> Histogram(const std::vector<double>& values, double max, int bins) {
  std::vector<long> h(static_cast<size_t>(bins), 0);
  if (!(max > 0)) max = 1.0;
  for (double v : values) {
    int b = static_cast<int>(v / max * bins);
    b = std::max(0, std::min(bins - 1, b));
    ++h[static_cast<size_t>(b)];
  }
  return h;
}

CampaignReport BuildCampaignReport(const Campaign& c, const std::string& dir,
                                   const std::vector<std::vector<fdi::ChannelThreshold>>& thresholds) {
  CampaignReport rep;
  // one aggregate per (method, fault cell), in campaign order
  std::map<std::pair<std::string, std::string>, size_t> cell_index;  // (method, case/channel)
  for (const auto& m : c.methods)
    for (size_t k = 1; k < c.cells.size(); ++k) {
      const CampaignCell& cell = c.cells[k];
      CellAggregate a;
      a.method = m.name;
      a.fault_case = cell.CaseName();
      a.type = cell.type_label;
      a.channel = cell.channel;
      a.magnitude = cell.magnitude ? common::FormatDouble(*cell.magnitude) : "";
      cell_index[{m.name, a.fault_case + "/" + a.channel}] = rep.cells.size();
      rep.cells.push_back(a);
    }
  std::map<std::pair<std::string, std::string>, size_t> fa_index;
  for (size_t m = 0; m < c.methods.size(); ++m) {
    std::map<std::string, double> t;
    if (m < thresholds.size())
      for (const auto& th : thresholds[m]) t[th.channel] = th.threshold;
    rep.thresholds.push_back(t);
  }

  std::ifstream in(dir + "/runs.csv");
  if (!in) throw sim::ScenarioError(dir + "/runs.csv: cannot open");
  std::string line;
  std::getline(in, line);
  if (line + "\n" != RunsCsvHeader(c))
    throw sim::ScenarioError(dir + "/runs.csv: its header differs from this campaign's");
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const RunRecord r = ParseRunRow(c, line);
    ++rep.runs;
    ++rep.status_counts[r.status];
    const bool failed = r.status == "error";
    if (r.fault_channel.empty()) {
      if (failed) continue;
      // fault-free: per residual channel
      std::stringstream ss(r.false_alarm_detail);
      std::string item;
      while (std::getline(ss, item, ';')) {
        const size_t a = item.find(':'), b = item.rfind(':');
        if (a == std::string::npos || b == a) continue;
        const std::string ch = item.substr(0, a);
        auto it = fa_index.find({r.method, ch});
        if (it == fa_index.end()) {
          FalseAlarmAggregate f;
          f.method = r.method;
          f.channel = ch;
          it = fa_index.emplace(std::make_pair(r.method, ch), rep.false_alarms.size()).first;
          rep.false_alarms.push_back(f);
        }
        FalseAlarmAggregate& f = rep.false_alarms[it->second];
        ++f.runs;
        f.alarms += std::stol(item.substr(a + 1, b - a - 1));
        f.hours += r.duration_flown / 3600.0;
        f.peaks.push_back(std::stod(item.substr(b + 1)));
      }
      continue;
    }
    const auto it = cell_index.find({r.method, r.fault_case + "/" + r.fault_channel});
    if (it == cell_index.end())
      throw sim::ScenarioError(dir + "/runs.csv: run " + std::to_string(r.run) + " names no cell of the campaign");
    CellAggregate& a = rep.cells[it->second];
    if (r.fault_type == "event") {
      CampaignReport::EventRun e;
      e.run = r.run;
      e.method = r.method;
      e.label = r.fault_channel;
      e.window = r.values.empty() ? "" : r.values[0];
      e.status = r.status == "error" ? "error: " + r.status_reason : r.status_reason;
      e.detected = r.detected;
      e.detection_time_s = r.detection_time_s;
      e.first_channel = r.isolated_channel;
      e.channels = r.false_alarm_detail;
      rep.events.push_back(e);
    }
    ++a.runs;
    if (failed) {
      ++a.failed;
      continue;
    }
    a.false_alarms += r.false_alarms;
    a.peaks.push_back(r.peak_statistic);
    if (r.detected) {
      ++a.detected;
      a.times.push_back(r.detection_time_s);
    }
    if (!r.isolated_channel.empty() && r.isolated_channel != r.fault_channel) ++a.misisolated;
  }
  return rep;
}

void WriteCampaignTables(const Campaign& c, const CampaignReport& rep, const std::string& dir) {
  std::string md = "# Campaign " + c.name + ": " + std::to_string(rep.runs) + " runs\n\n";
  md +=
      "Built from runs.csv. Detection time: s from the fault onset to the first alarm on the faulty channel "
      "(mean and sample standard deviation over the detected runs). Undetected: flown runs without that alarm. "
      "False alarms: alarms on channels without an active fault, summed over the runs of the column. "
      "Failed: runs that could not be flown (status error).\n\n";
  std::string csv =
      "method,case,channel,runs,failed,detected,undetected,misisolated,mean_detection_time_s,std_detection_time_s,"
      "min_detection_time_s,max_detection_time_s,false_alarms\n";

  // per method and fault case: the seed paper's Tables 1-4
  std::vector<std::string> cases;
  for (size_t k = 1; k < c.cells.size(); ++k)
    if (c.cells[k].type_label != "event" && std::find(cases.begin(), cases.end(), c.cells[k].CaseName()) == cases.end())
      cases.push_back(c.cells[k].CaseName());
  int table = 0;
  for (const auto& m : c.methods) {
    for (const auto& cs : cases) {
      std::vector<const CellAggregate*> cols;
      for (const auto& ch : c.channels)
        for (const auto& a : rep.cells)
          if (a.method == m.name && a.fault_case == cs && a.channel == ch) cols.push_back(&a);
      ++table;
      md += "## Table " + std::to_string(table) + ": " + cs + " faults (" + m.name + ")\n\n|  |";
      std::string sep = "|---|";
      for (const auto* a : cols) {
        md += " " + Upper(a->channel) + " |";
        sep += "---:|";
      }
      md += "\n" + sep + "\n";
      auto row = [&](const std::string& name, auto f) {
        md += "| " + name + " |";
        for (const auto* a : cols) md += " " + f(*a) + " |";
        md += "\n";
      };
      row("Runs", [](const CellAggregate& a) { return std::to_string(a.runs); });
      row("Mean detection time (s)", [](const CellAggregate& a) { return common::FormatFixed(a.mean_time(), 2); });
      row("Std detection time (s)", [](const CellAggregate& a) { return common::FormatFixed(a.std_time(), 2); });
      row("Undetected faults", [](const CellAggregate& a) { return std::to_string(a.undetected()); });
      row("Misisolated", [](const CellAggregate& a) { return std::to_string(a.misisolated); });
      row("False alarms", [](const CellAggregate& a) { return std::to_string(a.false_alarms); });
      row("Failed runs", [](const CellAggregate& a) { return std::to_string(a.failed); });
      md += "\n";
      for (const auto* a : cols) {
        double mn = std::numeric_limits<double>::quiet_NaN(), mx = mn;
        if (!a->times.empty()) {
          mn = *std::min_element(a->times.begin(), a->times.end());
          mx = *std::max_element(a->times.begin(), a->times.end());
        }
        csv += m.name + "," + cs + "," + a->channel + "," + std::to_string(a->runs) + "," + std::to_string(a->failed) +
               "," + std::to_string(a->detected) + "," + std::to_string(a->undetected()) + "," +
               std::to_string(a->misisolated) + "," + (a->times.empty() ? "" : common::FormatDouble(a->mean_time())) +
               "," + (a->times.empty() ? "" : common::FormatDouble(a->std_time())) + "," +
               (a->times.empty() ? "" : common::FormatDouble(mn)) + "," +
               (a->times.empty() ? "" : common::FormatDouble(mx)) + "," + std::to_string(a->false_alarms) + "\n";
      }
    }
  }
  // Table 5: the method comparison, mean detection time ("-" where some faults went undetected)
  if (c.outputs.table5 && c.methods.size() > 0) {
    for (const auto& cs : cases) {
      ++table;
      md += "## Table " + std::to_string(table) + ": method comparison, " + cs +
            " faults: mean detection time (s); '-' where some faults went undetected\n\n| Method |";
      std::string sep = "|---|";
      for (const auto& ch : c.channels) {
        md += " " + Upper(ch) + " |";
        sep += "---:|";
      }
      md += "\n" + sep + "\n";
      for (const auto& m : c.methods) {
        md += "| " + m.name + " |";
        for (const auto& ch : c.channels)
          for (const auto& a : rep.cells)
            if (a.method == m.name && a.fault_case == cs && a.channel == ch)
              md += " " +
                    (a.undetected() > 0 || a.detected == 0 ? std::string("-") : common::FormatFixed(a.mean_time(), 2)) +
                    " |";
        md += "\n";
      }
      md += "\n";
    }
  }
  // fault-free: false-alarm rate at the calibrated thresholds
  std::string fa_csv = "method,channel,runs,hours,false_alarms,rate_per_hour,rate_lo_95,rate_hi_95,threshold\n";
  if (!rep.false_alarms.empty()) {
    for (const auto& m : c.methods) {
      md += "## False alarms on fault-free runs (" + m.name +
            ")\n\n| Channel | Runs | Hours | False alarms | Rate (1/h) | 95 % interval (1/h) |";
      md += c.calibration.enabled ? " Target (1/h) |\n|---|---:|---:|---:|---:|---:|---:|\n"
                                  : "\n|---|---:|---:|---:|---:|---:|\n";
      for (const auto& f : rep.false_alarms) {
        if (f.method != m.name) continue;
        md += "| " + f.channel + " | " + std::to_string(f.runs) + " | " + common::FormatFixed(f.hours, 3) + " | " +
              std::to_string(f.alarms) + " | " + common::FormatFixed(f.rate(), 3) + " | " +
              common::FormatFixed(f.rate_lo(), 3) + " - " + common::FormatFixed(f.rate_hi(), 3) + " |" +
              (c.calibration.enabled ? " " + common::FormatFixed(c.calibration.false_alarms_per_hour, 3) + " |" : "") +
              "\n";
      }
      md += "\n";
    }
    for (size_t mi = 0; mi < c.methods.size(); ++mi)
      for (const auto& f : rep.false_alarms) {
        if (f.method != c.methods[mi].name) continue;
        const auto& th = rep.thresholds[mi];
        const auto it = th.find(f.channel);
        fa_csv += f.method + "," + f.channel + "," + std::to_string(f.runs) + "," + common::FormatDouble(f.hours) +
                  "," + std::to_string(f.alarms) + "," + common::FormatDouble(f.rate()) + "," +
                  common::FormatDouble(f.rate_lo()) + "," + common::FormatDouble(f.rate_hi()) + "," +
                  (it == th.end() ? "" : common::FormatDouble(it->second)) + "\n";
      }
  }
  // labelled events of the logs (log campaigns)
  if (!rep.events.empty()) {
    md +=
        "## Labelled events in the logs\n\nDetection time: s from the label to the first alarm of any residual "
        "(from logs.event_pre before it on; negative: before the label). Channels: every residual that alarmed "
        "from then on (channel:alarms:peak).\n\n| Run | Method | Label | Window | Detected | Detection time (s) | "
        "First alarm | Channels | Notes |\n|---:|---|---|---|---|---:|---|---|---|\n";
    for (const auto& e : rep.events) {
      std::string chans = e.channels;
      for (auto& ch : chans)
        if (ch == ';') ch = ' ';
      md += "| " + std::to_string(e.run) + " | " + e.method + " | " + e.label + " | " + e.window + " | " +
            (e.detected ? "yes" : "no") + " | " + (e.detected ? common::FormatFixed(e.detection_time_s, 3) : "-") +
            " | " + (e.first_channel.empty() ? "-" : e.first_channel) + " | " + (chans.empty() ? "-" : chans) + " | " +
            e.status + " |\n";
    }
    md += "\n";
  }
  // detection probability against magnitude; minimum detectable fault
  std::string dp = "method,type,channel,magnitude,runs,detected,probability,lo_95,hi_95\n";
  for (const auto& m : c.methods) {
    bool any_mag = false;
    for (const auto& t : c.types) any_mag |= t.magnitudes.size() > 0;
    if (any_mag)
      md += "## Minimum detectable fault (" + m.name +
            "): the magnitude nearest to no fault detected in >= 90 % of runs\n\n";
    std::string mdf;
    for (const auto& t : c.types) {
      if (t.magnitudes.empty()) continue;
      if (mdf.empty()) {
        mdf = "| Type |";
        std::string sep = "|---|";
        for (const auto& ch : c.channels) {
          mdf += " " + Upper(ch) + " |";
          sep += "---:|";
        }
        mdf += "\n" + sep + "\n";
      }
      mdf += "| " + t.label + " |";
      for (const auto& ch : c.channels) {
        double best = std::numeric_limits<double>::quiet_NaN();
        for (const auto& a : rep.cells) {
          if (a.method != m.name || a.type != t.label || a.channel != ch) continue;
          const long n = a.runs - a.failed;
          const auto ci = WilsonInterval(a.detected, n);
          const double p = n > 0 ? static_cast<double>(a.detected) / static_cast<double>(n) : 0.0;
          dp += m.name + "," + t.label + "," + ch + "," + a.magnitude + "," + std::to_string(n) + "," +
                std::to_string(a.detected) + "," + common::FormatDouble(p) + "," + common::FormatDouble(ci.first) +
                "," + common::FormatDouble(ci.second) + "\n";
          const double mag = std::stod(a.magnitude);
          const double neutral = Neutral(TypeOfLabel(c, t.label));
          if (n > 0 && p >= 0.9 && (std::isnan(best) || std::abs(mag - neutral) < std::abs(best - neutral))) best = mag;
        }
        mdf += " " + (std::isnan(best) ? std::string("none") : common::FormatDouble(best)) + " |";
      }
      mdf += "\n";
    }
    if (!mdf.empty()) md += mdf + "\n";
  }
  // ROC and detection-time histograms
  std::string roc = "method,case,channel,threshold,tpr,fpr\n";
  std::string hist = "method,case,channel,bin_lo_s,bin_hi_s,count\n";
  double tmax = 0;
  for (const auto& a : rep.cells)
    for (double t : a.times) tmax = std::max(tmax, t);
  if (!(tmax > 0)) tmax = 1.0;
  const int bins = c.outputs.histogram_bins;
  for (const auto& a : rep.cells) {
    std::vector<double> neg;
    for (const auto& f : rep.false_alarms)
      if (f.method == a.method && f.channel == a.channel) neg = f.peaks;
    for (const auto& p : RocCurve(a.peaks, neg))
      roc += a.method + "," + a.fault_case + "," + a.channel + "," + common::FormatDouble(p.threshold) + "," +
             common::FormatDouble(p.tpr) + "," + common::FormatDouble(p.fpr) + "\n";
    const std::vector<long> h = Histogram(a.times, tmax, bins);
    for (int b = 0; b < bins; ++b)
      hist += a.method + "," + a.fault_case + "," + a.channel + "," + common::FormatDouble(tmax * b / bins) + "," +
              common::FormatDouble(tmax * (b + 1) / bins) + "," + std::to_string(h[static_cast<size_t>(b)]) + "\n";
  }
  common::WriteFileAtomic(dir + "/tables.md", md);
  common::WriteFileAtomic(dir + "/tables.csv", csv);
  common::WriteFileAtomic(dir + "/false_alarm_rate.csv", fa_csv);
  common::WriteFileAtomic(dir + "/detection_probability.csv", dp);
  common::WriteFileAtomic(dir + "/roc.csv", roc);
  common::WriteFileAtomic(dir + "/detection_times.csv", hist);
}

void WriteCampaignSummary(const Campaign& c, const CampaignReport& rep, const std::string& extra,
                          const std::string& dir) {
  std::string j =
      "{\n  \"format_version\": 1,\n  \"campaign\": " + common::JsonString(c.name) +
      ",\n  \"file\": " + common::JsonString(c.file) + ",\n  \"scenario\": " + common::JsonString(c.scenario_file) +
      ",\n  \"seed\": " + std::to_string(c.seed) + ",\n  \"runs\": " + std::to_string(rep.runs) + ",\n  \"methods\": [";
  for (size_t m = 0; m < c.methods.size(); ++m) j += (m ? ", " : "") + common::JsonString(c.methods[m].name);
  j += "],\n  \"status\": {";
  bool first = true;
  for (const auto& [k, v] : rep.status_counts) {
    j += std::string(first ? "" : ", ") + common::JsonString(k) + ": " + std::to_string(v);
    first = false;
  }
  j += "},\n  \"thresholds\": {";
  for (size_t m = 0; m < rep.thresholds.size(); ++m) {
    j += std::string(m ? ", " : "") + common::JsonString(c.methods[m].name) + ": {";
    bool f2 = true;
    for (const auto& [ch, t] : rep.thresholds[m]) {
      j += std::string(f2 ? "" : ", ") + common::JsonString(ch) + ": " + common::FormatDouble(t);
      f2 = false;
    }
    j += "}";
  }
  long detected = 0, fault_runs = 0, failed = 0;
  for (const auto& a : rep.cells) {
    detected += a.detected;
    fault_runs += a.runs - a.failed;
    failed += a.failed;
  }
  long fa = 0;
  double hours = 0;
  for (const auto& f : rep.false_alarms) {
    fa += f.alarms;
    hours += f.hours;
  }
  j += "},\n  \"fault_runs\": " + std::to_string(fault_runs) + ",\n  \"detected\": " + std::to_string(detected) +
       ",\n  \"failed_fault_runs\": " + std::to_string(failed) +
       ",\n  \"fault_free_false_alarms\": " + std::to_string(fa) +
       ",\n  \"fault_free_channel_hours\": " + common::FormatDouble(hours);
  if (!extra.empty()) j += ",\n" + extra;
  j += "\n}\n";
  common::WriteFileAtomic(dir + "/summary.json", j);
}

}  // namespace helisim::campaign
