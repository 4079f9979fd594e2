// `helisim fdi` (the FDI bank on a recorded log, optionally with faults reproduced in it) and
// `helisim calibrate` (thresholds from fault-free logs at a target false-alarm rate).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include "campaign/replay.h"
#include "common/file.h"
#include "common/format.h"
#include "common/yaml.h"
#include "fdi/calibrate.h"
#include "fdi/errors.h"
#include "fdi/io/model_io.h"
#include "fdi/io/threshold_io.h"
#include "logs/log_table.h"
#include "sim/errors.h"
#include "sim/fdi_config.h"
#include "sim/fdi_outcome.h"
#include "sim/log.h"
#include "sim/scenario.h"
#include "sim/summary.h"
#include "tools/cli_util.h"
#include "tools/commands.h"
#include "tools/fdi_plots.h"

namespace helisim::tools {
namespace {

struct FdiArgs {
  std::string bank, log, out, thresholds, inject, config;
  long long seed = 1;
  double from = 0.0, to = 0.0;
  bool has_from = false, has_to = false;
  bool no_plots = false, force = false;
};

struct CalibrateArgs {
  std::string bank, out, config;
  std::vector<std::string> logs;
  double rate = 1.0, margin = 1.2;
  double from = 0.0, to = 0.0;
  bool has_from = false, has_to = false;
};

/// The monitor configuration: --config (the fdi: mapping of a scenario, without `bank`), or defaults;
/// then --thresholds.
fdi::MonitorConfig ConfigOf(const std::string& config_file, const std::string& thresholds, const fdi::Bank& bank,
                            double dt, bool* explicit_detector) {
  fdi::MonitorConfig c;
  *explicit_detector = false;
  if (!config_file.empty()) {
    c = sim::LoadFdiConfigFile(config_file, bank, dt, explicit_detector).monitor;
  }
  if (!thresholds.empty()) sim::ApplyThresholdFile(thresholds, *explicit_detector, &c);
  return c;
}

double LogDt(const logs::LogTable& log, std::optional<double> from, std::optional<double> to) {
  return log.CheckUniformTime(log.SelectTime(from, to));
}

int DoFdi(const FdiArgs& a) {
  const fdi::Bank bank = fdi::ReadModelOrBankFile(a.bank);
  const logs::LogTable log = logs::LogTable::ReadCsv(a.log);
  const std::optional<double> from = a.has_from ? std::optional<double>(a.from) : std::nullopt;
  const std::optional<double> to = a.has_to ? std::optional<double>(a.to) : std::nullopt;
  const double dt = LogDt(log, from, to);
  bool explicit_detector = false;
  const fdi::MonitorConfig config = ConfigOf(a.config, a.thresholds, bank, dt, &explicit_detector);
  if (config.thresholds.empty())
    throw sim::UsageError(
        "no thresholds: pass --thresholds THR.yaml (from helisim calibrate) or give thresholds in --config");
  campaign::LogFdiOptions opt;
  if (!a.inject.empty()) {
    const logs::RowRange rows = log.SelectTime(from, to);
    const double t_end = log.Columns({"t"}, rows)(0, rows.size() - 1) + dt;
    opt.inject = sim::LoadFaultsFile(a.inject, t_end);
  }
  opt.seed = static_cast<uint64_t>(a.seed);
  opt.from_s = from;
  opt.to_s = to;

  PrepareOutDir(a.out, a.force);
  auto csv = std::make_unique<sim::CsvLogWriter>(a.out + "/log.csv");
  sim::MemoryLog memory;
  sim::TeeLog tee;
  tee.Add(csv.get());
  if (!a.no_plots) tee.Add(&memory);
  opt.log = &tee;
  std::printf("helisim fdi: bank %s (%zu models) on %s\n", a.bank.c_str(), bank.models.size(), a.log.c_str());
  std::fflush(stdout);
  const campaign::LogFdiResult r = campaign::RunFdiOnLog(log, bank, config, opt);
  csv.reset();

  sim::RunResult as_run;  // the events file has the run's format
  as_run.events = r.events;
  common::WriteFileAtomic(a.out + "/events.csv", sim::EventsCsv(as_run));
  std::ostringstream o;
  auto num = [](double v) { return std::isfinite(v) ? common::FormatDouble(v) : std::string("null"); };
  o << "{\n  \"format_version\": 1,\n  \"helisim_version\": " << common::JsonString(HELISIM_VERSION) << ",\n"
    << "  \"bank\": " << common::JsonString(a.bank) << ",\n  \"log\": " << common::JsonString(a.log) << ",\n"
    << "  \"thresholds\": " << common::JsonString(a.thresholds) << ",\n  \"config\": " << common::JsonString(a.config)
    << ",\n"
    << "  \"inject\": " << common::JsonString(a.inject) << ",\n  \"seed\": " << a.seed << ",\n"
    << "  \"samples\": " << r.samples << ",\n  \"t_first_s\": " << num(r.t_first)
    << ",\n  \"t_last_s\": " << num(r.t_last) << ",\n  \"dt_s\": " << num(r.dt) << ",\n"
    << "  \"structure\": " << common::JsonString(fdi::BankStructureName(config.structure)) << ",\n"
    << "  \"detector\": " << common::JsonString(fdi::DetectorTypeName(config.detector.type)) << ",\n"
    << "  \"envelope_source\": " << common::JsonString(r.envelope_source) << ",\n"
    << "  \"monitor_wall_s\": " << num(r.wall_s) << ",\n"
    << sim::FdiOutcomeJson(r.faults, r.false_alarms) << "\n}\n";
  common::WriteFileAtomic(a.out + "/summary.json", o.str());
  std::vector<std::string> plots;
  if (!a.no_plots)
    plots = WriteFdiPlots(memory, r.residual_channels, config.thresholds, r.faults, r.false_alarms, a.out,
                          " - " + std::filesystem::path(a.log).filename().string());
  const std::string envelope = r.envelope_source.rfind("none", 0) == 0
                                   ? "envelope not checked" + r.envelope_source.substr(4)
                                   : "envelope from the " + r.envelope_source;
  std::printf("%ld samples, t = %.3f .. %.3f s, dt = %g s; %s; monitor %.1f ns per sample\n", r.samples, r.t_first,
              r.t_last, r.dt, envelope.c_str(), r.samples ? 1e9 * r.wall_s / static_cast<double>(r.samples) : 0.0);
  PrintFdiReport(r.faults, r.false_alarms);
  std::printf("outputs in %s/: log.csv, events.csv, summary.json", a.out.c_str());
  for (const auto& p : plots) std::printf(", %s", std::filesystem::path(p).filename().c_str());
  std::printf("\n");
  return 0;
}

int DoCalibrate(const CalibrateArgs& a) {
  if (!(a.rate > 0.0)) throw fdi::OptionError("--false-alarm-rate must be > 0 (alarms per hour)");
  if (!(a.margin >= 1.0)) throw fdi::OptionError("--margin must be >= 1");
  const fdi::Bank bank = fdi::ReadModelOrBankFile(a.bank);
  const std::optional<double> from = a.has_from ? std::optional<double>(a.from) : std::nullopt;
  const std::optional<double> to = a.has_to ? std::optional<double>(a.to) : std::nullopt;
  std::vector<logs::LogTable> logs;
  for (const auto& p : a.logs) logs.push_back(logs::LogTable::ReadCsv(p));
  const double dt = LogDt(logs.front(), from, to);
  for (size_t i = 1; i < logs.size(); ++i) {
    const double d = LogDt(logs[i], from, to);
    if (std::abs(d - dt) > 1e-6 * dt)
      throw fdi::InputError(a.logs[i] + ": sample period " + common::FormatDouble(d) + " s differs from " + a.logs[0] +
                            " (" + common::FormatDouble(dt) + " s)");
  }
  bool explicit_detector = false;
  fdi::MonitorConfig config = ConfigOf(a.config, "", bank, dt, &explicit_detector);
  config.thresholds.clear();  // statistics only

  auto pass = [&](fdi::ThresholdCalibrator* cal) {
    for (const auto& log : logs) {
      campaign::LogFdiOptions opt;
      opt.from_s = from;
      opt.to_s = to;
      opt.calibrator = cal;
      campaign::RunFdiOnLog(log, bank, config, opt);
    }
  };
  const std::vector<std::string> channels = fdi::ResidualChannels(bank, config);
  fdi::CalibrationOptions co;
  co.false_alarms_per_hour = a.rate;
  co.margin = a.margin;
  fdi::ThresholdCalibrator first(channels, dt);
  pass(&first);
  fdi::CalibrationReport report = first.Calibrate(co);
  if (config.detector.type != fdi::DetectorType::kThreshold) {
    // CUSUM and GLR run on R standardized by its fault-free mean and spread: measure those first,
    // then calibrate the statistic itself
    config.thresholds.clear();
    for (const auto& ch : report.channels)
      config.thresholds.push_back(
          {ch.channel, std::numeric_limits<double>::max(), ch.mean, ch.stddev > 0 ? ch.stddev : 1.0, std::nullopt});
    fdi::ThresholdCalibrator second(channels, dt);
    pass(&second);
    report = second.Calibrate(co);
  }
  fdi::WriteThresholdFile(a.out, report, config);

  std::printf(
      "helisim calibrate: %s on %zu log(s), %.4g h (%.1f s) of data after the warm-up; %s detector (persistence %d)\n",
      a.bank.c_str(), logs.size(), report.hours, report.hours * 3600.0,
      fdi::DetectorTypeName(config.detector.type).c_str(), config.detector.persistence);
  std::printf("target %g false alarms per hour, margin %g (threshold = margin x level)\n", a.rate, a.margin);
  std::printf("  %-10s %12s %12s %9s %12s %10s %12s\n", "channel", "threshold", "level", "method", "max seen",
              "crossings", "est. per h");
  for (const auto& c : report.channels)
    std::printf("  %-10s %12.5g %12.5g %9s %12.5g %10ld %12.3g\n", c.channel.c_str(), c.threshold, c.level,
                c.method.c_str(), c.max_statistic, c.crossings_at_threshold, c.expected_per_hour);
  // how much data the rate needs: with no alarm in T hours the one-sided 95 % upper bound on a
  // Poisson rate is -ln(0.05) / T = 3.0 / T, so showing `rate` takes at least 3.0 / rate hours
  const double need_h = -std::log(0.05) / a.rate;
  std::printf(
      "data needed: %.3g fault-free hours show %g alarms per hour (0 alarms in T hours bound the rate by 3.0/T at "
      "95 %%); this calibration has %.3g h (%.1f s), %s\n",
      need_h, a.rate, report.hours, report.hours * 3600.0,
      report.hours >= need_h ? "enough"
                             : ("a factor " + common::FormatFixed(need_h / report.hours, 0) + " short").c_str());
  if (a.rate * report.hours < co.min_tail_events)
    std::printf(
        "note: %g alarms per hour over %.4g h is fewer than %g crossings: the levels are extrapolated from the "
        "exponential tail of the largest peaks (method 'tail'); more fault-free data makes them empirical\n",
        a.rate, report.hours, co.min_tail_events);
  if (a.rate * report.hours < 1.0)
    std::printf(
        "note: %g alarms per hour over %.4g h allows less than one crossing in the data: every level is at "
        "least the largest value seen\n",
        a.rate, report.hours);
  std::printf("wrote %s\n", a.out.c_str());
  return 0;
}

}  // namespace

void RegisterFdi(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<FdiArgs>();
  CLI::App* c = app.add_subcommand(
      "fdi", "Run an FDI bank on a recorded log (simulated or real), optionally reproducing faults in it first");
  c->add_option("bank", a->bank, "bank (or model) file from helisim identify --per-output or helisim baseline")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("log", a->log, "CSV log with a uniform time column t (helisim log.csv or helisim import output)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--out", a->out, "output directory (refused if not empty, unless --force)")->required();
  c->add_option("--thresholds", a->thresholds, "thresholds file from helisim calibrate")->check(CLI::ExistingFile);
  c->add_option("--inject", a->inject,
                "faults file (a YAML mapping with faults: in the scenario format) to reproduce in the log")
      ->check(CLI::ExistingFile);
  c->add_option("--config", a->config,
                "monitor configuration: the keys of a scenario's fdi: section except bank (structure, detector, "
                "residuals, envelope, warmup, clear, thresholds)")
      ->check(CLI::ExistingFile);
  c->add_option("--seed", a->seed, "seed of the injected noise and spike faults (default 1)")
      ->check(CLI::NonNegativeNumber);
  CLI::Option* f = c->add_option("--from", a->from, "first time used (s, the log's t)");
  CLI::Option* t = c->add_option("--to", a->to, "last time used (s)");
  c->add_flag("--no-plots", a->no_plots, "do not draw the PNG plots");
  c->add_flag("--force", a->force, "write into an existing non-empty output directory");
  c->callback([a, f, t, &exit_code] {
    a->has_from = f->count() > 0;
    a->has_to = t->count() > 0;
    exit_code = DoFdi(*a);
  });
}

void RegisterCalibrate(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<CalibrateArgs>();
  CLI::App* c = app.add_subcommand(
      "calibrate", "Set each residual's threshold from fault-free logs at a target false-alarm rate per hour");
  c->add_option("bank", a->bank, "bank (or model) file")->required()->check(CLI::ExistingFile);
  c->add_option("logs", a->logs, "fault-free CSV logs (not the identification logs, ideally)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--false-alarm-rate", a->rate, "target false alarms per hour of flight, per channel")->required();
  c->add_option("--margin", a->margin, "threshold = margin x the level at that rate (default 1.2)");
  c->add_option("--out", a->out, "thresholds YAML file to write")->required();
  c->add_option("--config", a->config, "monitor configuration (as for helisim fdi)")->check(CLI::ExistingFile);
  CLI::Option* f = c->add_option("--from", a->from, "first time used from each log (s)");
  CLI::Option* t = c->add_option("--to", a->to, "last time used from each log (s)");
  c->callback([a, f, t, &exit_code] {
    a->has_from = f->count() > 0;
    a->has_to = t->count() > 0;
    exit_code = DoCalibrate(*a);
  });
}

}  // namespace helisim::tools
