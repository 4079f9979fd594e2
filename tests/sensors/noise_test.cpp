// Statistics of the channel error model: Allan deviation of a static gyro and accelerometer
// (noise density and bias instability), Gauss-Markov and random-walk discretization, the
// deterministic terms (scale factor, offsets, resolution, saturation), state save/restore.

#include "sensors/noise.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "sensors/suite.h"

namespace helisim::sensors {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Overlapping Allan deviation of samples y (period dt) at cluster size m (tau = m dt):
// avar = 1 / (2 (N - 2m + 1)) sum_k (ybar_{k+m} - ybar_k)^2, ybar_k = mean of y[k .. k+m-1].
double OverlappingAdev(const std::vector<double>& y, int m) {
  const size_t n = y.size();
  std::vector<double> s(n + 1, 0.0);
  for (size_t i = 0; i < n; ++i) s[i + 1] = s[i] + y[i];
  const size_t count = n - 2 * m + 1;
  double acc = 0.0;
  for (size_t k = 0; k < count; ++k) {
    const double a = (s[k + m] - s[k]) / m;
    const double b = (s[k + 2 * m] - s[k + m]) / m;
    acc += (b - a) * (b - a);
  }
  return std::sqrt(acc / (2.0 * count));
}

// Fits log(adev) = log(N) - 0.5 log(tau) over the given cluster sizes: returns N (adev at 1 s)
// and the least-squares slope.
void FitWhite(const std::vector<double>& y, double dt, const std::vector<int>& ms, double* n_at_1s, double* slope) {
  std::vector<double> lx, ly;
  for (int m : ms) {
    lx.push_back(std::log(m * dt));
    ly.push_back(std::log(OverlappingAdev(y, m)));
  }
  double mx = 0, my = 0;
  for (size_t i = 0; i < lx.size(); ++i) mx += lx[i] / lx.size(), my += ly[i] / ly.size();
  double sxy = 0, sxx = 0, sum = 0;
  for (size_t i = 0; i < lx.size(); ++i) {
    sxy += (lx[i] - mx) * (ly[i] - my);
    sxx += (lx[i] - mx) * (lx[i] - mx);
    sum += ly[i] + 0.5 * lx[i];  // log N with the slope fixed at -1/2
  }
  *slope = sxy / sxx;
  *n_at_1s = std::exp(sum / lx.size());
}

// Static vehicle, level, all sensors at `rate` Hz (control rate = rate), resolution off (the
// quantization step of the ADIS16448 exceeds the per-sample noise at a few Hz: its white
// contribution q^2/12 would mask N; quantization is tested on its own below).
std::vector<std::vector<double>> StaticRecord(double rate, long n, const std::vector<Channel>& chans, uint64_t seed) {
  SensorParams p;
  p.imu.rate_hz = p.mag.rate_hz = p.gps.rate_hz = p.sonar.rate_hz = p.rpm.rate_hz = p.baro.rate_hz = rate;
  p.gps.latency = 0.0;
  for (auto& nz : p.noise) nz.resolution = 0.0;
  SensorSuite suite(p, 1.0 / rate, seed);
  TruthSample s;
  s.f_B = Eigen::Vector3d(0, 0, -9.80665);
  std::vector<std::vector<double>> out(chans.size(), std::vector<double>(n));
  for (long k = 0; k < n; ++k) {
    s.tick = k;
    s.t = k / rate;
    const Readings r = suite.Sample(s, nullptr);
    for (size_t i = 0; i < chans.size(); ++i) out[i][k] = r.value[chans[i]];
  }
  return out;
}

TEST(AllanTest, GaussMarkovPeakConstants) {
  // numerical maximum of the closed form
  double best = 0, best_x = 0;
  for (int i = 1; i < 100000; ++i) {
    const double x = i * 1e-4;
    const double a = GaussMarkovAllanDeviation(1.0, 1.0, x);
    if (a > best) best = a, best_x = x;
  }
  EXPECT_NEAR(best, kGmAllanPeakRatio, 1e-4);
  EXPECT_NEAR(best_x, kGmAllanPeakTauRatio, 2e-3);
  // short-tau limit: rate random walk with K^2 = 2 sigma^2 / tau -> adev^2 = 2 T / (3 tau)
  EXPECT_NEAR(GaussMarkovAllanDeviation(1.0, 100.0, 0.1), std::sqrt(2 * 0.1 / 300.0), 1e-5);
  // long-tau limit: white with N^2 = 2 sigma^2 tau -> adev^2 = 2 tau / T
  EXPECT_NEAR(GaussMarkovAllanDeviation(1.0, 1.0, 1e4), std::sqrt(2.0 / 1e4), 1e-5);
}

// The default ADIS16448 gyro and accelerometer, static: the Allan deviation gives back the noise
// density (slope -1/2, value at 1 s) and the bias-instability floor 0.6174 sigma_b at 1.893 tau.
TEST(AllanTest, StaticImuRecoversNoiseDensityAndBiasInstability) {
  const double rate = 4.0;
  const long n = 1000000;  // 250000 s: 130 x the gyro's Allan peak time (1893 s)
  const auto rec = StaticRecord(rate, n, {kGyroX, kAccY}, 42);
  const ChannelNoise gyro = DefaultChannelNoise(kGyroX);
  const ChannelNoise acc = DefaultChannelNoise(kAccY);

  for (int i = 0; i < 2; ++i) {
    const ChannelNoise& cfg = i == 0 ? gyro : acc;
    SCOPED_TRACE(i == 0 ? "gyro_x" : "acc_y");
    double n_hat = 0, slope = 0;
    FitWhite(rec[i], 1.0 / rate, {1, 2, 4, 8}, &n_hat, &slope);  // tau = 0.25 .. 2 s
    EXPECT_NEAR(slope, -0.5, 0.05);
    EXPECT_NEAR(n_hat / cfg.noise_density, 1.0, 0.15) << "N measured " << n_hat;
    EXPECT_NEAR(n_hat / cfg.noise_density, 1.0, 0.03);  // in fact much closer

    const double tau_pk = kGmAllanPeakTauRatio * cfg.bias_tau;
    const int m = static_cast<int>(std::lround(tau_pk * rate));
    const double adev = OverlappingAdev(rec[i], m);
    const double white2 = cfg.noise_density * cfg.noise_density / tau_pk;
    const double floor_hat = std::sqrt(std::max(0.0, adev * adev - white2));
    const double datasheet_floor = kGmAllanPeakRatio * cfg.bias_sigma;  // 14.5 deg/h, 0.25 mg
    EXPECT_NEAR(floor_hat / datasheet_floor, 1.0, 0.15) << "floor measured " << floor_hat;
    // the curve really has its maximum (flat top) there: lower at tau_pk / 8 and 8 tau_pk
    EXPECT_LT(OverlappingAdev(rec[i], m / 8), adev);
    EXPECT_LT(OverlappingAdev(rec[i], 8 * m), adev);
  }
  // the ADIS16448 figures in physical units
  EXPECT_NEAR(kGmAllanPeakRatio * gyro.bias_sigma * 180.0 / kPi * 3600.0, 14.5, 1e-9);
  EXPECT_NEAR(kGmAllanPeakRatio * acc.bias_sigma / 9.80665 * 1000.0, 0.25, 1e-12);
}

TEST(NoiseModelTest, RandomWalkAllanSlopePlusHalf) {
  ChannelNoise p;
  p.random_walk = 0.01;
  ChannelNoiseModel model(p, 0.1, Rng(7));
  std::vector<double> y(400000);
  for (auto& v : y) v = model.Sample(0.0);
  for (int m : {30, 100, 300}) {  // 3, 10, 30 s
    const double tau = m * 0.1;
    EXPECT_NEAR(OverlappingAdev(y, m) / (p.random_walk * std::sqrt(tau / 3.0)), 1.0, 0.15) << tau;
  }
}

TEST(NoiseModelTest, GaussMarkovStationaryVarianceAndCorrelation) {
  ChannelNoise p;
  p.bias_sigma = 2.0;
  p.bias_tau = 5.0;
  const double dt = 0.5;
  ChannelNoiseModel model(p, dt, Rng(11));
  const int n = 200000;
  std::vector<double> b(n);
  for (auto& v : b) v = model.Sample(0.0);
  double m = 0, v0 = 0, v1 = 0;
  for (double x : b) m += x / n;
  for (int k = 0; k + 1 < n; ++k) v0 += (b[k] - m) * (b[k] - m), v1 += (b[k] - m) * (b[k + 1] - m);
  EXPECT_NEAR(std::sqrt(v0 / (n - 1)), 2.0, 0.1);
  EXPECT_NEAR(v1 / v0, std::exp(-dt / p.bias_tau), 0.01);
}

TEST(NoiseModelTest, WhiteNoiseSigmaFromDensityAndRate) {
  ChannelNoise p;
  p.noise_density = 0.01;
  p.noise_sigma = 0.03;
  ChannelNoiseModel model(p, 0.01, Rng(3));  // density part: 0.01 / sqrt(0.01) = 0.1
  double s2 = 0;
  const int n = 100000;
  for (int k = 0; k < n; ++k) s2 += std::pow(model.Sample(0.0), 2) / n;
  EXPECT_NEAR(std::sqrt(s2), std::sqrt(0.1 * 0.1 + 0.03 * 0.03), 0.002);
}

TEST(NoiseModelTest, TurnOnBiasDrawnOncePerRun) {
  ChannelNoise p;
  p.turn_on_bias_sigma = 0.5;
  double s2 = 0;
  const int runs = 4000;
  for (int r = 0; r < runs; ++r) {
    ChannelNoiseModel model(p, 0.01, Rng::ForComponent(r, "x"));
    const double b = model.Sample(0.0);
    EXPECT_EQ(model.Sample(0.0), b);  // constant within a run
    s2 += b * b / runs;
  }
  EXPECT_NEAR(std::sqrt(s2), 0.5, 0.03);
}

TEST(NoiseModelTest, DeterministicTerms) {
  ChannelNoise p;
  p.scale_factor = 0.02;
  p.constant_bias = 0.3;
  ChannelNoiseModel a(p, 0.01, Rng(1));
  EXPECT_DOUBLE_EQ(a.Sample(10.0), 1.02 * 10.0 + 0.3);
  p.resolution = 0.25;
  ChannelNoiseModel b(p, 0.01, Rng(1));
  EXPECT_DOUBLE_EQ(b.Sample(10.0), 10.5);  // 10.5 = 42 steps of 0.25
  EXPECT_DOUBLE_EQ(b.Sample(0.1), 0.5);    // 0.402 -> 0.5
  p.range_min = -1.0;
  p.range_max = 2.0;
  ChannelNoiseModel c(p, 0.01, Rng(1));
  EXPECT_DOUBLE_EQ(c.Sample(10.0), 2.0);
  EXPECT_DOUBLE_EQ(c.Sample(-10.0), -1.0);
}

TEST(NoiseModelTest, ValidationMessages) {
  ChannelNoise p;
  EXPECT_EQ(ValidateChannelNoise(p, "noise.gyro_x."), "");
  p.noise_density = -1.0;
  EXPECT_NE(ValidateChannelNoise(p, "noise.gyro_x.").find("noise.gyro_x.noise_density = -1"), std::string::npos);
  p = ChannelNoise{};
  p.range_min = 2.0;
  p.range_max = 1.0;
  EXPECT_NE(ValidateChannelNoise(p, "").find("range_min < range_max"), std::string::npos);
}

TEST(NoiseModelTest, SaveRestoreContinuesTheStream) {
  ChannelNoise p = DefaultChannelNoise(kGyroZ);
  ChannelNoiseModel a(p, 0.01, Rng(99));
  for (int k = 0; k < 101; ++k) a.Sample(0.1);  // odd count: a spare normal is pending
  std::vector<double> st;
  a.SaveState(&st);
  ASSERT_EQ(static_cast<int>(st.size()), ChannelNoiseModel::kStateSize);
  std::vector<double> ref;
  for (int k = 0; k < 50; ++k) ref.push_back(a.Sample(0.1));
  ChannelNoiseModel b(p, 0.01, Rng(5));
  size_t pos = 0;
  b.RestoreState(st, &pos);
  for (int k = 0; k < 50; ++k) EXPECT_EQ(b.Sample(0.1), ref[k]);
}

}  // namespace
}  // namespace helisim::sensors
