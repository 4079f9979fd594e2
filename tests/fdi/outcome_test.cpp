// DetectionTrace: detection, isolation, detection time, peak statistic and false alarms scored on a
// hand-made trace. The monitor runs three zero predictors (R_j = y_j^2 exactly) with clear_s = 0,
// so that channel j is in alarm exactly at the samples where y_j^2 > 5.

#include "fdi/outcome.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "fdi/monitor.h"

namespace helisim::fdi {
namespace {

constexpr double kDt = 0.1;
constexpr long kN = 120;  // 12 s

StateSpaceModel Zero(const std::string& out) {
  StateSpaceModel m;
  m.dt = kDt;
  m.inputs = {"u"};
  m.outputs = {out};
  m.order = 1;
  m.markov_parameters = 1;
  m.A = Eigen::MatrixXd::Zero(1, 1);
  m.B = Eigen::MatrixXd::Zero(1, 1);
  m.C = Eigen::MatrixXd::Ones(1, 1);
  m.D = Eigen::MatrixXd::Zero(1, 1);
  m.K = Eigen::MatrixXd::Zero(1, 1);
  m.input_offset = Eigen::VectorXd::Zero(1);
  m.output_offset = Eigen::VectorXd::Zero(1);
  m.input_scale = Eigen::VectorXd::Ones(1);
  m.output_scale = Eigen::VectorXd::Ones(1);
  m.output_max_deviation = Eigen::VectorXd::Ones(1);
  m.innovation_covariance = Eigen::MatrixXd::Ones(1, 1);
  return m;
}

struct Script {
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(3, kN);  // per output, per sample
  // active[c][k] for the label channels {"y2", "other", "y0", "y1"}
  std::vector<std::vector<uint8_t>> active = std::vector<std::vector<uint8_t>>(4, std::vector<uint8_t>(kN, 0));
  void Set(int out, long from, long to, double v) {  // samples [from, to]
    for (long k = from; k <= to; ++k) y(out, k) = v;
  }
  void Label(int label, long from, long to) {
    for (long k = from; k <= to && k < kN; ++k) active[label][k] = 1;
  }
};

DetectionTrace Record(const Script& s) {
  Bank bank;
  bank.models = {Zero("y0"), Zero("y1"), Zero("y2")};
  MonitorConfig cfg;
  cfg.warmup_s = 0.0;
  cfg.clear_s = 0.0;
  cfg.thresholds = {{"y0", 5.0, 0.0, 1.0}, {"y1", 5.0, 0.0, 1.0}, {"y2", 5.0, 0.0, 1.0}};
  FdiMonitor mon(bank, cfg, kDt);
  DetectionTrace trace({"y2", "other", "y0", "y1"});
  std::vector<uint8_t> labels(4);
  for (long k = 0; k < kN; ++k) {
    EXPECT_EQ(mon.Step(Eigen::VectorXd::Zero(1), s.y.col(k), {}), StepStatus::kOk);
    for (int c = 0; c < 4; ++c) labels[c] = s.active[c][k];
    trace.Record(mon, labels.data());
    for (int j = 0; j < 3; ++j)  // the script does what the test says it does
      EXPECT_EQ(mon.alarm()[j] == AlarmLevel::kAlarm, s.y(j, k) * s.y(j, k) > 5.0) << j << " at " << k;
  }
  return trace;
}

constexpr int kY2 = 0, kY0 = 2, kY1 = 3;  // label indices
const double kInf = std::numeric_limits<double>::infinity();

TEST(DetectionTrace, ScoresDetectionIsolationStandingAlarmsGraceAndFalseAlarms) {
  Script s;
  // A: y0 stuck in [1, 2) s (samples 10-19), alarm at 12-14: detected after 0.2 s, peak 16
  s.Label(kY0, 10, 19);
  s.Set(0, 12, 12, 3.0);
  s.Set(0, 13, 13, 4.0);
  s.Set(0, 14, 14, 3.0);
  s.Set(0, 15, 15, 1.5);
  // after A ends (2 s): alarms within the 2 s grace (samples 20-39) are A's doing, later ones false
  s.Set(0, 25, 25, 3.0);
  s.Set(0, 38, 38, 3.0);  // 1.8 s after the end: excused
  s.Set(0, 40, 40, 3.0);  // 2.0 s after the end: false
  s.Set(0, 45, 46, 5.0);  // false, statistic 25
  // B: y1 drift in [6, 7) s (samples 60-69): y1 stays below its threshold, y2 raises an alarm at 63:
  // isolated to another channel (and a false alarm of y2)
  s.Label(kY1, 60, 69);
  s.Set(1, 60, 69, 1.0);
  s.Set(2, 63, 63, 3.0);
  s.Set(1, 75, 75, 3.0);  // in B's grace: not false
  // C: y2 multiplicative in [9, 10) s (samples 90-99): an alarm standing since 8.7 s (a false alarm,
  // and no detection of C), quiet at 93-94, raised again at 95: detected after 0.5 s
  s.Label(kY2, 90, 99);
  s.Set(2, 87, 92, 2.5);
  s.Set(2, 95, 95, 4.0);
  // D: y1, lasting from 11 s: never detected
  s.Label(kY1, 110, kN - 1);
  // a label channel no residual isolates changes nothing
  s.Label(1, 0, kN - 1);

  const DetectionTrace trace = Record(s);
  EXPECT_EQ(trace.samples(), kN);
  const std::vector<FaultWindow> windows = {
      {"y0", "stuck", 1.0, 2.0},
      {"y1", "drift", 6.0, 7.0},
      {"y2", "multiplicative", 9.0, 10.0},
      {"y1", "stuck", 11.0, kInf},
  };
  const double flown = 11.9;
  std::vector<FaultOutcome> out;
  std::vector<ChannelFalseAlarms> fa;
  trace.Outcomes(windows, 0.0, kDt, flown, &out, &fa);
  ASSERT_EQ(out.size(), 4u);

  EXPECT_EQ(out[0].channel, "y0");
  EXPECT_EQ(out[0].type, "stuck");
  EXPECT_EQ(out[0].onset_s, 1.0);
  EXPECT_EQ(out[0].end_s, 2.0);
  EXPECT_TRUE(out[0].detected);
  EXPECT_EQ(out[0].detected_by, "y0");
  EXPECT_NEAR(out[0].detection_time_s, 0.2, 1e-12);
  EXPECT_EQ(out[0].peak_statistic, 16.0);

  EXPECT_FALSE(out[1].detected);
  EXPECT_EQ(out[1].detected_by, "y2") << "the first alarm in the window names the isolated channel";
  EXPECT_EQ(out[1].detection_time_s, -1.0);
  EXPECT_EQ(out[1].peak_statistic, 1.0);

  EXPECT_TRUE(out[2].detected) << "the rise at 9.5 s";
  EXPECT_EQ(out[2].detected_by, "y2");
  EXPECT_NEAR(out[2].detection_time_s, 0.5, 1e-12) << "not 0: the alarm standing at the onset does not count";
  EXPECT_EQ(out[2].peak_statistic, 16.0);

  EXPECT_FALSE(out[3].detected);
  EXPECT_EQ(out[3].detected_by, "");
  EXPECT_EQ(out[3].end_s, flown) << "a lasting fault ends with the data";
  EXPECT_EQ(out[3].peak_statistic, 0.0);

  // per isolated channel, in the order first isolated (the residual order at the first sample)
  ASSERT_EQ(fa.size(), 3u);
  EXPECT_EQ(fa[0].channel, "y0");
  EXPECT_EQ(fa[0].count, 2) << "40 and 45; 25 and 38 are in A's grace";
  EXPECT_EQ(fa[0].peak_statistic, 25.0);
  EXPECT_EQ(fa[1].channel, "y1");
  EXPECT_EQ(fa[1].count, 0) << "75 is in B's grace";
  EXPECT_EQ(fa[1].peak_statistic, 0.0);
  EXPECT_EQ(fa[2].channel, "y2");
  EXPECT_EQ(fa[2].count, 2) << "63 (B is y1's fault) and the standing alarm raised at 87";
  EXPECT_EQ(fa[2].peak_statistic, 9.0) << "63's; 95's 16 is during C";
}

TEST(DetectionTrace, AStandingAlarmAloneIsNoDetectionAndAChannelWithoutLabelsHasNoGrace) {
  Script s;
  s.Set(0, 5, 30, 3.0);  // raised at 0.5 s, standing through the fault
  s.Label(kY0, 10, 19);
  s.Set(1, 40, 40, 3.0);
  const DetectionTrace trace = Record(s);
  std::vector<FaultOutcome> out;
  std::vector<ChannelFalseAlarms> fa;
  trace.Outcomes({{"y0", "stuck", 1.0, 2.0}, {"nope", "stuck", 1.0, 2.0}}, 0.0, kDt, 12.0, &out, &fa);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_FALSE(out[0].detected);
  EXPECT_EQ(out[0].detected_by, "");
  EXPECT_EQ(out[0].peak_statistic, 9.0);
  EXPECT_FALSE(out[1].detected) << "a channel no residual isolates";
  EXPECT_EQ(out[1].peak_statistic, 0.0);
  ASSERT_EQ(fa.size(), 3u);
  EXPECT_EQ(fa[0].count, 1);
  EXPECT_EQ(fa[1].count, 1);
  EXPECT_EQ(fa[2].count, 0);

  // the same samples with labels for y0 only
  Bank bank;
  bank.models = {Zero("y0"), Zero("y1"), Zero("y2")};
  MonitorConfig cfg;
  cfg.warmup_s = 0.0;
  cfg.clear_s = 0.0;
  cfg.thresholds = {{"y0", 5.0, 0.0, 1.0}, {"y1", 5.0, 0.0, 1.0}, {"y2", 5.0, 0.0, 1.0}};
  FdiMonitor mon(bank, cfg, kDt);
  DetectionTrace only_y0({"y0"});
  for (long k = 0; k < kN; ++k) {
    ASSERT_EQ(mon.Step(Eigen::VectorXd::Zero(1), s.y.col(k), {}), StepStatus::kOk);
    const uint8_t active = k <= 45;  // y0 active from the start to well past y1's alarm at 40
    only_y0.Record(mon, &active);
  }
  only_y0.Outcomes({}, 0.0, kDt, 12.0, &out, &fa);
  EXPECT_TRUE(out.empty());
  ASSERT_EQ(fa.size(), 3u);
  EXPECT_EQ(fa[0].count, 0) << "y0's alarm is raised while y0 is labelled active";
  EXPECT_EQ(fa[1].count, 1) << "y1 has no labels: its alarm is false";
}

TEST(DetectionTrace, NothingRecorded) {
  const DetectionTrace trace({"y0"});
  std::vector<FaultOutcome> out;
  std::vector<ChannelFalseAlarms> fa = {{"stale", 3, 1.0}};
  trace.Outcomes({{"y0", "stuck", 1.0, kInf}}, 0.0, kDt, 5.0, &out, &fa);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].detected);
  EXPECT_EQ(out[0].end_s, 5.0);
  EXPECT_TRUE(fa.empty());
}

}  // namespace
}  // namespace helisim::fdi
