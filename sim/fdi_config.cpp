#include "sim/fdi_config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>

#include "common/controls.h"
#include "fdi/io/model_io.h"
#include "fdi/io/threshold_io.h"
#include "sensors/measurement.h"
#include "sim/errors.h"

namespace helisim::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kMinCollapseSamples = 30;

fdi::DetectorParams ReadDetector(common::YamlMap m, const fdi::DetectorParams& def) {
  fdi::DetectorParams d = def;
  d.type = fdi::ParseDetectorType(m.Choice("type", fdi::DetectorTypeName(def.type), {"threshold", "cusum", "glr"}));
  d.persistence = static_cast<int>(m.Integer("persistence", def.persistence, 1, 100000));
  d.cusum_drift = m.Number("cusum_drift", def.cusum_drift, 0.0, 1e6);
  d.glr_window = static_cast<int>(m.Integer("glr_window", def.glr_window, 1, 100000));
  m.Finish();
  return d;
}

bool SameDetector(const fdi::DetectorParams& a, const fdi::DetectorParams& b) {
  return a.type == b.type && a.persistence == b.persistence && a.cusum_drift == b.cusum_drift &&
         a.glr_window == b.glr_window;
}

std::string DetectorText(const fdi::DetectorParams& d) {
  return fdi::DetectorTypeName(d.type) + " (persistence " + std::to_string(d.persistence) + ", cusum_drift " +
         common::FormatDouble(d.cusum_drift) + ", glr_window " + std::to_string(d.glr_window) + ")";
}

}  // namespace

fdi::Bank CachedModelOrBankFile(const std::string& path) {
  struct Entry {
    std::filesystem::file_time_type mtime;
    std::uintmax_t size = 0;
    fdi::Bank bank;
  };
  static std::mutex mutex;
  static std::map<std::string, Entry> cache;
  std::error_code ec;
  const std::string key = std::filesystem::absolute(path, ec).lexically_normal().string();
  const auto mtime = std::filesystem::last_write_time(path, ec);
  const bool stamped = !ec;
  const auto size = stamped ? std::filesystem::file_size(path, ec) : 0;
  if (stamped && !ec) {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(key);
    if (it != cache.end() && it->second.mtime == mtime && it->second.size == size) return it->second.bank;
  }
  fdi::Bank bank = fdi::ReadModelOrBankFile(path);  // outside the lock: threads parse different files at once
  if (stamped && !ec) {
    std::lock_guard<std::mutex> lock(mutex);
    cache[key] = Entry{mtime, size, bank};
  }
  return bank;
}

void ApplyThresholdFile(const std::string& path, bool explicit_detector, fdi::MonitorConfig* config) {
  const fdi::ThresholdFile file = fdi::ReadThresholdFile(path);
  if (explicit_detector && !SameDetector(file.detector, config->detector))
    throw ScenarioError(path + ": the thresholds were calibrated for the detector " + DetectorText(file.detector) +
                        ", but the configuration asks for " + DetectorText(config->detector) +
                        ". Calibrate again with this detector, or drop fdi.detector to use the file's.");
  if (file.structure != config->structure)
    throw ScenarioError(path + ": the thresholds were calibrated for the " + fdi::BankStructureName(file.structure) +
                        " structure, but the configuration asks for " + fdi::BankStructureName(config->structure));
  config->detector = file.detector;
  config->thresholds = file.thresholds;
}

void ReadFdiSection(common::YamlMap m, double sample_dt, FdiSection* out, const fdi::Bank* bank_override) {
  FdiSection& f = *out;
  f.enabled = true;
  if (bank_override) {
    f.bank = *bank_override;
  } else {
    f.bank_file = m.Resolve(m.RequiredString("bank"));
    try {
      f.bank = CachedModelOrBankFile(f.bank_file);
    } catch (const fdi::InputError& e) {
      m.Fail("bank", std::string("cannot read the bank file: ") + e.what());
    }
  }
  fdi::MonitorConfig& c = f.monitor;
  c.structure = fdi::ParseBankStructure(m.Choice("structure", "dedicated", {"dedicated", "global", "generalized"}));
  // the detector is the user's when the file or an override (a campaign parameter) gives it
  const bool explicit_detector = m.Has("detector") || m.Overridden("detector");
  c.detector = ReadDetector(m.Map("detector"), c.detector);
  c.warmup_s = m.Number("warmup", c.warmup_s, 0.0, 1e6, "s");
  c.clear_s = m.Number("clear", c.clear_s, 0.0, 1e6, "s");
  // smoothing: s of moving average for the default residuals (one per bank output), converted to
  // samples of each output's model
  // collapse_window: s; adds to every default residual "<channel>" its frozen-sensor twin
  // "<channel>.flat" (fdi::ResidualSpec::collapse) averaged over that window
  const double smoothing_s = m.Number("smoothing", 0.0, 0.0, 1e4, "s");
  const double collapse_s = m.Number("collapse_window", 0.0, 0.0, 1e4, "s");
  // collapse_of: what the .flat residuals average (fdi::CollapseSignal)
  const fdi::CollapseSignal collapse_of =
      fdi::ParseCollapseSignal(m.Choice("collapse_of", "increment", {"increment", "error"}));
  if (m.Has("collapse_of") && !(collapse_s > 0.0)) m.Fail("collapse_of", "needs collapse_window > 0");
  for (const char* key : {"smoothing", "collapse_window", "collapse_of"})
    if (m.Has(key) && m.Has("residuals"))
      m.Fail(key,
             "applies to the default residuals; with residuals: give each its own smoothing (samples) and collapse");
  if ((smoothing_s > 0.0 || collapse_s > 0.0) && c.structure == fdi::BankStructure::kDedicated) {
    auto samples = [](double s, double dt) { return std::max(1, static_cast<int>(std::lround(s / dt))); };
    for (const auto& model : f.bank.models)
      for (const auto& o : model.outputs) {
        fdi::ResidualSpec spec;
        spec.channel = o;
        spec.smoothing = samples(smoothing_s, model.dt);
        c.residuals.push_back(spec);
      }
    if (collapse_s > 0.0)
      for (const auto& model : f.bank.models)
        for (const auto& o : model.outputs) {
          fdi::ResidualSpec spec;
          spec.channel = o + fdi::kCollapseSuffix;
          spec.outputs = {o};
          // at least kMinCollapseSamples samples: a slow sensor (GPS at 10 Hz) needs a longer window
          spec.smoothing = std::max(kMinCollapseSamples, samples(collapse_s, model.dt));
          spec.collapse = true;
          spec.collapse_of = collapse_of;
          c.residuals.push_back(spec);
        }
  } else if (smoothing_s > 0.0 || collapse_s > 0.0) {
    m.Fail(m.Has("smoothing") ? "smoothing" : "collapse_window",
           "applies to the dedicated structure's default residuals");
  }
  for (common::YamlMap r : m.MapList("residuals")) {
    fdi::ResidualSpec spec;
    spec.channel = r.RequiredString("channel");
    spec.smoothing = static_cast<int>(r.Integer("smoothing", 1, 1, 100000));
    if (r.Has("weights")) spec.weights = r.NumberList("weights", {}, 1, 0.0, 1e300);
    if (r.Has("outputs")) spec.outputs = r.StringList("outputs");
    spec.collapse = r.Bool("collapse", false);
    spec.collapse_of = fdi::ParseCollapseSignal(r.Choice("collapse_of", "increment", {"increment", "error"}));
    if (r.Has("collapse_of") && !spec.collapse) r.Fail("collapse_of", "needs collapse: true");
    if (!spec.weights.empty() && spec.weights.size() != (spec.outputs.empty() ? 1 : spec.outputs.size()))
      r.Fail("weights",
             "needs one weight per output (" + std::to_string(spec.outputs.empty() ? 1 : spec.outputs.size()) + ")");
    r.Finish();
    c.residuals.push_back(spec);
  }
  {
    common::YamlMap e = m.Map("envelope");
    c.envelope.enabled = e.Bool("enabled", true);
    c.envelope.max_horizontal_speed =
        e.Number("max_horizontal_speed", c.envelope.max_horizontal_speed, 0.0, 1e3, "m/s");
    c.envelope.max_vertical_speed = e.Number("max_vertical_speed", c.envelope.max_vertical_speed, 0.0, 1e3, "m/s");
    c.envelope.max_pitch = e.Number("max_pitch_deg", c.envelope.max_pitch / kDeg, 0.0, 90.0, "deg") * kDeg;
    c.envelope.max_roll = e.Number("max_roll_deg", c.envelope.max_roll / kDeg, 0.0, 180.0, "deg") * kDeg;
    f.envelope_from_truth = e.Choice("source", "navigation", {"navigation", "truth"}) == "truth";
    e.Finish();
  }
  if (m.Has("thresholds")) {
    if (m.IsScalar("thresholds")) {
      f.thresholds_file = m.Resolve(m.String("thresholds", ""));
      try {
        ApplyThresholdFile(f.thresholds_file, explicit_detector, &c);
      } catch (const fdi::InputError& e) {
        m.Fail("thresholds", std::string("cannot read the thresholds file: ") + e.what());
      } catch (const ScenarioError& e) {
        m.Fail("thresholds", e.what());
      }
    } else {
      common::YamlMap t = m.Map("thresholds");
      for (const std::string& ch : t.Keys()) {
        fdi::ChannelThreshold th;
        th.channel = ch;
        th.threshold = t.Number(ch, 1.0, 1e-300, 1e300);
        c.thresholds.push_back(th);
      }
      t.Finish();
    }
  }
  {
    common::YamlMap r = m.Map("reconfiguration");
    f.reconfigure = r.Bool("enabled", false);
    if (f.reconfigure || r.Has("model")) {
      f.reconfiguration_model_file = r.Resolve(r.RequiredString("model"));
      try {
        f.reconfiguration_model = fdi::ReadModelFile(f.reconfiguration_model_file);
        fdi::GeneralizedObservers probe(f.reconfiguration_model);
      } catch (const fdi::InputError& e) {
        r.Fail("model", std::string("cannot use this model for reconfiguration: ") + e.what());
      }
    }
    r.Finish();
  }
  m.Finish();

  // the loop feeds the bank from the log's channels: every output must be a sensor channel and every
  // input one of the four controls
  std::string controls;
  for (const char* name : common::kControlNames) controls += (controls.empty() ? "" : ", ") + std::string(name);
  for (const auto& model : f.bank.models) {
    for (const auto& in : model.inputs)
      if (!common::ControlIndex(in) && !bank_override)
        m.Fail("bank", "model input '" + in + "' is not a control of the simulator (" + controls + ")");
    for (const auto& o : model.outputs) {
      if (!sensors::ParseChannel(o) && !bank_override)
        m.Fail("bank", "model output '" + o + "' is not a sensor channel of the simulator");
    }
  }
  try {
    fdi::FdiMonitor probe(f.bank, c, sample_dt);
  } catch (const fdi::InputError& e) {
    m.FailHere(std::string("the monitor cannot be built from this configuration: ") + e.what());
  }
}

FdiSection LoadFdiConfigFile(const std::string& path, const fdi::Bank& bank, double sample_dt,
                             bool* explicit_detector) {
  common::YamlMap m = common::YamlMap::LoadFile(path);
  if (explicit_detector) *explicit_detector = m.Has("detector");
  FdiSection f;
  if (m.Has("bank")) m.Fail("bank", "the bank comes from the command line in helisim fdi; remove this key");
  ReadFdiSection(m, sample_dt, &f, &bank);
  return f;
}

}  // namespace helisim::sim
