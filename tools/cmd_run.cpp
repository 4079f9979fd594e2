// helisim run / check / bench
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "common/file.h"
#include "common/format.h"
#include "dynamics/vehicle.h"
#include "sim/errors.h"
#include "sim/run.h"
#include "sim/scenario.h"
#include "sim/summary.h"
#include "tools/cli_util.h"
#include "tools/commands.h"
#include "tools/fdi_plots.h"
#include "tools/interrupt.h"
#include "tools/run_plots.h"

namespace fs = std::filesystem;

namespace helisim::tools {
namespace {

struct RunArgs {
  std::string scenario;
  std::string out;
  long long seed = -1;
  double duration = -1.0;
  bool no_log = false;
  bool no_plots = false;
  bool force = false;
};

sim::ScenarioOverrides OverridesOf(const RunArgs& a) {
  sim::ScenarioOverrides o;
  if (a.seed >= 0) o.seed = static_cast<uint64_t>(a.seed);
  if (a.duration > 0) o.duration = a.duration;
  return o;
}

int DoRun(const RunArgs& a) {
  const sim::Scenario sc = sim::LoadScenario(a.scenario, OverridesOf(a));
  PrepareOutDir(a.out, a.force);
  common::WriteFileAtomic(a.out + "/scenario.resolved.yaml", sc.resolved_yaml);

  std::unique_ptr<sim::CsvLogWriter> csv;
  sim::MemoryLog memory;
  sim::TeeLog tee;
  if (!a.no_log) {
    csv = std::make_unique<sim::CsvLogWriter>(a.out + "/log.csv");
    tee.Add(csv.get());
  }
  if (!a.no_plots) tee.Add(&memory);

  InterruptScope interrupt;
  sim::RunOptions opt;
  opt.log = tee.empty() ? nullptr : &tee;
  opt.stop = interrupt.flag();
  std::printf("helisim: flying %s (%s, seed %llu, %.1f s at %.0f Hz)\n", a.scenario.c_str(), sc.name.c_str(),
              static_cast<unsigned long long>(sc.seed), sc.duration, sc.control_rate);
  std::fflush(stdout);
  sim::RunResult r = sim::Run(sc, opt);
  csv.reset();  // flush and close log.csv before the summary says it is complete

  common::WriteFileAtomic(a.out + "/summary.json", sim::SummaryJson(sc, r, HELISIM_VERSION));
  common::WriteFileAtomic(a.out + "/events.csv", sim::EventsCsv(r));
  std::vector<std::string> plots;
  if (!a.no_plots) plots = WriteRunPlots(sc, memory, a.out);
  if (!a.no_plots && r.fdi) {
    const auto more =
        WriteFdiPlots(memory, fdi::ResidualChannels(sc.fdi.bank, sc.fdi.monitor), sc.fdi.monitor.thresholds, r.faults,
                      r.false_alarms, a.out, " - " + sc.name + " (seed " + std::to_string(sc.seed) + ")");
    plots.insert(plots.end(), more.begin(), more.end());
  }

  std::printf("status: %s at t = %.2f s (%s)\n", sim::RunStatusName(r.status).c_str(), r.status_time,
              r.status_reason.c_str());
  std::printf("flown %.2f s in %.3f s wall: %.0f x real time; integrator %s: %ld steps, %ld rhs evals, %ld restarts\n",
              r.duration_flown, r.wall_s, r.real_time_factor(), sim::IntegratorMethodName(sc.integrator.method).c_str(),
              r.integrator.steps, r.integrator.rhs_evals, r.integrator.restarts);
  if (!r.nav_stats.empty()) std::printf("navigation updates accepted/received: %s\n", r.nav_stats.c_str());
  if (r.fdi) PrintFdiReport(r.faults, r.false_alarms);
  std::printf("outputs in %s/: scenario.resolved.yaml, summary.json, events.csv%s", a.out.c_str(),
              a.no_log ? "" : ", log.csv");
  for (const auto& p : plots) std::printf(", %s", fs::path(p).filename().c_str());
  std::printf("\n");
  return r.status == sim::RunStatus::kInterrupted ? interrupt.exit_code() : 0;
}

int DoCheck(const std::string& path) {
  const sim::Scenario sc = sim::LoadScenario(path);
  std::printf("%s: valid scenario '%s': %.1f s at %.0f Hz, %zu manoeuvres, %zu set points, %zu gusts, integrator %s\n",
              path.c_str(), sc.name.c_str(), sc.duration, sc.control_rate, sc.manoeuvres.size(), sc.setpoints.size(),
              sc.gusts.size(), sim::IntegratorMethodName(sc.integrator.method).c_str());
  return 0;
}

int DoBench(const RunArgs& a, int repeat) {
  const sim::Scenario sc = sim::LoadScenario(a.scenario, OverridesOf(a));
  sim::RunOptions opt;
  opt.profile = true;
  double best_rtf = 0.0;
  sim::RunResult last;
  for (int i = 0; i < repeat; ++i) {
    last = sim::Run(sc, opt);
    best_rtf = std::max(best_rtf, last.real_time_factor());
  }
  // unprofiled run for the headline figure (the timers themselves cost a little)
  sim::RunOptions plain;
  double best_plain = 0.0;
  for (int i = 0; i < repeat; ++i) best_plain = std::max(best_plain, sim::Run(sc, plain).real_time_factor());

  const double ticks = static_cast<double>(std::max(1L, last.ticks));
  std::printf("scenario %s: %.1f s of flight, %ld ticks, status %s\n", a.scenario.c_str(), last.duration_flown,
              last.ticks, sim::RunStatusName(last.status).c_str());
  std::printf("real-time factor: %.0f x (best of %d, no log, no plots, one core)\n", best_plain, repeat);
  std::printf("integrator %s: %.2f steps/tick, %.2f rhs evals/tick, %.3f error-test failures/tick\n",
              sim::IntegratorMethodName(sc.integrator.method).c_str(), last.integrator.steps / ticks,
              last.integrator.rhs_evals / ticks, last.integrator.error_test_failures / ticks);
  const auto& st = last.stage;
  const double total = st.sensors + st.navigation + st.fdi + st.control + st.wind + st.integrate + st.log + st.other;
  auto line = [&](const char* name, double s) {
    std::printf("  %-10s %8.3f us/tick  %5.1f %%\n", name, 1e6 * s / ticks, total > 0 ? 100.0 * s / total : 0.0);
  };
  std::printf("per tick (profiled run, %.0f x real time):\n", best_rtf);
  line("sensors", st.sensors);
  line("navigation", st.navigation);
  if (last.fdi) line("fdi", st.fdi);
  line("control", st.control);
  line("wind", st.wind);
  line("integrate", st.integrate);
  line("other", st.other);
  // cost of one right-hand side evaluation
  dynamics::State xdot;
  const int n_eval = 200000;
  const auto t0 = std::chrono::steady_clock::now();
  dynamics::State x = last.trim.x;
  for (int i = 0; i < n_eval; ++i) {
    x[dynamics::kVelU] = 1e-9 * i;
    dynamics::Derivatives(0.0, x, last.trim.u, dynamics::Wind{}, sc.vehicle, sc.environment, &xdot);
  }
  const double per = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n_eval;
  std::printf("one right-hand side (dynamics::Derivatives): %.0f ns; rhs share of integrate: %.0f %%\n", per * 1e9,
              st.integrate > 0 ? 100.0 * per * last.integrator.rhs_evals / st.integrate : 0.0);
  return 0;
}

}  // namespace

void RegisterRun(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand("run", "Fly a scenario in closed loop and write log, summary and plots");
  run->add_option("scenario", args->scenario, "Scenario YAML file")->required()->check(CLI::ExistingFile);
  run->add_option("--out", args->out, "Output directory (refused if it exists and is not empty)")->required();
  run->add_option("--seed", args->seed, "Master seed (overrides the scenario's)")->check(CLI::NonNegativeNumber);
  run->add_option("--duration", args->duration, "Seconds of flight (overrides the scenario's)")
      ->check(CLI::PositiveNumber);
  run->add_flag("--no-log", args->no_log, "Do not write log.csv");
  run->add_flag("--no-plots", args->no_plots, "Do not draw the PNG plots");
  run->add_flag("--force", args->force, "Write into an existing non-empty output directory");
  run->callback([args, &exit_code] { exit_code = DoRun(*args); });

  auto bench_args = std::make_shared<RunArgs>();
  auto repeat = std::make_shared<int>(3);
  CLI::App* bench = app.add_subcommand("bench", "Measure the real-time factor and where the time goes (no outputs)");
  bench->add_option("scenario", bench_args->scenario, "Scenario YAML file")->required()->check(CLI::ExistingFile);
  bench->add_option("--seed", bench_args->seed, "Master seed")->check(CLI::NonNegativeNumber);
  bench->add_option("--duration", bench_args->duration, "Seconds of flight")->check(CLI::PositiveNumber);
  bench->add_option("--repeat", *repeat, "Runs to take the best of")->check(CLI::Range(1, 100));
  bench->callback([bench_args, repeat, &exit_code] { exit_code = DoBench(*bench_args, *repeat); });
}

void RegisterCheck(CLI::App& app, int& exit_code) {
  auto path = std::make_shared<std::string>();
  CLI::App* check = app.add_subcommand("check", "Validate a scenario file without flying it");
  check->add_option("scenario", *path, "Scenario YAML file")->required()->check(CLI::ExistingFile);
  check->callback([path, &exit_code] { exit_code = DoCheck(*path); });
}

}  // namespace helisim::tools
