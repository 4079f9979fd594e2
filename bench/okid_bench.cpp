// OKID identification speed: the target is 60,000 samples, 4 inputs, 12 outputs, p = 20 in
// under 1 s on one core. Also varies the record length and p, and compares the two least-squares
// solvers. Data: a random stable 16-state system with process and measurement noise (fixed seed).

#include <cmath>
#include <map>
#include <random>

#include <benchmark/benchmark.h>

#include "bench/bench_util.h"
#include "fdi/okid.h"

namespace {

using helisim::fdi::Experiment;

using helisim::bench::Gauss;

const Experiment& Data(Eigen::Index samples) {
  static std::map<Eigen::Index, Experiment> cache;
  auto it = cache.find(samples);
  if (it != cache.end()) return it->second;
  constexpr int n = 16, m = 4, q = 12;
  Gauss g(2024);
  Eigen::MatrixXd A = g.Matrix(n, n);
  A *= 0.95 / A.eigenvalues().cwiseAbs().maxCoeff();
  const Eigen::MatrixXd B = g.Matrix(n, m), C = g.Matrix(q, n), D = 0.1 * g.Matrix(q, m);
  Experiment e;
  e.u = g.Matrix(m, samples);
  e.y.resize(q, samples);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  for (Eigen::Index k = 0; k < samples; ++k) {
    e.y.col(k) = C * x + D * e.u.col(k) + 0.05 * g.Matrix(q, 1);
    x = A * x + B * e.u.col(k) + 0.05 * g.Matrix(n, 1);
  }
  return cache.emplace(samples, std::move(e)).first->second;
}

// Whole chain: regression, recursions, ERA (automatic order), observer gain.
void BM_Okid(benchmark::State& state) {
  const Experiment& e = Data(state.range(0));
  helisim::fdi::OkidOptions o;
  o.markov_parameters = static_cast<int>(state.range(1));
  o.realization = state.range(2) ? helisim::fdi::RealizationMethod::kEraDc : helisim::fdi::RealizationMethod::kEra;
  int order = 0;
  for (auto _ : state) {
    const auto r = helisim::fdi::Okid({e}, o);
    order = r.order;
    benchmark::DoNotOptimize(r.A.data());
  }
  state.counters["order"] = order;
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Okid)
    ->ArgNames({"samples", "p", "dc"})
    ->Args({60000, 20, 0})
    ->Args({60000, 20, 1})
    ->Args({15000, 20, 0})
    ->Args({30000, 20, 0})
    ->Args({120000, 20, 0})
    ->Args({240000, 20, 0})
    ->Args({60000, 10, 0})
    ->Args({60000, 40, 0})
    ->Unit(benchmark::kMillisecond);

// Only the least-squares step, both solvers.
void BM_ObserverMarkov(benchmark::State& state) {
  const Experiment& e = Data(state.range(0));
  helisim::fdi::LeastSquaresOptions ls;
  ls.method = state.range(2) ? helisim::fdi::LeastSquaresMethod::kBlockedQr
                             : helisim::fdi::LeastSquaresMethod::kNormalEquations;
  for (auto _ : state) {
    const auto r = helisim::fdi::EstimateObserverMarkov({e}, static_cast<int>(state.range(1)), ls);
    benchmark::DoNotOptimize(r.D.data());
  }
}
BENCHMARK(BM_ObserverMarkov)
    ->ArgNames({"samples", "p", "qr"})
    ->Args({60000, 20, 0})
    ->Args({60000, 20, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace
