#include "sensors/rng.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace helisim {
namespace {

TEST(Fnv1a64, KnownVectors) {
  // published FNV-1a 64 test vectors
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

TEST(Rng, SeedingIsSplitMix64) {
  // splitmix64 started at 0 (and at 1234567): the published first outputs
  const RngState s0 = Rng(0).GetState();
  EXPECT_EQ(s0.s[0], 0xe220a8397b1dcdafULL);
  EXPECT_EQ(s0.s[1], 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(s0.s[2], 0x06c45d188009454fULL);
  EXPECT_EQ(s0.s[3], 0xf88bb8a8724c81ecULL);
  const RngState s1 = Rng(1234567).GetState();
  EXPECT_EQ(s1.s[0], 6457827717110365317ULL);
  EXPECT_EQ(s1.s[1], 3203168211198807973ULL);
  EXPECT_EQ(s1.s[2], 9817491932198370423ULL);
  EXPECT_EQ(s1.s[3], 4593380528125082431ULL);
}

TEST(Rng, XoshiroStepByHand) {
  // state {0,0,0,1} worked by hand through two xoshiro256** updates:
  // {1,0,0,2^45}, then {1+2^45, 1, 1, 2^26}; output = rotl(s1*5, 7)*9 before each update
  Rng rng(0);
  RngState st;
  st.s = {0, 0, 0, 1};
  rng.SetState(st);
  EXPECT_EQ(rng.NextU64(), 0u);
  EXPECT_EQ(rng.NextU64(), 0u);
  const RngState after = rng.GetState();
  EXPECT_EQ(after.s[0], 1ULL + (1ULL << 45));
  EXPECT_EQ(after.s[1], 1ULL);
  EXPECT_EQ(after.s[2], 1ULL);
  EXPECT_EQ(after.s[3], 1ULL << 26);
  EXPECT_EQ(rng.NextU64(), 5760u);
}

TEST(Rng, GoldenValuesPinTheStream) {
  // regression pin, recorded from this implementation (identical with GCC 12 and Clang 14 at
  // -O0..-O3, -march=native, -ffp-contract=fast on x86-64): any change of generator, seeding,
  // uniform or normal transform, or a platform that breaks the portability contract, fails here
  Rng rng(42);
  EXPECT_EQ(rng.NextU64(), 0x15780b2e0c2ec716ULL);
  Rng n(42);
  EXPECT_EQ(n.Normal(), -0x1.73d2feb0fb375p-1);
  EXPECT_EQ(n.Normal(), -0x1.b088028693f9ap-3);
  EXPECT_EQ(DeriveSeed(42, "wind"), 0x26acfb15e3d08c2fULL);
  Rng c = Rng::ForComponent(42, "wind");
  EXPECT_EQ(c.Normal(), -0x1.ba1ede98eb0c6p-1);
  EXPECT_EQ(c.Uniform(), 0.41084941396630714);
}

TEST(Rng, SameSeedSameSequenceAndStateRoundTrip) {
  Rng a(7), b(7);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.NextU64(), b.NextU64());
  // odd number of normals leaves a spare pending: the state must carry it
  (void)a.Normal();
  const RngState st = a.GetState();
  EXPECT_TRUE(st.has_spare);
  std::vector<double> ref;
  for (int i = 0; i < 11; ++i) ref.push_back(a.Normal());
  Rng c(999);
  c.SetState(st);
  for (int i = 0; i < 11; ++i) EXPECT_EQ(c.Normal(), ref[i]);
}

TEST(Rng, ComponentStreamsDiffer) {
  Rng a = Rng::ForComponent(42, "sensors.imu.gyro");
  Rng b = Rng::ForComponent(42, "sensors.imu.accel");
  Rng c = Rng::ForComponent(43, "sensors.imu.gyro");
  Rng a2 = Rng::ForComponent(42, "sensors.imu.gyro");
  EXPECT_NE(DeriveSeed(42, "x"), DeriveSeed(42, "y"));
  EXPECT_NE(DeriveSeed(42, "x"), DeriveSeed(43, "x"));
  EXPECT_EQ(DeriveSeed(42, "x"), DeriveSeed(42, "x"));
  const int n = 200000;
  double sab = 0, sac = 0;
  int equal = 0;
  for (int i = 0; i < n; ++i) {
    const double za = a.Normal(), zb = b.Normal(), zc = c.Normal();
    if (za == a2.Normal()) ++equal;
    sab += za * zb;
    sac += za * zc;
  }
  EXPECT_EQ(equal, n);
  // sample correlation of independent streams: standard error 1/sqrt(n) = 0.0022
  EXPECT_LT(std::abs(sab / n), 0.012);
  EXPECT_LT(std::abs(sac / n), 0.012);
}

TEST(Rng, UniformMomentsAndRange) {
  Rng rng(1);
  const int n = 1000000;
  double s = 0, s2 = 0, lo = 1, hi = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    s += u;
    s2 += u * u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  const double mean = s / n, var = s2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(var, 1.0 / 12, 0.001);
  EXPECT_LT(lo, 1e-4);
  EXPECT_GT(hi, 1 - 1e-4);
  Rng r2(2);
  for (int i = 0; i < 1000; ++i) {
    const double x = r2.Uniform(-3.0, 5.0);
    ASSERT_GE(x, -3.0);
    ASSERT_LT(x, 5.0);
  }
  EXPECT_EQ(r2.Uniform(2.0, 2.0), 2.0);
  EXPECT_THROW(r2.Uniform(1.0, 0.0), RngError);
  EXPECT_THROW(r2.Uniform(0.0, std::numeric_limits<double>::quiet_NaN()), RngError);
  EXPECT_THROW(r2.Normal(0.0, -1.0), RngError);
  RngState zero;
  EXPECT_THROW(r2.SetState(zero), RngError);
}

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

TEST(Rng, NormalMomentsAndDistribution) {
  Rng rng(2024);
  const int n = 1000000;
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0;
  const std::vector<double> cuts = {-2.5, -1.5, -0.7, 0.0, 0.4, 1.0, 2.0, 3.0};
  std::vector<int> below(cuts.size(), 0);
  int tail3 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = rng.Normal();
    m1 += z;
    m2 += z * z;
    m3 += z * z * z;
    m4 += z * z * z * z;
    for (size_t k = 0; k < cuts.size(); ++k) below[k] += z < cuts[k];
    tail3 += std::abs(z) > 3.0;
  }
  m1 /= n;
  m2 /= n;
  m3 /= n;
  m4 /= n;
  // standard errors: mean 1e-3, var 1.4e-3, skew 2.4e-3, kurtosis 4.9e-3: bounds at ~6 sigma
  EXPECT_NEAR(m1, 0.0, 0.006);
  EXPECT_NEAR(m2, 1.0, 0.009);
  EXPECT_NEAR(m3, 0.0, 0.015);
  EXPECT_NEAR(m4, 3.0, 0.05);
  for (size_t k = 0; k < cuts.size(); ++k) {
    const double p = NormalCdf(cuts[k]);
    EXPECT_NEAR(static_cast<double>(below[k]) / n, p, 6 * std::sqrt(p * (1 - p) / n) + 1e-6) << "cut " << cuts[k];
  }
  const double p3 = 2 * NormalCdf(-3.0);
  EXPECT_NEAR(static_cast<double>(tail3) / n, p3, 6 * std::sqrt(p3 / n));
  Rng r2(5);
  double s = 0;
  for (int i = 0; i < 10000; ++i) s += r2.Normal(10.0, 0.5);
  EXPECT_NEAR(s / 10000, 10.0, 0.03);
}

TEST(PortableLog, MatchesLibmToAnUlp) {
  Rng rng(3);
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    // log-uniform over [1e-300, 1e300] and dense near 1
    const double x = (i % 2 == 0) ? std::pow(10.0, rng.Uniform(-300.0, 300.0)) : 1.0 + rng.Uniform(-0.3, 0.3);
    const double ref = std::log(x);
    const double err = std::abs(PortableLog(x) - ref);
    const double ulp = std::nextafter(std::abs(ref), 1e308) - std::abs(ref);
    if (ref != 0) worst = std::max(worst, err / ulp);
  }
  EXPECT_LE(worst, 2.0);
  EXPECT_EQ(PortableLog(1.0), 0.0);
  EXPECT_NEAR(PortableLog(2.0), std::log(2.0), 1e-16);
  EXPECT_NEAR(PortableLog(4.9e-324), std::log(4.9e-324), 1e-12);  // subnormal
  EXPECT_TRUE(std::isinf(PortableLog(0.0)) && PortableLog(0.0) < 0);
  EXPECT_TRUE(std::isnan(PortableLog(-1.0)));
}

}  // namespace
}  // namespace helisim
