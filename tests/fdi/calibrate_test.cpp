// ThresholdCalibrator on i.i.d. data of known distribution: empirical rate, tail extrapolation,
// merging, serialization.

#include "fdi/calibrate.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "fdi/errors.h"

namespace helisim::fdi {
namespace {

constexpr double kDt = 0.01;  // 360000 samples per hour

// i.i.d. Exp(1) on channel 0 and 2 Exp(1) on channel 1 (residual = statistic).
void Feed(ThresholdCalibrator& cal, long n, std::uint64_t seed, long warmup = 0) {
  std::mt19937_64 eng(seed);
  cal.BeginRun();
  Eigen::VectorXd s(2);
  for (long k = 0; k < n; ++k) {
    const double u1 = (static_cast<double>(eng() >> 11) + 1.0) * 0x1.0p-53;
    const double u2 = (static_cast<double>(eng() >> 11) + 1.0) * 0x1.0p-53;
    s << -std::log(u1), -2.0 * std::log(u2);
    if (k < warmup) s.setConstant(NAN);
    cal.Add(s, s);
  }
  cal.EndRun();
}

// Each value a run of one sample on channel a (channel b at 1): lone outliers.
void FeedOutliers(ThresholdCalibrator& cal, std::initializer_list<double> values) {
  for (double v : values) {
    cal.BeginRun();
    Eigen::VectorXd s(2);
    s << v, 1.0;
    cal.Add(s, s);
    cal.EndRun();
  }
}

long UpCrossings(long n, std::uint64_t seed, double h) {
  std::mt19937_64 eng(seed);
  long count = 0;
  double prev = -INFINITY;
  for (long k = 0; k < n; ++k) {
    const double x = -std::log((static_cast<double>(eng() >> 11) + 1.0) * 0x1.0p-53);
    eng();
    if (prev <= h && x > h) ++count;
    prev = x;
  }
  return count;
}

// Level with n p (1 - p) = lambda T for Exp(1), p = exp(-h): the analytic up-crossing level.
double AnalyticLevel(double crossings, double samples) {
  const double p = (1.0 - std::sqrt(1.0 - 4.0 * crossings / samples)) / 2.0;
  return -std::log(p);
}

TEST(ThresholdCalibrator, EmpiricalThresholdGivesTheTargetRate) {
  ThresholdCalibrator cal({"a", "b"}, kDt);
  Feed(cal, 360000, 1, 100);
  EXPECT_NEAR(cal.hours(), (360000 - 100) * kDt / 3600.0, 1e-12);
  CalibrationOptions o;
  o.false_alarms_per_hour = 200.0;
  o.margin = 1.0;
  const CalibrationReport rep = cal.Calibrate(o);
  ASSERT_EQ(rep.channels.size(), 2u);
  EXPECT_EQ(rep.runs, 1);
  const ChannelCalibration& a = rep.channels[0];
  EXPECT_EQ(a.method, "empirical");
  EXPECT_LE(a.crossings_at_threshold, 200 * rep.hours + 1e-9);
  EXPECT_NEAR(a.level, AnalyticLevel(200.0 * rep.hours, 359900), 0.12);
  EXPECT_NEAR(rep.channels[1].level, 2.0 * AnalyticLevel(200.0 * rep.hours, 359900), 0.25);
  EXPECT_NEAR(a.mean, 1.0, 0.01);
  EXPECT_NEAR(a.stddev, 1.0, 0.01);
  EXPECT_NEAR(rep.channels[1].mean, 2.0, 0.02);
  // on fresh data the rate at the threshold is the target (Poisson sd ~ 14 for 200)
  const long fresh = UpCrossings(360000, 99, a.threshold);
  EXPECT_NEAR(static_cast<double>(fresh), 200.0, 50.0);
  // the margin multiplies
  o.margin = 1.5;
  EXPECT_DOUBLE_EQ(cal.Calibrate(o).channels[0].threshold, 1.5 * cal.Calibrate(o).channels[0].level);
  EXPECT_EQ(ThresholdCalibrator::Thresholds(rep)[0].threshold, a.threshold);
}

TEST(ThresholdCalibrator, TailExtrapolationIsCloseToTheAnalyticQuantile) {
  ThresholdCalibrator cal({"a", "b"}, kDt);
  for (int r = 0; r < 4; ++r) Feed(cal, 180000, 10 + r);  // 2 hours in 4 runs
  CalibrationOptions o;
  o.false_alarms_per_hour = 1.0;  // lambda T = 2 < 5: tail
  o.margin = 1.0;
  const CalibrationReport rep = cal.Calibrate(o);
  EXPECT_EQ(rep.runs, 4);
  const ChannelCalibration& a = rep.channels[0];
  EXPECT_EQ(a.method, "tail");
  const double analytic = AnalyticLevel(2.0, 720000);  // about 12.8
  EXPECT_NEAR(a.level, analytic, 0.8) << a.level << " vs " << analytic;
  EXPECT_NEAR(rep.channels[1].level, 2.0 * analytic, 1.6);
  EXPECT_NEAR(a.expected_per_hour, 1.0, 1e-6);  // the tail model at its own level
  // an empirical read-off at the same rate would be limited by the data: the tail goes beyond
  EXPECT_GT(a.level, 0.0);
}

// lambda T < 1 allows no crossing in the data: a lone outlier far above the exponential tail of
// the rest sets the level (the tail fit alone would extrapolate below it).
TEST(ThresholdCalibrator, BelowOneAllowedCrossingTheLevelIsAtLeastTheLargestValue) {
  ThresholdCalibrator cal({"a", "b"}, kDt);
  Feed(cal, 36000, 7);        // 0.1 h of Exp(1)
  FeedOutliers(cal, {60.0});  // one outlier on channel a
  CalibrationOptions o;
  o.false_alarms_per_hour = 1.0;  // lambda T = 0.1
  o.margin = 1.0;
  const CalibrationReport rep = cal.Calibrate(o);
  EXPECT_EQ(rep.channels[0].method, "tail");
  EXPECT_DOUBLE_EQ(rep.channels[0].level, 60.0);
  // without the outlier, the tail level of 2 Exp(1) at 0.1 crossings in 36000 samples: 2 ln(36000 / 0.1)
  EXPECT_NEAR(rep.channels[1].level, 2.0 * std::log(36000 / 0.1), 2.5);
}

// 1 <= lambda T < 5 (the tail fit's range): the level is never below the empirical one. Two lone
// outliers and lambda T = 1.5 allow one crossing: the level is the second outlier.
TEST(ThresholdCalibrator, TailLevelIsNeverBelowTheEmpiricalLevel) {
  ThresholdCalibrator cal({"a", "b"}, kDt);
  Feed(cal, 36000, 8);
  FeedOutliers(cal, {60.0, 50.0});
  CalibrationOptions o;
  o.false_alarms_per_hour = 15.0;  // lambda T = 1.5
  o.margin = 1.0;
  const CalibrationReport rep = cal.Calibrate(o);
  EXPECT_EQ(rep.channels[0].method, "tail");
  EXPECT_DOUBLE_EQ(rep.channels[0].level, 50.0);
  EXPECT_LT(rep.channels[1].level, 30.0) << "no outlier on b: the tail fit";
}

TEST(ThresholdCalibrator, MergeIsOrderIndependentAndEqualsOnePass) {
  ThresholdCalibrator one({"a", "b"}, kDt), p1({"a", "b"}, kDt), p2({"a", "b"}, kDt), p3({"a", "b"}, kDt);
  Feed(one, 30000, 1);
  Feed(one, 20000, 2);
  Feed(one, 25000, 3);
  Feed(p1, 30000, 1);
  Feed(p2, 20000, 2);
  Feed(p3, 25000, 3);
  ThresholdCalibrator x = p1, y = p3;
  x.Merge(p2);
  x.Merge(p3);
  y.Merge(p2);
  y.Merge(p1);
  CalibrationOptions o;
  o.false_alarms_per_hour = 100.0;
  for (double rate : {100.0, 2.0}) {
    o.false_alarms_per_hour = rate;
    const CalibrationReport a = one.Calibrate(o), b = x.Calibrate(o), c = y.Calibrate(o);
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(a.channels[i].threshold, b.channels[i].threshold);
      EXPECT_EQ(b.channels[i].threshold, c.channels[i].threshold);
      EXPECT_EQ(b.channels[i].crossings_at_threshold, c.channels[i].crossings_at_threshold);
      EXPECT_EQ(b.channels[i].method, c.channels[i].method);
      EXPECT_NEAR(b.channels[i].mean, c.channels[i].mean, 1e-12);
      EXPECT_NEAR(b.channels[i].stddev, c.channels[i].stddev, 1e-12);
    }
    EXPECT_EQ(b.hours, c.hours);
    EXPECT_EQ(b.runs, 3);
  }
  ThresholdCalibrator other({"a", "c"}, kDt);
  EXPECT_THROW(x.Merge(other), InputError);
}

TEST(ThresholdCalibrator, SerializeRoundTrip) {
  ThresholdCalibrator cal({"gyro_x", "acc z"}, kDt);
  Feed(cal, 20000, 5);
  const std::vector<double> flat = cal.Serialize();
  const ThresholdCalibrator back = ThresholdCalibrator::Deserialize(flat);
  EXPECT_EQ(back.channels(), cal.channels());
  EXPECT_EQ(back.Serialize(), flat);
  CalibrationOptions o;
  const CalibrationReport a = cal.Calibrate(o), b = back.Calibrate(o);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(a.channels[i].threshold, b.channels[i].threshold);
    EXPECT_EQ(a.channels[i].mean, b.channels[i].mean);
  }
  std::vector<double> bad = flat;
  bad.pop_back();
  EXPECT_THROW(ThresholdCalibrator::Deserialize(bad), InputError);
  bad = flat;
  bad.push_back(1.0);
  EXPECT_THROW(ThresholdCalibrator::Deserialize(bad), InputError);
  bad = flat;
  bad[0] = 1.0;
  EXPECT_THROW(ThresholdCalibrator::Deserialize(bad), InputError);
  EXPECT_THROW(ThresholdCalibrator::Deserialize({}), InputError);
}

TEST(ThresholdCalibrator, RejectsBadOptionsAndEmptyData) {
  ThresholdCalibrator cal({"a", "b"}, kDt);
  EXPECT_THROW(cal.Calibrate({}), InputError);  // no data
  Feed(cal, 1000, 1, 1000);                     // all warm-up
  EXPECT_THROW(cal.Calibrate({}), InputError);
  Feed(cal, 1000, 2);
  CalibrationOptions o;
  o.false_alarms_per_hour = 0.0;
  EXPECT_THROW(cal.Calibrate(o), InputError);
  o = {};
  o.margin = 0.9;
  EXPECT_THROW(cal.Calibrate(o), InputError);
  EXPECT_THROW(cal.Add(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3)), InputError);
}

}  // namespace
}  // namespace helisim::fdi
