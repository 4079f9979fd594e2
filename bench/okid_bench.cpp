// OKID identification speed: issue 14's target is 60,000 samples, 4 inputs, 12 outputs, p = 20 with
// the combined realization and the automatic order (held-out prediction error) in under 0.5 s on one
// core. BM_OkidLegacy is the chain as it was before issue 14 (separate gain fit G = pinv(O) [Yo],
// order at the largest Hankel gap), for the side-by-side figures in docs/identification.md. Also varies the record
// length and p, and compares the two least-squares solvers. Data: a random stable 16-state system with process and
// measurement noise (fixed seed).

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

// Whole chain: regression, recursions, ERA, observer gain; gain 0 = combined, 1 = separate; order 0 =
// automatic (held-out prediction error, OrderSelectionOptions), else given.
void BM_Okid(benchmark::State& state) {
  const Experiment& e = Data(state.range(0));
  helisim::fdi::OkidOptions o;
  o.markov_parameters = static_cast<int>(state.range(1));
  o.realization = state.range(2) ? helisim::fdi::RealizationMethod::kEraDc : helisim::fdi::RealizationMethod::kEra;
  o.gain = state.range(3) ? helisim::fdi::GainRealization::kSeparate : helisim::fdi::GainRealization::kCombined;
  o.order = static_cast<int>(state.range(4));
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
    ->ArgNames({"samples", "p", "dc", "separate", "order"})
    ->Args({60000, 20, 0, 0, 0})
    ->Args({60000, 20, 0, 1, 0})
    ->Args({60000, 20, 0, 0, 16})
    ->Args({60000, 20, 1, 0, 0})
    ->Args({15000, 20, 0, 0, 0})
    ->Args({240000, 20, 0, 0, 0})
    ->Args({60000, 10, 0, 0, 0})
    ->Args({60000, 40, 0, 0, 0})
    ->Unit(benchmark::kMillisecond);

// The chain before issue 14: regression, system Markov parameters, ERA of Y alone at the largest gap
// of the Hankel singular values (orders 2 and up), G = pinv(O) [Yo_1..Yo_p].
void BM_OkidLegacy(benchmark::State& state) {
  const Experiment& e = Data(state.range(0));
  const int p = static_cast<int>(state.range(1));
  helisim::fdi::EraOptions era;
  era.rows = p;
  era.cols = p;
  int order = 0;
  for (auto _ : state) {
    const auto obs = helisim::fdi::EstimateObserverMarkov({e}, p);
    const auto Y = helisim::fdi::SystemMarkovParameters(obs, helisim::fdi::EraMarkovCount(era));
    const auto Yo = helisim::fdi::ObserverGainMarkovParameters(obs, p);
    const auto real = helisim::fdi::RealizeEra(Y, 0, era);
    const Eigen::MatrixXd G = helisim::fdi::ObserverGainFromMarkov(real.A, real.C, Yo);
    order = real.order;
    benchmark::DoNotOptimize(G.data());
    benchmark::DoNotOptimize((real.A + G * real.C).eigenvalues().data());
  }
  state.counters["order"] = order;
}
BENCHMARK(BM_OkidLegacy)->ArgNames({"samples", "p"})->Args({60000, 20})->Unit(benchmark::kMillisecond);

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
