// ResidualDetector: CUSUM average run lengths, GLR on a known shift, persistence.

#include "fdi/detector.h"

#include <cmath>

#include <gtest/gtest.h>

#include "fdi_test_util.h"

namespace helisim::fdi {
namespace {

// Mean number of samples to the first s > h (restarting after each alarm) on N(mu, 1) input.
double AverageRunLength(DetectorParams p, double h, double mu, int runs, std::uint64_t seed) {
  testing::Gaussian g(seed);
  // a residual with mean 3 and sd 2 standardized by the detector: R = 3 + 2 (z + mu)
  ResidualDetector d(p, 3.0, 2.0);
  double total = 0.0;
  for (int r = 0; r < runs; ++r) {
    d.Reset();
    long n = 0;
    while (true) {
      ++n;
      if (d.Update(3.0 + 2.0 * (g() + mu)) > h) break;
    }
    total += static_cast<double>(n);
  }
  return total / runs;
}

TEST(ResidualDetector, TwoSidedCusumAverageRunLengths) {
  DetectorParams p;
  p.type = DetectorType::kCusum;
  p.cusum_drift = 0.5;
  // in control: about 168 (h = 4) and 465 (h = 5); run lengths are near-geometric, sd ~ mean
  const double arl4 = AverageRunLength(p, 4.0, 0.0, 3000, 1);
  EXPECT_NEAR(arl4, 168.0, 168.0 * 0.07) << arl4;  // 3.9 standard errors
  const double arl5 = AverageRunLength(p, 5.0, 0.0, 1500, 2);
  EXPECT_NEAR(arl5, 465.0, 465.0 * 0.10) << arl5;  // 3.9 standard errors
  // a 1-sigma shift: about 8 and 10 samples
  EXPECT_NEAR(AverageRunLength(p, 4.0, 1.0, 3000, 3), 8.4, 0.5);
  EXPECT_NEAR(AverageRunLength(p, 5.0, 1.0, 3000, 4), 10.4, 0.6);
}

TEST(ResidualDetector, CusumFollowsThePageRecursion) {
  DetectorParams p;
  p.type = DetectorType::kCusum;
  p.cusum_drift = 0.25;
  ResidualDetector d(p, 1.0, 0.5);
  double pos = 0.0, neg = 0.0;
  testing::Gaussian g(5);
  for (int k = 0; k < 200; ++k) {
    const double R = 1.0 + 0.5 * g() + (k > 100 ? 0.3 : 0.0);
    const double z = (R - 1.0) / 0.5;
    pos = std::max(0.0, pos + z - 0.25);
    neg = std::max(0.0, neg - z - 0.25);
    EXPECT_NEAR(d.Statistic(R), std::max(pos, neg), 1e-12);
  }
}

TEST(ResidualDetector, GlrOnAKnownShift) {
  DetectorParams p;
  p.type = DetectorType::kGlr;
  p.glr_window = 30;
  ResidualDetector d(p, 0.0, 1.0);
  // noise-free: zero, then a shift mu from sample 10: g = L mu^2 / 2 for L <= M samples into it
  const double mu = 0.8;
  for (int k = 0; k < 10; ++k) EXPECT_EQ(d.Statistic(0.0), 0.0);
  for (int L = 1; L <= 60; ++L) EXPECT_NEAR(d.Statistic(mu), std::min(L, 30) * mu * mu / 2.0, 1e-12) << L;
  // a negative shift is found too (two-sided)
  d.Reset();
  for (int L = 1; L <= 5; ++L) EXPECT_NEAR(d.Statistic(-2.0), L * 2.0, 1e-12);
  // white noise with M = 1: g = z^2 / 2, mean 1/2
  p.glr_window = 1;
  ResidualDetector d1(p, 0.0, 1.0);
  testing::Gaussian g(6);
  double sum = 0.0;
  for (int k = 0; k < 40000; ++k) sum += d1.Statistic(g());
  EXPECT_NEAR(sum / 40000, 0.5, 0.02);
  // a 1-sigma shift in noise is detected at h = 8 after about 2 h / mu^2 = 16 samples
  p.glr_window = 100;
  ResidualDetector d2(p, 0.0, 1.0);
  testing::Gaussian g2(7);
  double delay = 0.0;
  for (int r = 0; r < 300; ++r) {
    d2.Reset();
    int n = 0;
    while (d2.Update(g2() + 1.0) <= 8.0) ++n;
    delay += n + 1;
  }
  delay /= 300;
  EXPECT_GT(delay, 8.0);
  EXPECT_LT(delay, 20.0);
}

TEST(ResidualDetector, PersistenceIsARunningMinimum) {
  DetectorParams p;
  p.persistence = 3;
  ResidualDetector d(p, 0.0, 1.0);
  const double in[] = {0, 5, 5, 0, 5, 5, 5, 7, 1};
  const double expect[] = {NAN, NAN, 0, 0, 0, 0, 5, 5, 1};
  for (int k = 0; k < 9; ++k) {
    const double s = d.Update(in[k]);
    if (std::isnan(expect[k]))
      EXPECT_TRUE(std::isnan(s)) << k;
    else
      EXPECT_EQ(s, expect[k]) << k;
  }
  d.Reset();
  EXPECT_TRUE(std::isnan(d.Update(9.0)));
  DetectorParams bad;
  bad.persistence = 0;
  EXPECT_THROW(ResidualDetector(bad, 0.0, 1.0), MonitorConfigError);
  EXPECT_THROW(ResidualDetector(DetectorParams{}, 0.0, 0.0), MonitorConfigError);
}

}  // namespace
}  // namespace helisim::fdi
