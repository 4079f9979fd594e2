// Manoeuvre shapes: the 3211 and the doublet exact to the tick, the sweep's frequency and tapers.
#include "sim/manoeuvre.h"

#include <cmath>

#include <gtest/gtest.h>

using namespace helisim::sim;

TEST(Manoeuvre, The3211IsThreeTwoOneOneUnitsLongWithAlternatingSigns) {
  Manoeuvre m;
  m.type = ManoeuvreType::k3211;
  m.start = 10.0;
  m.amplitude = 0.02;
  m.unit_time = 0.3;
  EXPECT_DOUBLE_EQ(m.Length(), 2.1);
  const double dt = 0.01;
  // sample on the ticks, as the loop does: t = k dt
  int plus = 0, minus = 0, zero = 0;
  double prev = 0.0;
  int sign_changes = 0;
  for (long k = 0; k < 1500; ++k) {
    const double v = m.Offset(static_cast<double>(k) * dt);
    if (v > 0)
      ++plus;
    else if (v < 0)
      ++minus;
    else
      ++zero;
    if (v != 0 && prev != 0 && (v > 0) != (prev > 0)) ++sign_changes;
    if (v != 0) prev = v;
    EXPECT_TRUE(v == 0.0 || std::abs(v) == 0.02);
  }
  EXPECT_EQ(plus, 90 + 30);   // 3 dt + 1 dt at 30 ticks each
  EXPECT_EQ(minus, 60 + 30);  // 2 dt + 1 dt
  EXPECT_EQ(sign_changes, 3);
  EXPECT_EQ(m.Offset(10.0), 0.02);         // onset exactly on its tick
  EXPECT_EQ(m.Offset(10.0 + 0.9), -0.02);  // 3 dt later: the first negative tick
  EXPECT_EQ(m.Offset(10.0 + 1.5), 0.02);
  EXPECT_EQ(m.Offset(10.0 + 1.8), -0.02);
  EXPECT_EQ(m.Offset(12.1), 0.0);  // over after 7 dt
  EXPECT_EQ(m.Offset(9.99), 0.0);
}

TEST(Manoeuvre, DoubletAndOffsetsAddPerChannel) {
  Manoeuvre d;
  d.type = ManoeuvreType::kDoublet;
  d.channel = Channel::kPed;
  d.start = 1.0;
  d.amplitude = 0.1;
  d.unit_time = 0.5;
  EXPECT_EQ(d.Offset(1.2), 0.1);
  EXPECT_EQ(d.Offset(1.6), -0.1);
  EXPECT_EQ(d.Offset(2.0), 0.0);
  Manoeuvre e = d;
  e.channel = Channel::kLat;
  const auto c = ManoeuvreOffsets({d, d, e}, 1.2);
  EXPECT_DOUBLE_EQ(c.ped, 0.2);
  EXPECT_DOUBLE_EQ(c.lat, 0.1);
  EXPECT_EQ(c.col, 0.0);
  EXPECT_EQ(c.lon, 0.0);
}

TEST(Manoeuvre, SweepStartsAndEndsAtZeroAndSweepsItsBand) {
  Manoeuvre s;
  s.type = ManoeuvreType::kSweep;
  s.start = 0.0;
  s.amplitude = 1.0;
  s.f0 = 0.5;
  s.f1 = 4.0;
  s.duration = 20.0;
  EXPECT_NEAR(s.Offset(0.0), 0.0, 1e-6);
  EXPECT_NEAR(s.Offset(19.9999), 0.0, 1e-3);
  // count zero crossings in the first and last 2 s: frequency rises from ~f0 to ~f1
  auto crossings = [&](double a, double b) {
    int n = 0;
    double prev = s.Offset(a);
    for (double t = a + 1e-3; t < b; t += 1e-3) {
      const double v = s.Offset(t);
      if ((v > 0) != (prev > 0)) ++n;
      prev = v;
    }
    return n;
  };
  const int early = crossings(1.0, 3.0), late = crossings(17.0, 19.0);
  EXPECT_GT(late, 4 * early);
  double peak = 0;
  for (double t = 0; t < 20; t += 1e-3) peak = std::max(peak, std::abs(s.Offset(t)));
  EXPECT_LE(peak, 1.0);
  EXPECT_GT(peak, 0.99);
}

TEST(Manoeuvre, ChannelNames) {
  Channel c;
  EXPECT_TRUE(ParseChannel("lon", &c));
  EXPECT_EQ(c, Channel::kLon);
  EXPECT_FALSE(ParseChannel("yaw", &c));
  EXPECT_EQ(ChannelName(Channel::kCol), "col");
}
