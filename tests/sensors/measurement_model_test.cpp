// The ideal measurement model against values worked by hand (a rotated, misaligned IMU off the
// c.g. on a yawed, rotating and accelerating vehicle; magnetometer with iron; GPS lever arm; sonar
// beam and range; baro zero), and the suite with its noise off equal to it, bit for bit.

#include "sensors/measurement_model.h"

#include <cmath>
#include <optional>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "sensors/suite.h"

namespace helisim::sensors {
namespace {

constexpr double kG = 9.80665;

// Flat ground at z = 0 (NED): a downward ray from height h hits at h / cos(tilt).
class FlatWorld : public RangeFinderWorld {
 public:
  std::optional<double> CastRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range) const override {
    if (d.z() <= 0.0) return std::nullopt;
    const double s = -o.z() / d.z();
    if (s < 0.0 || s > max_range) return std::nullopt;
    return s;
  }
};

// The mounts of the hand computation below.
SensorParams HandParams() {
  SensorParams p;
  p.noise = IdealChannelNoise();
  p.gps.latency = 0.0;
  p.imu.yaw = M_PI / 2;  // IMU x along body y: v_S = (v_B,y, -v_B,x, v_B,z)
  p.imu.pos_x = 0.1;
  p.imu.pos_y = 0.0;
  p.imu.pos_z = 0.05;
  p.imu.gyro_mis_xy = 0.01;  // gyro x senses 1 % of gyro y
  p.imu.acc_mis_zx = -0.02;  // acc z senses -2 % of acc x
  p.mag.field_intensity = 50.0;
  p.mag.inclination = M_PI / 3;  // B_W = (25, 0, 25 sqrt 3)
  p.mag.declination = 0.0;
  p.mag.hard_x = 1.0;
  p.mag.hard_y = 2.0;
  p.mag.hard_z = 3.0;
  p.mag.soft_xx = 1.1;
  p.gps.pos_x = 0.0;
  p.gps.pos_y = 0.0;
  p.gps.pos_z = -0.3;
  p.sonar.pos_x = 0.0;
  p.sonar.pos_y = 0.0;
  p.sonar.pos_z = 0.15;
  return p;
}

// Nose east (yaw 90 deg, level), rates (0.5, 0, 2) rad/s, angular acceleration (0, 1, 0) rad/s^2,
// hovering 5 m over the origin plane at (10, 20), moving (1, 2, 3) m/s.
TruthSample HandTruth() {
  TruthSample s;
  s.p_W = Eigen::Vector3d(10.0, 20.0, -5.0);
  s.v_W = Eigen::Vector3d(1.0, 2.0, 3.0);
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  s.w_B = Eigen::Vector3d(0.5, 0.0, 2.0);
  s.dw_B = Eigen::Vector3d(0.0, 1.0, 0.0);
  s.f_B = Eigen::Vector3d(0.0, 0.0, -kG);
  s.omega_rotor = 157.0;
  return s;
}

TEST(MeasurementModel, MatchesTheHandComputation) {
  const SensorGeometry g = SensorGeometryOf(HandParams());
  const FlatWorld world;
  const IdealValues v = IdealReadings(g, HandTruth(), -2.0, &world);
  const double tol = 1e-12;
  // gyro: w_S = (w_y, -w_x, w_z) = (0, -0.5, 2); x senses 1 % of y
  EXPECT_NEAR(v.value[kGyroX], -0.005, tol);
  EXPECT_NEAR(v.value[kGyroY], -0.5, tol);
  EXPECT_NEAR(v.value[kGyroZ], 2.0, tol);
  // acc: r = (0.1, 0, 0.05); dw x r = (0.05, 0, -0.1); w x r = (0, 0.175, 0);
  // w x (w x r) = (-0.35, 0, 0.0875); f_imu_B = (-0.3, 0, -g - 0.0125); f_S = (0, 0.3, -g - 0.0125);
  // z senses -2 % of x (0)
  EXPECT_NEAR(v.value[kAccX], 0.0, tol);
  EXPECT_NEAR(v.value[kAccY], 0.3, tol);
  EXPECT_NEAR(v.value[kAccZ], -kG - 0.0125, tol);
  // mag: B_B = R_BW B_W = (B_y, -B_x, B_z) = (0, -25, 25 sqrt 3); S_xx = 1.1; + (1, 2, 3)
  EXPECT_NEAR(v.value[kMagX], 1.0, tol);
  EXPECT_NEAR(v.value[kMagY], -23.0, tol);
  EXPECT_NEAR(v.value[kMagZ], 25.0 * std::sqrt(3.0) + 3.0, tol);
  // gps: the antenna 0.3 m above the c.g.; w x r_gps = (0, 0.15, 0) -> W: (-0.15, 0, 0)
  EXPECT_NEAR(v.value[kGpsX], 10.0, tol);
  EXPECT_NEAR(v.value[kGpsY], 20.0, tol);
  EXPECT_NEAR(v.value[kGpsZ], -5.3, tol);
  EXPECT_NEAR(v.value[kGpsVx], 0.85, tol);
  EXPECT_NEAR(v.value[kGpsVy], 2.0, tol);
  EXPECT_NEAR(v.value[kGpsVz], 3.0, tol);
  // sonar 0.15 m below the c.g., looking straight down: 4.85 m to the ground
  EXPECT_TRUE(v.sonar_echo);
  EXPECT_NEAR(v.value[kSonar], 4.85, tol);
  EXPECT_EQ(v.value[kRpm], 157.0);
  EXPECT_EQ(v.value[kBaroAlt], 3.0);  // 3 m above the baro's zero at z = -2
}

TEST(MeasurementModel, SonarHasNoEchoBeyondItsBeamOrRangeOrWorld) {
  const SensorGeometry g = SensorGeometryOf(HandParams());
  const FlatWorld world;
  TruthSample s = HandTruth();
  EXPECT_FALSE(IdealReadings(g, s, 0.0, nullptr).sonar_echo);
  // tilted 0.2 rad (inside the 0.26 rad beam): slant range; 0.3 rad: none
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()));
  const IdealValues tilted = IdealReadings(g, s, 0.0, &world);
  EXPECT_TRUE(tilted.sonar_echo);
  EXPECT_NEAR(tilted.value[kSonar], (5.0 - 0.15 * std::cos(0.2)) / std::cos(0.2), 1e-12);
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  EXPECT_FALSE(IdealReadings(g, s, 0.0, &world).sonar_echo);
  s = HandTruth();
  s.p_W.z() = -8.0;  // 7.85 m: beyond the 7.65 m range
  EXPECT_FALSE(IdealReadings(g, s, 0.0, &world).sonar_echo);
}

TEST(MeasurementModel, ComputesOnlyTheGroupsAsked) {
  const SensorGeometry g = SensorGeometryOf(HandParams());
  std::array<bool, kNumGroups> only_mag{};
  only_mag[kGroupMag] = true;
  const IdealValues v = IdealReadings(g, HandTruth(), 0.0, nullptr, only_mag);
  EXPECT_NEAR(v.value[kMagY], -23.0, 1e-12);
  EXPECT_EQ(v.value[kGyroY], 0.0);
  EXPECT_EQ(v.value[kGpsZ], 0.0);
  EXPECT_EQ(v.value[kRpm], 0.0);
}

// The suite with every noise term off reads the ideal model exactly (the GPS delayed by its
// latency, the baro zeroed at the first sample), over a varied trajectory.
TEST(MeasurementModel, SuiteWithoutNoiseReadsTheIdealModel) {
  SensorParams p = HandParams();
  p.gps.latency = 0.03;  // 3 ticks
  p.imu.roll = 0.1;
  p.imu.pitch = -0.05;
  p.mag.yaw = 0.3;
  p.imu.acc_mis_xy = 0.004;
  p.mag.soft_yz = 0.02;
  const double dt = 0.01;
  SensorSuite suite(p, dt, 7);
  const SensorGeometry g = SensorGeometryOf(p);
  const FlatWorld world;
  std::vector<IdealValues> ideal;
  double baro_ref = 0.0;
  for (long k = 0; k < 60; ++k) {
    const double t = k * dt;
    TruthSample s;
    s.tick = k;
    s.t = t;
    s.p_W = Eigen::Vector3d(3.0 * t, -1.0 + t * t, -4.0 - 0.5 * std::sin(3.0 * t));
    s.v_W = Eigen::Vector3d(3.0, 2.0 * t, -1.5 * std::cos(3.0 * t));
    s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.7 * t, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.1 * std::sin(5.0 * t), Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()));
    s.w_B = Eigen::Vector3d(0.3 * std::cos(2.0 * t), -0.2, 0.7);
    s.dw_B = Eigen::Vector3d(-0.6 * std::sin(2.0 * t), 0.1, 0.0);
    s.f_B = Eigen::Vector3d(0.2 * t, -0.1, -kG + 0.3 * std::sin(t));
    s.omega_rotor = 150.0 + t;
    if (k == 0) baro_ref = s.p_W.z();
    ideal.push_back(IdealReadings(g, s, baro_ref, &world));
    const Readings r = suite.Sample(s, &world);
    for (int c = 0; c < kNumChannels; ++c) {
      const auto ch = static_cast<Channel>(c);
      if (!r.fresh[GroupOf(ch)]) continue;
      SCOPED_TRACE(std::string(ChannelName(ch)) + " at tick " + std::to_string(k));
      if (GroupOf(ch) == kGroupGps) {
        EXPECT_EQ(r.value[c], ideal[std::max(0L, k - 3)].value[c]);
      } else if (ch == kSonar) {
        ASSERT_TRUE(ideal[k].sonar_echo);
        EXPECT_EQ(r.value[c], ideal[k].value[c]);
      } else {
        EXPECT_EQ(r.value[c], ideal[k].value[c]);
      }
    }
  }
  // and not trivially: the channels moved over the run
  EXPECT_GT(std::abs(ideal[59].value[kAccY] - ideal[0].value[kAccY]), 0.05);
  EXPECT_GT(std::abs(ideal[59].value[kMagX] - ideal[0].value[kMagX]), 1.0);
  EXPECT_GT(std::abs(ideal[59].value[kBaroAlt]), 0.1);
}

}  // namespace
}  // namespace helisim::sensors
