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

// kinematic: adds to the residuals "<channel>.kin" (fdi/kinematic.h) for each listed channel: the GPS
// position against the GPS velocity, the magnetometer against the gyros (dm/dt = -w x m; gyro_z
// from the same relation as a ramp), the accelerometers against the gyros and the GPS velocity
// (heading from the magnetometer). Without other residuals the bank's default ones come first.
// window, reference and trend: a number (s) for every group, or a map {gps, acc, mag, gyro} of
// numbers (defaults: window 0.1, 2, 1, 2 s; reference 0.1, 4, 2, 2 s; trend 0, 10, 0, 0 s);
// gyro_bias_tau 12 s (the parities that use the gyros report from then on).
void ReadKinematic(common::YamlMap k, const fdi::Bank& bank, fdi::MonitorConfig* c) {
  const char* groups[] = {"gps", "acc", "mag", "gyro"};
  // GPS: one update each (the velocity's integrated noise grows with the window faster than
  // averaging takes off the position's); IMU and magnetometer: longer, to average their noise
  const double def_window[] = {0.1, 2.0, 1.0, 2.0}, def_reference[] = {0.1, 4.0, 2.0, 2.0};
  const double def_trend[] = {0.0, 10.0, 0.0, 0.0};
  double window[4], reference[4], trend[4];
  auto per_group = [&](const char* key, const double* def, double* out) {
    for (int g = 0; g < 4; ++g) out[g] = def[g];
    if (!k.Has(key)) return;
    const double lo = def == def_trend ? 0.0 : 1e-3;
    if (k.IsScalar(key)) {
      const double v = k.Number(key, def[0], lo, 1e4, "s");
      for (int g = 0; g < 4; ++g) out[g] = v;
    } else {
      common::YamlMap w = k.Map(key);
      for (int g = 0; g < 4; ++g) out[g] = w.Number(groups[g], def[g], lo, 1e4, "s");
      w.Finish();
    }
  };
  per_group("window", def_window, window);
  per_group("reference", def_reference, reference);
  per_group("trend", def_trend, trend);
  fdi::KinematicParams p;
  p.gyro_bias_tau_s = k.Number("gyro_bias_tau", 12.0, 1e-3, 1e6, "s");
  p.latency_s = k.Number("latency", p.latency_s, 0.0, 10.0, "s");
  p.declination = k.Number("declination", p.declination, -M_PI, M_PI, "rad");
  p.step_ratio = k.Number("step_ratio", p.step_ratio, 1.0, 1e3);
  p.ramp_ratio = k.Number("ramp_ratio", p.ramp_ratio, 1.0, 1e3);
  const std::vector<std::string> channels = k.StringList("channels");
  if (c->residuals.empty())
    for (const auto& model : bank.models)
      for (const auto& o : model.outputs) {
        fdi::ResidualSpec one;
        one.channel = o;
        c->residuals.push_back(one);
      }
  for (const auto& ch : channels) {
    fdi::ResidualSpec spec;
    spec.channel = ch + ".kin";
    spec.kinematic = p;
    const char axis = ch.empty() ? '?' : ch.back();
    const int comp = axis == 'x' ? 0 : axis == 'y' ? 1 : axis == 'z' ? 2 : -1;
    const std::string group = ch.size() > 2 ? ch.substr(0, ch.size() - 2) : ch;
    const bool known = comp >= 0 && (group == "gps" || group == "mag" || group == "acc" || ch == "gyro_z");
    if (!known) k.Fail("channels", "'" + ch + "' has no kinematic residual (gps_x..z, acc_x..z, mag_x..z, gyro_z)");
    const int g = group == "gps" ? 0 : group == "acc" ? 1 : group == "mag" ? 2 : 3;
    spec.kinematic.window_s = window[g];
    spec.kinematic.reference_s = reference[g];
    spec.kinematic.trend_s = trend[g];
    if (group == "gps") {
      spec.kinematic.relation = fdi::KinematicRelation::kPositionVelocity;
      spec.outputs = {ch, std::string("gps_v") + axis};
      spec.clock = ch;
    } else if (group == "mag" || group == "gyro") {
      spec.kinematic.relation = fdi::KinematicRelation::kVectorRotation;
      spec.kinematic.component = comp;
      spec.kinematic.gyro = group == "gyro";
      spec.outputs = {"mag_x", "mag_y", "mag_z", "gyro_x", "gyro_y", "gyro_z"};
      spec.clock = "mag_x";  // at the magnetometer's rate
    } else {
      spec.kinematic.relation = fdi::KinematicRelation::kSpecificForce;
      spec.kinematic.component = comp;
      spec.outputs = {"acc_x",  "acc_y",  "acc_z",  "gyro_x", "gyro_y", "gyro_z",
                      "gps_vx", "gps_vy", "gps_vz", "mag_x",  "mag_y"};
      spec.clock = "gps_x";  // at the velocity's rate
    }
    for (const auto& r : c->residuals)
      if (r.channel == spec.channel) k.Fail("channels", "'" + ch + "' is listed twice");
    c->residuals.push_back(spec);
  }
  k.Finish();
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
  if (m.Has("kinematic")) ReadKinematic(m.Map("kinematic"), f.bank, &c);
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
