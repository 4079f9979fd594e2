// Navigation filter (error-state EKF): truth trajectories written analytically here, sensors
// simulated here with helisim::Rng (white noise, constant biases), and the filter checked for
// accuracy, bias estimation, NEES consistency, GPS outage and outlier handling, latency
// compensation, the sonar's tilt model, self-initialization and checkpointing.
#include "sim/navigation.h"

#include <cmath>
#include <functional>
#include <string>

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include "sensors/rng.h"

using namespace helisim::sim;
using Vec3 = Eigen::Vector3d;

namespace {

constexpr double kG = 9.80665;
constexpr double kDt = 0.01;  // s, 100 Hz control rate

/// Truth at one instant: position/velocity/acceleration (NED) and ZYX Euler angles with rates.
struct Truth {
  Vec3 p, v, a;
  Vec3 eul, eul_dot;  // roll, pitch, yaw (rad) and their rates
  Eigen::Quaterniond q() const {
    return Eigen::Quaterniond(Eigen::AngleAxisd(eul.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(eul.y(), Vec3::UnitY()) *
                              Eigen::AngleAxisd(eul.x(), Vec3::UnitX()));
  }
  /// Body rates from the Euler rates (ZYX).
  Vec3 w_B() const {
    const double sr = std::sin(eul.x()), cr = std::cos(eul.x()), sp = std::sin(eul.y()), cp = std::cos(eul.y());
    return {eul_dot.x() - eul_dot.z() * sp, eul_dot.y() * cr + eul_dot.z() * sr * cp,
            -eul_dot.y() * sr + eul_dot.z() * cr * cp};
  }
};
using Trajectory = std::function<Truth(double)>;

// A sinusoid A sin(w t + f) with its first and second derivatives.
struct Sin {
  double A, w, f;
  double x(double t) const { return A * std::sin(w * t + f); }
  double dx(double t) const { return A * w * std::cos(w * t + f); }
  double ddx(double t) const { return -A * w * w * std::sin(w * t + f); }
};

/// Hover at 3 m with small sinusoidal position and attitude motion.
Truth Hover(double t) {
  const Sin pn{0.3, 0.5, 0.0}, pe{0.2, 0.7, 1.0}, pd{0.1, 0.9, 0.3};
  const Sin r{0.05, 0.8, 0.0}, p{0.04, 0.6, 0.5}, y{0.1, 0.3, 0.2};
  Truth s;
  s.p = Vec3(pn.x(t), pe.x(t), -3.0 + pd.x(t));
  s.v = Vec3(pn.dx(t), pe.dx(t), pd.dx(t));
  s.a = Vec3(pn.ddx(t), pe.ddx(t), pd.ddx(t));
  s.eul = Vec3(r.x(t), p.x(t), 0.6 + y.x(t));
  s.eul_dot = Vec3(r.dx(t), p.dx(t), y.dx(t));
  return s;
}

/// Constant-rate coordinated turn: radius 20 m at 0.2 rad/s (4 m/s), 10 m up, nose along the path.
Truth Turn(double t) {
  const double Rc = 20.0, W = 0.2, V = Rc * W;
  Truth s;
  s.p = Vec3(Rc * std::sin(W * t), Rc * (1.0 - std::cos(W * t)), -10.0);
  s.v = Vec3(V * std::cos(W * t), V * std::sin(W * t), 0.0);
  s.a = Vec3(-V * W * std::sin(W * t), V * W * std::cos(W * t), 0.0);
  s.eul = Vec3(std::atan(V * W / kG), -0.02, W * t);
  s.eul_dot = Vec3(0.0, 0.0, W);
  return s;
}

/// Static hover, tilted by a constant roll (kinematics only: the IMU reads what it would).
Truth TiltedStatic(double) {
  Truth s;
  s.p = Vec3(1.0, -2.0, -3.0);
  s.v.setZero();
  s.a.setZero();
  s.eul = Vec3(0.3, 0.0, 0.4);
  s.eul_dot.setZero();
  return s;
}

/// Sensor noise and the layout of the simulated sensors (truth side).
struct SensorSetup {
  double gyro_nd = 3.39e-4, acc_nd = 4e-3;  // densities as in NavParams defaults
  Vec3 b_g{0.005, -0.004, 0.003};           // rad/s, constant gyro bias (about 0.3 deg/s)
  Vec3 b_a{0.10, -0.08, 0.15};              // m/s^2, constant accelerometer bias
  double gps_sigma_ne = 0.05, gps_sigma_d = 0.10, gps_vel_ne = 0.05, gps_vel_d = 0.10;
  Vec3 r_gps_B{0.1, 0.05, -0.3};
  int gps_every = 10;           // ticks (10 Hz)
  int gps_delay = 0;            // ticks of latency
  Vec3 mag_W{0.2, 0.02, 0.45};  // gauss
  double mag_sigma = 0.003;     // gauss per axis
  int mag_every = 2;
  double baro_sigma = 0.5;
  int baro_every = 5;
  double sonar_sigma = 0.03;
  double sonar_max = 5.0;  // m: beyond this, out of range
  Vec3 r_sonar_B{0.0, 0.0, 0.0};
  int sonar_every = 5;
  bool baro = true;
  bool sonar = true;
};

/// Sensor samples of tick k (time k dt) from a trajectory.
class Sensors {
 public:
  Sensors(const Trajectory& traj, const SensorSetup& s, uint64_t seed)
      : traj_(traj), s_(s), rng_(helisim::Rng::ForComponent(seed, "test.navigation")) {}

  NavInputs At(int k) {
    const double t = k * kDt;
    const Truth x = traj_(t);
    const Eigen::Matrix3d R = x.q().toRotationMatrix();
    NavInputs in;
    in.t = t;
    const double sg = s_.gyro_nd / std::sqrt(kDt), sa = s_.acc_nd / std::sqrt(kDt);
    in.gyro_B = x.w_B() + s_.b_g + sg * N3();
    in.acc_B = R.transpose() * (x.a - Vec3(0, 0, kG)) + s_.b_a + sa * N3();
    if (k % s_.gps_every == 0) {
      const Truth xd = traj_(t - s_.gps_delay * kDt);
      const Eigen::Matrix3d Rd = xd.q().toRotationMatrix();
      in.gps_new = true;
      in.gps_p_W = xd.p + Rd * s_.r_gps_B + Scaled3(s_.gps_sigma_ne, s_.gps_sigma_ne, s_.gps_sigma_d);
      in.gps_v_W = xd.v + Rd * xd.w_B().cross(s_.r_gps_B) + Scaled3(s_.gps_vel_ne, s_.gps_vel_ne, s_.gps_vel_d);
    }
    if (k % s_.mag_every == 0) {
      in.mag_new = true;
      in.mag_B = R.transpose() * s_.mag_W + s_.mag_sigma * N3();
    }
    if (s_.baro && k % s_.baro_every == 0) {
      in.baro_new = true;
      in.baro_alt = -x.p.z() + s_.baro_sigma * N();
    }
    if (s_.sonar && k % s_.sonar_every == 0) {
      in.sonar_new = true;
      const double h = -(x.p.z() + (R * s_.r_sonar_B).z());
      const double range = h / R(2, 2) + s_.sonar_sigma * N();
      in.sonar_valid = range < s_.sonar_max;
      in.sonar_range = in.sonar_valid ? range : s_.sonar_max;
    }
    return in;
  }

 private:
  double N() { return rng_.Normal(); }
  // Three draws in separate statements: the order of the arguments of one call is unspecified in C++
  // (GCC evaluates them right to left, clang left to right). z, y, x is the order the recorded
  // bounds of these tests were met with.
  Vec3 N3() { return Scaled3(1.0, 1.0, 1.0); }
  Vec3 Scaled3(double sx, double sy, double sz) {
    const double z = sz * N();
    const double y = sy * N();
    const double x = sx * N();
    return Vec3(x, y, z);
  }
  Trajectory traj_;
  SensorSetup s_;
  helisim::Rng rng_;
};

NavParams ParamsFor(const SensorSetup& s) {
  NavParams p;
  p.gyro_noise_density = s.gyro_nd;
  p.accel_noise_density = s.acc_nd;
  p.gps_pos_sigma_ne = s.gps_sigma_ne;
  p.gps_pos_sigma_d = s.gps_sigma_d;
  p.gps_vel_sigma_ne = s.gps_vel_ne;
  p.gps_vel_sigma_d = s.gps_vel_d;
  p.gps_lever_x = s.r_gps_B.x();
  p.gps_lever_y = s.r_gps_B.y();
  p.gps_lever_z = s.r_gps_B.z();
  p.gps_latency = s.gps_delay * kDt;
  p.baro_sigma = s.baro_sigma;
  p.sonar_sigma = s.sonar_sigma;
  p.sonar_lever_x = s.r_sonar_B.x();
  p.sonar_lever_y = s.r_sonar_B.y();
  p.sonar_lever_z = s.r_sonar_B.z();
  return p;
}

NavEstimate TruthEstimate(const Truth& x) {
  NavEstimate e;
  e.p_W = x.p;
  e.v_W = x.v;
  e.q_WB = x.q();
  e.w_B = x.w_B();
  return e;
}

/// Error state (truth - estimate) in the filter's convention.
Eigen::Matrix<double, 15, 1> ErrorOf(const Truth& x, const Vec3& bg, const Vec3& ba, const NavEstimate& est,
                                     const NavigationFilter& f) {
  Eigen::Matrix<double, 15, 1> e;
  e.segment<3>(kErrPos) = x.p - est.p_W;
  e.segment<3>(kErrVel) = x.v - est.v_W;
  const Eigen::AngleAxisd aa(est.q_WB.conjugate() * x.q());
  e.segment<3>(kErrAtt) = aa.angle() * aa.axis();
  e.segment<3>(kErrGyroBias) = bg - f.gyro_bias();
  e.segment<3>(kErrAccelBias) = ba - f.accel_bias();
  return e;
}

/// Error statistics of a run over [t_from, t_end].
struct RunStats {
  double max_att_deg = 0, max_vel = 0, max_pos = 0, rms_pos = 0, nees_mean = 0;
  Vec3 bg_err = Vec3::Zero();
  int n = 0;
};

/// Runs the filter for `ticks` ticks (first Update at tick 1, Initialize with the truth at 0 unless
/// self_init); `edit` may change the inputs of a tick (outages, outliers).
RunStats RunFilter(
    NavigationFilter* f, const Trajectory& traj, const SensorSetup& s, uint64_t seed, int ticks, double t_from,
    bool self_init = false, const std::function<void(int, NavInputs*)>& edit = nullptr,
    const std::function<void(int, const Truth&, const NavEstimate&, const NavigationFilter&)>& watch = nullptr) {
  Sensors sensors(traj, s, seed);
  if (!self_init) f->Initialize(TruthEstimate(traj(0.0)));
  RunStats st;
  double sum_p2 = 0, sum_nees = 0;
  for (int k = self_init ? 0 : 1; k <= ticks; ++k) {
    NavInputs in = sensors.At(k);
    if (edit) edit(k, &in);
    const NavEstimate est = f->Update(in);
    const Truth x = traj(in.t);
    if (watch) watch(k, x, est, *f);
    if (in.t + 1e-9 < t_from) continue;
    const Eigen::Matrix<double, 15, 1> e = ErrorOf(x, s.b_g, s.b_a, est, *f);
    st.max_att_deg = std::max(st.max_att_deg, e.segment<3>(kErrAtt).norm() * 180.0 / M_PI);
    st.max_vel = std::max(st.max_vel, e.segment<3>(kErrVel).norm());
    st.max_pos = std::max(st.max_pos, e.segment<3>(kErrPos).norm());
    sum_p2 += e.segment<3>(kErrPos).squaredNorm();
    sum_nees += e.dot(f->covariance().ldlt().solve(e));
    ++st.n;
    st.bg_err = e.segment<3>(kErrGyroBias);
  }
  st.rms_pos = std::sqrt(sum_p2 / st.n);
  st.nees_mean = sum_nees / st.n;
  return st;
}

}  // namespace

TEST(NavParams, DefaultsAreValidAndBadValuesThrow) {
  NavParams p;
  EXPECT_EQ(helisim::ValidateFields(p, NavParamSpecs()), "");
  EXPECT_NO_THROW(NavigationFilter(p, Vec3(0.2, 0, 0.4), kDt));
  p.gps_pos_sigma_ne = -1.0;
  EXPECT_THROW(NavigationFilter(p, Vec3(0.2, 0, 0.4), kDt), NavError);
  EXPECT_THROW(NavigationFilter(NavParams{}, Vec3(0, 0, 0.4), kDt), NavError);  // no horizontal field
  EXPECT_THROW(NavigationFilter(NavParams{}, Vec3(0.2, 0, 0.4), 0.0), NavError);
}

TEST(NavigationFilter, StrictInputs) {
  NavigationFilter f(NavParams{}, Vec3(0.2, 0, 0.4), kDt);
  f.Initialize(NavEstimate{});
  NavInputs in;
  in.t = 0.01;
  in.acc_B = Vec3(0, 0, -kG);
  f.Update(in);
  in.t = 0.03;  // skipped a tick
  EXPECT_THROW(f.Update(in), NavError);
  in.t = 0.02;
  in.gyro_B.x() = std::nan("");
  EXPECT_THROW(f.Update(in), NavError);
}

TEST(NavigationFilter, HoverConvergesAndEstimatesTheGyroBias) {
  const SensorSetup s;
  NavigationFilter f(ParamsFor(s), s.mag_W, kDt);
  const RunStats st = RunFilter(&f, Hover, s, 1, 6000, 30.0);  // 60 s, statistics over the last 30 s
  std::printf("hover: max att %.3f deg, max vel %.4f m/s, max pos %.4f m, rms pos %.4f m, gyro bias err %.5f deg/s\n",
              st.max_att_deg, st.max_vel, st.max_pos, st.rms_pos, st.bg_err.cwiseAbs().maxCoeff() * 180 / M_PI);
  EXPECT_LT(st.max_att_deg, 1.0);
  EXPECT_LT(st.max_vel, 0.1);
  EXPECT_LT(st.max_pos, 3.0 * s.gps_sigma_d);
  EXPECT_LT(st.rms_pos, 1.5 * s.gps_sigma_d);
  // gyro bias 0.3 deg/s, estimated within 0.03 deg/s on every axis
  EXPECT_LT(st.bg_err.cwiseAbs().maxCoeff(), 0.03 * M_PI / 180.0) << st.bg_err.transpose();
  // the vertical accelerometer bias is observable in hover
  EXPECT_NEAR(f.accel_bias().z(), s.b_a.z(), 0.02);
  EXPECT_GT(f.accepted(NavSensor::kMag), 2900);
  EXPECT_GT(f.accepted(NavSensor::kBaro), 1050);  // 1200 samples, the first 5 s set the datum
  EXPECT_GT(f.accepted(NavSensor::kSonar), 1100);
  // 0.999 gates: a handful of rejections of consistent data at most
  for (NavSensor n : {NavSensor::kGpsPos, NavSensor::kGpsVel, NavSensor::kMag, NavSensor::kBaro, NavSensor::kSonar})
    EXPECT_LE(f.rejected(n), 10) << static_cast<int>(n);
}

TEST(NavigationFilter, TurnConvergesAndEstimatesAllBiases) {
  SensorSetup s;
  s.sonar = true;  // 10 m up: beyond the sonar's 5 m, every sample out of range
  NavigationFilter f(ParamsFor(s), s.mag_W, kDt);
  const RunStats st = RunFilter(&f, Turn, s, 2, 9000, 45.0);  // 90 s: more than a full circle
  std::printf("turn: max att %.3f deg, max vel %.4f m/s, max pos %.4f m, rms pos %.4f m, gyro bias err %.5f deg/s\n",
              st.max_att_deg, st.max_vel, st.max_pos, st.rms_pos, st.bg_err.cwiseAbs().maxCoeff() * 180 / M_PI);
  EXPECT_LT(st.max_att_deg, 1.0);
  EXPECT_LT(st.max_vel, 0.1);
  EXPECT_LT(st.max_pos, 3.0 * s.gps_sigma_d);
  EXPECT_LT(st.bg_err.cwiseAbs().maxCoeff(), 0.03 * M_PI / 180.0) << st.bg_err.transpose();
  // turning makes the horizontal accelerometer biases observable too
  EXPECT_LT((f.accel_bias() - s.b_a).cwiseAbs().maxCoeff(), 0.03) << f.accel_bias().transpose();
  EXPECT_EQ(f.accepted(NavSensor::kSonar), 0);
  EXPECT_EQ(f.stats(NavSensor::kSonar).skipped, 9000 / 5);
}

TEST(NavigationFilter, NeesIsConsistentOverSeeds) {
  // Mean NEES over time (after 20 s) and 10 seeds, for the 15 error states. The samples are
  // correlated in time, so the bounds are loose: a filter off by a factor 2 in covariance fails.
  const SensorSetup s;
  double sum = 0;
  const int seeds = 10;
  // the filter's model matched to the simulated sensors: constant biases (a tiny random walk) and
  // the heading noise of the simulated magnetometer, sigma / |horizontal field|
  NavParams p = ParamsFor(s);
  p.gyro_bias_random_walk = 1e-7;
  p.accel_bias_random_walk = 1e-6;
  p.mag_heading_sigma = s.mag_sigma / s.mag_W.head<2>().norm();
  for (int i = 0; i < seeds; ++i) {
    NavigationFilter f(p, s.mag_W, kDt);
    const RunStats st = RunFilter(&f, i % 2 ? Turn : Hover, s, 100 + i, 4000, 20.0);
    sum += st.nees_mean;
  }
  const double nees = sum / seeds;
  std::printf("mean NEES (15 states, 10 runs): %.2f\n", nees);
  EXPECT_GT(nees, 0.6 * 15) << nees;
  EXPECT_LT(nees, 1.5 * 15) << nees;
}

TEST(NavigationFilter, GpsOutageDegradesGracefullyAndRecovers) {
  const SensorSetup s;
  NavigationFilter f(ParamsFor(s), s.mag_W, kDt);
  double err_before = 0, sig_before = 0, err_end = 0, sig_end = 0, err_after = 0;
  bool consistent = true;
  auto edit = [](int k, NavInputs* in) {
    if (k >= 3000 && k < 4000) in->gps_new = false;  // 30 s to 40 s
  };
  auto watch = [&](int k, const Truth& x, const NavEstimate& est, const NavigationFilter& nf) {
    const Vec3 e = x.p - est.p_W;
    const double sig = std::sqrt(nf.covariance().block<3, 3>(0, 0).trace());
    if (k == 2999) {
      err_before = e.norm();
      sig_before = sig;
    }
    if (k == 3999) {
      err_end = e.norm();
      sig_end = sig;
    }
    if (k == 4500) err_after = e.norm();
    // during the outage the error stays inside the filter's own 3-sigma bound on every axis
    if (k >= 3000 && k < 4000)
      for (int i = 0; i < 3; ++i)
        if (std::abs(e[i]) > 3.0 * std::sqrt(nf.covariance()(i, i)) + 1e-3) consistent = false;
  };
  // sonar off: a sonar would hold the height, the test is about the horizontal drift too
  SensorSetup s2 = s;
  s2.sonar = false;
  RunFilter(&f, Hover, s2, 3, 5000, 0.0, false, edit, watch);
  EXPECT_TRUE(consistent);
  EXPECT_GT(sig_end, 3.0 * sig_before);          // the covariance grows during the outage
  EXPECT_LT(err_end, 2.0);                       // m after 10 s on the IMU alone
  EXPECT_LT(err_after, 3.0 * s.gps_sigma_d);     // recovered 5 s after GPS returns
  EXPECT_EQ(f.rejected(NavSensor::kGpsPos), 0);  // the first samples after the outage pass the gate
  std::printf("outage: err before %.3f (sigma %.3f), at end %.3f (sigma %.3f), 5 s after %.3f m\n", err_before,
              sig_before, err_end, sig_end, err_after);
}

TEST(NavigationFilter, GrossGpsOutlierIsRejectedByTheGate) {
  // one GPS position sample 20 m off at 25 s: rejected by the gate (the run without the gate shows
  // what it would have done), and the estimate hardly differs from the clean run's
  const SensorSetup s;
  NavParams no_gate = ParamsFor(s);
  no_gate.gate_gps_pos = 1e9;
  NavigationFilter clean(ParamsFor(s), s.mag_W, kDt), dirty(ParamsFor(s), s.mag_W, kDt), open(no_gate, s.mag_W, kDt);
  std::vector<Vec3> p_clean, p_dirty, p_open;
  auto rec = [](std::vector<Vec3>* v) {
    return [v](int, const Truth&, const NavEstimate& e, const NavigationFilter&) { v->push_back(e.p_W); };
  };
  auto outlier = [](int k, NavInputs* in) {
    if (k == 2500) in->gps_p_W += Vec3(20.0, 0.0, 0.0);
  };
  RunFilter(&clean, Hover, s, 4, 3000, 0.0, false, nullptr, rec(&p_clean));
  RunFilter(&dirty, Hover, s, 4, 3000, 0.0, false, outlier, rec(&p_dirty));
  RunFilter(&open, Hover, s, 4, 3000, 0.0, false, outlier, rec(&p_open));
  EXPECT_EQ(dirty.rejected(NavSensor::kGpsPos), clean.rejected(NavSensor::kGpsPos) + 1);
  EXPECT_EQ(dirty.accepted(NavSensor::kGpsPos), clean.accepted(NavSensor::kGpsPos) - 1);
  ASSERT_EQ(p_clean.size(), p_dirty.size());
  double max_diff = 0, max_open = 0;
  for (size_t i = 0; i < p_clean.size(); ++i) {
    if (i < 2499) ASSERT_EQ(p_clean[i], p_dirty[i]) << i;  // identical before the outlier
    max_diff = std::max(max_diff, (p_clean[i] - p_dirty[i]).norm());
    max_open = std::max(max_open, (p_clean[i] - p_open[i]).norm());
  }
  EXPECT_LT(max_diff, 0.03);  // one missing fix
  EXPECT_GT(max_open, 1.0);   // what the outlier does when let through
  EXPECT_EQ(dirty.gps_resets(), 0);
}

TEST(NavigationFilter, PersistentGpsJumpEndsInAReset) {
  // every sample from 20 s on is 30 m off (a wrong but persistent fix): after the timeout the
  // filter resets to GPS instead of coasting forever
  const SensorSetup s;
  NavigationFilter f(ParamsFor(s), s.mag_W, kDt);
  Vec3 p_end;
  RunFilter(
      &f, Hover, s, 5, 3000, 0.0, false,
      [](int k, NavInputs* in) {
        if (k >= 2000) in->gps_p_W += Vec3(30.0, 0.0, 0.0);
      },
      [&](int, const Truth&, const NavEstimate& e, const NavigationFilter&) { p_end = e.p_W; });
  EXPECT_EQ(f.gps_resets(), 1);
  EXPECT_NEAR(p_end.x() - Hover(30.0).p.x(), 30.0, 0.3);
}

TEST(NavigationFilter, LatencyIsCompensated) {
  // Turn at 4 m/s: a 0.1 s old fix lags 0.4 m. With the latency known the error is close to the
  // zero-latency error; ignoring it is much worse.
  SensorSetup s0;
  SensorSetup s1 = s0;
  s1.gps_delay = 10;
  NavigationFilter f0(ParamsFor(s0), s0.mag_W, kDt), f1(ParamsFor(s1), s1.mag_W, kDt);
  NavParams ignore = ParamsFor(s1);
  ignore.gps_latency = 0.0;
  ignore.gate_gps_pos = ignore.gate_gps_vel = 1e9;  // let it use every lagging sample
  NavigationFilter fi(ignore, s1.mag_W, kDt);
  ASSERT_EQ(f1.latency_ticks(), 10);
  const RunStats a = RunFilter(&f0, Turn, s0, 6, 6000, 20.0);
  const RunStats b = RunFilter(&f1, Turn, s1, 6, 6000, 20.0);
  const RunStats c = RunFilter(&fi, Turn, s1, 6, 6000, 20.0);
  std::printf("rms position error: latency 0: %.4f m, 0.1 s compensated: %.4f m, ignored: %.4f m\n", a.rms_pos,
              b.rms_pos, c.rms_pos);
  EXPECT_LT(b.rms_pos, 1.5 * a.rms_pos);
  EXPECT_GT(c.rms_pos, 2.0 * b.rms_pos);
  EXPECT_LT(b.max_att_deg, 1.0);
  EXPECT_LT(b.max_vel, 0.1);
}

TEST(NavigationFilter, SonarRangeIsCorrectedForTilt) {
  // Rolled 0.3 rad at 3 m: the range reads h / cos(0.3) = 3.14 m. With GPS height made useless and
  // no baro, the height comes from the sonar and must be h, not the range.
  SensorSetup s;
  s.baro = false;
  s.r_sonar_B = Vec3(0.05, 0.1, 0.15);
  NavParams p = ParamsFor(s);
  p.gps_pos_sigma_d = 50.0;
  p.gps_vel_sigma_d = 50.0;
  NavigationFilter f(p, s.mag_W, kDt);
  Truth x0 = TiltedStatic(0);
  double err = 0;
  RunFilter(
      &f, TiltedStatic, s, 7, 2000, 0.0, false,
      [](int, NavInputs* in) { in->gps_p_W.z() += 2.0; },  // GPS height 2 m off: must not matter
      [&](int, const Truth& x, const NavEstimate& e, const NavigationFilter&) { err = e.p_W.z() - x.p.z(); });
  EXPECT_LT(std::abs(err), 0.03) << err;
  EXPECT_GT(f.accepted(NavSensor::kSonar), 350);
  EXPECT_EQ(f.rejected(NavSensor::kSonar), 0);
  EXPECT_GT(-x0.p.z() / std::cos(0.3) - -x0.p.z(), 0.1);  // what ignoring the tilt would cost
}

TEST(NavigationFilter, InitializesItselfFromTheFirstSamples) {
  SensorSetup s;
  NavigationFilter f(ParamsFor(s), s.mag_W, kDt);
  EXPECT_FALSE(f.initialized());
  int k_aligned = -1;
  const RunStats st = RunFilter(&f, Hover, s, 8, 3000, 15.0, true, nullptr,
                                [&](int k, const Truth&, const NavEstimate&, const NavigationFilter& nf) {
                                  if (k_aligned < 0 && nf.aligned()) k_aligned = k;
                                });
  EXPECT_EQ(k_aligned, 0);  // tick 0 has mag and GPS samples
  EXPECT_LT(st.max_att_deg, 1.0);
  EXPECT_LT(st.max_vel, 0.1);
  EXPECT_LT(st.max_pos, 3.0 * s.gps_sigma_d);
}

TEST(NavigationFilter, SelfInitializationWithLateMagAndGps) {
  // the first mag sample at 1 s, the first GPS at 2 s (with 0.1 s latency)
  SensorSetup s;
  s.gps_delay = 10;
  NavigationFilter f(ParamsFor(s), s.mag_W, kDt);
  const RunStats st = RunFilter(&f, Hover, s, 9, 3000, 15.0, true, [](int k, NavInputs* in) {
    if (k < 100) in->mag_new = false;
    if (k < 200) in->gps_new = false;
  });
  EXPECT_TRUE(f.aligned());
  EXPECT_LT(st.max_att_deg, 1.0);
  EXPECT_LT(st.max_vel, 0.1);
  EXPECT_LT(st.max_pos, 3.0 * s.gps_sigma_d);
}

TEST(NavigationFilter, SaveAndRestoreContinueBitIdentically) {
  SensorSetup s;
  s.gps_delay = 10;  // the latency buffer is part of the state
  NavigationFilter a(ParamsFor(s), s.mag_W, kDt);
  Sensors sensors(Hover, s, 10);
  a.Initialize(TruthEstimate(Hover(0.0)));
  std::vector<NavInputs> ins;
  for (int k = 1; k <= 1000; ++k) ins.push_back(sensors.At(k));
  for (int k = 0; k < 500; ++k) a.Update(ins[k]);
  const std::vector<double> saved = a.SaveState();
  NavigationFilter b(ParamsFor(s), s.mag_W, kDt);
  b.RestoreState(saved);
  for (int k = 500; k < 1000; ++k) {
    const NavEstimate ea = a.Update(ins[k]), eb = b.Update(ins[k]);
    ASSERT_EQ(ea.p_W, eb.p_W);
    ASSERT_EQ(ea.v_W, eb.v_W);
    ASSERT_EQ(ea.q_WB.coeffs(), eb.q_WB.coeffs());
  }
  EXPECT_EQ(a.covariance(), b.covariance());
  EXPECT_EQ(a.accepted(NavSensor::kGpsPos), b.accepted(NavSensor::kGpsPos));
  // a state from a filter with another latency is refused
  NavParams other = ParamsFor(s);
  other.gps_latency = 0.0;
  NavigationFilter c(other, s.mag_W, kDt);
  EXPECT_THROW(c.RestoreState(saved), NavError);
  std::vector<double> cut(saved.begin(), saved.end() - 1);
  EXPECT_THROW(b.RestoreState(cut), NavError);
}

TEST(NavigationFilter, MagnetometerIsHeadingOnly) {
  // The true field's vertical component is 30% stronger than the filter's model (a disturbance of
  // the inclination): the heading-only update ignores it, and the attitude stays right. A field of
  // twice the expected norm is refused by the norm check.
  SensorSetup s;
  const Vec3 model_W = s.mag_W;
  s.mag_W.z() *= 1.3;
  NavigationFilter f(ParamsFor(s), model_W, kDt);
  const RunStats st = RunFilter(&f, Turn, s, 11, 6000, 30.0);
  EXPECT_LT(st.max_att_deg, 0.5);
  EXPECT_LE(f.rejected(NavSensor::kMag), 10);
  SensorSetup s2;
  s2.mag_W *= 2.0;
  NavigationFilter g(ParamsFor(s2), model_W, kDt);
  RunFilter(&g, Hover, s2, 12, 1000, 0.0);
  EXPECT_EQ(g.rejected(NavSensor::kMag), 500);
  EXPECT_EQ(g.accepted(NavSensor::kMag), 0);
}

TEST(NavigationFilter, BaroDatumIsAveragedAtTheStart) {
  // The baro reports height above the start point (3 m below the vehicle's start): its samples
  // are accepted, not gated out as a 3 m error, and hold the height with GPS height made useless.
  SensorSetup s;
  s.sonar = false;
  NavParams p = ParamsFor(s);
  p.gps_pos_sigma_d = 50.0;
  p.gps_vel_sigma_d = 50.0;
  NavigationFilter f(p, s.mag_W, kDt);
  const RunStats st = RunFilter(&f, Hover, s, 14, 3000, 10.0, false, [](int, NavInputs* in) { in->baro_alt -= 3.0; });
  EXPECT_LE(f.rejected(NavSensor::kBaro), 5);
  EXPECT_GT(f.accepted(NavSensor::kBaro), 490);
  EXPECT_EQ(f.stats(NavSensor::kBaro).skipped, 101);  // samples at 0.05 s ... 5.05 s average the datum
  EXPECT_LT(st.max_pos, 1.0);                         // 2 baro sigmas: the height holds
}
