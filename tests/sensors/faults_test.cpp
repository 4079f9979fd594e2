// The fault injector on known signals: every fault type, labels, onset/end exact to the tick,
// several faults at once, fractions of the reference maximum, twin runs, bad entries.

#include "sensors/faults.h"

#include <cmath>
#include <functional>
#include <limits>

#include <gtest/gtest.h>

#include "sensors/errors.h"
#include "sensors/suite.h"

namespace helisim::sensors {
namespace {

constexpr double kDt = 0.01;

// Known input: channel c at tick k has value Signal(c, k); group g is fresh every n_g ticks
// (gyro every tick, gps every 10).
double Signal(int c, long k) { return 100.0 * c + 0.5 * k; }

struct RunOut {
  std::vector<Readings> out;
  std::vector<std::array<uint8_t, kNumChannels>> labels;
  std::vector<FaultEvent> events;
};

RunOut RunInjector(const std::vector<FaultSpec>& faults, long n, uint64_t seed = 1) {
  FaultInjector inj(faults, kDt, seed);
  RunOut run;
  for (long k = 0; k < n; ++k) {
    Readings r;
    for (int c = 0; c < kNumChannels; ++c)
      r.value[c] = Signal(c, k - k % (GroupOf(static_cast<Channel>(c)) == kGroupGps ? 10 : 1));
    for (int g = 0; g < kNumGroups; ++g) r.fresh[g] = g == kGroupGps ? (k % 10 == 0) : true;
    std::array<uint8_t, kNumChannels> lab;
    lab.fill(7);
    inj.Apply(k, k * kDt, &r, &lab);
    run.out.push_back(r);
    run.labels.push_back(lab);
  }
  run.events = inj.events();
  return run;
}

FaultSpec Fault(const std::string& target, FaultType type, double start,
                double duration = std::numeric_limits<double>::infinity()) {
  FaultSpec f;
  f.target = target;
  f.type = type;
  f.start = start;
  f.duration = duration;
  return f;
}

// Every channel not in `faulty` is untouched and unlabelled at every tick.
void ExpectOthersClean(const RunOut& run, const std::vector<Channel>& faulty) {
  for (size_t k = 0; k < run.out.size(); ++k) {
    for (int c = 0; c < kNumChannels; ++c) {
      if (std::find(faulty.begin(), faulty.end(), c) != faulty.end()) continue;
      const long kk = static_cast<long>(k);
      ASSERT_EQ(run.out[k].value[c], Signal(c, kk - kk % (GroupOf(static_cast<Channel>(c)) == kGroupGps ? 10 : 1)));
      ASSERT_EQ(run.labels[k][c], 0);
    }
  }
}

TEST(FaultTest, StuckHoldsTheLastValueBeforeOnset) {
  const RunOut run = RunInjector({Fault("gyro_z", FaultType::kStuck, 0.5, 0.3)}, 120);
  for (long k = 0; k < 120; ++k) {
    const bool active = k >= 50 && k < 80;
    EXPECT_EQ(run.labels[k][kGyroZ], active ? 1 : 0) << k;
    EXPECT_EQ(run.out[k].value[kGyroZ], active ? Signal(kGyroZ, 49) : Signal(kGyroZ, k)) << k;
  }
  ExpectOthersClean(run, {kGyroZ});
  ASSERT_EQ(run.events.size(), 2u);
  EXPECT_EQ(run.events[0].kind, "fault_onset");
  EXPECT_EQ(run.events[0].channel, "gyro_z");
  EXPECT_DOUBLE_EQ(run.events[0].t, 0.50);
  EXPECT_EQ(run.events[1].kind, "fault_end");
  EXPECT_DOUBLE_EQ(run.events[1].t, 0.80);
  EXPECT_NE(run.events[0].detail.find("stuck"), std::string::npos);
}

TEST(FaultTest, StuckWithValueAndZeroOutput) {
  FaultSpec f = Fault("acc_x", FaultType::kStuck, 0.2);
  f.has_value = true;
  f.value = 0.0;
  const RunOut run = RunInjector({f}, 50);
  for (long k = 20; k < 50; ++k) EXPECT_EQ(run.out[k].value[kAccX], 0.0);
  EXPECT_EQ(run.out[19].value[kAccX], Signal(kAccX, 19));
  f.value = -3.5;
  const RunOut run2 = RunInjector({f}, 50);
  for (long k = 20; k < 50; ++k) EXPECT_EQ(run2.out[k].value[kAccX], -3.5);
  EXPECT_TRUE(run.events.size() == 1u && run.events[0].kind == "fault_onset");  // permanent: no end
}

TEST(FaultTest, DriftConstantAndRamp) {
  FaultSpec f = Fault("mag_y", FaultType::kDrift, 0.3, 0.4);
  f.offset = 2.0;
  f.rate = 10.0;  // per s
  const RunOut run = RunInjector({f}, 100);
  for (long k = 0; k < 100; ++k) {
    const bool active = k >= 30 && k < 70;
    const double expect = Signal(kMagY, k) + (active ? 2.0 + 10.0 * (k * kDt - 0.3) : 0.0);
    EXPECT_NEAR(run.out[k].value[kMagY], expect, 1e-9) << k;
    EXPECT_EQ(run.labels[k][kMagY], active ? 1 : 0);
  }
  ExpectOthersClean(run, {kMagY});
}

TEST(FaultTest, DriftAsFractionOfReferenceMaximum) {
  FaultSpec f = Fault("rpm", FaultType::kDrift, 0.1);
  f.offset = 0.5;  // the seed paper: drift of 50 % of the maximum sensor value
  f.fraction = true;
  f.reference_max = {12.0};
  const RunOut run = RunInjector({f}, 30);
  EXPECT_DOUBLE_EQ(run.out[20].value[kRpm], Signal(kRpm, 20) + 6.0);
  EXPECT_NE(run.events[0].detail.find("reference_max=12"), std::string::npos);
}

TEST(FaultTest, MultiplicativeScalesTheOutput) {
  FaultSpec f = Fault("baro_alt", FaultType::kMultiplicative, 0.0);
  f.factor = 0.1;  // the seed paper: 10 % of the nominal output
  const RunOut run = RunInjector({f}, 20);
  for (long k = 0; k < 20; ++k) {
    EXPECT_DOUBLE_EQ(run.out[k].value[kBaroAlt], 0.1 * Signal(kBaroAlt, k));
    EXPECT_EQ(run.labels[k][kBaroAlt], 1);
  }
  EXPECT_DOUBLE_EQ(run.events[0].t, 0.0);
}

TEST(FaultTest, NoiseAddsWhiteNoiseOfTheGivenSigma) {
  FaultSpec f = Fault("gyro_x", FaultType::kNoise, 1.0);
  f.sigma = 2.0;
  const long n = 20100;
  const RunOut run = RunInjector({f}, n);
  double m = 0, s2 = 0, lag1 = 0;
  std::vector<double> e;
  for (long k = 100; k < n; ++k) e.push_back(run.out[k].value[kGyroX] - Signal(kGyroX, k));
  for (double v : e) m += v / e.size();
  for (size_t i = 0; i < e.size(); ++i) s2 += (e[i] - m) * (e[i] - m) / e.size();
  for (size_t i = 0; i + 1 < e.size(); ++i) lag1 += (e[i] - m) * (e[i + 1] - m) / e.size();
  EXPECT_NEAR(m, 0.0, 0.05);
  EXPECT_NEAR(std::sqrt(s2), 2.0, 0.05);
  EXPECT_NEAR(lag1 / s2, 0.0, 0.03);
  for (long k = 0; k < 100; ++k) EXPECT_EQ(run.out[k].value[kGyroX], Signal(kGyroX, k));
}

TEST(FaultTest, NoiseOnASlowSensorIsDrawnPerSampleAndHeld) {
  FaultSpec f = Fault("gps_x", FaultType::kNoise, 0.0);
  f.sigma = 1.0;
  const RunOut run = RunInjector({f}, 200);
  for (long k = 0; k < 200; ++k) {
    if (k % 10 != 0) EXPECT_EQ(run.out[k].value[kGpsX], run.out[k - 1].value[kGpsX]) << k;
  }
  EXPECT_NE(run.out[10].value[kGpsX] - Signal(kGpsX, 10), run.out[20].value[kGpsX] - Signal(kGpsX, 20));
}

TEST(FaultTest, SpikesAtTheirRateAndSize) {
  FaultSpec f = Fault("acc_z", FaultType::kSpikes, 0.0);
  f.rate = 5.0;  // per s
  f.size = 3.0;
  const long n = 200000;  // 2000 s: 10000 spikes expected
  const RunOut run = RunInjector({f}, n);
  long spikes = 0, up = 0;
  for (long k = 0; k < n; ++k) {
    const double d = run.out[k].value[kAccZ] - Signal(kAccZ, k);
    if (d != 0.0) {
      ASSERT_NEAR(std::abs(d), 3.0, 1e-9);
      ++spikes;
      if (d > 0) ++up;
    }
  }
  // per tick probability 1 - exp(-0.05): expected 9754, sd ~ 96
  EXPECT_NEAR(spikes, n * -std::expm1(-5.0 * kDt), 400.0);
  EXPECT_NEAR(static_cast<double>(up) / spikes, 0.5, 0.03);
}

TEST(FaultTest, IntermittentDropsFreshSamplesAndHoldsTheValue) {
  FaultSpec f = Fault("gyro", FaultType::kIntermittent, 1.0, 200.0);
  f.rate = 1.0;              // dropouts per s
  f.dropout_duration = 0.2;  // 20 ticks each
  const long n = 20100;
  const RunOut run = RunInjector({f}, n);
  long dropped = 0, episodes = 0;
  for (long k = 100; k < n; ++k) {
    const bool fresh = run.out[k].fresh[kGroupGyro];
    for (Channel c : {kGyroX, kGyroY, kGyroZ}) {
      EXPECT_EQ(run.labels[k][c], 1);
      if (fresh) {
        ASSERT_EQ(run.out[k].value[c], Signal(c, k));
      } else {
        ASSERT_EQ(run.out[k].value[c], run.out[k - 1].value[c]);  // held
      }
    }
    if (!fresh) {
      ++dropped;
      if (run.out[k - 1].fresh[kGroupGyro]) ++episodes;
    }
    EXPECT_TRUE(run.out[k].fresh[kGroupAcc]);  // other groups untouched
  }
  // renewal cycle: 20 dropped ticks + on average 1/p fresh ticks (p = 1 - exp(-0.01))
  const double p = -std::expm1(-f.rate * kDt);
  EXPECT_NEAR(static_cast<double>(dropped) / (n - 100), 20.0 / (20.0 + 1.0 / p), 0.02);
  EXPECT_NEAR(static_cast<double>(dropped) / episodes, 20.0, 1.0);  // merged episodes are rare
  for (long k = 0; k < 100; ++k) EXPECT_TRUE(run.out[k].fresh[kGroupGyro]);
}

TEST(FaultTest, DelayShiftsTheChannelAndTheFreshFlags) {
  FaultSpec f = Fault("gyro_y", FaultType::kDelay, 0.5);
  f.delay = 0.07;  // 7 ticks
  const RunOut run = RunInjector({f}, 100);
  for (long k = 0; k < 100; ++k) {
    EXPECT_EQ(run.out[k].value[kGyroY], Signal(kGyroY, k >= 50 ? k - 7 : k)) << k;
  }
  ExpectOthersClean(run, {kGyroY});
  // whole GPS group (10 Hz): values and fresh flags 3 ticks late
  FaultSpec g = Fault("gps", FaultType::kDelay, 0.0);
  g.delay = 0.03;
  const RunOut gps = RunInjector({g}, 60);
  for (long k = 3; k < 60; ++k) {
    EXPECT_EQ(gps.out[k].fresh[kGroupGps], (k - 3) % 10 == 0) << k;
    EXPECT_EQ(gps.out[k].value[kGpsVz], Signal(kGpsVz, (k - 3) - (k - 3) % 10)) << k;
  }
}

TEST(FaultTest, OnsetAndEndExactToTheTick) {
  // start 1.005 s lies between ticks 100 and 101: the first active tick is 101 (t >= start);
  // duration 0.5 s ends at 1.505: last active tick 150
  const RunOut run = RunInjector({Fault("sonar", FaultType::kMultiplicative, 1.005, 0.5)}, 300);
  for (long k = 0; k < 300; ++k) EXPECT_EQ(run.labels[k][kSonar], (k >= 101 && k <= 150) ? 1 : 0) << k;
  ASSERT_EQ(run.events.size(), 2u);
  EXPECT_DOUBLE_EQ(run.events[0].t, 1.01);
  EXPECT_DOUBLE_EQ(run.events[1].t, 1.51);
  // a start on a tick time computed with rounding error still starts on that tick
  const RunOut r2 = RunInjector({Fault("sonar", FaultType::kMultiplicative, 0.1 + 0.2, 0.1)}, 100);
  for (long k = 0; k < 100; ++k) EXPECT_EQ(r2.labels[k][kSonar], (k >= 30 && k < 40) ? 1 : 0) << k;
}

TEST(FaultTest, SeveralFaultsAtOnceApplyInListOrder) {
  FaultSpec drift = Fault("gyro_x", FaultType::kDrift, 0.2, 0.5);
  drift.offset = 1.0;
  FaultSpec mult = Fault("gyro_x", FaultType::kMultiplicative, 0.4, 0.5);
  mult.factor = 2.0;
  FaultSpec stuck = Fault("acc", FaultType::kStuck, 0.3, 0.2);
  const RunOut run = RunInjector({drift, mult, stuck}, 100);
  for (long k = 0; k < 100; ++k) {
    const bool d = k >= 20 && k < 70, m = k >= 40 && k < 90, s = k >= 30 && k < 50;
    double x = Signal(kGyroX, k);
    if (d) x += 1.0;
    if (m) x *= 2.0;
    EXPECT_DOUBLE_EQ(run.out[k].value[kGyroX], x) << k;
    EXPECT_EQ(run.labels[k][kGyroX], (d || m) ? 1 : 0);
    for (Channel c : {kAccX, kAccY, kAccZ}) {
      EXPECT_EQ(run.out[k].value[c], s ? Signal(c, 29) : Signal(c, k));
      EXPECT_EQ(run.labels[k][c], s ? 1 : 0);
    }
  }
  ExpectOthersClean(run, {kGyroX, kAccX, kAccY, kAccZ});
  // 1 + 1 + 3 onsets and as many ends, in time order
  EXPECT_EQ(run.events.size(), 10u);
  for (size_t i = 1; i < run.events.size(); ++i) EXPECT_LE(run.events[i - 1].t, run.events[i].t);
}

// Twin runs through the real sensor suite: same seed, with and without faults.
TEST(FaultTest, TwinRunsIdenticalBeforeOnsetAndDifferOnlyInFaultyChannels) {
  SensorParams p;  // default noisy sensors
  FaultSpec drift = Fault("gyro_z", FaultType::kDrift, 1.0);
  drift.offset = 0.05;
  FaultSpec spikes = Fault("gps", FaultType::kSpikes, 1.5);
  spikes.rate = 50.0;
  spikes.size = 2.0;
  SensorSuite clean_s(p, kDt, 2024), faulty_s(p, kDt, 2024);
  FaultInjector clean_f({}, kDt, 2024), faulty_f({drift, spikes}, kDt, 2024);
  TruthSample s;
  s.f_B = Eigen::Vector3d(0, 0, -9.80665);
  s.omega_rotor = 167.0;
  for (long k = 0; k < 300; ++k) {
    s.tick = k;
    s.t = k * kDt;
    s.p_W = Eigen::Vector3d(0.3 * s.t, 0, -10.0);
    s.v_W = Eigen::Vector3d(0.3, 0, 0);
    Readings a = clean_s.Sample(s, nullptr), b = faulty_s.Sample(s, nullptr);
    std::array<uint8_t, kNumChannels> la, lb;
    clean_f.Apply(k, s.t, &a, &la);
    faulty_f.Apply(k, s.t, &b, &lb);
    for (int c = 0; c < kNumChannels; ++c) {
      const bool in_drift = c == kGyroZ && k >= 100;
      const bool in_spikes = GroupOf(static_cast<Channel>(c)) == kGroupGps && k >= 150;
      if (!in_drift && !in_spikes) {
        ASSERT_EQ(a.value[c], b.value[c]) << ChannelName(static_cast<Channel>(c)) << " tick " << k;
      }
      ASSERT_EQ(lb[c], (in_drift || in_spikes) ? 1 : 0);
      ASSERT_EQ(la[c], 0);
    }
    if (k == 100) EXPECT_NEAR(b.value[kGyroZ] - a.value[kGyroZ], 0.05, 1e-12);  // at the onset tick
    EXPECT_EQ(a.fresh, b.fresh);
  }
}

TEST(FaultTest, BadEntriesGiveClearMessages) {
  FaultSpec f = Fault("gyro_w", FaultType::kStuck, 1.0);
  std::string e = ValidateFaultSpecs({Fault("gyro_x", FaultType::kStuck, 0.0), f});
  EXPECT_NE(e.find("faults[1] (gyro_w stuck): unknown channel 'gyro_w' (known: gyro_x"), std::string::npos) << e;
  EXPECT_THROW(FaultInjector({f}, kDt, 1), FaultSpecError);

  FaultSpec s = Fault("acc_x", FaultType::kSpikes, 1.0);
  s.rate = -1.0;
  e = ValidateFaultSpec(s);
  EXPECT_NE(e.find("spikes rate = -1. Violated constraint: rate >= 0"), std::string::npos) << e;
  FaultSpec i = Fault("acc_x", FaultType::kIntermittent, 1.0);
  i.rate = -2.0;
  EXPECT_NE(ValidateFaultSpec(i).find("intermittent rate = -2"), std::string::npos);

  EXPECT_NE(ValidateFaultSpec(Fault("rpm", FaultType::kStuck, 250.0), 200.0).find("not before the end of the run"),
            std::string::npos);
  EXPECT_NE(ValidateFaultSpec(Fault("rpm", FaultType::kStuck, -1.0)).find("start = -1"), std::string::npos);
  EXPECT_NE(ValidateFaultSpec(Fault("rpm", FaultType::kStuck, 1.0, 0.0)).find("duration = 0"), std::string::npos);

  FaultSpec fr = Fault("gyro", FaultType::kDrift, 1.0);
  fr.fraction = true;
  EXPECT_NE(ValidateFaultSpec(fr).find("needs reference_max"), std::string::npos);
  fr.reference_max = {1.0, 2.0};
  EXPECT_NE(ValidateFaultSpec(fr).find("one per channel of 'gyro' (3), got 2"), std::string::npos);
  fr.reference_max = {1.0, 2.0, 3.0};
  EXPECT_EQ(ValidateFaultSpec(fr), "");
  fr.reference_max = {1.0, -2.0, 3.0};
  EXPECT_NE(ValidateFaultSpec(fr).find("reference_max = -2"), std::string::npos);

  FaultSpec d = Fault("gyro_x", FaultType::kDelay, 1.0);
  d.delay = -0.1;
  EXPECT_NE(ValidateFaultSpec(d).find("delay = -0.1"), std::string::npos);
  FaultType t;
  EXPECT_TRUE(ParseFaultType("intermittent", &t));
  EXPECT_EQ(t, FaultType::kIntermittent);
  EXPECT_FALSE(ParseFaultType("bias", &t));
}

TEST(FaultTest, GroupFaultWithPerChannelReferenceMaximum) {
  FaultSpec f = Fault("gyro", FaultType::kStuck, 0.0);
  f.has_value = true;
  f.value = 0.5;
  f.fraction = true;
  f.reference_max = {1.0, 2.0, 4.0};
  const RunOut run = RunInjector({f}, 5);
  EXPECT_DOUBLE_EQ(run.out[3].value[kGyroX], 0.5);
  EXPECT_DOUBLE_EQ(run.out[3].value[kGyroY], 1.0);
  EXPECT_DOUBLE_EQ(run.out[3].value[kGyroZ], 2.0);
  ASSERT_EQ(run.events.size(), 3u);  // one onset per channel
  EXPECT_EQ(run.events[2].channel, "gyro_z");
}

}  // namespace
}  // namespace helisim::sensors
