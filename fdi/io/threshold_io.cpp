#include "fdi/io/threshold_io.h"

#include <cmath>
#include <limits>
#include <optional>
#include <set>

#include <yaml-cpp/yaml.h>

#include "common/file.h"
#include "common/yaml.h"
#include "fdi/io/model_io.h"

namespace helisim::fdi {
namespace {

bool Finite(double v) { return std::isfinite(v); }

constexpr long kMaxLong = std::numeric_limits<long>::max();

// A required number that must satisfy ok(v), else "must be <what>".
template <class F>
double Checked(common::YamlMap& m, const char* key, F ok, const char* what) {
  const double v = m.AnyNumber(key);
  if (!ok(v)) m.Fail(key, std::string("must be ") + what);
  return v;
}

ThresholdFile Thresholds(common::YamlMap& root) {
  root.CheckKeys(
      {"format_version", "structure", "detector", "false_alarms_per_hour", "margin", "hours", "runs", "channels"},
      {"min_tail_events"});
  ThresholdFile f;
  const long version = root.RequiredInteger("format_version", std::numeric_limits<long>::min(), kMaxLong);
  if (version != kThresholdFormatVersion)
    root.Fail("format_version", "version " + std::to_string(version) + " not supported (expected " +
                                    std::to_string(kThresholdFormatVersion) + ")");
  try {
    f.structure = ParseBankStructure(root.RequiredString("structure"));
  } catch (const MonitorConfigError& e) {
    root.Fail("structure", e.what());
  }
  common::YamlMap det = root.Map("detector");
  det.CheckKeys({"type", "persistence", "cusum_drift", "glr_window"});
  try {
    f.detector.type = ParseDetectorType(det.RequiredString("type"));
  } catch (const MonitorConfigError& e) {
    det.Fail("type", e.what());
  }
  f.detector.persistence = static_cast<int>(det.RequiredInteger("persistence", 1, 1000000));
  f.detector.cusum_drift = Checked(
      det, "cusum_drift", [](double v) { return v >= 0.0 && Finite(v); }, "finite and >= 0");
  f.detector.glr_window = static_cast<int>(det.RequiredInteger("glr_window", 1, 1000000));

  CalibrationReport& rep = f.report;
  rep.options.false_alarms_per_hour = Checked(
      root, "false_alarms_per_hour", [](double v) { return v > 0.0 && Finite(v); }, "finite and > 0");
  rep.options.margin = Checked(
      root, "margin", [](double v) { return v >= 1.0 && Finite(v); }, "finite and >= 1");
  if (root.Has("min_tail_events"))
    rep.options.min_tail_events = Checked(
        root, "min_tail_events", [](double v) { return v > 0.0 && Finite(v); }, "finite and > 0");
  rep.hours = Checked(
      root, "hours", [](double v) { return v >= 0.0 && Finite(v); }, "finite and >= 0");
  rep.runs = root.RequiredInteger("runs", 0, kMaxLong);

  if (!root.IsList("channels")) root.Fail("channels", "expected a non-empty list of channels");
  std::vector<common::YamlMap> chans = root.MapList("channels");
  if (chans.empty()) root.Fail("channels", "expected a non-empty list of channels");
  std::set<std::string> seen;
  std::vector<std::optional<CollapseSignal>> signals;
  bool any_signal = false;
  for (common::YamlMap& c : chans) {
    c.CheckKeys({"channel", "threshold", "level", "method", "mean", "stddev", "max_statistic", "crossings_at_threshold",
                 "expected_per_hour"},
                {"collapse_of"});
    ChannelCalibration cc;
    cc.channel = c.RequiredString("channel");
    if (cc.channel.empty()) c.Fail("channel", "must not be empty");
    if (!seen.insert(cc.channel).second) c.Fail("channel", "channel '" + cc.channel + "' appears twice");
    cc.threshold = Checked(
        c, "threshold", [](double v) { return v > 0.0; }, "> 0");
    cc.level = Checked(
        c, "level", [](double v) { return v >= 0.0; }, ">= 0");
    cc.method = c.RequiredString("method");
    if (cc.method != "empirical" && cc.method != "tail")
      c.Fail("method", "'" + cc.method + "' is not one of empirical, tail");
    cc.mean = Checked(c, "mean", Finite, "finite");
    cc.stddev = Checked(
        c, "stddev", [](double v) { return v >= 0.0 && Finite(v); }, "finite and >= 0");
    cc.max_statistic = Checked(
        c, "max_statistic", [](double v) { return !std::isnan(v); }, "a number");
    cc.crossings_at_threshold = c.RequiredInteger("crossings_at_threshold", 0, kMaxLong);
    cc.expected_per_hour = Checked(
        c, "expected_per_hour", [](double v) { return v >= 0.0 && Finite(v); }, "finite and >= 0");
    // collapse residuals: the signal they were calibrated on (see the legacy rule below)
    std::optional<CollapseSignal> signal;
    if (c.Has("collapse_of")) {
      try {
        signal = ParseCollapseSignal(c.RequiredString("collapse_of"));
      } catch (const MonitorConfigError& e) {
        c.Fail("collapse_of", e.what());
      }
      any_signal = true;
    }
    signals.push_back(signal);
    rep.channels.push_back(cc);
  }
  // a file with no collapse_of at all predates the key: its .flat channels (the name every tool gave
  // a collapse residual then) were calibrated on the prediction error
  if (!any_signal)
    for (std::size_t i = 0; i < signals.size(); ++i)
      if (IsCollapseResidual(rep.channels[i].channel)) signals[i] = CollapseSignal::kPredictionError;
  f.thresholds = ThresholdCalibrator::Thresholds(rep);
  for (std::size_t i = 0; i < f.thresholds.size(); ++i) f.thresholds[i].collapse_of = signals[i];
  return f;
}

}  // namespace

std::string ThresholdsToYaml(const CalibrationReport& report, const MonitorConfig& config) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "format_version" << YAML::Value << kThresholdFormatVersion;
  out << YAML::Key << "structure" << YAML::Value << BankStructureName(config.structure);
  out << YAML::Key << "detector" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "type" << YAML::Value << DetectorTypeName(config.detector.type);
  out << YAML::Key << "persistence" << YAML::Value << config.detector.persistence;
  out << YAML::Key << "cusum_drift" << YAML::Value << common::FormatDouble(config.detector.cusum_drift);
  out << YAML::Key << "glr_window" << YAML::Value << config.detector.glr_window;
  out << YAML::EndMap;
  out << YAML::Key << "false_alarms_per_hour" << YAML::Value
      << common::FormatDouble(report.options.false_alarms_per_hour);
  out << YAML::Key << "margin" << YAML::Value << common::FormatDouble(report.options.margin);
  out << YAML::Key << "min_tail_events" << YAML::Value << common::FormatDouble(report.options.min_tail_events);
  out << YAML::Key << "hours" << YAML::Value << common::FormatDouble(report.hours);
  out << YAML::Key << "runs" << YAML::Value << report.runs;
  out << YAML::Key << "channels" << YAML::Value << YAML::Block << YAML::BeginSeq;
  auto collapse_of = [&](const std::string& channel) -> const ResidualSpec* {
    for (const auto& spec : config.residuals)
      if (spec.channel == channel && spec.collapse) return &spec;
    return nullptr;
  };
  for (const auto& c : report.channels) {
    out << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "channel" << YAML::Value << YAML::DoubleQuoted << c.channel;
    out << YAML::Key << "threshold" << YAML::Value << common::FormatDouble(c.threshold);
    out << YAML::Key << "level" << YAML::Value << common::FormatDouble(c.level);
    out << YAML::Key << "method" << YAML::Value << c.method;
    out << YAML::Key << "mean" << YAML::Value << common::FormatDouble(c.mean);
    out << YAML::Key << "stddev" << YAML::Value << common::FormatDouble(c.stddev);
    out << YAML::Key << "max_statistic" << YAML::Value << common::FormatDouble(c.max_statistic);
    out << YAML::Key << "crossings_at_threshold" << YAML::Value << c.crossings_at_threshold;
    out << YAML::Key << "expected_per_hour" << YAML::Value << common::FormatDouble(c.expected_per_hour);
    if (const ResidualSpec* spec = collapse_of(c.channel))
      out << YAML::Key << "collapse_of" << YAML::Value << CollapseSignalName(spec->collapse_of);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

void WriteThresholdFile(const std::string& path, const CalibrationReport& report, const MonitorConfig& config) {
  try {
    common::WriteFileAtomic(path, ThresholdsToYaml(report, config));
  } catch (const common::OutputError& e) {
    throw ThresholdFileError(e.what());
  }
}

ThresholdFile ThresholdsFromYaml(const std::string& text, const std::string& origin) {
  return common::RethrowAs<ThresholdFileError>([&] {
    common::YamlMap root = common::YamlMap::LoadDocument(text, origin);
    return Thresholds(root);
  });
}

ThresholdFile ReadThresholdFile(const std::string& path) {
  const std::string text =
      common::RethrowAs<ThresholdFileError>([&] { return common::ReadWholeFile(path, "thresholds file"); });
  return ThresholdsFromYaml(text, path);
}

}  // namespace helisim::fdi
