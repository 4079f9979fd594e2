// Log campaigns: recorded logs as a campaign's base (log_campaign.h).
#include "campaign/log_campaign.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "campaign/replay.h"
#include "common/format.h"
#include "fdi/identify.h"
#include "fdi/io/model_io.h"
#include "logs/log_import.h"
#include "sensors/faults.h"
#include "sensors/rng.h"
#include "sim/errors.h"
#include "sim/fdi_config.h"
#include "sim/fdi_outcome.h"

namespace fs = std::filesystem;

namespace helisim::campaign {

namespace {

constexpr double kTimeTol = 1e-6;  // s: a window edge this close to the log's end is inside

std::vector<LogWindowSpec> ReadWindows(common::YamlMap& logs, const std::string& key,
                                       const std::set<std::string>& files, bool event) {
  std::vector<LogWindowSpec> out;
  long i = 0;
  for (common::YamlMap m : logs.MapList(key)) {
    LogWindowSpec w;
    w.key = "logs." + key + "[" + std::to_string(i++) + "]";
    w.where = m.Location("log");
    w.log = m.RequiredString("log");
    if (!files.count(w.log)) m.Fail("log", "not a log of logs.files");
    w.airborne = m.Bool("airborne", false);
    if (w.airborne) {
      w.from_s = m.Number("from", -1e12, -1e12, 1e12, "s");
      w.to_s = m.Number("to", 1e12, -1e12, 1e12, "s");
    } else {
      w.from_s = m.RequiredNumber("from", -1e12, 1e12, "s");
      w.to_s = m.RequiredNumber("to", -1e12, 1e12, "s");
    }
    if (!(w.to_s > w.from_s)) m.Fail("to", "Violated constraint: to > from (" + common::FormatDouble(w.from_s) + ")");
    if (event) w.label = m.RequiredString("label");
    m.Finish();
    out.push_back(w);
  }
  return out;
}

bool IsImported(const std::string& path) {
  if (fs::is_directory(path)) return true;
  return fs::path(path).extension() == ".ulg";
}

LoadedLog LoadOne(const LogFileSpec& f, const std::string& maps_dir) {
  LoadedLog l;
  l.name = f.name;
  if (!IsImported(f.path)) {
    l.table = logs::LogTable::ReadCsv(f.path);
  } else {
    std::vector<logs::LogMap> maps;
    if (!f.map.empty())
      maps.push_back(logs::ReadLogMap(f.map));
    else
      maps = logs::ReadLogMapDir(maps_dir);
    const logs::ulog::ULogContents c = logs::ReadLog(f.path, maps);
    const logs::LogMap& m = logs::SelectMap(maps, c, fs::is_directory(f.path));
    logs::ImportOptions io;
    if (f.rate_hz > 0) io.rate_hz = f.rate_hz;
    const logs::ImportedLog im = logs::Resample(c, m, io);
    std::ostringstream csv;
    logs::WriteImportCsv(im, csv);
    l.table = logs::LogTable::ParseCsv(csv.str(), f.path);
  }
  const logs::RowRange all{0, l.table.rows()};
  if (l.table.rows() < 2) throw sim::ScenarioError(f.where + ": logs.files." + f.name + ": fewer than 2 rows");
  const Eigen::MatrixXd t = l.table.Columns({"t"}, all);
  if (l.table.Has("t_log")) {
    const Eigen::MatrixXd tl = l.table.Columns({"t_log"}, all);
    l.clock_offset = tl(0, 0) - t(0, 0);
  }
  l.t_first = t(0, 0) + l.clock_offset;
  l.t_last = t(0, t.cols() - 1) + l.clock_offset;
  return l;
}

// The window on its log's clock, an airborne window resolved to the first airborne segment.
LogWindowSpec Resolve(const LogWindowSpec& w, const LoadedLog& l) {
  LogWindowSpec r = w;
  if (!w.airborne) return r;
  if (!l.table.Has("airborne"))
    throw sim::ScenarioError(w.where + ": " + w.key + ".airborne: the log '" + w.log + "' has no airborne column");
  const logs::RowRange all{0, l.table.rows()};
  const Eigen::MatrixXd a = l.table.Columns({"airborne", "t"}, all);
  Eigen::Index k = 0;
  while (k < a.cols() && (a(0, k) == 0.0 || a(1, k) + l.clock_offset < w.from_s)) ++k;
  if (k == a.cols())
    throw sim::ScenarioError(w.where + ": " + w.key + ": the log '" + w.log + "' has no airborne segment there");
  Eigen::Index e = k;
  while (e + 1 < a.cols() && a(0, e + 1) != 0.0 && a(1, e + 1) + l.clock_offset <= w.to_s) ++e;
  r.from_s = a(1, k) + l.clock_offset;
  r.to_s = a(1, e) + l.clock_offset;
  r.airborne = false;
  return r;
}

struct ResolvedWindows {
  std::vector<LogWindowSpec> identification, calibration, test, events;
};

std::mutex g_cache_mutex;
std::map<std::pair<std::string, uint64_t>, std::shared_ptr<const LogCampaignData>> g_cache;
std::map<std::pair<std::string, uint64_t>, std::shared_ptr<const ResolvedWindows>> g_windows;

std::shared_ptr<const ResolvedWindows> Windows(const Campaign& c) {
  const auto key = std::make_pair(c.file, c.fingerprint);
  {
    std::lock_guard<std::mutex> lock(g_cache_mutex);
    const auto it = g_windows.find(key);
    if (it != g_windows.end()) return it->second;
  }
  const auto data = LogData(c);
  auto w = std::make_shared<ResolvedWindows>();
  auto res = [&](const std::vector<LogWindowSpec>& in, std::vector<LogWindowSpec>* out) {
    for (const auto& x : in) out->push_back(Resolve(x, data->Log(x.log)));
  };
  const LogBase& b = *c.log_base;
  res(b.identification, &w->identification);
  res(b.calibration, &w->calibration);
  res(b.test, &w->test);
  res(b.events, &w->events);
  std::lock_guard<std::mutex> lock(g_cache_mutex);
  return g_windows.emplace(key, w).first->second;
}

// The fault of a cell at its onset: the cell's faults YAML (one entry), read by the FaultSpec table.
sensors::FaultSpec CellFault(const Campaign& c, const CampaignCell& cell, double onset, const fdi::Bank& bank) {
  const YAML::Node list = YAML::Load(cell.faults_yaml);
  const YAML::Node n = list[0];
  sensors::FaultSpec f;
  f.target = n["channel"].as<std::string>();
  if (!sensors::ParseFaultType(n["type"].as<std::string>(), &f.type))
    throw sim::ScenarioError(cell.where + ": unknown fault type");
  for (const auto& spec : sensors::FaultSpecNumberSpecs())
    if (n[spec.key]) f.*(spec.member) = n[spec.key].as<double>();
  f.has_value = static_cast<bool>(n["value"]);
  f.start = onset;
  if (n["fraction"]) f.fraction = n["fraction"].as<bool>();
  if (f.fraction) {
    if (n["reference_max"]) {
      if (n["reference_max"].IsSequence())
        for (const auto& v : n["reference_max"]) f.reference_max.push_back(v.as<double>());
      else
        f.reference_max.push_back(n["reference_max"].as<double>());
    } else {
      // reference_from, or the campaign's own bank: max |c - c_offset| on the identification data
      const fdi::Bank ref =
          n["reference_from"] ? fdi::ReadModelOrBankFile(n["reference_from"].as<std::string>()) : bank;
      for (sensors::Channel ch : sensors::ResolveTarget(f.target)) {
        bool found = false;
        for (const auto& model : ref.models)
          for (size_t j = 0; j < model.outputs.size() && !found; ++j)
            if (model.outputs[j] == sensors::ChannelName(ch)) {
              f.reference_max.push_back(model.output_max_deviation[static_cast<Eigen::Index>(j)]);
              found = true;
            }
        if (!found)
          throw sim::ScenarioError(cell.where + ": fraction: the reference bank has no output " +
                                   sensors::ChannelName(ch));
      }
    }
  }
  const std::string bad = sensors::ValidateFaultSpec(f);
  if (!bad.empty()) throw sim::ScenarioError(cell.where + ": faults: " + bad);
  (void)c;
  return f;
}

std::string WindowText(const LogWindowSpec& w) {
  return w.log + " " + common::FormatDouble(w.from_s) + "-" + common::FormatDouble(w.to_s) + " s";
}

}  // namespace

std::string LogWindowSpec::Name() const {
  return log + ":" + common::FormatDouble(from_s) + "-" + common::FormatDouble(to_s);
}

const LoadedLog& LogCampaignData::Log(const std::string& name) const {
  for (const auto& l : logs)
    if (l.name == name) return l;
  throw sim::ScenarioError("log campaign: no log named " + name);
}

LogBase ReadLogBase(common::YamlMap& top) {
  LogBase b;
  b.where = top.Location("logs");
  common::YamlMap L = top.Map("logs");
#ifdef HELISIM_DEFAULT_MAPS_DIR
  b.maps_dir = L.Has("maps") ? L.Resolve(L.RequiredString("maps")) : std::string(HELISIM_DEFAULT_MAPS_DIR);
#else
  b.maps_dir = L.Resolve(L.String("maps", "../maps"));
#endif
  std::set<std::string> names;
  {
    common::YamlMap F = L.Map("files");
    for (const std::string& k : F.Keys()) {
      common::YamlMap e = F.Map(k);
      LogFileSpec f;
      f.name = k;
      f.where = F.Location(k);
      f.path = e.Resolve(e.RequiredString("path"));
      if (!fs::exists(f.path)) e.Fail("path", "no such file or folder: " + f.path);
      if (e.Has("map")) f.map = e.Resolve(e.RequiredString("map"));
      f.rate_hz = e.Number("rate", 0.0, 0.0, 1e6, "Hz");
      e.Finish();
      names.insert(k);
      b.files.push_back(f);
    }
    if (b.files.empty()) L.Fail("files", "a log campaign needs at least one log (name: {path: FILE})");
    F.Finish();
  }
  b.identification = ReadWindows(L, "identification", names, false);
  b.calibration = ReadWindows(L, "calibration", names, false);
  b.test = ReadWindows(L, "test", names, false);
  b.events = ReadWindows(L, "events", names, true);
  if (b.test.empty() && b.events.empty()) L.Fail("test", "a log campaign needs test windows (or events)");
  b.allow_overlap = L.Bool("allow_overlap", false);
  b.warmup_s = L.Number("warmup", 1.0, 0.0, 1e6, "s");
  b.onset_margin_s = L.Number("onset_margin", 1.0, 0.0, 1e6, "s");
  b.event_pre_s = L.Number("event_pre", 0.2, 0.0, 1e6, "s");
  L.Finish();
  if (top.Has("bank") == top.Has("identify"))
    top.FailHere(
        "a log campaign gives its bank (bank: FILE) or identifies it (identify: {inputs, outputs}), one of them");
  if (top.Has("bank")) {
    b.bank_file = top.Resolve(top.RequiredString("bank"));
  } else {
    common::YamlMap id = top.Map("identify");
    b.inputs = id.StringList("inputs", 1);
    b.outputs = id.StringList("outputs", 1);
    b.markov_parameters = static_cast<int>(id.Integer("markov_parameters", 20, 1, 1000));
    id.Finish();
    if (b.identification.empty()) top.Fail("identify", "needs logs.identification windows");
  }
  if (top.Has("monitor")) b.monitor_file = top.Resolve(top.RequiredString("monitor"));
  return b;
}

std::shared_ptr<const LogCampaignData> LogData(const Campaign& c) {
  const auto key = std::make_pair(c.file, c.fingerprint);
  {
    std::lock_guard<std::mutex> lock(g_cache_mutex);
    const auto it = g_cache.find(key);
    if (it != g_cache.end()) return it->second;
  }
  const LogBase& b = *c.log_base;
  auto d = std::make_shared<LogCampaignData>();
  for (const auto& f : b.files) d->logs.push_back(LoadOne(f, b.maps_dir));
  // the sample period: the first identification log's (else the first log's); every window's log
  // is checked against it in ValidateLogCampaign
  {
    const LoadedLog& l = b.identification.empty() ? d->logs.front() : d->Log(b.identification.front().log);
    d->dt = l.table.CheckUniformTime({0, l.table.rows()});
  }
  if (!b.bank_file.empty()) {
    d->bank = fdi::ReadModelOrBankFile(b.bank_file);
    d->identification = "given: " + b.bank_file;
  } else {
    std::vector<fdi::Experiment> ex;
    for (const auto& w0 : b.identification) {
      const LoadedLog& l = d->Log(w0.log);
      const LogWindowSpec w = Resolve(w0, l);
      if (w.from_s < l.t_first - kTimeTol || w.to_s > l.t_last + kTimeTol)
        throw sim::ScenarioError(w.where + ": " + w.key + " = " + WindowText(w) +
                                 ": Violated constraint: inside the log '" + w.log + "' (" +
                                 common::FormatDouble(l.t_first) + " .. " + common::FormatDouble(l.t_last) + " s)");
      for (const auto& n : b.inputs)
        if (!l.table.Has(n))
          throw sim::ScenarioError(w.where + ": " + w.key + ": the log '" + w.log + "' has no column " + n +
                                   " (identify.inputs)");
      for (const auto& n : b.outputs)
        if (!l.table.Has(n))
          throw sim::ScenarioError(w.where + ": " + w.key + ": the log '" + w.log + "' has no column " + n +
                                   " (identify.outputs)");
      const logs::RowRange rows = l.table.SelectTime(w.from_s - l.clock_offset, w.to_s - l.clock_offset);
      ex.push_back({l.table.Columns(b.inputs, rows), l.table.Columns(b.outputs, rows)});
    }
    fdi::IdentifyOptions opt;
    opt.okid.markov_parameters = b.markov_parameters;
    d->bank = fdi::IdentifyBank(ex, d->dt, b.inputs, b.outputs, opt);
    d->identification = "identified on " + std::to_string(ex.size()) + " window(s)";
  }
  if (!b.monitor_file.empty()) d->config = sim::LoadFdiConfigFile(b.monitor_file, d->bank, d->dt).monitor;
  d->config.thresholds.clear();
  std::lock_guard<std::mutex> lock(g_cache_mutex);
  return g_cache.emplace(key, d).first->second;
}

void ValidateLogCampaign(const Campaign& c) {
  const LogBase& b = *c.log_base;
  const auto data = LogData(c);
  const auto win = Windows(c);
  // the bank's channels
  std::vector<std::string> needed;
  for (const auto& m : data->bank.models) {
    for (const auto& n : m.inputs) needed.push_back(n);
    for (const auto& n : m.outputs) needed.push_back(n);
  }
  for (const auto& ch : c.channels)
    for (sensors::Channel x : sensors::ResolveTarget(ch)) needed.push_back(sensors::ChannelName(x));
  auto check = [&](const std::vector<LogWindowSpec>& ws, const std::vector<LogWindowSpec>& spec) {
    for (size_t i = 0; i < ws.size(); ++i) {
      const LogWindowSpec& w = ws[i];
      const LoadedLog& l = data->Log(w.log);
      if (w.from_s < l.t_first - kTimeTol || w.to_s > l.t_last + kTimeTol) {
        const bool from_bad = w.from_s < l.t_first - kTimeTol;
        throw sim::ScenarioError(w.where + ": " + w.key + (from_bad ? ".from = " : ".to = ") +
                                 common::FormatDouble(from_bad ? w.from_s : w.to_s) +
                                 ": Violated constraint: inside the log '" + w.log + "' (" +
                                 common::FormatDouble(l.t_first) + " .. " + common::FormatDouble(l.t_last) + " s)");
      }
      for (const auto& n : needed)
        if (!l.table.Has(n))
          throw sim::ScenarioError(w.where + ": " + w.key + ": the log '" + w.log + "' (" + l.table.origin() +
                                   ") has no column " + n + ", which the bank or the fault matrix needs");
      const double dt = l.table.CheckUniformTime({0, l.table.rows()});
      if (std::abs(dt - data->dt) > 1e-6 * data->dt)
        throw sim::ScenarioError(w.where + ": " + w.key + ": the log '" + w.log + "' has a sample period of " +
                                 common::FormatDouble(dt) + " s, the bank's is " + common::FormatDouble(data->dt) +
                                 " s (give logs.files." + w.log + ".rate to import it on the bank's grid)");
      if (!w.label.empty()) {
        if (!l.table.Has(w.label))
          throw sim::ScenarioError(w.where + ": " + w.key + ".label: the log '" + w.log + "' has no column " + w.label);
        const logs::RowRange rows = l.table.SelectTime(w.from_s - l.clock_offset, w.to_s - l.clock_offset);
        const Eigen::MatrixXd lab = l.table.Columns({w.label}, rows);
        if (lab.cols() == 0 || lab(0, 0) != 0.0 || lab.maxCoeff() == 0.0)
          throw sim::ScenarioError(w.where + ": " + w.key + ".label: " + w.label +
                                   " does not go from 0 to 1 inside the window " + WindowText(w));
      }
      (void)spec;
    }
  };
  check(win->identification, b.identification);
  check(win->calibration, b.calibration);
  check(win->test, b.test);
  check(win->events, b.events);
  // identification and calibration data apart from the test data, unless stated on purpose
  if (!b.allow_overlap) {
    for (const auto* set : {&win->identification, &win->calibration})
      for (const auto& w : *set)
        for (const auto* tset : {&win->test, &win->events})
          for (const auto& t : *tset)
            if (w.log == t.log && w.from_s < t.to_s && t.from_s < w.to_s)
              throw sim::ScenarioError(t.where + ": " + t.key + " = " + WindowText(t) + ": overlaps " + w.key + " (" +
                                       WindowText(w) +
                                       ") of the same log; test on data apart from identification and calibration, "
                                       "or give logs.allow_overlap: true to do so on purpose");
  }
  // room for an onset in every test window
  if (c.cells.size() > 1)
    for (const auto& t : win->test) {
      if (b.onset_s) {
        if (t.from_s + *b.onset_s > t.to_s - b.onset_margin_s)
          throw sim::ScenarioError(b.onset_where + ": faults.start = " + common::FormatDouble(*b.onset_s) +
                                   ": the onset at " + common::FormatDouble(t.from_s + *b.onset_s) +
                                   " s is within logs.onset_margin (" + common::FormatDouble(b.onset_margin_s) +
                                   " s) of the end of " + t.key + " (" + WindowText(t) + ")");
      } else if (t.from_s + b.warmup_s > t.to_s - b.onset_margin_s) {
        throw sim::ScenarioError(t.where + ": " + t.key + " = " + WindowText(t) +
                                 ": no room for a fault onset between logs.warmup (" +
                                 common::FormatDouble(b.warmup_s) + " s) after its start and logs.onset_margin (" +
                                 common::FormatDouble(b.onset_margin_s) + " s) before its end");
      }
    }
}

void PlanLogRun(const Campaign& c, RunPlan* p) {
  const LogBase& b = *c.log_base;
  const auto win = Windows(c);
  p->values.clear();
  if (p->calibration) {
    p->values.emplace_back("log_window", win->calibration[static_cast<size_t>(p->sample)].Name());
    return;
  }
  const CampaignCell& cell = c.cells[static_cast<size_t>(p->cell)];
  if (cell.type_label == "event") {
    long k = -1;
    for (size_t i = 0; i < win->events.size(); ++i)
      if (win->events[i].label == cell.channel && ++k == p->replicate) {
        p->values.emplace_back("log_window", win->events[i].Name());
        return;
      }
    throw sim::ScenarioError(c.file + ": no event window for run " + std::to_string(p->index));
  }
  if (win->test.empty())
    throw sim::ScenarioError(c.file + ": logs.test: no test windows for run " + std::to_string(p->index));
  const size_t W = win->test.size();
  const LogWindowSpec& t = win->test[static_cast<size_t>(cell.fault_free() ? p->sample : p->replicate) % W];
  p->values.emplace_back("log_window", t.Name());
  if (cell.fault_free()) return;
  double onset;
  if (b.onset_s) {
    onset = t.from_s + *b.onset_s;
  } else {
    Rng rng(DeriveSeed(c.seed, "log_onset." + std::to_string(p->sample)));
    onset = rng.Uniform(t.from_s + b.warmup_s, t.to_s - b.onset_margin_s);
  }
  p->values.emplace_back("faults[0].start", common::FormatDouble(onset));
}

RunRecord RunLogCampaignRun(const Campaign& c, const RunPlan& plan, const RunContext& ctx) {
  try {
    const auto data = LogData(c);
    const auto win = Windows(c);
    const CampaignCell& cell = c.cells[static_cast<size_t>(plan.cell)];
    std::string wname;
    double onset = 0;
    bool faulty = false;
    for (const auto& [k, v] : plan.values) {
      if (k == "log_window") wname = v;
      if (k == "faults[0].start") {
        onset = std::stod(v);
        faulty = true;
      }
    }
    const LogWindowSpec* w = nullptr;
    for (const auto* set : {&win->calibration, &win->test, &win->events})
      for (const auto& x : *set)
        if (x.Name() == wname && (!plan.calibration || set == &win->calibration)) w = &x;
    if (!w) throw sim::ScenarioError("no window " + wname);
    const LoadedLog& l = data->Log(w->log);
    fdi::MonitorConfig cfg = data->config;
    if (!plan.calibration && ctx.thresholds && !ctx.thresholds->empty()) cfg.thresholds = *ctx.thresholds;
    LogFdiOptions o;
    o.seed = plan.seed;
    o.from_s = w->from_s - l.clock_offset;
    o.to_s = w->to_s - l.clock_offset;
    if (faulty) o.inject.push_back(CellFault(c, cell, onset - l.clock_offset, data->bank));
    std::unique_ptr<fdi::ThresholdCalibrator> cal;
    if (plan.calibration && ctx.calibrator) {
      cal = std::make_unique<fdi::ThresholdCalibrator>(fdi::ResidualChannels(data->bank, cfg), data->dt);
      o.calibrator = cal.get();
    }
    const LogFdiResult r = RunFdiOnLog(l.table, data->bank, cfg, o);
    if (ctx.calibrator) *ctx.calibrator = std::move(cal);
    sim::RunResult res;
    res.status = sim::RunStatus::kCompleted;
    res.duration_flown = static_cast<double>(r.samples) * r.dt;
    res.status_reason = "log window " + WindowText(*w);
    res.fdi = true;
    if (cell.type_label == "event" && !plan.calibration) {
      // a labelled event: detection from event_pre before the label on, by any residual
      const logs::RowRange rows = l.table.SelectTime(o.from_s, o.to_s);
      const Eigen::MatrixXd lab = l.table.Columns({w->label, "t"}, rows);
      Eigen::Index k = 0;
      while (k < lab.cols() && lab(0, k) == 0.0) ++k;
      const double t_label = lab(1, std::min<Eigen::Index>(k, lab.cols() - 1));
      const double from = t_label - c.log_base->event_pre_s;
      sim::FaultOutcome f;
      f.channel = w->label;
      f.type = "event";
      f.onset_s = t_label + l.clock_offset;
      f.end_s = r.t_last + l.clock_offset;
      std::map<std::string, int> counts;
      std::vector<std::string> order;
      long before = 0;
      for (const auto& e : r.events) {
        if (e.kind != "fdi_alarm") continue;
        if (e.t < from) {
          ++before;
          continue;
        }
        if (!f.detected) {
          f.detected = true;
          f.detection_time_s = e.t - t_label;
          f.detected_by = e.channel;
        }
        if (!counts.count(e.channel)) order.push_back(e.channel);
        ++counts[e.channel];
      }
      res.faults.push_back(f);
      for (const auto& ch : order) {
        double peak = 0.0;  // the channel's largest persistent statistic over the window
        for (const auto& fa : r.false_alarms)
          if (fa.channel == ch) peak = fa.peak_statistic;
        res.false_alarms.push_back({ch, counts[ch], peak});
      }
      res.status_reason += "; label " + w->label + " at " + common::FormatFixed(t_label + l.clock_offset, 3) + " s; " +
                           std::to_string(before) + " alarm(s) before it";
    } else {
      res.faults = r.faults;
      res.false_alarms = r.false_alarms;
    }
    return RecordOf(c, plan, res);
  } catch (const std::exception& e) {
    return ErrorRecord(c, plan, e.what());
  }
}

}  // namespace helisim::campaign
