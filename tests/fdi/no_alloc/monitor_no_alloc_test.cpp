// FdiMonitor::Step allocates nothing on any path: quiet samples, every alarm transition, envelope
// exits and entries, a full event ring, rejected samples; for every structure and detector. An
// executable of its own: it replaces malloc (glibc: through __libc_malloc) to count the calls made
// while a test says so, which catches operator new (libstdc++ allocates through malloc) and
// Eigen's heap (std::malloc) alike.

#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "fdi/monitor.h"

#if defined(__GLIBC__)
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t n, size_t size);
void* __libc_realloc(void* p, size_t size);
void* __libc_memalign(size_t alignment, size_t size);
}
namespace {

bool g_counting = false;
long g_allocations = 0;
}  // namespace
extern "C" {
void* malloc(size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_malloc(size);
}
void* calloc(size_t n, size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_realloc(p, size);
}
void* aligned_alloc(size_t alignment, size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** p, size_t alignment, size_t size) {
  if (g_counting) ++g_allocations;
  *p = __libc_memalign(alignment, size);
  return *p ? 0 : 12;  // ENOMEM
}
}
#endif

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

// Counts the allocations made in its lifetime.
class AllocationCounter {
 public:
  AllocationCounter() {
#if defined(__GLIBC__)
    g_allocations = 0;
    g_counting = true;
#endif
  }
  ~AllocationCounter() { Stop(); }
  long Stop() {
#if defined(__GLIBC__)
    g_counting = false;
    return g_allocations;
#else
    return 0;
#endif
  }
};

StateSpaceModel Model(const std::vector<std::string>& outputs, int order, double a) {
  const auto q = static_cast<Eigen::Index>(outputs.size());
  StateSpaceModel m;
  m.dt = kDt;
  m.inputs = {"u0", "u1"};
  m.outputs = outputs;
  m.order = order;
  m.markov_parameters = 1;
  m.A = a * Eigen::MatrixXd::Identity(order, order);
  m.B = Eigen::MatrixXd::Constant(order, 2, 0.3);
  m.C = Eigen::MatrixXd::Constant(q, order, 1.0);
  for (Eigen::Index i = 0; i < q; ++i) m.C(i, i % order) += 1.0 + static_cast<double>(i);
  m.D = Eigen::MatrixXd::Zero(q, 2);
  m.K = Eigen::MatrixXd::Constant(order, q, 0.05);
  m.input_offset = Eigen::VectorXd::Zero(2);
  m.output_offset = Eigen::VectorXd::Zero(q);
  m.input_scale = Eigen::VectorXd::Ones(2);
  m.output_scale = Eigen::VectorXd::Ones(q);
  m.output_max_deviation = Eigen::VectorXd::Ones(q);
  m.innovation_covariance = Eigen::MatrixXd::Identity(q, q);
  return m;
}

// Sample k: faults on output 1 in [100, 200) and on output 0 in [300, 340), outside the envelope
// in [150, 320) and every other 10 samples in [400, 480): alarms, warnings, withdrawals,
// confirmations, clearings and envelope events.
void Sample(long k, Eigen::VectorXd* u, Eigen::VectorXd* y, EnvelopeSample* env) {
  const double t = static_cast<double>(k);
  (*u)(0) = std::sin(0.05 * t);
  (*u)(1) = std::cos(0.03 * t);
  for (Eigen::Index j = 0; j < y->size(); ++j) (*y)(j) = 0.1 * std::sin(0.7 * t + static_cast<double>(j));
  if (k >= 100 && k < 200) (*y)(1) += 30.0;
  if (k >= 300 && k < 340) (*y)(0) += 30.0;
  *env = EnvelopeSample{};
  if (k >= 150 && k < 320) env->roll = 1.0;
  if (k >= 400 && k < 480 && (k / 10) % 2 == 0) env->pitch = -1.0;  // in and out: a burst of events
}

TEST(FdiMonitorNoAlloc, TheCounterSeesAllocations) {
  AllocationCounter count;
  std::vector<double>* v = new std::vector<double>(100, 1.0);
  Eigen::VectorXd e = Eigen::VectorXd::Ones(1000);
  delete v;
  EXPECT_GE(count.Stop(), 3) << "the malloc replacement does not see allocations: this test would prove nothing";
  EXPECT_EQ(e.sum(), 1000.0);
}

TEST(FdiMonitorNoAlloc, StepAllocatesNothingOnAnyPath) {
#if !defined(__GLIBC__)
  GTEST_SKIP() << "needs glibc's __libc_malloc";
#endif
  struct Case {
    BankStructure structure;
    DetectorType detector;
    bool kinematic = false;  // with kinematic parity residuals (fdi/kinematic.h) and their own outputs
  };
  const Case cases[] = {{BankStructure::kDedicated, DetectorType::kThreshold},
                        {BankStructure::kDedicated, DetectorType::kCusum},
                        {BankStructure::kDedicated, DetectorType::kGlr},
                        {BankStructure::kGlobal, DetectorType::kThreshold},
                        {BankStructure::kGeneralized, DetectorType::kThreshold},
                        {BankStructure::kDedicated, DetectorType::kThreshold, true}};
  const std::vector<std::string> outs = {"y0", "y1", "y2"};
  for (const Case& c : cases) {
    Bank bank;
    MonitorConfig cfg;
    cfg.structure = c.structure;
    cfg.detector.type = c.detector;
    cfg.detector.persistence = 2;
    cfg.detector.glr_window = 10;
    cfg.warmup_s = 0.1;
    cfg.clear_s = 0.2;
    cfg.event_capacity = 2;  // raised to 4 for three residuals; filled, since events are taken late
    if (c.structure == BankStructure::kDedicated) {
      for (const auto& o : outs) bank.models.push_back(Model({o}, 2, 0.5));
      ResidualSpec flat = Spec("y0.flat", {"y0"}, {}, 5);
      flat.collapse = true;
      cfg.residuals = {Spec("y0", {}, {}, 1), Spec("y1", {}, {}, 3), Spec("y2", {}, {}, 1), flat};
      if (c.kinematic) {
        ResidualSpec pv = Spec("y0.kin", {"y0", "v0"}, {}, 1);
        pv.kinematic.relation = KinematicRelation::kPositionVelocity;
        pv.kinematic.window_s = pv.kinematic.reference_s = 0.05;
        pv.clock = "y0";
        ResidualSpec rot = Spec("y1.kin", {"y0", "y1", "y2", "w0", "w1", "w2"}, {}, 2);
        rot.kinematic.relation = KinematicRelation::kVectorRotation;
        rot.kinematic.component = 1;
        rot.kinematic.window_s = rot.kinematic.reference_s = 0.05;
        rot.clock = "y1";
        cfg.residuals.push_back(pv);
        cfg.residuals.push_back(rot);
      }
    } else {
      bank.models.push_back(Model(outs, 3, 0.5));
    }
    FdiMonitor probe(bank, cfg, kDt);
    for (const auto& ch : probe.residual_channels()) cfg.thresholds.push_back({ch, 20.0, 1.0, 2.0});
    FdiMonitor mon(bank, cfg, kDt);
    Eigen::VectorXd u(2), y(static_cast<Eigen::Index>(mon.output_names().size())), bad_u(2), short_y(2);
    EnvelopeSample env, bad_env;
    bad_env.vertical_speed = std::numeric_limits<double>::quiet_NaN();
    short_y.setZero();
    long events = 0, rejected = 0, taken = 0;
    for (long k = 0; k < 500; ++k) {
      Sample(k, &u, &y, &env);
      bad_u = u;
      bad_u(1) = std::numeric_limits<double>::infinity();
      AllocationCounter count;
      const StepStatus s = mon.Step(u, y, env);
      if (k % 50 == 7) {
        rejected += mon.Step(bad_u, y, env) != StepStatus::kOk;
        rejected += mon.Step(u, short_y, env) != StepStatus::kOk;
        rejected += mon.Step(u, y, bad_env) != StepStatus::kOk;
      }
      events += static_cast<long>(mon.event_count());
      for (std::size_t i = 0; i < mon.event_count(); ++i) taken += mon.event(i).sample >= 0;
      if (k % 250 == 0) mon.ClearEvents();  // taken late: the ring overflows in between
      ASSERT_EQ(count.Stop(), 0) << BankStructureName(c.structure) << " " << DetectorTypeName(c.detector)
                                 << ": an allocation at sample " << k;
      ASSERT_EQ(s, StepStatus::kOk);
    }
    EXPECT_EQ(rejected, 30);
    EXPECT_GT(events, 0) << "the path through the alarm transitions was not taken";
    EXPECT_GT(taken, 0);
    const StepCounters counters = mon.counters();
    EXPECT_EQ(counters.rejected(), 30);
    EXPECT_GT(counters.events_dropped, 0) << "the full ring was not exercised";
    // and the run went through the transitions the test is about
    FdiMonitor again(bank, cfg, kDt);
    bool alarm = false, warning = false, clear = false, exit = false;
    for (long k = 0; k < 500; ++k) {
      Sample(k, &u, &y, &env);
      ASSERT_EQ(again.Step(u, y, env), StepStatus::kOk);
      for (const auto& e : again.TakeEvents()) {
        alarm = alarm || e.kind == MonitorEventKind::kAlarm || e.kind == MonitorEventKind::kConfirmation;
        warning = warning || e.kind == MonitorEventKind::kWarning;
        clear = clear || e.kind == MonitorEventKind::kClear || e.kind == MonitorEventKind::kWarningCleared;
        exit = exit || e.kind == MonitorEventKind::kEnvelopeExit;
      }
    }
    EXPECT_TRUE(alarm && warning && clear && exit)
        << BankStructureName(c.structure) << " " << DetectorTypeName(c.detector) << ": " << alarm << warning << clear
        << exit;
  }
}

}  // namespace
}  // namespace helisim::fdi
