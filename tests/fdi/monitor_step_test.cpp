// FdiMonitor's flight-software face: Step's status for bad samples (and that a rejected sample
// leaves no trace), its counters, the event ring, and the events' numbers and their text (the
// exact strings the monitor built in Step before events became numbers).

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <type_traits>

#include <gtest/gtest.h>

#include "fdi/monitor.h"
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
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The formatting of the event texts before this change (fdi/monitor.cpp's Num: ostream precision 4).
std::string OldNum(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

StateSpaceModel Model(const std::vector<std::string>& outputs, int order, double a, double b, double k) {
  const auto q = static_cast<Eigen::Index>(outputs.size());
  StateSpaceModel m;
  m.dt = kDt;
  m.inputs = {"u"};
  m.outputs = outputs;
  m.order = order;
  m.markov_parameters = 1;
  m.A = a * Eigen::MatrixXd::Identity(order, order);
  m.B = Eigen::MatrixXd::Constant(order, 1, b);
  m.C = Eigen::MatrixXd::Constant(q, order, 1.0);
  m.D = Eigen::MatrixXd::Zero(q, 1);
  m.K = Eigen::MatrixXd::Constant(order, q, k);
  m.input_offset = Eigen::VectorXd::Zero(1);
  m.output_offset = Eigen::VectorXd::Zero(q);
  m.input_scale = Eigen::VectorXd::Ones(1);
  m.output_scale = Eigen::VectorXd::Ones(q);
  m.output_max_deviation = Eigen::VectorXd::Ones(q);
  m.innovation_covariance = Eigen::MatrixXd::Identity(q, q);
  return m;
}

// Models that always predict 0 (A = B = K = 0), so that a residual is exactly its weighted y^2.
Bank ZeroDedicated() {
  Bank b;
  b.models = {Model({"y0"}, 1, 0.0, 0.0, 0.0), Model({"y1"}, 1, 0.0, 0.0, 0.0)};
  return b;
}
Bank ZeroFull() {
  Bank b;
  b.models = {Model({"y0", "y1"}, 1, 0.0, 0.0, 0.0)};
  return b;
}

// The observable state of a monitor after a sample.
struct Snapshot {
  Eigen::VectorXd residual, statistic, persistent, prediction;
  std::vector<AlarmLevel> alarm;
  std::vector<int> isolated;
  bool inside = true;
  long samples = 0;
};
Snapshot Snap(const FdiMonitor& m) {
  return {m.residual(), m.statistic(),       m.persistent_statistic(), m.prediction(),
          m.alarm(),    m.isolated_output(), m.inside_envelope(),      m.samples()};
}
// NaN == NaN here: a value that is NaN in both is the same value.
bool Same(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!(a(i) == b(i) || (std::isnan(a(i)) && std::isnan(b(i))))) return false;
  return true;
}
void ExpectSame(const Snapshot& a, const Snapshot& b, const std::string& where) {
  EXPECT_TRUE(Same(a.residual, b.residual)) << where;
  EXPECT_TRUE(Same(a.statistic, b.statistic)) << where;
  EXPECT_TRUE(Same(a.persistent, b.persistent)) << where;
  EXPECT_TRUE(Same(a.prediction, b.prediction)) << where;
  EXPECT_EQ(a.alarm, b.alarm) << where;
  EXPECT_EQ(a.isolated, b.isolated) << where;
  EXPECT_EQ(a.inside, b.inside) << where;
  EXPECT_EQ(a.samples, b.samples) << where;
}
bool SameEvent(const MonitorEvent& a, const MonitorEvent& b) {
  auto same = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  bool env = true;
  for (int i = 0; i < kNumEnvelopeLimits; ++i)
    env = env && same(a.envelope_value[i], b.envelope_value[i]) && same(a.envelope_limit[i], b.envelope_limit[i]);
  return a.sample == b.sample && a.t == b.t && a.kind == b.kind && a.residual == b.residual &&
         same(a.statistic, b.statistic) && same(a.threshold, b.threshold) && a.isolated_output == b.isolated_output &&
         a.envelope_violated == b.envelope_violated && env;
}

TEST(FdiMonitorStep, IsNoexceptAndItsStatusMustBeUsed) {
  static_assert(noexcept(std::declval<FdiMonitor&>().Step(std::declval<const Eigen::VectorXd&>(),
                                                          std::declval<const Eigen::VectorXd&>(),
                                                          std::declval<const EnvelopeSample&>())));
  static_assert(std::is_same_v<decltype(std::declval<FdiMonitor&>().Step(std::declval<const Eigen::VectorXd&>(),
                                                                         std::declval<const Eigen::VectorXd&>(),
                                                                         std::declval<const EnvelopeSample&>())),
                               StepStatus>);
  EXPECT_STREQ(StepStatusName(StepStatus::kOk), "ok");
  EXPECT_STREQ(StepStatusName(StepStatus::kRejectedWrongSize), "rejected_wrong_size");
  EXPECT_STREQ(StepStatusName(StepStatus::kRejectedNonFiniteInput), "rejected_non_finite_input");
  EXPECT_STREQ(StepStatusName(StepStatus::kRejectedNonFiniteOutput), "rejected_non_finite_output");
  EXPECT_STREQ(StepStatusName(StepStatus::kRejectedNonFiniteEnvelope), "rejected_non_finite_envelope");
}

TEST(FdiMonitorStep, RejectsEachKindOfBadSampleAndCountsIt) {
  MonitorConfig cfg;
  cfg.thresholds = {{"y0", 5.0, 0.0, 1.0}, {"y1", 5.0, 0.0, 1.0}};
  FdiMonitor mon(ZeroDedicated(), cfg, kDt);
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(1), y = Eigen::VectorXd::Zero(2);
  const Eigen::VectorXd u_nan = Eigen::VectorXd::Constant(1, kNaN);
  const Eigen::VectorXd u_inf = Eigen::VectorXd::Constant(1, -kInf);
  const Eigen::VectorXd y_inf = (Eigen::VectorXd(2) << 0.0, kInf).finished();
  const Eigen::VectorXd y_nan = (Eigen::VectorXd(2) << kNaN, 0.0).finished();
  EnvelopeSample env_nan, env_inf;
  env_nan.pitch = kNaN;
  env_inf.vertical_speed = -kInf;

  EXPECT_EQ(mon.Step(u, y, {}), StepStatus::kOk);
  EXPECT_EQ(mon.Step(u_nan, y, {}), StepStatus::kRejectedNonFiniteInput);
  EXPECT_EQ(mon.counters().last_rejection, StepStatus::kRejectedNonFiniteInput);
  EXPECT_EQ(mon.counters().last_rejection_index, 0);
  EXPECT_EQ(mon.counters().last_rejection_sample, 1);
  EXPECT_EQ(mon.Step(u_inf, y, {}), StepStatus::kRejectedNonFiniteInput);
  EXPECT_EQ(mon.Step(u, y_inf, {}), StepStatus::kRejectedNonFiniteOutput);
  EXPECT_EQ(mon.counters().last_rejection_index, 1);  // y1
  EXPECT_EQ(mon.Step(u, y_nan, {}), StepStatus::kRejectedNonFiniteOutput);
  EXPECT_EQ(mon.counters().last_rejection_index, 0);  // y0
  EXPECT_EQ(mon.Step(u, y, env_nan), StepStatus::kRejectedNonFiniteEnvelope);
  EXPECT_EQ(mon.counters().last_rejection_index, static_cast<int>(EnvelopeLimit::kPitch));
  EXPECT_EQ(mon.Step(u, y, env_inf), StepStatus::kRejectedNonFiniteEnvelope);
  EXPECT_EQ(mon.counters().last_rejection_index, static_cast<int>(EnvelopeLimit::kVerticalSpeed));
  EXPECT_EQ(mon.Step(Eigen::VectorXd::Zero(2), y, {}), StepStatus::kRejectedWrongSize);
  EXPECT_EQ(mon.Step(u, Eigen::VectorXd::Zero(3), {}), StepStatus::kRejectedWrongSize);
  EXPECT_EQ(mon.counters().last_rejection_index, -1);
  // the first failing check names the status: size, then input, then output, then envelope
  EXPECT_EQ(mon.Step(u_nan, y_nan, env_nan), StepStatus::kRejectedNonFiniteInput);
  EXPECT_EQ(mon.Step(u, y_nan, env_nan), StepStatus::kRejectedNonFiniteOutput);
  EXPECT_EQ(mon.Step(u_nan, Eigen::VectorXd::Zero(1), {}), StepStatus::kRejectedWrongSize);
  EXPECT_EQ(mon.Step(u, y, {}), StepStatus::kOk);

  const StepCounters& c = mon.counters();
  EXPECT_EQ(c.accepted, 2);
  EXPECT_EQ(mon.samples(), 2);
  EXPECT_EQ(c.rejected_non_finite_input, 3);
  EXPECT_EQ(c.rejected_non_finite_output, 3);
  EXPECT_EQ(c.rejected_non_finite_envelope, 2);
  EXPECT_EQ(c.rejected_wrong_size, 3);
  EXPECT_EQ(c.rejected(), 11);
  EXPECT_EQ(c.last_rejection, StepStatus::kRejectedWrongSize);
  EXPECT_EQ(c.last_rejection_sample, 1);  // the count of accepted samples when it came
  EXPECT_EQ(c.events_dropped, 0);
  EXPECT_EQ(mon.event_count(), 0u);
}

TEST(FdiMonitorStep, NonFiniteEnvelopeIsIgnoredWithTheEnvelopeDisabled) {
  MonitorConfig cfg;
  cfg.envelope.enabled = false;
  FdiMonitor mon(ZeroDedicated(), cfg, kDt);
  EnvelopeSample env;
  env.roll = kNaN;
  env.horizontal_speed = kInf;
  EXPECT_EQ(mon.Step(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(2), env), StepStatus::kOk);
  EXPECT_TRUE(mon.inside_envelope());
  EXPECT_EQ(mon.counters().rejected(), 0);
}

// Two monitors on the same good samples, one also given bad samples in between, in every alarm
// state (none, warning, alarm, clearing) and with every stateful part (observers with memory,
// smoothing, persistence, CUSUM and GLR, an increment collapse residual): after every good sample
// both are the same, and a bad sample changes nothing.
TEST(FdiMonitorStep, ARejectedSampleLeavesTheMonitorAsIfItNeverCame) {
  const long N = 600;
  testing::Gaussian g(21);
  Eigen::MatrixXd u(1, N), y(2, N);
  std::vector<EnvelopeSample> env(N);
  double x[2] = {0.0, 0.0};
  for (long k = 0; k < N; ++k) {
    u(0, k) = g();
    const double fault0 = k >= 150 && k < 260 ? 4.0 : 0.0;  // an alarm, then its clearing
    const double fault1 = k >= 330 && k < 420 ? 4.0 : 0.0;  // a warning (outside), confirmed at re-entry
    y(0, k) = x[0] + 0.1 * g() + fault0;
    y(1, k) = x[1] + 0.1 * g() + fault1;
    x[0] = 0.8 * x[0] + 0.5 * u(0, k);
    x[1] = 0.6 * x[1] - 0.4 * u(0, k);
    if (k >= 300 && k < 360) env[k].roll = 0.3;  // outside
  }
  Bank bank;
  bank.models = {Model({"y0"}, 1, 0.8, 0.5, 0.3), Model({"y1"}, 1, 0.6, -0.4, 0.2)};
  bank.models[0].innovation_covariance(0, 0) = 0.01;
  bank.models[1].innovation_covariance(0, 0) = 0.01;
  for (DetectorType type : {DetectorType::kThreshold, DetectorType::kCusum, DetectorType::kGlr}) {
    MonitorConfig cfg;
    cfg.detector.type = type;
    cfg.detector.persistence = 3;
    cfg.detector.glr_window = 20;
    cfg.warmup_s = 0.2;
    cfg.clear_s = 0.3;
    ResidualSpec flat = Spec("y0.flat", {"y0"}, {}, 10);
    flat.collapse = true;
    cfg.residuals = {Spec("y0", {}, {}, 1), Spec("y1", {}, {}, 4), flat};
    const double h = type == DetectorType::kThreshold ? 30.0 : 40.0;
    cfg.thresholds = {{"y0", h, 1.0, 1.4}, {"y1", h, 1.0, 1.4}, {"y0.flat", 1e6, 1.0, 1.0}};
    FdiMonitor clean(bank, cfg, kDt), bumpy(bank, cfg, kDt);
    const std::string name = DetectorTypeName(type);
    std::vector<MonitorEvent> clean_events, bumpy_events;
    long bad = 0;
    for (long k = 0; k < N; ++k) {
      const Eigen::VectorXd uk = u.col(k), yk = y.col(k);
      if (k % 7 == 3) {  // bad samples of every kind before this good one
        const Snapshot before = Snap(bumpy);
        Eigen::VectorXd ub = uk, yb = yk;
        ub(0) = kNaN;
        EXPECT_EQ(bumpy.Step(ub, yk, env[k]), StepStatus::kRejectedNonFiniteInput);
        yb(k % 2) = k % 3 ? kInf : kNaN;
        EXPECT_EQ(bumpy.Step(uk, yb, env[k]), StepStatus::kRejectedNonFiniteOutput);
        EnvelopeSample eb = env[k];
        eb.horizontal_speed = kNaN;  // NaN compares false: taken, it would read as inside
        EXPECT_EQ(bumpy.Step(uk, yk, eb), StepStatus::kRejectedNonFiniteEnvelope);
        EXPECT_EQ(bumpy.Step(uk, Eigen::VectorXd::Zero(1), env[k]), StepStatus::kRejectedWrongSize);
        bad += 4;
        ExpectSame(Snap(bumpy), before, name + " after bad samples at " + std::to_string(k));
        EXPECT_EQ(bumpy.event_count(), 0u);
      }
      ASSERT_EQ(clean.Step(uk, yk, env[k]), StepStatus::kOk);
      ASSERT_EQ(bumpy.Step(uk, yk, env[k]), StepStatus::kOk);
      ExpectSame(Snap(bumpy), Snap(clean), name + " at sample " + std::to_string(k));
      for (auto& e : clean.TakeEvents()) clean_events.push_back(e);
      for (auto& e : bumpy.TakeEvents()) bumpy_events.push_back(e);
    }
    ASSERT_EQ(bumpy_events.size(), clean_events.size()) << name;
    for (size_t i = 0; i < clean_events.size(); ++i) EXPECT_TRUE(SameEvent(bumpy_events[i], clean_events[i])) << i;
    // the run went through the states the test is about
    auto count = [&](MonitorEventKind kind) {
      long n = 0;
      for (const auto& e : clean_events) n += e.kind == kind;
      return n;
    };
    EXPECT_GE(count(MonitorEventKind::kAlarm), 1) << name;
    // a CUSUM that saw the fault takes far longer than the record to come back down
    if (type != DetectorType::kCusum) EXPECT_GE(count(MonitorEventKind::kClear), 1) << name;
    EXPECT_GE(count(MonitorEventKind::kWarning), 1) << name;
    EXPECT_GE(count(MonitorEventKind::kConfirmation), 1) << name;
    EXPECT_EQ(bumpy.counters().rejected(), bad);
    EXPECT_EQ(bumpy.counters().accepted, N);
    EXPECT_EQ(clean.counters().rejected(), 0);
  }
}

TEST(GeneralizedObserversStep, ARejectedSampleLeavesTheObserversAsTheyWere) {
  Bank b;
  b.models = {Model({"y0", "y1", "y2"}, 2, 0.7, 0.4, 0.1)};
  GeneralizedObservers clean(b.models[0]), bumpy(b.models[0]);
  testing::Gaussian g(5);
  for (long k = 0; k < 200; ++k) {
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, g());
    const Eigen::VectorXd y = (Eigen::VectorXd(3) << g(), g(), g()).finished();
    if (k % 9 == 4) {
      const Eigen::VectorXd before = bumpy.Prediction(1);
      Eigen::VectorXd bad = y;
      bad(2) = kNaN;
      EXPECT_EQ(bumpy.Step(u, bad), StepStatus::kRejectedNonFiniteOutput);
      EXPECT_EQ(bumpy.Step(Eigen::VectorXd::Constant(1, kInf), y), StepStatus::kRejectedNonFiniteInput);
      EXPECT_EQ(bumpy.Step(u, Eigen::VectorXd::Zero(2)), StepStatus::kRejectedWrongSize);
      EXPECT_TRUE(Same(bumpy.Prediction(1), before));
    }
    ASSERT_EQ(clean.Step(u, y), StepStatus::kOk);
    ASSERT_EQ(bumpy.Step(u, y), StepStatus::kOk);
    for (int j = 0; j < 3; ++j) EXPECT_TRUE(Same(bumpy.Prediction(j), clean.Prediction(j))) << k;
  }
}

// The dedicated bank of zero predictors: R_j = y_j^2 exactly, so every number of every event is known.
TEST(FdiMonitorEvents, NumbersAndTextOfEachKind) {
  MonitorConfig cfg;
  cfg.warmup_s = 0.0;
  cfg.clear_s = 0.02;  // two quiet samples
  cfg.residuals = {Spec("y0", {}, {1.0}, 1), Spec("y1", {}, {1.0}, 1)};
  cfg.thresholds = {{"y0", 5.0, 0.0, 1.0}, {"y1", 5.0, 0.0, 1.0}};
  FdiMonitor mon(ZeroDedicated(), cfg, kDt);
  EnvelopeSample out;  // outside: horizontal speed and roll
  out.horizontal_speed = 12.3456;
  out.roll = -0.2;
  struct Sample {
    double y0, y1;
    bool outside;
  };
  const Sample samples[] = {
      {0.0, 0.0, false},   // 0
      {0.0, 3.0, false},   // 1: fdi_alarm y1 (R = 9)
      {0.0, 0.0, false},   // 2
      {0.0, 0.0, false},   // 3: fdi_clear y1
      {0.0, 0.0, true},    // 4: envelope_exit
      {2.5, 0.0, true},    // 5: fdi_warning y0 (R = 6.25)
      {0.0, 0.0, true},    // 6: fdi_warning_cleared y0
      {111.1, 0.0, true},  // 7: fdi_warning y0 (R = 12343.21)
      {3.1, 0.0, false},   // 8: envelope_entry, fdi_confirmation y0 (R = 9.61)
  };
  std::vector<MonitorEvent> ev;
  for (const auto& s : samples) {
    ASSERT_EQ(mon.Step(Eigen::VectorXd::Zero(1), (Eigen::VectorXd(2) << s.y0, s.y1).finished(),
                       s.outside ? out : EnvelopeSample{}),
              StepStatus::kOk);
    for (auto& e : mon.TakeEvents()) ev.push_back(e);
  }
  ASSERT_EQ(ev.size(), 8u);
  const MonitorEventKind kinds[] = {MonitorEventKind::kAlarm,          MonitorEventKind::kClear,
                                    MonitorEventKind::kEnvelopeExit,   MonitorEventKind::kWarning,
                                    MonitorEventKind::kWarningCleared, MonitorEventKind::kWarning,
                                    MonitorEventKind::kEnvelopeEntry,  MonitorEventKind::kConfirmation};
  const long sample_of[] = {1, 3, 4, 5, 6, 7, 8, 8};
  const int residual_of[] = {1, 1, -1, 0, 0, 0, -1, 0};
  for (size_t i = 0; i < ev.size(); ++i) {
    EXPECT_EQ(ev[i].kind, kinds[i]) << i;
    EXPECT_EQ(ev[i].sample, sample_of[i]) << i;
    EXPECT_DOUBLE_EQ(ev[i].t, static_cast<double>(sample_of[i]) * kDt) << i;
    EXPECT_EQ(ev[i].residual, residual_of[i]) << i;
    if (residual_of[i] >= 0) {
      EXPECT_EQ(ev[i].threshold, 5.0) << i;
      EXPECT_EQ(ev[i].isolated_output, residual_of[i]) << i;
    }
  }
  EXPECT_EQ(ev[0].statistic, 9.0);
  EXPECT_EQ(ev[1].statistic, 0.0);  // s~ when it cleared
  EXPECT_EQ(ev[3].statistic, 6.25);
  EXPECT_EQ(ev[5].statistic, 111.1 * 111.1);
  EXPECT_EQ(ev[7].statistic, 3.1 * 3.1);
  // the envelope: which limits, their values and limits
  for (int i : {2, 3, 5}) {
    EXPECT_TRUE(ev[i].violates(EnvelopeLimit::kHorizontalSpeed));
    EXPECT_FALSE(ev[i].violates(EnvelopeLimit::kVerticalSpeed));
    EXPECT_FALSE(ev[i].violates(EnvelopeLimit::kPitch));
    EXPECT_TRUE(ev[i].violates(EnvelopeLimit::kRoll));
    EXPECT_EQ(ev[i].envelope_violated, 0b1001);
    EXPECT_EQ(ev[i].envelope_value[static_cast<int>(EnvelopeLimit::kHorizontalSpeed)], 12.3456);
    EXPECT_EQ(ev[i].envelope_value[static_cast<int>(EnvelopeLimit::kRoll)], 0.2);  // |roll|
    EXPECT_EQ(ev[i].envelope_limit[static_cast<int>(EnvelopeLimit::kHorizontalSpeed)], 10.0);
    EXPECT_EQ(ev[i].envelope_limit[static_cast<int>(EnvelopeLimit::kRoll)], cfg.envelope.max_roll);
  }
  EXPECT_EQ(ev[6].envelope_violated, 0);

  // the text, as events.csv has it
  const char* kind_names[] = {"fdi_alarm",           "fdi_clear",   "envelope_exit",  "fdi_warning",
                              "fdi_warning_cleared", "fdi_warning", "envelope_entry", "fdi_confirmation"};
  const std::string channels[] = {"y1", "y1", "", "y0", "y0", "y0", "", "y0"};
  const std::string envelope = "horizontal speed 12.35 m/s > 10 m/s, roll 0.2 rad > 0.1745 rad";
  const std::string details[] = {
      "s~ = 9 > 5 (threshold)",
      "at or below the threshold for 0.02 s",
      envelope,
      "s~ = 6.25 > 5 (threshold); outside the envelope: " + envelope,
      "detection ended outside the envelope",
      "s~ = 1.234e+04 > 5 (threshold); outside the envelope: " + envelope,
      "back inside the identification envelope",
      "s~ = 9.61 > 5 (threshold); back inside the envelope",
  };
  for (size_t i = 0; i < ev.size(); ++i) {
    EXPECT_STREQ(EventKindName(ev[i].kind), kind_names[i]) << i;
    EXPECT_EQ(EventChannel(ev[i], mon), channels[i]) << i;
    EXPECT_EQ(EventDetail(ev[i], mon), details[i]) << i;
  }
  // the same strings the monitor built in Step before (its formatter, ostream precision 4)
  const std::string old_env = "horizontal speed " + OldNum(12.3456) + " m/s > " + OldNum(10.0) + " m/s, roll " +
                              OldNum(0.2) + " rad > " + OldNum(cfg.envelope.max_roll) + " rad";
  EXPECT_EQ(EventDetail(ev[2], mon), old_env);
  EXPECT_EQ(EventDetail(ev[5], mon),
            "s~ = " + OldNum(111.1 * 111.1) + " > " + OldNum(5.0) + " (threshold); outside the envelope: " + old_env);
  EXPECT_EQ(EventDetail(ev[1], mon), "at or below the threshold for " + OldNum(0.02) + " s");
}

TEST(FdiMonitorEvents, NumberFormattingMatchesTheOldFormatter) {
  // "%.4g" against ostream precision 4 on awkward values
  MonitorConfig cfg;
  cfg.warmup_s = 0.0;
  cfg.residuals = {Spec("y0", {}, {1.0}, 1), Spec("y1", {}, {1.0}, 1)};
  for (double h : {1e-7, 0.1, 1.0 / 3.0, 2.0, 99999.5, 123456789.0, 5e300}) {
    cfg.thresholds = {{"y0", h, 0.0, 1.0}, {"y1", h, 0.0, 1.0}};
    FdiMonitor mon(ZeroDedicated(), cfg, kDt);
    const double y0 = std::sqrt(h) * 1.7;
    ASSERT_EQ(mon.Step(Eigen::VectorXd::Zero(1), (Eigen::VectorXd(2) << y0, 0.0).finished(), {}), StepStatus::kOk);
    const auto ev = mon.TakeEvents();
    ASSERT_EQ(ev.size(), 1u) << h;
    EXPECT_EQ(EventDetail(ev[0], mon), "s~ = " + OldNum(y0 * y0) + " > " + OldNum(h) + " (threshold)") << h;
  }
}

TEST(FdiMonitorEvents, CusumAndGlrNameTheirDetector) {
  for (DetectorType type : {DetectorType::kCusum, DetectorType::kGlr}) {
    MonitorConfig cfg;
    cfg.warmup_s = 0.0;
    cfg.detector.type = type;
    cfg.detector.cusum_drift = 0.0;
    cfg.residuals = {Spec("y0", {}, {1.0}, 1), Spec("y1", {}, {1.0}, 1)};
    cfg.thresholds = {{"y0", 3.0, 0.0, 2.0}, {"y1", 3.0, 0.0, 2.0}};
    FdiMonitor mon(ZeroDedicated(), cfg, kDt);
    ASSERT_EQ(mon.Step(Eigen::VectorXd::Zero(1), (Eigen::VectorXd(2) << 3.0, 0.0).finished(), {}), StepStatus::kOk);
    const auto ev = mon.TakeEvents();
    ASSERT_EQ(ev.size(), 1u);
    // z = (9 - 0) / 2 = 4.5: CUSUM max(0, 4.5 - 0) = 4.5; GLR 4.5^2 / 2 = 10.12
    const double s = type == DetectorType::kCusum ? 4.5 : 4.5 * 4.5 / 2.0;
    EXPECT_EQ(ev[0].statistic, s);
    EXPECT_EQ(EventDetail(ev[0], mon), "s~ = " + OldNum(s) + " > 3 (" + DetectorTypeName(type) + ")");
  }
}

TEST(FdiMonitorEvents, GlobalNamesTheLargestNormalizedErrorGeneralizedTheQuietResidual) {
  {
    MonitorConfig cfg;
    cfg.structure = BankStructure::kGlobal;
    cfg.warmup_s = 0.0;
    cfg.thresholds = {{"global", 5.0, 0.0, 1.0}};
    FdiMonitor mon(ZeroFull(), cfg, kDt);
    ASSERT_EQ(mon.Step(Eigen::VectorXd::Zero(1), (Eigen::VectorXd(2) << 1.0, 3.0).finished(), {}), StepStatus::kOk);
    const auto ev = mon.TakeEvents();
    ASSERT_EQ(ev.size(), 1u);
    EXPECT_EQ(ev[0].statistic, 10.0);  // e' S^-1 e, S = I
    EXPECT_EQ(ev[0].isolated_output, 1);
    EXPECT_EQ(EventChannel(ev[0], mon), "global");
    EXPECT_EQ(EventDetail(ev[0], mon), "s~ = 10 > 5 (threshold); largest normalized error: y1");
  }
  {
    MonitorConfig cfg;
    cfg.structure = BankStructure::kGeneralized;
    cfg.warmup_s = 0.0;
    cfg.thresholds = {{"y0", 5.0, 0.0, 1.0}, {"y1", 5.0, 0.0, 1.0}};
    FdiMonitor mon(ZeroFull(), cfg, kDt);
    // observer y0 uses y1 only: residual y0 = y1^2 detects, residual y1 = y0^2 is quiet: y1 declared
    ASSERT_EQ(mon.Step(Eigen::VectorXd::Zero(1), (Eigen::VectorXd(2) << 0.0, 3.0).finished(), {}), StepStatus::kOk);
    const auto ev = mon.TakeEvents();
    ASSERT_EQ(ev.size(), 1u);
    EXPECT_EQ(ev[0].kind, MonitorEventKind::kAlarm);
    EXPECT_EQ(ev[0].residual, 1);
    EXPECT_EQ(EventChannel(ev[0], mon), "y1");
    EXPECT_EQ(EventDetail(ev[0], mon), "every residual but y1's detects");
  }
}

TEST(FdiMonitorEvents, RingKeepsTheNewestAndCountsTheDropped) {
  MonitorConfig cfg;
  cfg.warmup_s = 0.0;
  cfg.clear_s = 0.0;       // clears at the first quiet sample
  cfg.event_capacity = 1;  // raised to 3: two residuals and the envelope
  cfg.residuals = {Spec("y0", {}, {1.0}, 1), Spec("y1", {}, {1.0}, 1)};
  cfg.thresholds = {{"y0", 5.0, 0.0, 1.0}, {"y1", 5.0, 0.0, 1.0}};
  FdiMonitor mon(ZeroDedicated(), cfg, kDt);
  EnvelopeSample out;
  out.pitch = 1.0;
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(1);
  // one sample with three events: envelope_exit, fdi_warning y0, fdi_warning y1: nothing lost
  ASSERT_EQ(mon.Step(u, Eigen::VectorXd::Constant(2, 3.0), out), StepStatus::kOk);
  ASSERT_EQ(mon.event_count(), 3u);
  EXPECT_EQ(mon.event(0).kind, MonitorEventKind::kEnvelopeExit);
  EXPECT_EQ(mon.event(1).residual, 0);
  EXPECT_EQ(mon.event(2).residual, 1);
  EXPECT_EQ(mon.counters().events_dropped, 0);
  EXPECT_THROW(mon.event(3), std::out_of_range);
  // not taken: the next sample's two withdrawals overwrite the two oldest
  ASSERT_EQ(mon.Step(u, Eigen::VectorXd::Zero(2), out), StepStatus::kOk);
  ASSERT_EQ(mon.event_count(), 3u);
  EXPECT_EQ(mon.counters().events_dropped, 2);
  EXPECT_EQ(mon.event(0).kind, MonitorEventKind::kWarning);
  EXPECT_EQ(mon.event(0).residual, 1);
  EXPECT_EQ(mon.event(1).kind, MonitorEventKind::kWarningCleared);
  EXPECT_EQ(mon.event(1).residual, 0);
  EXPECT_EQ(mon.event(2).kind, MonitorEventKind::kWarningCleared);
  EXPECT_EQ(mon.event(2).residual, 1);
  EXPECT_EQ(mon.event(2).sample, 1);
  const auto taken = mon.TakeEvents();
  ASSERT_EQ(taken.size(), 3u);
  EXPECT_EQ(taken[0].kind, MonitorEventKind::kWarning);
  EXPECT_EQ(taken[2].kind, MonitorEventKind::kWarningCleared);
  EXPECT_EQ(mon.event_count(), 0u);
  ASSERT_EQ(mon.Step(u, Eigen::VectorXd::Zero(2), {}), StepStatus::kOk);
  ASSERT_EQ(mon.event_count(), 1u);
  EXPECT_EQ(mon.event(0).kind, MonitorEventKind::kEnvelopeEntry);
  mon.ClearEvents();
  EXPECT_EQ(mon.event_count(), 0u);
  EXPECT_TRUE(mon.TakeEvents().empty());
}

}  // namespace
}  // namespace helisim::fdi
