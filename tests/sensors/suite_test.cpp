// Physics of measurement of the sensor suite: specific force at hover trim, magnetometer under
// rotation, lever arms, GPS latency and error correlation, sonar over analytic terrain, multi-rate
// sampling, channel independence, validation, checkpoints.

#include "sensors/suite.h"

#include <cmath>
#include <optional>

#include <gtest/gtest.h>

#include "dynamics/trim.h"
#include "dynamics/vehicle.h"
#include "sensors/errors.h"

namespace helisim::sensors {
namespace {

constexpr double kG = 9.80665;

SensorParams IdealParams() {
  SensorParams p;
  p.noise = IdealChannelNoise();
  p.gps.latency = 0.0;
  return p;
}

Eigen::Vector3d Read3(const Readings& r, Channel c0) {
  return Eigen::Vector3d(r.value[c0], r.value[c0 + 1], r.value[c0 + 2]);
}

Eigen::Quaterniond Euler(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

// --- analytic worlds for the sonar (ground z = 0 is the NED origin plane; up is -z) ---

// Ground surface z = -tan(slope) x (rises towards north for slope > 0).
class SlopeWorld : public RangeFinderWorld {
 public:
  explicit SlopeWorld(double slope) : n_(std::sin(slope), 0.0, std::cos(slope)) {}
  std::optional<double> CastRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range) const override {
    // plane n . p = 0 with n = (sin a, 0, cos a); points above the ground have n . p < 0
    const double den = n_.dot(d);
    if (den <= 0.0) return std::nullopt;
    const double s = -n_.dot(o) / den;
    if (s < 0.0 || s > max_range) return std::nullopt;
    return s;
  }

 private:
  Eigen::Vector3d n_;
};

// Flat ground z = 0 plus an axis-aligned box [lo, hi] (slab method).
class BoxWorld : public RangeFinderWorld {
 public:
  BoxWorld(Eigen::Vector3d lo, Eigen::Vector3d hi) : lo_(lo), hi_(hi) {}
  std::optional<double> CastRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range) const override {
    std::optional<double> best = SlopeWorld(0.0).CastRay(o, d, max_range);
    double t0 = 0.0, t1 = max_range;
    for (int i = 0; i < 3; ++i) {
      if (std::abs(d[i]) < 1e-15) {
        if (o[i] < lo_[i] || o[i] > hi_[i]) return best;
        continue;
      }
      double a = (lo_[i] - o[i]) / d[i], b = (hi_[i] - o[i]) / d[i];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
      if (t0 > t1) return best;
    }
    if (!best || t0 < *best) best = t0;
    return best;
  }

 private:
  Eigen::Vector3d lo_, hi_;
};

TEST(SuiteTest, AccelerometerReadsTheSpecificForceOfHoverTrim) {
  dynamics::VehicleParams vp;
  dynamics::Environment env;
  dynamics::TrimRequest req;
  req.altitude = 20.0;
  const dynamics::TrimResult trim = dynamics::Trim(req, vp, env);
  dynamics::State xdot;
  dynamics::AuxOutputs aux;
  dynamics::Derivatives(0.0, trim.x, trim.u, dynamics::Wind{}, vp, env, &xdot, &aux);

  TruthSample s;
  s.q_WB = dynamics::AttitudeOf(trim.x);
  s.p_W = trim.x.segment<3>(dynamics::kPosN);
  s.w_B = trim.x.segment<3>(dynamics::kP);
  s.dw_B = xdot.segment<3>(dynamics::kP);
  s.f_B = aux.specific_force_B;
  s.omega_rotor = trim.x[dynamics::kOmega];
  SensorSuite suite(IdealParams(), 0.01, 1);
  const Readings r = suite.Sample(s, nullptr);
  // unaccelerated: the specific force is minus gravity in body axes, |f| = g, mostly up (-z_B)
  const Eigen::Vector3d minus_g_B = s.q_WB.inverse() * Eigen::Vector3d(0, 0, -env.gravity);
  EXPECT_LT((Read3(r, kAccX) - minus_g_B).norm(), 1e-6);
  EXPECT_NEAR(Read3(r, kAccX).norm(), env.gravity, 1e-6);
  EXPECT_LT(r.value[kAccZ], -0.99 * env.gravity);
  EXPECT_DOUBLE_EQ(r.value[kRpm], trim.x[dynamics::kOmega]);

  // with the default (noisy) ADIS16448 model, level hover reads -g on z within its error budget
  SensorParams noisy;
  noisy.noise[kAccZ].turn_on_bias_sigma = 0.0;
  SensorSuite real(noisy, 0.01, 2);
  TruthSample level;
  level.f_B = Eigen::Vector3d(0, 0, -kG);
  double mean = 0;
  for (long k = 0; k < 1000; ++k) {
    level.tick = k;
    mean += real.Sample(level, nullptr).value[kAccZ] / 1000.0;
  }
  EXPECT_NEAR(mean, -kG, 4.0 * noisy.noise[kAccZ].bias_sigma + 0.01);
}

TEST(SuiteTest, MagnetometerRotatesWithTheVehicle) {
  SensorParams p = IdealParams();
  const Eigen::Vector3d B_W = EarthField_W(p.mag);
  EXPECT_NEAR(B_W.norm(), p.mag.field_intensity, 1e-12);
  EXPECT_NEAR(std::atan2(B_W.z(), B_W.head<2>().norm()), p.mag.inclination, 1e-12);
  EXPECT_NEAR(std::atan2(B_W.y(), B_W.x()), p.mag.declination, 1e-12);
  SensorSuite suite(p, 0.01, 1);
  TruthSample s;
  // level, nose east: body x = east, body y = south
  s.q_WB = Euler(0, 0, M_PI / 2);
  Eigen::Vector3d m = Read3(suite.Sample(s, nullptr), kMagX);
  EXPECT_LT((m - Eigen::Vector3d(B_W.y(), -B_W.x(), B_W.z())).norm(), 1e-9);
  // arbitrary attitude: m = R_BW B_W, norm preserved
  for (int i = 0; i < 5; ++i) {
    s.tick += 2;  // mag at 50 Hz: every second tick
    s.q_WB = Euler(0.3 * i - 0.5, 0.2 * i - 0.4, 1.1 * i);
    m = Read3(suite.Sample(s, nullptr), kMagX);
    EXPECT_LT((m - s.q_WB.inverse() * B_W).norm(), 1e-9);
    EXPECT_NEAR(m.norm(), p.mag.field_intensity, 1e-9);
  }
  // hard and soft iron: m = S R_BW B_W + h
  p.mag.hard_x = 5.0;
  p.mag.hard_z = -3.0;
  p.mag.soft_xx = 1.1;
  p.mag.soft_xy = 0.05;
  SensorSuite iron(p, 0.01, 1);
  s.tick = 0;
  m = Read3(iron.Sample(s, nullptr), kMagX);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  S(0, 0) = 1.1;
  S(0, 1) = 0.05;
  EXPECT_LT((m - (S * (s.q_WB.inverse() * B_W) + Eigen::Vector3d(5, 0, -3))).norm(), 1e-9);
}

TEST(SuiteTest, LeverArmAddsCentripetalAndTangentialTerms) {
  SensorParams p = IdealParams();
  p.imu.pos_x = 0.5;
  p.imu.pos_y = 0.0;
  p.imu.pos_z = 0.0;
  SensorSuite suite(p, 0.01, 1);
  TruthSample s;
  s.w_B = Eigen::Vector3d(0, 0, 2.0);  // constant yaw rate 2 rad/s
  Readings r = suite.Sample(s, nullptr);
  // w x (w x r) = -|w|^2 r = (-2, 0, 0): centripetal, towards the axis
  EXPECT_LT((Read3(r, kAccX) - Eigen::Vector3d(-2.0, 0, 0)).norm(), 1e-12);
  EXPECT_LT((Read3(r, kGyroX) - s.w_B).norm(), 1e-15);  // gyros do not see the lever arm
  s.tick = 1;
  s.dw_B = Eigen::Vector3d(0, 0, 3.0);
  r = suite.Sample(s, nullptr);
  EXPECT_LT((Read3(r, kAccX) - Eigen::Vector3d(-2.0, 1.5, 0)).norm(), 1e-12);  // + dw x r
  // general case, also with a mount rotation: acc = R_SB (f + dw x r + w x (w x r))
  p.imu.pos_y = -0.1;
  p.imu.pos_z = 0.2;
  p.imu.yaw = 0.5;
  p.imu.roll = 0.1;
  SensorSuite mounted(p, 0.01, 1);
  s.tick = 0;
  s.w_B = Eigen::Vector3d(0.3, -0.7, 1.2);
  s.dw_B = Eigen::Vector3d(-1.0, 0.4, 0.2);
  s.f_B = Eigen::Vector3d(0.5, -0.2, -9.7);
  r = mounted.Sample(s, nullptr);
  const Eigen::Vector3d rr(0.5, -0.1, 0.2);
  const Eigen::Matrix3d R_SB = MountRotation(0.1, 0.0, 0.5).transpose();
  EXPECT_LT((Read3(r, kAccX) - R_SB * (s.f_B + s.dw_B.cross(rr) + s.w_B.cross(s.w_B.cross(rr)))).norm(), 1e-12);
  EXPECT_LT((Read3(r, kGyroX) - R_SB * s.w_B).norm(), 1e-12);
}

TEST(SuiteTest, MisalignmentCouplesAxes) {
  SensorParams p = IdealParams();
  p.imu.gyro_mis_xy = 0.01;
  p.imu.acc_mis_zx = -0.02;
  SensorSuite suite(p, 0.01, 1);
  TruthSample s;
  s.w_B = Eigen::Vector3d(0, 1.0, 0);
  s.f_B = Eigen::Vector3d(1.0, 0, -kG);
  const Readings r = suite.Sample(s, nullptr);
  EXPECT_DOUBLE_EQ(r.value[kGyroX], 0.01);
  EXPECT_DOUBLE_EQ(r.value[kAccZ], -kG - 0.02);
}

TEST(SuiteTest, GpsLeverArmAndLatency) {
  SensorParams p = IdealParams();
  p.gps.latency = 0.05;  // 5 ticks
  p.gps.rate_hz = 20.0;  // every 5 ticks
  SensorSuite suite(p, 0.01, 1);
  ASSERT_EQ(suite.GpsLatencyTicks(), 5);
  ASSERT_EQ(suite.TicksPerSample(kGroupGps), 5);
  const Eigen::Vector3d r_gps(0.0, 0.0, -0.3);
  TruthSample s;
  s.v_W = Eigen::Vector3d(2.0, -1.0, 0.5);
  s.w_B = Eigen::Vector3d(0.0, 0.0, 0.4);
  for (long k = 0; k <= 40; ++k) {
    s.tick = k;
    s.t = 0.01 * k;
    s.q_WB = Euler(0.0, 0.0, 0.4 * s.t);
    s.p_W = Eigen::Vector3d(1.0, 2.0, -10.0) + s.v_W * s.t;
    const Readings r = suite.Sample(s, nullptr);
    EXPECT_EQ(r.fresh[kGroupGps], k % 5 == 0) << k;
    if (k >= 10 && k % 5 == 0) {
      const double td = 0.01 * (k - 5);
      const Eigen::Quaterniond qd = Euler(0.0, 0.0, 0.4 * td);
      const Eigen::Vector3d pd = Eigen::Vector3d(1.0, 2.0, -10.0) + s.v_W * td + qd * r_gps;
      EXPECT_LT((Read3(r, kGpsX) - pd).norm(), 1e-12) << k;
      // the antenna sits on the yaw axis (r_gps along z), so w x r = 0: velocity = c.g. velocity
      EXPECT_LT((Read3(r, kGpsVx) - s.v_W).norm(), 1e-12);
    }
  }
  // an antenna off the axis adds w x r to the velocity
  p.gps.pos_x = 1.0;
  p.gps.latency = 0.0;
  SensorSuite off(p, 0.01, 1);
  s.tick = 0;
  s.q_WB = Eigen::Quaterniond::Identity();
  const Readings r = off.Sample(s, nullptr);
  EXPECT_LT((Read3(r, kGpsVx) - (s.v_W + Eigen::Vector3d(0, 0.4, 0))).norm(), 1e-12);
}

TEST(SuiteTest, GpsErrorAutocorrelationMatchesItsTimeConstant) {
  SensorParams p;
  p.gps.latency = 0.0;
  const double tau = 2.0, sigma = 0.01;
  for (Channel c : {kGpsX, kGpsY, kGpsZ}) {
    p.noise[c] = ChannelNoise{};
    p.noise[c].bias_sigma = sigma;
    p.noise[c].bias_tau = tau;
  }
  SensorSuite suite(p, 0.01, 5);
  TruthSample s;
  s.p_W = Eigen::Vector3d(3.0, 4.0, -20.0);
  std::vector<double> ex, ev;
  for (long k = 0; k < 400000; ++k) {  // 4000 s = 2000 tau, 40000 GPS samples
    s.tick = k;
    const Readings r = suite.Sample(s, nullptr);
    if (!r.fresh[kGroupGps]) continue;
    ex.push_back(r.value[kGpsX] - (s.p_W.x() + 0.0));
    ev.push_back(r.value[kGpsVx]);
  }
  auto autocorr = [](const std::vector<double>& e, int lag) {
    double m = 0;
    for (double v : e) m += v / e.size();
    double c0 = 0, cl = 0;
    for (size_t i = 0; i < e.size(); ++i) c0 += (e[i] - m) * (e[i] - m);
    for (size_t i = 0; i + lag < e.size(); ++i) cl += (e[i] - m) * (e[i + lag] - m);
    return cl / c0;
  };
  double var = 0;
  for (double v : ex) var += v * v / ex.size();
  EXPECT_NEAR(std::sqrt(var) / sigma, 1.0, 0.1);
  for (int lag : {5, 10, 20, 40}) {  // 0.5, 1, 2, 4 s at 10 Hz
    EXPECT_NEAR(autocorr(ex, lag), std::exp(-0.1 * lag / tau), 0.05) << lag;
  }
  const double tau_hat = -2.0 / std::log(autocorr(ex, 20));
  EXPECT_NEAR(tau_hat / tau, 1.0, 0.15);
  // the velocity error is white
  EXPECT_NEAR(autocorr(ev, 1), 0.0, 0.03);
}

TEST(SuiteTest, SonarOverSlopeAndBoxAndOutOfRange) {
  SensorParams p = IdealParams();
  p.sonar.rate_hz = 100.0;
  const double h = 5.0, mount = p.sonar.pos_z;
  SensorSuite suite(p, 0.01, 1);
  TruthSample s;
  long tick = 0;
  auto read = [&](const RangeFinderWorld* w) {
    s.tick = tick++;
    return suite.Sample(s, w).value[kSonar];
  };
  // flat ground, level at 5 m
  s.p_W = Eigen::Vector3d(2.0, 0.0, -h);
  const SlopeWorld flat(0.0);
  EXPECT_NEAR(read(&flat), h - mount, 1e-12);
  // slope of 10 deg rising north: the ground below x = 2 is at height 2 tan(10 deg)
  const double a = 10.0 * M_PI / 180.0;
  const SlopeWorld slope(a);
  // vertical ray from (2, 0, -h + mount) to the plane z = -x tan a
  EXPECT_NEAR(read(&slope), (h - mount) - 2.0 * std::tan(a), 1e-12);
  // a box 1.5 m tall under the vehicle, then beside it
  const BoxWorld box(Eigen::Vector3d(1.0, -1.0, -1.5), Eigen::Vector3d(3.0, 1.0, 0.0));
  EXPECT_NEAR(read(&box), h - mount - 1.5, 1e-12);
  s.p_W.x() = 4.0;
  EXPECT_NEAR(read(&box), h - mount, 1e-12);
  // tilted within the beam over flat ground: slant range
  s.q_WB = Euler(0.2, 0.0, 0.0);
  const Eigen::Vector3d o = s.p_W + s.q_WB * Eigen::Vector3d(0, 0, mount);
  EXPECT_NEAR(read(&flat), -o.z() / std::cos(0.2), 1e-12);
  // beyond the beam half-angle: out of range
  s.q_WB = Euler(p.sonar.beam_half_angle + 0.01, 0.0, 0.0);
  EXPECT_EQ(read(&flat), p.sonar.out_of_range_value);
  // beyond the maximum range, and without a world
  s.q_WB = Eigen::Quaterniond::Identity();
  s.p_W.z() = -(p.sonar.max_range + 1.0);
  EXPECT_EQ(read(&flat), p.sonar.out_of_range_value);
  EXPECT_EQ(read(nullptr), -1.0);
  s.p_W.z() = -(p.sonar.max_range - 0.5) - mount;
  EXPECT_NEAR(read(&flat), p.sonar.max_range - 0.5, 1e-12);

  // default model: below the minimum range reads the minimum (20 cm), 1 cm steps
  SensorParams d;
  d.sonar.rate_hz = 100.0;
  d.noise[kSonar].noise_sigma = 0.0;
  SensorSuite real(d, 0.01, 1);
  TruthSample g;
  g.p_W.z() = -mount - 0.05;
  EXPECT_DOUBLE_EQ(real.Sample(g, &flat).value[kSonar], 0.20);
  g.tick = 1;
  g.p_W.z() = -mount - 3.456;
  EXPECT_NEAR(real.Sample(g, &flat).value[kSonar], 3.46, 1e-12);
}

TEST(SuiteTest, MultiRateFreshFlagsAndHeldValues) {
  SensorParams p;  // defaults: imu 100, mag 50, gps 10, sonar 10, rpm 50, baro 25 Hz
  SensorSuite suite(p, 0.01, 3);
  const std::array<int, kNumGroups> n = {1, 1, 2, 10, 10, 2, 4};
  for (int g = 0; g < kNumGroups; ++g) EXPECT_EQ(suite.TicksPerSample(static_cast<Group>(g)), n[g]);
  TruthSample s;
  s.f_B = Eigen::Vector3d(0, 0, -kG);
  s.omega_rotor = 167.0;
  Readings prev{};
  int gyro_changes = 0;
  for (long k = 0; k < 100; ++k) {
    s.tick = k;
    s.t = 0.01 * k;
    const Readings r = suite.Sample(s, nullptr);
    for (int g = 0; g < kNumGroups; ++g) {
      ASSERT_EQ(r.fresh[g], k % n[g] == 0) << GroupName(static_cast<Group>(g)) << " tick " << k;
      if (!r.fresh[g]) {  // between samples: the last sample is held
        for (Channel c : ChannelsOfGroup(static_cast<Group>(g))) ASSERT_EQ(r.value[c], prev.value[c]);
      }
    }
    if (k > 0 && r.value[kGyroZ] != prev.value[kGyroZ]) ++gyro_changes;
    prev = r;
  }
  // noisy gyro sampled every tick (sigma 5 LSB per sample): nearly always a new quantized value
  EXPECT_GT(gyro_changes, 80);
}

TEST(SuiteTest, ChannelsHaveIndependentStreams) {
  SensorParams a;
  SensorParams b;
  b.noise[kGyroX].noise_density *= 3.0;  // change one channel's model
  b.noise[kGyroX].turn_on_bias_sigma = 0.0;
  SensorSuite sa(a, 0.01, 9), sb(b, 0.01, 9), sc(a, 0.01, 10);
  TruthSample s;
  bool differs_seed = false;
  int differs_x = 0;
  for (long k = 0; k < 200; ++k) {
    s.tick = k;
    const Readings ra = sa.Sample(s, nullptr), rb = sb.Sample(s, nullptr), rc = sc.Sample(s, nullptr);
    for (int c = 0; c < kNumChannels; ++c) {
      if (c != kGyroX) ASSERT_EQ(ra.value[c], rb.value[c]) << ChannelName(static_cast<Channel>(c));
    }
    if (ra.value[kGyroX] != rb.value[kGyroX]) ++differs_x;
    differs_seed = differs_seed || ra.value[kGyroY] != rc.value[kGyroY];
  }
  EXPECT_TRUE(differs_seed);
  EXPECT_GT(differs_x, 150);  // the changed channel itself differs (up to equal quantized values)
}

TEST(SuiteTest, SaveRestoreReproducesTheRun) {
  SensorParams p;
  SensorSuite a(p, 0.01, 4);
  TruthSample s;
  s.f_B = Eigen::Vector3d(0, 0, -kG);
  auto at = [&](long k) {
    s.tick = k;
    s.t = 0.01 * k;
    s.p_W = Eigen::Vector3d(0.1 * k, 0, -10.0 - 0.01 * k);
    return s;
  };
  for (long k = 0; k < 123; ++k) a.Sample(at(k), nullptr);
  const std::vector<double> st = a.SaveState();
  std::vector<Readings> ref;
  for (long k = 123; k < 200; ++k) ref.push_back(a.Sample(at(k), nullptr));
  SensorSuite b(p, 0.01, 777);
  b.RestoreState(st);
  for (long k = 123; k < 200; ++k) {
    const Readings r = b.Sample(at(k), nullptr);
    EXPECT_EQ(r.value, ref[k - 123].value);
    EXPECT_EQ(r.fresh, ref[k - 123].fresh);
  }
  EXPECT_THROW(b.RestoreState(std::vector<double>(3, 0.0)), SensorConfigError);
}

TEST(SuiteTest, ValidationMessages) {
  EXPECT_EQ(ValidateSensorParams(SensorParams{}, 0.01), "");
  SensorParams p;
  p.gps.rate_hz = 7.0;
  EXPECT_NE(ValidateSensorParams(p, 0.01).find("gps.rate_hz = 7. Violated constraint: control rate 100 Hz"),
            std::string::npos)
      << ValidateSensorParams(p, 0.01);
  EXPECT_THROW(SensorSuite(p, 0.01, 1), SensorConfigError);
  p = SensorParams{};
  p.gps.latency = 0.015;
  EXPECT_NE(ValidateSensorParams(p, 0.01).find("gps.latency = 0.015"), std::string::npos);
  p = SensorParams{};
  p.noise[kAccY].noise_density = -1.0;
  EXPECT_NE(ValidateSensorParams(p, 0.01).find("noise.acc_y.noise_density = -1"), std::string::npos);
  p = SensorParams{};
  p.imu.rate_hz = 200.0;  // faster than the control rate
  EXPECT_NE(ValidateSensorParams(p, 0.01).find("imu.rate_hz = 200"), std::string::npos);
  p = SensorParams{};
  p.mag.soft_xx = 0.0;
  p.mag.soft_yy = 0.0;
  EXPECT_NE(ValidateSensorParams(p, 0.01).find("det(S_soft)"), std::string::npos);
  p = SensorParams{};
  p.sonar.beam_half_angle = -0.1;
  EXPECT_NE(ValidateSensorParams(p, 0.01).find("sonar.beam_half_angle"), std::string::npos);
}

TEST(SuiteTest, DefaultsAreSourced) {
  for (int c = 0; c < kNumChannels; ++c) {
    EXPECT_GT(std::string(DefaultChannelNoiseSource(static_cast<Channel>(c))).size(), 10u);
  }
  for (const auto& f : ImuParamSpecs()) EXPECT_GT(std::string(f.source).size(), 3u) << f.key;
  for (const auto& f : SonarParamSpecs()) EXPECT_GT(std::string(f.source).size(), 3u) << f.key;
}

}  // namespace
}  // namespace helisim::sensors
