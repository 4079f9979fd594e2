// Cost of FdiMonitor::Step per sample, what an onboard computer pays at every control tick:
// a 12-channel dedicated bank of realistic orders (2-18, as OKID gives with p = 20), the global
// chi-square model and the generalized scheme (12 observers on an 18-state model), with each detector.
// Models are random with a stable observer (fixed seed); the data are noise.

#include <cmath>
#include <random>

#include <benchmark/benchmark.h>

#include "bench/bench_util.h"
#include "fdi/kinematic.h"
#include "fdi/monitor.h"

namespace {

using namespace helisim::fdi;

using helisim::bench::Gauss;

constexpr int kInputs = 4, kOutputs = 12;
constexpr double kDt = 0.01;

std::vector<std::string> Names(const char* prefix, int n) {
  std::vector<std::string> v;
  for (int i = 0; i < n; ++i) v.push_back(prefix + std::to_string(i));
  return v;
}

// Random model with A - K C of spectral radius 0.9.
StateSpaceModel RandomModel(int n, const std::vector<std::string>& outputs, Gauss& g) {
  const int q = static_cast<int>(outputs.size());
  StateSpaceModel m;
  m.dt = kDt;
  m.inputs = Names("u", kInputs);
  m.outputs = outputs;
  m.order = n;
  m.markov_parameters = 20;
  Eigen::MatrixXd F = g.Matrix(n, n);
  F *= 0.9 / F.eigenvalues().cwiseAbs().maxCoeff();
  m.C = g.Matrix(q, n);
  m.K = 0.1 * g.Matrix(n, q);
  m.A = F + m.K * m.C;
  m.B = g.Matrix(n, kInputs);
  m.D = Eigen::MatrixXd::Zero(q, kInputs);
  m.input_offset = Eigen::VectorXd::Zero(kInputs);
  m.input_scale = Eigen::VectorXd::Ones(kInputs);
  m.output_offset = Eigen::VectorXd::Zero(q);
  m.output_scale = Eigen::VectorXd::Ones(q);
  m.output_max_deviation = Eigen::VectorXd::Ones(q);
  const Eigen::MatrixXd W = g.Matrix(q, q);
  m.innovation_covariance = 0.1 * W * W.transpose() + Eigen::MatrixXd::Identity(q, q);
  return m;
}

Bank DedicatedBank() {
  Gauss g(7);
  const int orders[kOutputs] = {2, 4, 6, 8, 10, 12, 14, 16, 18, 6, 10, 18};  // mean 10.3
  Bank b;
  const auto outs = Names("y", kOutputs);
  for (int j = 0; j < kOutputs; ++j) b.models.push_back(RandomModel(orders[j], {outs[j]}, g));
  return b;
}

Bank FullModelBank() {
  Gauss g(8);
  Bank b;
  b.models.push_back(RandomModel(18, Names("y", kOutputs), g));
  return b;
}

void RunStep(benchmark::State& state, const Bank& bank, BankStructure structure) {
  MonitorConfig cfg;
  cfg.structure = structure;
  cfg.detector.type = static_cast<DetectorType>(state.range(0));
  cfg.detector.glr_window = 50;
  cfg.warmup_s = 0.0;
  FdiMonitor probe(bank, cfg, kDt);
  for (const auto& c : probe.residual_channels()) cfg.thresholds.push_back({c, 1e9, 1.0, 1.0});
  FdiMonitor mon(bank, cfg, kDt);
  Gauss g(9);
  constexpr int kRecord = 1024;
  const Eigen::MatrixXd U = g.Matrix(kInputs, kRecord), Y = g.Matrix(kOutputs, kRecord);
  const EnvelopeSample env{};
  long k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(mon.Step(U.col(k % kRecord), Y.col(k % kRecord), env));
    benchmark::DoNotOptimize(mon.persistent_statistic().data());
    ++k;
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(DetectorTypeName(cfg.detector.type));
}

void BM_DedicatedBank12(benchmark::State& state) {
  static const Bank bank = DedicatedBank();
  RunStep(state, bank, BankStructure::kDedicated);
}
void BM_Global18(benchmark::State& state) {
  static const Bank bank = FullModelBank();
  RunStep(state, bank, BankStructure::kGlobal);
}
void BM_Generalized12x18(benchmark::State& state) {
  static const Bank bank = FullModelBank();
  RunStep(state, bank, BankStructure::kGeneralized);
}

// One kinematic parity residual (fdi/kinematic.h), per sample: Tick at 100 Hz and Update at its
// clock (arg: 0 position-velocity at 10 Hz, 1 vector rotation at 50 Hz, 2 specific force at 10 Hz),
// 1 s test and 2 s reference windows, 0.1 s latency.
void BM_KinematicParity(benchmark::State& state) {
  const int kind = static_cast<int>(state.range(0));
  KinematicParams p;
  p.relation = kind == 0   ? KinematicRelation::kPositionVelocity
               : kind == 1 ? KinematicRelation::kVectorRotation
                           : KinematicRelation::kSpecificForce;
  p.latency_s = 0.1;
  const int period = kind == 1 ? 2 : 10;
  KinematicParity parity(p, kDt, period);
  Gauss g(10);
  constexpr int kRecord = 1024;
  const Eigen::MatrixXd X = g.Matrix(11, kRecord);
  long k = 0;
  double sum = 0.0;
  for (auto _ : state) {
    parity.Tick(X.col(k % kRecord).data());
    if (k % period == 0) sum += parity.Update();
    benchmark::DoNotOptimize(sum);
    ++k;
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(KinematicRelationName(p.relation));
}
BENCHMARK(BM_KinematicParity)->Arg(0)->Arg(1)->Arg(2);

// The shipped bank's shape with the nine kinematic residuals beside the twelve dedicated ones:
// inputs y0..y11 stand for the 12 channels (gps x,y,z at 10 Hz would be slower in a real bank; here
// every model is at 100 Hz), plus the three velocities the parities add.
void BM_DedicatedBank12Kinematic(benchmark::State& state) {
  static const Bank bank = DedicatedBank();
  MonitorConfig cfg;
  cfg.warmup_s = 0.0;
  for (int j = 0; j < kOutputs; ++j) {
    ResidualSpec one;
    one.channel = "y" + std::to_string(j);
    cfg.residuals.push_back(one);
  }
  auto add = [&](const std::string& name, KinematicRelation rel, int comp, std::vector<std::string> outs,
                 const std::string& clock) {
    ResidualSpec s;
    s.channel = name;
    s.outputs = std::move(outs);
    s.kinematic.relation = rel;
    s.kinematic.component = comp;
    s.kinematic.latency_s = 0.1;
    s.clock = clock;
    cfg.residuals.push_back(s);
  };
  for (int c = 0; c < 3; ++c) {
    add("p" + std::to_string(c) + ".kin", KinematicRelation::kPositionVelocity, 0,
        {"y" + std::to_string(c), "v" + std::to_string(c)}, "y" + std::to_string(c));
    add("m" + std::to_string(c) + ".kin", KinematicRelation::kVectorRotation, c, {"y6", "y7", "y8", "y9", "y10", "y11"},
        "y6");
    add("f" + std::to_string(c) + ".kin", KinematicRelation::kSpecificForce, c,
        {"y3", "y4", "y5", "y9", "y10", "y11", "v0", "v1", "v2", "y6", "y7"}, "y0");
  }
  FdiMonitor probe(bank, cfg, kDt);
  for (const auto& c : probe.residual_channels()) cfg.thresholds.push_back({c, 1e9, 1.0, 1.0});
  FdiMonitor mon(bank, cfg, kDt);
  Gauss g(9);
  constexpr int kRecord = 1024;
  const Eigen::MatrixXd U = g.Matrix(kInputs, kRecord), Y = g.Matrix(kOutputs + 3, kRecord);
  const EnvelopeSample env{};
  long k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(mon.Step(U.col(k % kRecord), Y.col(k % kRecord), env));
    benchmark::DoNotOptimize(mon.persistent_statistic().data());
    ++k;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DedicatedBank12Kinematic);

BENCHMARK(BM_DedicatedBank12)->Arg(0)->Arg(1)->Arg(2);
BENCHMARK(BM_Global18)->Arg(0)->Arg(1)->Arg(2);
BENCHMARK(BM_Generalized12x18)->Arg(0)->Arg(1)->Arg(2);

}  // namespace
