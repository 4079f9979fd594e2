#include "fdi/io/threshold_io.h"

#include <cmath>
#include <set>

#include <yaml-cpp/yaml.h>

#include "common/strict_yaml.h"
#include "fdi/io/model_io.h"

namespace helisim::fdi {
namespace {

using Reader = common::StrictYamlReader<ThresholdFileError>;

bool Finite(double v) { return std::isfinite(v); }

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
  common::WriteWholeFile<ThresholdFileError>(ThresholdsToYaml(report, config), path);
}

ThresholdFile ThresholdsFromYaml(const std::string& text, const std::string& origin) {
  YAML::Node root = common::ParseStrictYaml<ThresholdFileError>(text, origin);
  Reader r(origin);
  r.CheckKeys(
      root, "",
      {"format_version", "structure", "detector", "false_alarms_per_hour", "margin", "hours", "runs", "channels"},
      {"min_tail_events"});
  ThresholdFile f;
  const long version = r.Long(root["format_version"], "format_version");
  if (version != kThresholdFormatVersion)
    r.Fail(root["format_version"], "format_version",
           "version " + std::to_string(version) + " not supported (expected " +
               std::to_string(kThresholdFormatVersion) + ")");
  try {
    f.structure = ParseBankStructure(r.String(root["structure"], "structure"));
  } catch (const MonitorConfigError& e) {
    r.Fail(root["structure"], "structure", e.what());
  }
  const YAML::Node det = root["detector"];
  r.CheckKeys(det, "detector", {"type", "persistence", "cusum_drift", "glr_window"});
  try {
    f.detector.type = ParseDetectorType(r.String(det["type"], "detector.type"));
  } catch (const MonitorConfigError& e) {
    r.Fail(det["type"], "detector.type", e.what());
  }
  const long pers = r.Long(det["persistence"], "detector.persistence");
  if (pers < 1 || pers > 1000000) r.Fail(det["persistence"], "detector.persistence", "must be >= 1");
  f.detector.persistence = static_cast<int>(pers);
  f.detector.cusum_drift = r.Checked(
      det["cusum_drift"], "detector.cusum_drift", [](double v) { return v >= 0.0 && Finite(v); }, "finite and >= 0");
  const long win = r.Long(det["glr_window"], "detector.glr_window");
  if (win < 1 || win > 1000000) r.Fail(det["glr_window"], "detector.glr_window", "must be >= 1");
  f.detector.glr_window = static_cast<int>(win);

  CalibrationReport& rep = f.report;
  rep.options.false_alarms_per_hour = r.Checked(
      root["false_alarms_per_hour"], "false_alarms_per_hour", [](double v) { return v > 0.0 && Finite(v); },
      "finite and > 0");
  rep.options.margin = r.Checked(
      root["margin"], "margin", [](double v) { return v >= 1.0 && Finite(v); }, "finite and >= 1");
  if (root["min_tail_events"])
    rep.options.min_tail_events = r.Checked(
        root["min_tail_events"], "min_tail_events", [](double v) { return v > 0.0 && Finite(v); }, "finite and > 0");
  rep.hours = r.Checked(
      root["hours"], "hours", [](double v) { return v >= 0.0 && Finite(v); }, "finite and >= 0");
  rep.runs = r.Long(root["runs"], "runs");
  if (rep.runs < 0) r.Fail(root["runs"], "runs", "must be >= 0");

  const YAML::Node chans = root["channels"];
  if (!chans.IsSequence() || chans.size() == 0) r.Fail(chans, "channels", "expected a non-empty list of channels");
  std::set<std::string> seen;
  std::vector<std::optional<CollapseSignal>> signals;
  bool any_signal = false;
  for (std::size_t i = 0; i < chans.size(); ++i) {
    const std::string p = "channels[" + std::to_string(i) + "]";
    const YAML::Node c = chans[i];
    r.CheckKeys(c, p,
                {"channel", "threshold", "level", "method", "mean", "stddev", "max_statistic", "crossings_at_threshold",
                 "expected_per_hour"},
                {"collapse_of"});
    ChannelCalibration cc;
    cc.channel = r.String(c["channel"], p + ".channel");
    if (cc.channel.empty()) r.Fail(c["channel"], p + ".channel", "must not be empty");
    if (!seen.insert(cc.channel).second)
      r.Fail(c["channel"], p + ".channel", "channel '" + cc.channel + "' appears twice");
    cc.threshold = r.Checked(
        c["threshold"], p + ".threshold", [](double v) { return v > 0.0; }, "> 0");
    cc.level = r.Checked(
        c["level"], p + ".level", [](double v) { return v >= 0.0; }, ">= 0");
    cc.method = r.String(c["method"], p + ".method");
    if (cc.method != "empirical" && cc.method != "tail")
      r.Fail(c["method"], p + ".method", "'" + cc.method + "' is not one of empirical, tail");
    cc.mean = r.Checked(c["mean"], p + ".mean", Finite, "finite");
    cc.stddev = r.Checked(
        c["stddev"], p + ".stddev", [](double v) { return v >= 0.0 && Finite(v); }, "finite and >= 0");
    cc.max_statistic = r.Checked(
        c["max_statistic"], p + ".max_statistic", [](double v) { return !std::isnan(v); }, "a number");
    cc.crossings_at_threshold = r.Long(c["crossings_at_threshold"], p + ".crossings_at_threshold");
    if (cc.crossings_at_threshold < 0)
      r.Fail(c["crossings_at_threshold"], p + ".crossings_at_threshold", "must be >= 0");
    cc.expected_per_hour = r.Checked(
        c["expected_per_hour"], p + ".expected_per_hour", [](double v) { return v >= 0.0 && Finite(v); },
        "finite and >= 0");
    // collapse residuals: the signal they were calibrated on (see the legacy rule below)
    std::optional<CollapseSignal> signal;
    if (c["collapse_of"]) {
      try {
        signal = ParseCollapseSignal(r.String(c["collapse_of"], p + ".collapse_of"));
      } catch (const MonitorConfigError& e) {
        r.Fail(c["collapse_of"], p + ".collapse_of", e.what());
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

ThresholdFile ReadThresholdFile(const std::string& path) {
  return ThresholdsFromYaml(common::ReadWholeFile<ThresholdFileError>(path, "thresholds file"), path);
}

}  // namespace helisim::fdi
