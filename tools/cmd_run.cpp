// helisim run / check / bench
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <vector>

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
  // profiled runs: the real-time factor reported is the median run's, and so are the stage times
  // printed with it; the spread is over all the runs
  sim::RunOptions opt;
  opt.profile = true;
  // the process's CPU time per run too: on a shared machine the wall clock also counts the time
  // the process waited for a core, the CPU time does not
  const auto cpu_now = [] {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  std::vector<sim::RunResult> runs;
  std::vector<double> cpu_rtf;
  for (int i = 0; i < repeat; ++i) {
    const double c0 = cpu_now();
    runs.push_back(sim::Run(sc, opt));
    cpu_rtf.push_back(runs.back().duration_flown / std::max(1e-9, cpu_now() - c0));
  }
  std::sort(cpu_rtf.begin(), cpu_rtf.end());
  std::vector<size_t> order(runs.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](size_t x, size_t y) { return runs[x].real_time_factor() < runs[y].real_time_factor(); });
  const sim::RunResult& med = runs[order[order.size() / 2]];
  // unprofiled runs (the timers themselves cost a little)
  sim::RunOptions plain;
  std::vector<double> plain_rtf;
  for (int i = 0; i < repeat; ++i) plain_rtf.push_back(sim::Run(sc, plain).real_time_factor());
  std::sort(plain_rtf.begin(), plain_rtf.end());

  const double ticks = static_cast<double>(std::max(1L, med.ticks));
  std::printf("scenario %s: %.1f s of flight, %ld ticks, status %s\n", a.scenario.c_str(), med.duration_flown,
              med.ticks, sim::RunStatusName(med.status).c_str());
  std::printf("real-time factor: %.0f x (median of %d profiled runs, range %.0f-%.0f; no log, no plots, one core)\n",
              med.real_time_factor(), repeat, runs[order.front()].real_time_factor(),
              runs[order.back()].real_time_factor());
  std::printf("without the stage timers: %.0f x (median of %d, range %.0f-%.0f)\n", plain_rtf[plain_rtf.size() / 2],
              repeat, plain_rtf.front(), plain_rtf.back());
  std::printf("on CPU time (profiled runs, set-up included): %.0f x (median of %d, range %.0f-%.0f)\n",
              cpu_rtf[cpu_rtf.size() / 2], repeat, cpu_rtf.front(), cpu_rtf.back());
  std::printf("integrator %s: %.2f steps/tick, %.2f rhs evals/tick, %.3f error-test failures/tick\n",
              sim::IntegratorMethodName(sc.integrator.method).c_str(), med.integrator.steps / ticks,
              med.integrator.rhs_evals / ticks, med.integrator.error_test_failures / ticks);
  const auto& st = med.stage;
  const double total = st.sensors + st.navigation + st.fdi + st.control + st.wind + st.integrate + st.log + st.other;
  auto line = [&](const char* name, double sim::StageTimes::*field) {
    double lo = 1e300, hi = 0.0;
    for (const auto& r : runs) {
      lo = std::min(lo, r.stage.*field / std::max(1L, r.ticks));
      hi = std::max(hi, r.stage.*field / std::max(1L, r.ticks));
    }
    const double s = st.*field;
    std::printf("  %-10s %8.3f us/tick  %5.1f %%   (runs: %.3f-%.3f)\n", name, 1e6 * s / ticks,
                total > 0 ? 100.0 * s / total : 0.0, 1e6 * lo, 1e6 * hi);
  };
  std::printf("per tick, the median run (%.0f x real time):\n", med.real_time_factor());
  line("sensors", &sim::StageTimes::sensors);
  line("navigation", &sim::StageTimes::navigation);
  if (med.fdi) line("fdi", &sim::StageTimes::fdi);
  line("control", &sim::StageTimes::control);
  line("wind", &sim::StageTimes::wind);
  line("integrate", &sim::StageTimes::integrate);
  line("other", &sim::StageTimes::other);
  const sim::RunResult& last = med;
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
  auto repeat = std::make_shared<int>(5);
  CLI::App* bench = app.add_subcommand("bench", "Measure the real-time factor and where the time goes (no outputs)");
  bench->add_option("scenario", bench_args->scenario, "Scenario YAML file")->required()->check(CLI::ExistingFile);
  bench->add_option("--seed", bench_args->seed, "Master seed")->check(CLI::NonNegativeNumber);
  bench->add_option("--duration", bench_args->duration, "Seconds of flight")->check(CLI::PositiveNumber);
  bench->add_option("--repeat", *repeat, "Runs to take the median of")->check(CLI::Range(1, 100));
  bench->callback([bench_args, repeat, &exit_code] { exit_code = DoBench(*bench_args, *repeat); });
}

void RegisterCheck(CLI::App& app, int& exit_code) {
  auto path = std::make_shared<std::string>();
  CLI::App* check = app.add_subcommand("check", "Validate a scenario file without flying it");
  check->add_option("scenario", *path, "Scenario YAML file")->required()->check(CLI::ExistingFile);
  check->callback([path, &exit_code] { exit_code = DoCheck(*path); });
}

}  // namespace helisim::tools
