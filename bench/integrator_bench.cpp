// Integrator choice by measurement: each SUNDIALS method flies the default scenario's first 30 s
// (hover in moderate turbulence, then a collective 3211); the error is the largest deviation of
// the logged state from a reference flown with Dormand-Prince 5(4) at rtol 1e-12, atol 1e-14.
// Counters: steps and right-hand-side evaluations per tick, position (m) and attitude (rad) error.
#include <cmath>

#include <benchmark/benchmark.h>

#include "sim/log.h"
#include "sim/run.h"
#include "sim/scenario.h"

namespace {

using namespace helisim::sim;

Scenario Base() {
  ScenarioOverrides o;
  o.duration = 30.0;
  return LoadScenario(std::string(HELISIM_SOURCE_DIR) + "/scenarios/default.yaml", o);
}

const MemoryLog& Reference() {
  static const MemoryLog ref = [] {
    Scenario s = Base();
    s.integrator.method = IntegratorMethod::kArkodeErk;
    s.integrator.erk_table = "ARKODE_DORMAND_PRINCE_7_4_5";
    s.integrator.rtol = 1e-12;
    s.integrator.atol = 1e-14;
    MemoryLog log;
    RunOptions opt;
    opt.log = &log;
    Run(s, opt);
    return log;
  }();
  return ref;
}

double MaxDiff(const MemoryLog& a, const MemoryLog& b, std::initializer_list<const char*> cols) {
  double m = 0;
  for (const char* c : cols) {
    const auto& x = a.Column(c);
    const auto& y = b.Column(c);
    for (size_t i = 0; i < std::min(x.size(), y.size()); ++i) m = std::max(m, std::abs(x[i] - y[i]));
  }
  return m;
}

void Fly(benchmark::State& state, IntegratorMethod method, const char* table, double rtol, double fixed_step) {
  Scenario s = Base();
  s.integrator.method = method;
  s.integrator.erk_table = table;
  s.integrator.rtol = rtol;
  s.integrator.atol = rtol * 1e-2;
  s.integrator.fixed_step = fixed_step;
  const MemoryLog& ref = Reference();
  RunResult r;
  MemoryLog log;
  for (auto _ : state) {
    RunOptions opt;
    r = Run(s, opt);
  }
  {
    RunOptions opt;
    opt.log = &log;
    Run(s, opt);
  }
  const double ticks = static_cast<double>(r.ticks);
  state.counters["steps/tick"] = r.integrator.steps / ticks;
  state.counters["rhs/tick"] = r.integrator.rhs_evals / ticks;
  state.counters["pos_err_m"] = MaxDiff(log, ref, {"pos_x", "pos_y", "pos_z"});
  state.counters["att_err_rad"] = MaxDiff(log, ref, {"roll", "pitch", "yaw"});
  state.counters["x_realtime"] = r.real_time_factor();
  state.SetLabel(RunStatusName(r.status));
}

}  // namespace

BENCHMARK_CAPTURE(Fly, dopri5_1e - 4, IntegratorMethod::kDopri5, "", 1e-4, 0.005)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Fly, dopri5_1e - 6, IntegratorMethod::kDopri5, "", 1e-6, 0.005)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Fly, erk_bs32_1e - 6, IntegratorMethod::kArkodeErk, "", 1e-6, 0.005)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Fly, erk_bs32_1e - 4, IntegratorMethod::kArkodeErk, "", 1e-4, 0.005)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Fly, erk_dp54_1e - 6, IntegratorMethod::kArkodeErk, "ARKODE_DORMAND_PRINCE_7_4_5", 1e-6, 0.005)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Fly, erk_dp54_1e - 4, IntegratorMethod::kArkodeErk, "ARKODE_DORMAND_PRINCE_7_4_5", 1e-4, 0.005)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Fly, erk_fixed_z4_5ms, IntegratorMethod::kArkodeErkFixed, "", 1e-6, 0.005)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Fly, erk_fixed_z4_10ms, IntegratorMethod::kArkodeErkFixed, "", 1e-6, 0.01)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Fly, dirk_1e - 6, IntegratorMethod::kArkodeDirk, "", 1e-6, 0.005)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Fly, cvode_bdf_1e - 6, IntegratorMethod::kCvodeBdf, "", 1e-6, 0.005)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Fly, cvode_adams_1e - 6, IntegratorMethod::kCvodeAdams, "", 1e-6, 0.005)
    ->Unit(benchmark::kMillisecond);
