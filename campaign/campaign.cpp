#include "campaign/campaign.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "campaign/log_campaign.h"
#include "sensors/faults.h"
#include "sensors/measurement.h"
#include "sensors/rng.h"
#include "sim/errors.h"

namespace helisim::campaign {
namespace {

const std::map<std::string, std::string>& MagnitudeKeys() {
  static const std::map<std::string, std::string> k = {
      {"stuck", "value"}, {"drift", "offset"}, {"multiplicative", "factor"},
      {"noise", "sigma"}, {"spikes", "size"},  {"intermittent", "rate"},
      {"delay", "delay"}};
  return k;
}

// The seed of sample s of a stream ("run", "calibration"); 63 bits: a scenario seed is a
// non-negative YAML integer.
uint64_t RunSeed(uint64_t campaign_seed, const std::string& stream, long sample) {
  return DeriveSeed(campaign_seed, stream + "." + std::to_string(sample)) >> 1;
}

ParameterDistribution ReadParameter(common::YamlMap& params, const std::string& key) {
  ParameterDistribution p;
  p.key_path = key;
  p.where = params.Location(key);
  if (params.IsScalar(key) || params.IsList(key)) {
    // a plain value: fixed (a list given directly is a fixed list value, e.g. a vector)
    p.kind = DistributionKind::kFixed;
    p.values.push_back(params.ValueText(key));
    return p;
  }
  common::YamlMap m = params.Map(key);
  const std::string dist = m.Choice("dist", "", {"fixed", "uniform", "normal", "log_uniform", "choice", "list"});
  if (dist == "fixed") {
    p.kind = DistributionKind::kFixed;
    p.values.push_back(m.ValueText("value"));
  } else if (dist == "uniform" || dist == "log_uniform") {
    p.kind = dist == "uniform" ? DistributionKind::kUniform : DistributionKind::kLogUniform;
    const double lo = dist == "uniform" ? -1e12 : 1e-300;
    p.a = m.RequiredNumber("min", lo, 1e12);
    p.b = m.RequiredNumber("max", lo, 1e12);
    if (!(p.b >= p.a)) m.Fail("max", "Violated constraint: max >= min (" + common::FormatDouble(p.a) + ")");
  } else if (dist == "normal") {
    p.kind = DistributionKind::kNormal;
    p.a = m.RequiredNumber("mean", -1e12, 1e12);
    p.b = m.RequiredNumber("stddev", 0.0, 1e12);
    p.lo = m.Number("min", p.lo, -std::numeric_limits<double>::infinity(), 1e12);
    p.hi = m.Number("max", p.hi, -1e12, std::numeric_limits<double>::infinity());
    if (!(p.hi > p.lo)) m.Fail("max", "Violated constraint: max > min");
    // the truncation window must hold some mass, or resampling would not end
    if (p.a + 6 * p.b < p.lo || p.a - 6 * p.b > p.hi)
      m.Fail("mean", "the truncation window [min, max] lies more than 6 standard deviations from the mean");
  } else {
    p.kind = dist == "choice" ? DistributionKind::kChoice : DistributionKind::kList;
    p.values = m.ValueTexts("values", 1);
    if (p.kind == DistributionKind::kChoice && m.Has("weights")) {
      p.weights = m.Numbers("weights", {}, p.values.size(), 0.0, 1e12);
      double sum = 0;
      for (double w : p.weights) sum += w;
      if (!(sum > 0)) m.Fail("weights", "the weights must not all be zero");
    }
  }
  m.Finish();
  return p;
}

FaultTypeSpec ReadFaultType(common::YamlMap m) {
  FaultTypeSpec t;
  t.where = m.Location("type");
  t.type = m.Choice("type", "", sensors::FaultTypeNames());
  t.magnitude_key = MagnitudeKeys().at(t.type);
  if (m.Has("magnitudes")) t.magnitudes = m.NumberList("magnitudes", {}, 1, -1e9, 1e9);
  t.label = m.String("label", t.type);
  if (t.label.empty() || t.label.find_first_of(",\"\n/= ") != std::string::npos)
    m.Fail("label", "a label is a non-empty word without commas, quotes, '/', '=' or spaces");
  for (const std::string& k : m.Keys()) {
    if (k == "type" || k == "magnitudes" || k == "label") continue;
    if (k == "channel" || k == "start" || k == "duration")
      m.Fail(k, "set by the matrix (faults.channels, faults.start, faults.duration)");
    if (k == t.magnitude_key && !t.magnitudes.empty())
      m.Fail(k, "given by magnitudes for every cell; remove one of them");
    std::string text = m.ValueText(k);
    if (k == "reference_from") {
      // relative to the campaign file, handed on as an absolute path
      text = std::filesystem::absolute(m.Resolve(YAML::Load(text).as<std::string>())).lexically_normal().string();
      text = common::FlowText(YAML::Node(text));
    }
    t.fixed.emplace_back(k, text);
  }
  m.Finish();
  return t;
}

std::string CellFaults(const std::string& channel, const FaultTypeSpec& t, std::optional<double> magnitude,
                       double start, std::optional<double> duration) {
  YAML::Node f(YAML::NodeType::Map);
  f["channel"] = channel;
  f["type"] = t.type;
  f["start"] = common::FormatDouble(start);
  if (duration) f["duration"] = common::FormatDouble(*duration);
  for (const auto& [k, v] : t.fixed) f[k] = YAML::Load(v);
  if (magnitude) f[t.magnitude_key] = common::FormatDouble(*magnitude);
  YAML::Node list(YAML::NodeType::Sequence);
  list.push_back(f);
  return common::FlowText(list);
}

std::string NumberText(double v) { return common::FormatDouble(v); }

/// Plans run `sample` of `method` in `cell` (evaluation) or a calibration run.
RunPlan MakePlan(const Campaign& c, long method, long cell, long replicate, long sample, bool calibration, long index) {
  RunPlan p;
  p.index = index;
  p.calibration = calibration;
  p.method = method;
  p.cell = cell;
  p.replicate = replicate;
  p.sample = sample;
  const std::string stream = calibration ? "calibration" : "run";
  p.seed = RunSeed(c.seed, stream, sample);
  if (c.log_base) {
    PlanLogRun(c, &p);  // a window of a log and an onset inside it; no scenario
    return p;
  }
  const bool faulty = !calibration && !c.cells[static_cast<size_t>(cell)].fault_free();
  p.overrides.seed = p.seed;
  p.overrides.duration = c.duration;
  auto& ov = p.overrides.key_paths.values;
  ov.emplace_back("faults", calibration ? std::string("[]") : c.cells[static_cast<size_t>(cell)].faults_yaml);
  // calibrated campaigns set the thresholds in memory: the scenario's own are not even read
  if (c.calibration.enabled) ov.emplace_back("fdi.thresholds", "{}");
  for (const auto& kv : c.methods[static_cast<size_t>(method)].overrides) ov.push_back(kv);
  for (const auto& par : c.parameters) {
    if (par.fault_only() && !faulty) continue;
    const std::string v = SampleParameter(par, c.seed, stream, sample);
    p.values.emplace_back(par.key_path, v);
    ov.emplace_back(par.key_path, v);
  }
  return p;
}

void Validate(Campaign& c) {
  auto load = [&](const RunPlan& plan, const std::string& where, const std::string& what) {
    try {
      return LoadRunScenario(c, plan);
    } catch (const sim::ScenarioError& e) {
      // blame the campaign entry whose key path the scenario's message names, if any
      const std::string msg = e.what();
      for (const auto& par : c.parameters) {
        if (msg.find(" " + par.key_path + " = ") != std::string::npos ||
            msg.find("'" + par.key_path + "'") != std::string::npos) {
          std::string v;
          for (const auto& kv : plan.values)
            if (kv.first == par.key_path) v = kv.second;
          throw sim::ScenarioError(par.where + ": parameters." + par.key_path + " = " + v + ": the scenario '" +
                                   c.scenario_file + "' rejects it: " + msg);
        }
      }
      throw sim::ScenarioError(where + ": " + what + ": the scenario '" + c.scenario_file + "' rejects it: " + msg);
    }
  };
  // a fault run first when there is one (the faults[*] parameters need a fault)
  long first_fault_run = -1;
  if (c.cells.size() > 1) first_fault_run = c.cells[0].runs;
  const long first_run = c.runs_per_method() > 0 ? 0 : -1;
  if (first_run < 0 && !c.calibration.enabled) throw sim::ScenarioError(c.file + ": the campaign has no runs");

  std::string base_text;
  for (size_t m = 0; m < c.methods.size(); ++m) {
    const RunPlan p = first_run >= 0 ? PlanRun(c, static_cast<long>(m) * c.runs_per_method())
                                     : PlanCalibrationRun(c, static_cast<long>(m), 0);
    const sim::Scenario s = load(p, c.methods[m].where, "method " + c.methods[m].name);
    if (c.calibration.enabled && !s.fdi.enabled)
      throw sim::ScenarioError(c.calibration.enabled ? c.file + ": calibration: the scenario has no fdi: section" : "");
    if (m == 0) base_text = s.resolved_yaml;
  }
  for (size_t cell = 1; cell < c.cells.size(); ++cell) {
    long index = 0;
    for (size_t k = 0; k < cell; ++k) index += c.cells[k].runs;
    load(PlanRun(c, index), c.cells[cell].where,
         "fault cell " + c.cells[cell].channel + " " + c.cells[cell].CaseName());
  }
  if (c.calibration.enabled) load(PlanCalibrationRun(c, 0, 0), c.file, "calibration run 0");
  // the extreme values of every distribution
  for (const auto& par : c.parameters) {
    const long run = par.fault_only() ? first_fault_run : first_run;
    if (run < 0) {
      if (par.fault_only())
        throw sim::ScenarioError(par.where + ": parameters." + par.key_path +
                                 ": a faults[*] value needs a fault matrix");
      continue;
    }
    std::vector<std::string> extremes;
    switch (par.kind) {
      case DistributionKind::kUniform:
      case DistributionKind::kLogUniform:
        extremes = {NumberText(par.a), NumberText(par.b)};
        break;
      case DistributionKind::kNormal:
        extremes = {NumberText(std::max(par.lo, std::min(par.hi, par.a)))};
        if (std::isfinite(par.lo)) extremes.push_back(NumberText(par.lo));
        if (std::isfinite(par.hi)) extremes.push_back(NumberText(par.hi));
        break;
      default:
        extremes = par.values;
    }
    for (const auto& v : extremes) {
      RunPlan p = PlanRun(c, run);
      for (auto& kv : p.overrides.key_paths.values)
        if (kv.first == par.key_path) kv.second = v;
      load(p, par.where, "parameters." + par.key_path + " = " + v);
    }
  }
  c.fingerprint = Fnv1a64(c.resolved_yaml + "\n---\n" + base_text);
}

}  // namespace

std::string DistributionKindName(DistributionKind kind) {
  switch (kind) {
    case DistributionKind::kFixed:
      return "fixed";
    case DistributionKind::kUniform:
      return "uniform";
    case DistributionKind::kNormal:
      return "normal";
    case DistributionKind::kLogUniform:
      return "log_uniform";
    case DistributionKind::kChoice:
      return "choice";
    case DistributionKind::kList:
      return "list";
  }
  return "?";
}

std::string CampaignCell::CaseName() const {
  if (fault_free()) return "fault_free";
  return magnitude ? type_label + "=" + common::FormatDouble(*magnitude) : type_label;
}

long Campaign::runs_per_method() const {
  long n = 0;
  for (const auto& c : cells) n += c.runs;
  return n;
}

std::string SampleParameter(const ParameterDistribution& p, uint64_t campaign_seed, const std::string& stream,
                            long sample) {
  Rng rng(DeriveSeed(campaign_seed, "param." + stream + "." + std::to_string(sample) + "." + p.key_path));
  switch (p.kind) {
    case DistributionKind::kFixed:
      return p.values[0];
    case DistributionKind::kUniform:
      return common::FormatDouble(p.a == p.b ? p.a : rng.Uniform(p.a, p.b));
    case DistributionKind::kLogUniform:
      return common::FormatDouble(p.a == p.b ? p.a : std::exp(rng.Uniform(std::log(p.a), std::log(p.b))));
    case DistributionKind::kNormal: {
      // truncated by resampling (the window holds mass, LoadCampaign checks)
      for (int i = 0; i < 100000; ++i) {
        const double v = rng.Normal(p.a, p.b);
        if (v >= p.lo && v <= p.hi) return common::FormatDouble(v);
      }
      return common::FormatDouble(std::max(p.lo, std::min(p.hi, p.a)));
    }
    case DistributionKind::kChoice: {
      const size_t n = p.values.size();
      if (p.weights.empty())
        return p.values[std::min(n - 1, static_cast<size_t>(rng.Uniform() * static_cast<double>(n)))];
      double sum = 0;
      for (double w : p.weights) sum += w;
      const double u = rng.Uniform() * sum;
      double acc = 0;
      for (size_t i = 0; i < n; ++i) {
        acc += p.weights[i];
        if (u < acc) return p.values[i];
      }
      for (size_t i = n; i-- > 0;)
        if (p.weights[i] > 0) return p.values[i];
      return p.values[n - 1];
    }
    case DistributionKind::kList:
      return p.values[static_cast<size_t>(sample) % p.values.size()];
  }
  return p.values.empty() ? "" : p.values[0];
}

Campaign LoadCampaign(const std::string& path) {
  common::YamlMap top = common::YamlMap::LoadFile(path);
  Campaign c;
  c.file = path;
  const long version = top.Integer("format_version", kCampaignFormatVersion, 1, 1000);
  if (version != kCampaignFormatVersion)
    top.Fail("format_version", "this helisim reads campaign format_version " + std::to_string(kCampaignFormatVersion));
  c.name = top.String("name", "campaign");
  const bool log_campaign = top.Has("logs");
  if (log_campaign) {
    // recorded logs instead of a scenario (log_campaign.h)
    for (const char* k : {"scenario", "parameters", "duration", "methods"})
      if (top.Has(k))
        top.Fail(k, "not a key of a log campaign (its base is logs:, one bank: or identify:, and monitor:)");
    c.log_base = ReadLogBase(top);
    ParameterDistribution w;
    w.key_path = "log_window";
    w.values = {""};
    w.where = c.log_base->where;
    c.parameters.push_back(w);
    w.key_path = "faults[0].start";
    c.parameters.push_back(w);
  } else {
    c.scenario_file = top.Resolve(top.RequiredString("scenario"));
  }
  c.seed = static_cast<uint64_t>(top.Integer("seed", 1, 0, std::numeric_limits<long>::max()));
  if (top.Has("duration")) c.duration = top.Number("duration", 0.0, 0.01, 1e6, "s");

  if (!log_campaign) {
    common::YamlMap params = top.Map("parameters");
    std::set<std::string> seen;
    for (const std::string& key : params.Keys()) {
      if (key == "seed" || key == "duration" || key == "faults")
        params.Fail(key, "set by the campaign itself (seed, duration, faults); vary faults[0].<key> instead");
      c.parameters.push_back(ReadParameter(params, key));
    }
    params.Finish();
  }

  // the fault-free cell first, then the matrix
  CampaignCell free_cell;
  free_cell.faults_yaml = "[]";
  free_cell.where = top.Location("fault_free_runs");
  free_cell.runs =
      top.Integer("fault_free_runs", log_campaign ? static_cast<long>(c.log_base->test.size()) : 0, 0, 100000000);
  c.cells.push_back(free_cell);
  if (top.Has("faults")) {
    common::YamlMap f = top.Map("faults");
    const std::vector<std::string> ch_texts = f.ValueTexts("channels", 1);
    for (const auto& t : ch_texts) {
      const std::string ch = YAML::Load(t).as<std::string>();
      if (sensors::ResolveTarget(ch).empty())
        f.Fail("channels", "unknown channel or sensor '" + ch + "' (known: " + sensors::KnownTargetsText() + ")");
      c.channels.push_back(ch);
    }
    double start = 0.0;
    if (!log_campaign) {
      start = f.RequiredNumber("start", 0.0, 1e6, "s");
    } else if (f.Has("start")) {
      // s after each test window's start (default: drawn inside the window)
      c.log_base->onset_where = f.Location("start");
      c.log_base->onset_s = f.Number("start", 0.0, 0.0, 1e6, "s");
    }
    std::optional<double> duration;
    if (f.Has("duration")) duration = f.Number("duration", 0.0, 1e-6, 1e9, "s");
    for (common::YamlMap t : f.MapList("types")) c.types.push_back(ReadFaultType(t));
    if (c.types.empty()) f.FailHere("missing required key 'types' (a list of fault types)");
    {
      std::set<std::string> labels;
      for (const auto& t : c.types)
        if (!labels.insert(t.label).second)
          throw sim::ScenarioError(t.where + ": faults.types: label '" + t.label +
                                   "' appears twice (give each a label:)");
    }
    const long per_cell = f.Integer("runs_per_cell", 1, 1, 100000000);
    for (const auto& ch : c.channels) {
      for (const auto& t : c.types) {
        std::vector<std::optional<double>> mags;
        if (t.magnitudes.empty()) mags.push_back(std::nullopt);
        for (double m : t.magnitudes) mags.emplace_back(m);
        for (const auto& m : mags) {
          CampaignCell cell;
          cell.channel = ch;
          cell.type_label = t.label;
          cell.magnitude = m;
          cell.runs = per_cell;
          cell.faults_yaml = CellFaults(ch, t, m, start, duration);
          cell.where = t.where;
          c.cells.push_back(cell);
        }
      }
    }
    f.Finish();
  }

  if (log_campaign) {
    // labelled events in the logs: one cell per label, one run per events window
    std::vector<std::string> labels;
    for (const auto& w : c.log_base->events)
      if (std::find(labels.begin(), labels.end(), w.label) == labels.end()) labels.push_back(w.label);
    for (const auto& lab : labels) {
      CampaignCell cell;
      cell.channel = lab;
      cell.type_label = "event";
      cell.faults_yaml = "[]";
      cell.where = c.log_base->where;
      for (const auto& w : c.log_base->events) cell.runs += w.label == lab ? 1 : 0;
      c.cells.push_back(cell);
    }
  }
  if (top.Has("calibration")) {
    common::YamlMap m = top.Map("calibration");
    c.calibration.enabled = true;
    if (log_campaign) {
      if (m.Has("runs")) m.Fail("runs", "a log campaign has one calibration run per logs.calibration window");
      if (c.log_base->calibration.empty()) m.FailHere("calibration: needs logs.calibration windows");
    }
    c.calibration.runs =
        log_campaign ? static_cast<long>(c.log_base->calibration.size()) : m.Integer("runs", 10, 1, 100000000);
    c.calibration.false_alarms_per_hour = m.Number("false_alarms_per_hour", 1.0, 1e-9, 1e9, "1/h");
    c.calibration.margin = m.Number("margin", 1.2, 1.0, 100.0);
    c.calibration.min_tail_events = m.Number("min_tail_events", 5.0, 0.0, 1e9);
    m.Finish();
  }

  for (common::YamlMap m : top.MapList("methods")) {
    CampaignMethod meth;
    meth.where = m.Location("name");
    meth.name = m.RequiredString("name");
    if (meth.name.empty() || meth.name.find_first_of(",\"\n") != std::string::npos)
      m.Fail("name", "a method name is non-empty, without commas or quotes");
    for (const auto& other : c.methods)
      if (other.name == meth.name) m.Fail("name", "two methods have this name");
    if (m.Has("bank")) {
      const std::string bank = m.Resolve(m.RequiredString("bank"));
      meth.overrides.emplace_back(
          "fdi.bank", common::FlowText(YAML::Node(std::filesystem::absolute(bank).lexically_normal().string())));
    }
    common::YamlMap set = m.Map("set");
    for (const std::string& k : set.Keys()) {
      if (k == "fdi.bank" && m.Has("bank")) set.Fail(k, "given twice (bank: and set:)");
      meth.overrides.emplace_back(k, set.ValueText(k));
    }
    set.Finish();
    m.Finish();
    c.methods.push_back(meth);
  }
  if (c.methods.empty()) {
    CampaignMethod def;
    def.name = "default";
    def.where = path;
    c.methods.push_back(def);
  }

  {
    common::YamlMap o = top.Map("outputs");
    c.outputs.plots = o.Bool("plots", true);
    c.outputs.table5 = o.Bool("table5", c.methods.size() > 1);
    c.outputs.residuals = o.Bool("residuals", false);
    c.outputs.histogram_bins = static_cast<int>(o.Integer("histogram_bins", 20, 1, 1000));
    o.Finish();
  }
  top.Finish();
  c.resolved_yaml = top.ResolvedText();

  // seeds of evaluation and calibration runs never coincide (distinct streams; checked anyway)
  {
    std::set<uint64_t> eval;
    for (long s = 0; s < c.runs_per_method(); ++s) eval.insert(RunSeed(c.seed, "run", s));
    for (long i = 0; i < (c.calibration.enabled ? c.calibration.runs : 0); ++i)
      if (eval.count(RunSeed(c.seed, "calibration", i)))
        top.Fail("seed", "a calibration seed equals an evaluation seed; choose another campaign seed");
  }
  if (log_campaign) {
    // the logs are part of the campaign: their sizes enter the fingerprint
    std::string sizes;
    for (const auto& f : c.log_base->files) {
      std::error_code ec;
      sizes += f.path + "=" +
               std::to_string(std::filesystem::is_directory(f.path) ? 0 : std::filesystem::file_size(f.path, ec)) +
               "\n";
    }
    c.fingerprint = Fnv1a64(c.resolved_yaml + "\n---\n" + sizes);
    ValidateLogCampaign(c);
    return c;
  }
  Validate(c);
  return c;
}

RunPlan PlanRun(const Campaign& c, long index) {
  const long per = c.runs_per_method();
  if (index < 0 || index >= c.total_runs())
    throw sim::UsageError("run " + std::to_string(index) + " is not in the campaign (runs 0 to " +
                          std::to_string(c.total_runs() - 1) + ")");
  const long method = index / per;
  long sample = index % per;
  long cell = 0;
  long rest = sample;
  while (rest >= c.cells[static_cast<size_t>(cell)].runs) {
    rest -= c.cells[static_cast<size_t>(cell)].runs;
    ++cell;
  }
  return MakePlan(c, method, cell, rest, sample, false, index);
}

RunPlan PlanCalibrationRun(const Campaign& c, long method, long index) {
  if (!c.calibration.enabled || index < 0 || index >= c.calibration.runs || method < 0 ||
      method >= static_cast<long>(c.methods.size()))
    throw sim::UsageError("calibration run " + std::to_string(index) + " of method " + std::to_string(method) +
                          " is not in the campaign");
  return MakePlan(c, method, 0, index, index, true, index);
}

sim::Scenario LoadRunScenario(const Campaign& c, const RunPlan& plan) {
  if (c.log_base) throw sim::UsageError(c.file + ": a log campaign has no scenario (its runs are windows of logs)");
  return sim::LoadScenario(c.scenario_file, plan.overrides);
}

std::vector<long> ShareOf(const std::vector<long>& pending, int rank, int size) {
  std::vector<long> out;
  for (size_t k = 0; k < pending.size(); ++k)
    if (static_cast<int>(k % static_cast<size_t>(size)) == rank) out.push_back(pending[k]);
  return out;
}

}  // namespace helisim::campaign
