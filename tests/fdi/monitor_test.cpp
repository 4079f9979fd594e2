// FdiMonitor: dedicated, global and generalized banks on known systems; envelope logic; warm-up;
// multi-rate stepping; configuration errors.

#include "fdi/monitor.h"

#include <cmath>

#include <gtest/gtest.h>

#include "fdi/calibrate.h"
#include "fdi/detector.h"
#include "fdi/errors.h"
#include "fdi_test_util.h"

namespace helisim::fdi {
namespace {

// A residual spec by its first four fields (the others at their defaults).
inline ResidualSpec Spec(std::string channel, std::vector<std::string> outputs = {}, std::vector<double> weights = {},
                         int smoothing = 1) {
  ResidualSpec s;
  s.channel = std::move(channel);
  s.outputs = std::move(outputs);
  s.weights = std::move(weights);
  s.smoothing = smoothing;
  return s;
}

constexpr double kDt = 0.01;

// A first-order single-input model x+ = a x + b u + k (y - x), y^ = x (scales 1, offsets 0).
StateSpaceModel FirstOrder(const std::string& out, double a, double b, double k, double noise_var) {
  StateSpaceModel m;
  m.dt = kDt;
  m.inputs = {"u"};
  m.outputs = {out};
  m.order = 1;
  m.markov_parameters = 1;
  m.A = Eigen::MatrixXd::Constant(1, 1, a);
  m.B = Eigen::MatrixXd::Constant(1, 1, b);
  m.C = Eigen::MatrixXd::Constant(1, 1, 1.0);
  m.D = Eigen::MatrixXd::Zero(1, 1);
  m.K = Eigen::MatrixXd::Constant(1, 1, k);
  m.input_offset = Eigen::VectorXd::Zero(1);
  m.output_offset = Eigen::VectorXd::Zero(1);
  m.input_scale = Eigen::VectorXd::Ones(1);
  m.output_scale = Eigen::VectorXd::Ones(1);
  m.output_max_deviation = Eigen::VectorXd::Ones(1);
  m.innovation_covariance = Eigen::MatrixXd::Constant(1, 1, noise_var);
  return m;
}

// Two decoupled first-order channels y_j = x_j + v_j, x_j+ = a_j x_j + b_j u (true system), and their
// dedicated models with gain K = 0 (open loop: the one-step error is exactly v_j + fault_j).
struct TwoChannel {
  double a[2] = {0.9, 0.7}, b[2] = {0.5, -1.0}, sv = 0.1;
  Bank bank() const {
    Bank bk;
    bk.models = {FirstOrder("y0", a[0], b[0], 0.0, sv * sv), FirstOrder("y1", a[1], b[1], 0.0, sv * sv)};
    return bk;
  }
  // u: 1 x N, y: 2 x N; fault(j, k) added to output j at sample k.
  template <class Fault>
  void Simulate(long N, std::uint64_t seed, Fault fault, Eigen::MatrixXd& u, Eigen::MatrixXd& y) const {
    testing::Gaussian g(seed);
    u.resize(1, N);
    y.resize(2, N);
    double x[2] = {0.0, 0.0};
    for (long k = 0; k < N; ++k) {
      u(0, k) = g();
      for (int j = 0; j < 2; ++j) {
        y(j, k) = x[j] + sv * g() + fault(j, k);
        x[j] = a[j] * x[j] + b[j] * u(0, k);
      }
    }
  }
};

std::vector<ChannelThreshold> Thresholds(const std::vector<std::string>& channels, double h) {
  std::vector<ChannelThreshold> t;
  for (const auto& c : channels) t.push_back({c, h, 0.0, 1.0});
  return t;
}

// An event as events.csv writes it.
struct TextEvent {
  long sample = 0;
  double t = 0.0;
  std::string kind, channel, detail;
};

struct Trace {
  std::vector<std::vector<AlarmLevel>> alarm;
  std::vector<TextEvent> events;
  Eigen::MatrixXd persistent, residual;
};

Trace RunMonitor(FdiMonitor& mon, const Eigen::MatrixXd& u, const Eigen::MatrixXd& y,
                 const std::vector<EnvelopeSample>& env = {}) {
  Trace t;
  const Eigen::Index N = u.cols();
  t.persistent.resize(static_cast<Eigen::Index>(mon.residual_channels().size()), N);
  t.residual = t.persistent;
  for (Eigen::Index k = 0; k < N; ++k) {
    EXPECT_EQ(mon.Step(u.col(k), y.col(k), env.empty() ? EnvelopeSample{} : env[static_cast<std::size_t>(k)]),
              StepStatus::kOk);
    t.alarm.push_back(mon.alarm());
    t.persistent.col(k) = mon.persistent_statistic();
    t.residual.col(k) = mon.residual();
    for (const auto& e : mon.TakeEvents())
      t.events.push_back({e.sample, e.t, EventKindName(e.kind), EventChannel(e, mon), EventDetail(e, mon)});
  }
  return t;
}

std::vector<TextEvent> OfKind(const std::vector<TextEvent>& ev, const std::string& kind) {
  std::vector<TextEvent> out;
  for (const auto& e : ev)
    if (e.kind == kind) out.push_back(e);
  return out;
}

TEST(FdiMonitor, DedicatedBankIsolatesAStepFaultAtTheExpectedSample) {
  const TwoChannel sys;
  const long kf = 300;
  Eigen::MatrixXd u, y;
  sys.Simulate(
      1000, 11, [&](int j, long k) { return j == 1 && k >= kf ? 40.0 * sys.sv : 0.0; }, u, y);
  for (int P : {1, 4}) {
    MonitorConfig cfg;
    cfg.detector.persistence = P;
    cfg.thresholds = Thresholds({"y0", "y1"}, 50.0);  // chi-square(1): P(> 50) ~ 1e-12
    cfg.clear_s = 100.0;
    FdiMonitor mon(sys.bank(), cfg, kDt);
    ASSERT_EQ(mon.residual_channels(), (std::vector<std::string>{"y0", "y1"}));
    const Trace t = RunMonitor(mon, u, y);
    const auto alarms = OfKind(t.events, "fdi_alarm");
    ASSERT_EQ(alarms.size(), 1u) << "P = " << P;
    EXPECT_EQ(alarms[0].channel, "y1");
    EXPECT_EQ(alarms[0].sample, kf + P - 1);
    EXPECT_DOUBLE_EQ(alarms[0].t, (kf + P - 1) * kDt);
    for (long k = 0; k < 1000; ++k) {
      EXPECT_EQ(t.alarm[k][0], AlarmLevel::kNone);
      EXPECT_EQ(t.alarm[k][1], k >= kf + P - 1 ? AlarmLevel::kAlarm : AlarmLevel::kNone) << k;
    }
    EXPECT_EQ(mon.isolated_output(), (std::vector<int>{0, 1}));
  }
}

TEST(FdiMonitor, ResidualIsWeightedSquaredErrorWithDefaultWeights) {
  const TwoChannel sys;
  Eigen::MatrixXd u, y;
  sys.Simulate(
      400, 12, [](int, long) { return 0.0; }, u, y);
  MonitorConfig cfg;
  cfg.residuals = {Spec("y0", {}, {}, 1), Spec("both", {"y0", "y1"}, {2.0, 3.0}, 1), Spec("smooth", {"y1"}, {}, 5)};
  FdiMonitor mon(sys.bank(), cfg, kDt);
  // open-loop predictions, exact: x+ = a x + b u
  double x[2] = {0.0, 0.0};
  std::vector<double> r2;
  for (Eigen::Index k = 0; k < u.cols(); ++k) {
    EXPECT_EQ(mon.Step(u.col(k), y.col(k), {}), StepStatus::kOk);
    const double e0 = y(0, k) - x[0], e1 = y(1, k) - x[1];
    EXPECT_NEAR(mon.prediction()(0), x[0], 1e-12);
    EXPECT_NEAR(mon.residual()(0), e0 * e0 / (sys.sv * sys.sv), 1e-9);  // DefaultWeight = 1 / S_jj
    EXPECT_NEAR(mon.residual()(1), 2.0 * e0 * e0 + 3.0 * e1 * e1, 1e-9);
    r2.push_back(e1 * e1 / (sys.sv * sys.sv));
    double avg = 0.0;
    const int w = std::min<int>(5, static_cast<int>(r2.size()));
    for (int i = 0; i < w; ++i) avg += r2[r2.size() - 1 - i] / w;
    EXPECT_NEAR(mon.residual()(2), avg, 1e-9);
    for (int j = 0; j < 2; ++j) x[j] = sys.a[j] * x[j] + sys.b[j] * u(0, k);
  }
  // fault-free R of one output with the default weight is chi-square(1): mean 1 (loose MC bound)
  EXPECT_EQ(mon.statistic().size(), 3);
}

TEST(FdiMonitor, WarmUpDeclaresNothingAndReportsNaN) {
  const TwoChannel sys;
  Eigen::MatrixXd u, y;
  sys.Simulate(
      300, 13, [](int j, long k) { return j == 0 && k >= 50 && k < 200 ? 5.0 : 0.0; }, u, y);
  MonitorConfig cfg;
  cfg.thresholds = Thresholds({"y0", "y1"}, 50.0);
  cfg.warmup_s = 1.0;  // 100 samples
  cfg.clear_s = 0.2;
  FdiMonitor mon(sys.bank(), cfg, kDt);
  const Trace t = RunMonitor(mon, u, y);
  for (long k = 0; k < 100; ++k) {
    EXPECT_TRUE(std::isnan(t.persistent(0, k)));
    EXPECT_FALSE(std::isnan(t.residual(0, k)));
    EXPECT_EQ(t.alarm[k][0], AlarmLevel::kNone);
  }
  const auto alarms = OfKind(t.events, "fdi_alarm");
  ASSERT_EQ(alarms.size(), 1u);
  EXPECT_EQ(alarms[0].sample, 100);  // the first sample after the warm-up
  const auto clears = OfKind(t.events, "fdi_clear");
  ASSERT_EQ(clears.size(), 1u);
  EXPECT_EQ(clears[0].sample, 200 + 20 - 1);  // 20 quiet samples = clear_s
}

std::vector<EnvelopeSample> OutsideBetween(long N, long from, long to) {
  std::vector<EnvelopeSample> env(static_cast<std::size_t>(N));
  for (long k = from; k < to; ++k) env[static_cast<std::size_t>(k)].horizontal_speed = 12.0;  // > 10 m/s
  return env;
}

TEST(FdiMonitor, DetectionOutsideTheEnvelopeIsAWarningConfirmedAtReEntry) {
  const TwoChannel sys;
  Eigen::MatrixXd u, y;
  sys.Simulate(
      500, 14, [](int j, long k) { return j == 1 && k >= 150 && k < 300 ? 5.0 : 0.0; }, u, y);
  MonitorConfig cfg;
  cfg.thresholds = Thresholds({"y0", "y1"}, 50.0);
  cfg.warmup_s = 0.0;
  cfg.clear_s = 0.5;
  FdiMonitor mon(sys.bank(), cfg, kDt);
  const Trace t = RunMonitor(mon, u, y, OutsideBetween(500, 100, 200));
  const auto exit = OfKind(t.events, "envelope_exit"), entry = OfKind(t.events, "envelope_entry");
  ASSERT_EQ(exit.size(), 1u);
  ASSERT_EQ(entry.size(), 1u);
  EXPECT_EQ(exit[0].sample, 100);
  EXPECT_NE(exit[0].detail.find("horizontal speed"), std::string::npos);
  EXPECT_EQ(entry[0].sample, 200);
  const auto warn = OfKind(t.events, "fdi_warning"), conf = OfKind(t.events, "fdi_confirmation");
  ASSERT_EQ(warn.size(), 1u);
  EXPECT_EQ(warn[0].sample, 150);
  EXPECT_EQ(warn[0].channel, "y1");
  ASSERT_EQ(conf.size(), 1u);
  EXPECT_EQ(conf[0].sample, 200);
  EXPECT_TRUE(OfKind(t.events, "fdi_alarm").empty());
  for (long k = 150; k < 200; ++k) EXPECT_EQ(t.alarm[k][1], AlarmLevel::kWarning);
  for (long k = 200; k < 349; ++k) EXPECT_EQ(t.alarm[k][1], AlarmLevel::kAlarm);
  const auto clear = OfKind(t.events, "fdi_clear");
  ASSERT_EQ(clear.size(), 1u);
  EXPECT_EQ(clear[0].sample, 300 + 50 - 1);
  EXPECT_EQ(t.alarm[349][1], AlarmLevel::kNone);
}

TEST(FdiMonitor, WarningIsWithdrawnIfTheDetectionEndsOutside) {
  const TwoChannel sys;
  Eigen::MatrixXd u, y;
  sys.Simulate(
      400, 15, [](int j, long k) { return j == 0 && k >= 120 && k < 150 ? 5.0 : 0.0; }, u, y);
  MonitorConfig cfg;
  cfg.thresholds = Thresholds({"y0", "y1"}, 50.0);
  cfg.warmup_s = 0.0;
  FdiMonitor mon(sys.bank(), cfg, kDt);
  const Trace t = RunMonitor(mon, u, y, OutsideBetween(400, 100, 200));
  const auto warn = OfKind(t.events, "fdi_warning"), withdrawn = OfKind(t.events, "fdi_warning_cleared");
  ASSERT_EQ(warn.size(), 1u);
  EXPECT_EQ(warn[0].sample, 120);
  ASSERT_EQ(withdrawn.size(), 1u);
  EXPECT_EQ(withdrawn[0].sample, 150);
  EXPECT_TRUE(OfKind(t.events, "fdi_confirmation").empty());
  EXPECT_TRUE(OfKind(t.events, "fdi_alarm").empty());
  for (long k = 0; k < 400; ++k) EXPECT_NE(t.alarm[k][0], AlarmLevel::kAlarm);
}

TEST(FdiMonitor, EnvelopeLimitsAreConfigurableAndCanBeDisabled) {
  const TwoChannel sys;
  Eigen::MatrixXd u, y;
  sys.Simulate(
      50, 16, [](int j, long k) { return j == 0 && k >= 10 ? 5.0 : 0.0; }, u, y);
  std::vector<EnvelopeSample> env(50);
  for (auto& e : env) e.roll = 0.2;  // > 10 deg
  MonitorConfig cfg;
  cfg.thresholds = Thresholds({"y0", "y1"}, 50.0);
  cfg.warmup_s = 0.0;
  {
    FdiMonitor mon(sys.bank(), cfg, kDt);
    const Trace t = RunMonitor(mon, u, y, env);
    EXPECT_FALSE(mon.inside_envelope());
    EXPECT_EQ(OfKind(t.events, "fdi_warning").size(), 1u);
    EXPECT_EQ(OfKind(t.events, "envelope_exit")[0].sample, 0);
  }
  cfg.envelope.max_roll = 0.3;
  {
    FdiMonitor mon(sys.bank(), cfg, kDt);
    const Trace t = RunMonitor(mon, u, y, env);
    EXPECT_EQ(OfKind(t.events, "fdi_alarm").size(), 1u);
  }
  cfg.envelope.max_roll = 0.1;
  cfg.envelope.enabled = false;
  {
    FdiMonitor mon(sys.bank(), cfg, kDt);
    const Trace t = RunMonitor(mon, u, y, env);
    EXPECT_TRUE(mon.inside_envelope());
    EXPECT_EQ(OfKind(t.events, "fdi_alarm").size(), 1u);
  }
}

TEST(FdiMonitor, SlowModelStepsEveryNthSampleAndHoldsItsPrediction) {
  // model at 2 * kDt beside one at kDt
  const TwoChannel sys;
  Bank bank = sys.bank();
  bank.models[1].dt = 2 * kDt;
  bank.models[1].K(0, 0) = 0.3;
  Eigen::MatrixXd u, y;
  sys.Simulate(
      200, 17, [](int, long) { return 0.0; }, u, y);
  MonitorConfig cfg;
  cfg.warmup_s = 0.0;
  FdiMonitor mon(bank, cfg, kDt);
  // the slow model's own one-step predictions on the decimated record
  Eigen::MatrixXd ud(1, 100), yd(1, 100);
  for (int i = 0; i < 100; ++i) {
    ud(0, i) = u(0, 2 * i);
    yd(0, i) = y(1, 2 * i);
  }
  const Eigen::MatrixXd pd = PredictOneStep(bank.models[1], ud, yd);
  double held_residual = 0.0;
  for (int k = 0; k < 200; ++k) {
    EXPECT_EQ(mon.Step(u.col(k), y.col(k), {}), StepStatus::kOk);
    EXPECT_NEAR(mon.prediction()(1), pd(0, k / 2), 1e-12) << k;
    if (k % 2 == 0) {
      const double e = yd(0, k / 2) - pd(0, k / 2);
      EXPECT_NEAR(mon.residual()(1), e * e / (sys.sv * sys.sv), 1e-9);
      held_residual = mon.residual()(1);
    } else {
      EXPECT_EQ(mon.residual()(1), held_residual);
    }
  }
  bank.models[1].dt = 1.5 * kDt;
  EXPECT_THROW(FdiMonitor(bank, cfg, kDt), MonitorConfigError);
}

// A 2-state, 3-output system in innovation form x+ = A x + B u + K e, y = C x + D u + e, e ~ N(0, S).
StateSpaceModel ThreeOutputModel() {
  StateSpaceModel m;
  m.dt = kDt;
  m.inputs = {"u"};
  m.outputs = {"a", "b", "c"};
  m.order = 2;
  m.markov_parameters = 1;
  m.A.resize(2, 2);
  m.A << 0.9, 0.2, -0.1, 0.8;
  m.B.resize(2, 1);
  m.B << 1.0, 0.5;
  m.C.resize(3, 2);
  m.C << 1.0, 0.0, 0.0, 1.0, 1.0, 1.0;
  m.D = Eigen::MatrixXd::Zero(3, 1);
  m.K.resize(2, 3);
  m.K << 0.3, 0.0, 0.1, 0.0, 0.2, 0.1;
  m.input_offset = Eigen::VectorXd::Zero(1);
  m.output_offset = Eigen::VectorXd::Constant(3, 2.0);
  m.input_scale = Eigen::VectorXd::Ones(1);
  m.output_scale = (Eigen::VectorXd(3) << 1.0, 2.0, 0.5).finished();
  m.output_max_deviation = Eigen::VectorXd::Ones(3);
  m.innovation_covariance.resize(3, 3);
  m.innovation_covariance << 0.04, 0.01, 0.0, 0.01, 0.03, 0.005, 0.0, 0.005, 0.05;
  return m;
}

// Raw data of the model's own innovation form; fault(j, k) added to raw output j.
template <class Fault>
void SimulateInnovationForm(const StateSpaceModel& m, long N, std::uint64_t seed, Fault fault, Eigen::MatrixXd& u,
                            Eigen::MatrixXd& y) {
  testing::Gaussian g(seed);
  const Eigen::MatrixXd L = m.innovation_covariance.llt().matrixL();
  u = g.Matrix(1, N);
  y.resize(3, N);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  for (long k = 0; k < N; ++k) {
    const Eigen::VectorXd e = L * g.Matrix(3, 1);
    const Eigen::VectorXd ys = m.C * x + m.D * u.col(k) + e;
    x = m.A * x + m.B * u.col(k) + m.K * e;
    for (int j = 0; j < 3; ++j) y(j, k) = m.output_offset(j) + m.output_scale(j) * ys(j) + fault(j, k);
  }
}

TEST(FdiMonitor, GlobalChiSquareHasMeanQOnFaultFreeDataAndNamesTheFaultyOutput) {
  const StateSpaceModel m = ThreeOutputModel();
  Bank bank;
  bank.models = {m};
  Eigen::MatrixXd u, y;
  SimulateInnovationForm(
      m, 40000, 21, [](int, long) { return 0.0; }, u, y);
  MonitorConfig cfg;
  cfg.structure = BankStructure::kGlobal;
  cfg.warmup_s = 0.0;
  FdiMonitor mon(bank, cfg, kDt);
  ASSERT_EQ(mon.residual_channels(), std::vector<std::string>{"global"});
  double sum = 0.0, sum2 = 0.0;
  for (Eigen::Index k = 0; k < u.cols(); ++k) {
    EXPECT_EQ(mon.Step(u.col(k), y.col(k), {}), StepStatus::kOk);
    sum += mon.residual()(0);
    sum2 += mon.residual()(0) * mon.residual()(0);
  }
  const double n = static_cast<double>(u.cols());
  EXPECT_NEAR(sum / n, 3.0, 0.06);                          // chi-square(3): mean 3, sd sqrt(6)/sqrt(n) = 0.012
  EXPECT_NEAR(sum2 / n - (sum / n) * (sum / n), 6.0, 0.4);  // variance 2 q

  // a step on output c (raw sd 0.5 * 0.22): alarm on the global channel, c named
  SimulateInnovationForm(
      m, 600, 22, [](int j, long k) { return j == 2 && k >= 300 ? 2.0 : 0.0; }, u, y);
  cfg.thresholds = {{"global", 40.0, 0.0, 1.0}};
  cfg.clear_s = 100.0;
  FdiMonitor mon2(bank, cfg, kDt);
  const Trace t = RunMonitor(mon2, u, y);
  const auto alarms = OfKind(t.events, "fdi_alarm");
  ASSERT_EQ(alarms.size(), 1u);
  EXPECT_EQ(alarms[0].sample, 300);
  EXPECT_EQ(mon2.isolated_output()[0], 2);
  EXPECT_NE(alarms[0].detail.find("largest normalized error: c"), std::string::npos);
}

TEST(FdiMonitor, GeneralizedSchemeIsolatesOneFault) {
  const StateSpaceModel m = ThreeOutputModel();
  Bank bank;
  bank.models = {m};
  for (int f = 0; f < 3; ++f) {
    Eigen::MatrixXd u, y;
    const double size = 40.0 * std::sqrt(m.innovation_covariance(f, f)) * m.output_scale(f);
    SimulateInnovationForm(
        m, 800, 30 + f, [&](int j, long k) { return j == f && k >= 400 ? size : 0.0; }, u, y);
    MonitorConfig cfg;
    cfg.structure = BankStructure::kGeneralized;
    cfg.thresholds = Thresholds({"a", "b", "c"}, 60.0);
    cfg.clear_s = 100.0;
    FdiMonitor mon(bank, cfg, kDt);
    ASSERT_EQ(mon.residual_channels(), (std::vector<std::string>{"a", "b", "c"}));
    const Trace t = RunMonitor(mon, u, y);
    const auto alarms = OfKind(t.events, "fdi_alarm");
    ASSERT_EQ(alarms.size(), 1u) << "fault on " << f;
    EXPECT_EQ(alarms[0].channel, m.outputs[f]);
    EXPECT_EQ(alarms[0].sample, 400);
    // residual f never saw the fault: it does not detect
    for (long k = 0; k < 800; ++k) EXPECT_FALSE(t.persistent(f, k) > 60.0) << k;  // NaN in the warm-up
  }
}

// Generalized: a residual whose detector has not started (its window still filling) is not "the
// quiet one". Faults on b and c make residuals b and c detect; a's residual, smoothed over more
// samples than the run has, must not be declared for being NaN.
TEST(FdiMonitor, GeneralizedNeverDeclaresAResidualThatHasNotStarted) {
  const StateSpaceModel m = ThreeOutputModel();
  Bank bank;
  bank.models = {m};
  Eigen::MatrixXd u, y;
  const double sb = 40.0 * std::sqrt(m.innovation_covariance(1, 1)) * m.output_scale(1);
  const double sc = 40.0 * std::sqrt(m.innovation_covariance(2, 2)) * m.output_scale(2);
  SimulateInnovationForm(
      m, 600, 41, [&](int j, long k) { return k >= 300 ? (j == 1   ? sb
                                                          : j == 2 ? sc
                                                                   : 0.0)
                                                       : 0.0; }, u, y);
  MonitorConfig cfg;
  cfg.structure = BankStructure::kGeneralized;
  cfg.residuals = {Spec("a", {}, {}, 1000), Spec("b", {}, {}, 1), Spec("c", {}, {}, 1)};
  cfg.thresholds = Thresholds({"a", "b", "c"}, 60.0);
  FdiMonitor mon(bank, cfg, kDt);
  const Trace t = RunMonitor(mon, u, y);
  EXPECT_GT(t.persistent(1, 400), 60.0);
  EXPECT_GT(t.persistent(2, 400), 60.0);
  EXPECT_TRUE(std::isnan(t.persistent(0, 599)));
  EXPECT_TRUE(OfKind(t.events, "fdi_alarm").empty());
}

TEST(GeneralizedObservers, VirtualSensorNeverSeesItsOwnOutput) {
  const StateSpaceModel m = ThreeOutputModel();
  GeneralizedObservers clean(m), faulty(m);
  Eigen::MatrixXd u, y;
  SimulateInnovationForm(
      m, 500, 41, [](int, long) { return 0.0; }, u, y);
  double se = 0.0, moved = 0.0;
  for (Eigen::Index k = 0; k < u.cols(); ++k) {
    Eigen::VectorXd yf = y.col(k);
    if (k >= 200) yf(1) = 0.0;  // stuck at zero
    ASSERT_EQ(clean.Step(u.col(k), y.col(k)), StepStatus::kOk);
    ASSERT_EQ(faulty.Step(u.col(k), yf), StepStatus::kOk);
    EXPECT_NEAR(faulty.Prediction(1)(1), clean.Prediction(1)(1), 1e-12);
    if (k >= 200) {
      moved = std::max(moved, std::abs(faulty.Prediction(0)(1) - clean.Prediction(0)(1)));
      se += std::pow(y(1, k) - clean.Prediction(1)(1), 2);
    }
  }
  EXPECT_GT(moved, 0.1);  // observer 0 uses output 1, so the fault moves its prediction
  // the virtual sensor is a useful estimate: its error is well below the output's spread
  const double var_y = (y.row(1).array() - y.row(1).mean()).square().mean();
  EXPECT_LT(se / 300.0, 0.5 * var_y);
  StateSpaceModel no_cov = m;
  no_cov.innovation_covariance.resize(0, 0);
  EXPECT_THROW(GeneralizedObservers{no_cov}, ModelError);
}

TEST(FdiMonitor, CusumRunsOnTheStandardizedResidual) {
  const TwoChannel sys;
  Eigen::MatrixXd u, y;
  sys.Simulate(
      500, 18, [](int j, long k) { return j == 0 && k >= 250 ? 0.15 : 0.0; }, u, y);
  MonitorConfig cfg;
  cfg.detector.type = DetectorType::kCusum;
  cfg.detector.persistence = 2;
  cfg.warmup_s = 0.5;
  cfg.thresholds = {{"y0", 1e9, 1.0, std::sqrt(2.0)}, {"y1", 1e9, 1.0, std::sqrt(2.0)}};
  FdiMonitor mon(sys.bank(), cfg, kDt);
  ResidualDetector ref(cfg.detector, 1.0, std::sqrt(2.0));
  for (Eigen::Index k = 0; k < u.cols(); ++k) {
    EXPECT_EQ(mon.Step(u.col(k), y.col(k), {}), StepStatus::kOk);
    if (k < 50) continue;
    double s = 0.0;
    const double p = ref.Update(mon.residual()(0), &s);
    EXPECT_EQ(mon.statistic()(0), s);
    if (std::isnan(p))
      EXPECT_TRUE(std::isnan(mon.persistent_statistic()(0)));
    else
      EXPECT_EQ(mon.persistent_statistic()(0), p);
  }
}

TEST(FdiMonitor, CalibratedThresholdsHoldTheirFalseAlarmRateOnOtherSeeds) {
  const TwoChannel sys;
  MonitorConfig cfg;
  cfg.clear_s = 0.0;      // every up-crossing can be an alarm
  const long N = 180000;  // half an hour per run
  ThresholdCalibrator cal({"y0", "y1"}, kDt);
  for (std::uint64_t seed : {101u, 102u}) {
    Eigen::MatrixXd u, y;
    sys.Simulate(
        N, seed, [](int, long) { return 0.0; }, u, y);
    FdiMonitor mon(sys.bank(), cfg, kDt);
    cal.BeginRun();
    for (Eigen::Index k = 0; k < N; ++k) {
      EXPECT_EQ(mon.Step(u.col(k), y.col(k), {}), StepStatus::kOk);
      cal.Add(mon.persistent_statistic(), mon.residual());
    }
    cal.EndRun();
  }
  CalibrationOptions o;
  o.false_alarms_per_hour = 100.0;
  o.margin = 1.0;
  const CalibrationReport rep = cal.Calibrate(o);
  // chi-square(1) residual: P(R > h) = lambda dt / 3600 gives h near 12
  EXPECT_NEAR(rep.channels[0].level, 12.0, 1.5);
  EXPECT_NEAR(rep.channels[0].mean, 1.0, 0.02);
  cfg.thresholds = ThresholdCalibrator::Thresholds(rep);
  long alarms = 0;
  double hours = 0.0;
  for (std::uint64_t seed : {201u, 202u}) {
    Eigen::MatrixXd u, y;
    sys.Simulate(
        N, seed, [](int, long) { return 0.0; }, u, y);
    FdiMonitor mon(sys.bank(), cfg, kDt);
    alarms += static_cast<long>(OfKind(RunMonitor(mon, u, y).events, "fdi_alarm").size());
    hours += (N - 100) * kDt / 3600.0;
  }
  // two channels at 100 per hour each over one hour: 200 alarms expected (Poisson sd 14)
  EXPECT_NEAR(static_cast<double>(alarms) / 2.0, 100.0 * hours, 30.0) << alarms;
}

// The frozen-sensor residual on the sensor's increments: exactly 1 / (moving average of
// m (c_k - 2 c_k-1 + c_k-2)^2 / 6) over the window, infinite once the window holds only a stuck sensor, and
// about 4x its fault-free level under a factor 0.5. The open-loop model (K = 0) cannot follow its
// sensor, so the prediction-error variant of the same residual does not collapse on the stuck one.
TEST(FdiMonitor, IncrementCollapseResidualSeesAStuckOrScaledSensor) {
  const TwoChannel sys;
  const long N = 1200, k_stuck = 400, k_scaled = 800, W = 50;
  Eigen::MatrixXd u, y;
  sys.Simulate(
      N, 21, [](int, long) { return 0.0; }, u, y);
  for (long k = k_stuck; k < k_scaled; ++k) y(0, k) = y(0, k_stuck - 1);  // y0 stuck at its last value
  for (long k = k_scaled; k < N; ++k) y(1, k) *= 0.5;                     // y1 at half its reading
  MonitorConfig cfg;
  ResidualSpec inc{"y0.flat", {"y0"}, {}, static_cast<int>(W)};
  inc.collapse = true;
  ResidualSpec err = inc;
  err.channel = "y0.err";
  err.collapse_of = CollapseSignal::kPredictionError;
  ResidualSpec inc1 = inc;
  inc1.channel = "y1.flat";
  inc1.outputs = {"y1"};
  cfg.residuals = {inc, err, inc1};
  FdiMonitor mon(sys.bank(), cfg, kDt);
  const Trace t = RunMonitor(mon, u, y);
  const double m = 1.0 / (sys.sv * sys.sv);  // DefaultWeight
  EXPECT_TRUE(std::isnan(t.residual(0, 0)) && std::isnan(t.residual(0, 1))) << "no second difference yet";
  for (long k : {2L, 10L, 50L, 51L, 52L, 300L, k_stuck + 10}) {
    double sum = 0.0;
    const long from = std::max(2L, k - W + 1);
    for (long j = from; j <= k; ++j) sum += m * std::pow(y(0, j) - 2.0 * y(0, j - 1) + y(0, j - 2), 2) / 6.0;
    EXPECT_NEAR(t.residual(0, k), (k - from + 1) / sum, 1e-9 * t.residual(0, k)) << k;
  }
  EXPECT_GT(t.residual(0, k_stuck + W), 1e290) << "a window of zero second differences";
  EXPECT_LT(t.residual(0, k_stuck + W - 1), 1e290) << "the first one after the onset is not zero";
  // fault-free: about 1 / (m sv^2 (1 + var of the true increments / 2 sv^2)) <= 1
  double fault_free_max = 0.0, err_during_stuck_max = 0.0, err_fault_free_max = 0.0;
  for (long k = W; k < k_stuck; ++k) {
    fault_free_max = std::max(fault_free_max, t.residual(0, k));
    err_fault_free_max = std::max(err_fault_free_max, t.residual(1, k));
  }
  for (long k = k_stuck + W; k < k_scaled; ++k) err_during_stuck_max = std::max(err_during_stuck_max, t.residual(1, k));
  EXPECT_LT(fault_free_max, 3.0);
  EXPECT_LT(err_during_stuck_max, err_fault_free_max) << "K = 0: the prediction error does not collapse";
  double before = 0.0, after = 0.0;
  for (long k = W; k < k_scaled; ++k) before += t.residual(2, k) / (k_scaled - W);
  for (long k = k_scaled + W; k < N; ++k) after += t.residual(2, k) / (N - k_scaled - W);
  EXPECT_NEAR(after / before, 4.0, 1.0) << "factor 0.5: a quarter of the increment energy";
}

// A smoothed residual starts its detector only once its window is full: with no warm-up and a
// window of W samples, the statistic is NaN through update W - 1 and finite from update W (the
// increment collapse residual: two updates later, its first two give no second difference).
TEST(FdiMonitor, SmoothedResidualStartsItsDetectorWithAFullWindow) {
  const TwoChannel sys;
  Eigen::MatrixXd u, y;
  sys.Simulate(
      100, 31, [](int, long) { return 0.0; }, u, y);
  const int W = 20;
  MonitorConfig cfg;
  cfg.warmup_s = 0.0;
  ResidualSpec flat = Spec("y0.flat", {"y0"}, {}, W);
  flat.collapse = true;
  cfg.residuals = {Spec("y0", {}, {}, 1), Spec("y1", {}, {}, W), flat};
  FdiMonitor mon(sys.bank(), cfg, kDt);
  const Trace t = RunMonitor(mon, u, y);
  EXPECT_TRUE(std::isfinite(t.persistent(0, 0))) << "no smoothing: from the first sample";
  EXPECT_TRUE(std::isnan(t.persistent(1, W - 2)));
  EXPECT_TRUE(std::isfinite(t.persistent(1, W - 1)));
  EXPECT_TRUE(std::isfinite(t.residual(1, 0))) << "the residual itself is reported from the first sample";
  EXPECT_TRUE(std::isnan(t.persistent(2, W)));
  EXPECT_TRUE(std::isfinite(t.persistent(2, W + 1)));
}

TEST(FdiMonitor, CollapseThresholdsHoldOnlyForTheirSignal) {
  const TwoChannel sys;
  MonitorConfig c;
  ResidualSpec flat = Spec("y0.flat", {"y0"}, {}, 10);
  flat.collapse = true;
  c.residuals = {Spec("y0", {}, {}, 1), flat};
  c.thresholds = Thresholds({"y0", "y0.flat"}, 5.0);
  c.thresholds[1].collapse_of = CollapseSignal::kIncrement;
  EXPECT_NO_THROW(FdiMonitor(sys.bank(), c, kDt));
  c.thresholds[1].collapse_of = CollapseSignal::kPredictionError;
  try {
    FdiMonitor mon(sys.bank(), c, kDt);
    FAIL();
  } catch (const MonitorConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'y0.flat' was calibrated on the collapse of the prediction error"),
              std::string::npos)
        << e.what();
  }
  c.thresholds[1].collapse_of.reset();
  c.thresholds[0].collapse_of = CollapseSignal::kIncrement;  // y0 is not a collapse residual
  EXPECT_THROW(FdiMonitor(sys.bank(), c, kDt), MonitorConfigError);
  EXPECT_EQ(ParseCollapseSignal(CollapseSignalName(CollapseSignal::kPredictionError)),
            CollapseSignal::kPredictionError);
  EXPECT_THROW(ParseCollapseSignal("variance"), MonitorConfigError);
}

TEST(FdiMonitor, ConfigurationErrors) {
  const TwoChannel sys;
  const Bank bank = sys.bank();
  auto build = [&](MonitorConfig c) { FdiMonitor mon(bank, c, kDt); };
  MonitorConfig c;
  c.residuals = {Spec("y0", {"nope"}, {}, 1)};
  EXPECT_THROW(build(c), MonitorConfigError);
  c = {};
  c.thresholds = Thresholds({"y0"}, 5.0);  // y1 missing
  EXPECT_THROW(build(c), MonitorConfigError);
  c.thresholds = Thresholds({"y0", "y1", "y2"}, 5.0);
  EXPECT_THROW(build(c), MonitorConfigError);
  c = {};
  c.detector.persistence = 0;
  EXPECT_THROW(build(c), MonitorConfigError);
  c = {};
  c.residuals = {Spec("y0", {"y0", "y1"}, {1.0}, 1)};
  EXPECT_THROW(build(c), MonitorConfigError);
  c = {};
  c.structure = BankStructure::kGlobal;  // needs one model
  EXPECT_THROW(build(c), MonitorConfigError);
  EXPECT_THROW(ParseBankStructure("tree"), MonitorConfigError);
  EXPECT_THROW(ParseDetectorType("magic"), MonitorConfigError);
  EXPECT_EQ(ParseDetectorType(DetectorTypeName(DetectorType::kGlr)), DetectorType::kGlr);
  c = {};
  c.event_capacity = 0;
  EXPECT_THROW(build(c), MonitorConfigError);
  // a bad sample is not a configuration error: Step rejects it (tests/fdi/monitor_step_test.cpp)
}

TEST(DefaultWeight, FromCovarianceThenFitThenScale) {
  StateSpaceModel m = FirstOrder("y", 0.5, 1.0, 0.0, 0.25);
  m.output_scale(0) = 2.0;
  EXPECT_DOUBLE_EQ(DefaultWeight(m, 0), 1.0 / (0.25 * 4.0));
  m.innovation_covariance.resize(0, 0);
  m.fit = {{90.0, 50.0, 10.0}};
  EXPECT_NEAR(DefaultWeight(m, 0), 1.0 / (0.1 * 4.0), 1e-12);
  m.fit = {{100.0, 50.0, 10.0}};
  EXPECT_NEAR(DefaultWeight(m, 0), 1.0 / (1e-6 * 4.0), 1e-3);
  m.fit.clear();
  EXPECT_DOUBLE_EQ(DefaultWeight(m, 0), 0.25);
}

}  // namespace
}  // namespace helisim::fdi
