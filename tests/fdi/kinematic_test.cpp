// The kinematic parity residuals (fdi/kinematic.h) on synthetic motion: fault-free consistent
// signals give D ~ 0, a step b on the checked sensor gives D = b over the test window (not absorbed
// like a dedicated observer's error), slow errors cancel, bad parameters are refused.
#include "fdi/kinematic.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "fdi/errors.h"

namespace helisim::fdi {
namespace {

constexpr double kDt = 0.01;

// Runs a parity over n samples of inputs in(k), returns D of `component` at every update (NaN
// before the windows are full).
template <class F>
std::vector<double> Steps(KinematicParity& p, int period, long n, int component, F in) {
  std::vector<double> d;
  std::vector<double> x(11, 0.0);
  for (long k = 0; k < n; ++k) {
    in(k, x.data());
    p.Tick(x.data());
    if (k % period == 0) {
      p.Update();
      d.push_back(p.step()(component));
    }
  }
  return d;
}

TEST(KinematicParity, PositionAgainstVelocitySeesAStepOfItsFullSize) {
  KinematicParams prm;
  prm.relation = KinematicRelation::kPositionVelocity;
  prm.window_s = 1.0;
  prm.reference_s = 2.0;
  const int period = 10;  // 10 Hz
  const double b = 0.05;  // m, from t = 20 s
  KinematicParity p(prm, kDt, period);
  // p = sin(0.5 t) + 3 t, v its derivative, both held at 10 Hz
  const auto d = Steps(p, period, 4000, 0, [&](long k, double* x) {
    const double t = static_cast<double>(k - k % period) * kDt;
    x[0] = std::sin(0.5 * t) + 3.0 * t + (t >= 20.0 ? b : 0.0);
    x[1] = 0.5 * std::cos(0.5 * t) + 3.0;
  });
  double quiet = 0.0, peak = 0.0;
  for (size_t i = 0; i < d.size(); ++i) {
    const double t = static_cast<double>(i) * period * kDt;
    if (!std::isfinite(d[i])) continue;
    if (t < 19.9 || t > 23.5) quiet = std::max(quiet, std::abs(d[i]));
    if (t >= 20.0 && t <= 23.0) peak = std::max(peak, d[i]);
  }
  EXPECT_LT(quiet, 0.01 * 3.0);  // the held velocity's rectangle rule against a ramp of 3 m/s
  EXPECT_NEAR(peak, b, 0.01 * 3.0 + 1e-9);
  // one full window after the onset D is the whole step, whatever the motion
  const size_t at = static_cast<size_t>(std::lround(21.0 / (period * kDt)));
  EXPECT_NEAR(d[at], b, 0.03);
}

// The body yaws, rolls and pitches sinusoidally with a turn-on gyro bias; the magnetometer (50 Hz,
// held) and the gyros (100 Hz) are exact. Returns, per update, R of the mag_x step parity and of the
// yaw-gyro ramp parity, with a step `mag_step` on m_x or `gyro_step` on w_z from t = 30 s.
struct RotationRun {
  std::vector<double> t, mag_x, gyro_z;
};
RotationRun FlyRotation(double mag_step, double gyro_step) {
  const int period = 2;  // 50 Hz
  const Eigen::Vector3d m_w(26.0, 1.0, 34.0);
  const Eigen::Vector3d bias(0.008, -0.005, 0.006);  // rad/s
  KinematicParams prm;
  prm.relation = KinematicRelation::kVectorRotation;
  prm.window_s = 2.0;
  KinematicParity px(prm, kDt, period);
  prm.gyro = true;
  prm.component = 2;
  KinematicParity pz(prm, kDt, period);
  // fast and small, as a hovering body moves: the gyros' running mean is then close to their bias
  auto angles = [](double t) {
    return Eigen::Vector3d(0.01 * std::sin(1.3 * t), 0.008 * std::sin(1.7 * t), 0.016 * std::sin(1.1 * t));
  };
  auto rot = [](const Eigen::Vector3d& a) {  // R_WB from roll, pitch, yaw (ZYX)
    return (Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
  };
  RotationRun out;
  std::vector<double> x(6, 0.0);
  for (long k = 0; k < 5000; ++k) {
    const double t = static_cast<double>(k) * kDt;
    const double h = 1e-5;  // body rate from the rotation's derivative
    const Eigen::Matrix3d W = rot(angles(t)).transpose() * (rot(angles(t + h)) - rot(angles(t - h))) / (2 * h);
    const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
    const Eigen::Vector3d mh = rot(angles(static_cast<double>(k - k % period) * kDt)).transpose() * m_w;
    for (int i = 0; i < 3; ++i) x[static_cast<size_t>(i)] = mh(i);
    for (int i = 0; i < 3; ++i) x[static_cast<size_t>(3 + i)] = w(i) + bias(i);
    if (t >= 30.0) {
      x[0] += mag_step;
      x[5] += gyro_step;
    }
    px.Tick(x.data());
    pz.Tick(x.data());
    if (k % period == 0) {
      out.t.push_back(t);
      out.mag_x.push_back(px.Update());
      out.gyro_z.push_back(pz.Update());
    }
  }
  return out;
}

double Max(const RotationRun& r, const std::vector<double>& v, double t0, double t1) {
  double m = 0.0;
  for (size_t i = 0; i < v.size(); ++i)
    if (r.t[i] >= t0 && r.t[i] < t1 && std::isfinite(v[i])) m = std::max(m, v[i]);
  return m;
}

TEST(KinematicParity, RotationTellsAMagnetometerStepFromAYawGyroStep) {
  // GLR units: uT^2 (sum over the onset's samples of the projected parity squared)
  const RotationRun clean = FlyRotation(0.0, 0.0);
  const double floor_x = Max(clean, clean.mag_x, 10.0, 50.0), floor_z = Max(clean, clean.gyro_z, 10.0, 50.0);
  // a 0.3 uT step on m_x: GLR m b^2, 100 samples in the 2 s window: 9; reported by mag_x only
  const RotationRun mag = FlyRotation(0.3, 0.0);
  EXPECT_LT(floor_x, 0.25 * 9.0);
  EXPECT_GT(Max(mag, mag.mag_x, 30.0, 32.5), 0.5 * 9.0);
  EXPECT_LE(Max(mag, mag.gyro_z, 30.0, 33.0), std::max(2.0 * floor_z, 1.0));
  // a 0.03 rad/s step on the yaw gyro: a ramp of 0.78 uT/s along e_z x m (GLR ~80 after 2 s),
  // reported by gyro_z, not by mag_x
  const RotationRun gyro = FlyRotation(0.0, 0.03);
  EXPECT_GT(Max(gyro, gyro.gyro_z, 30.0, 32.5), std::max(4.0 * floor_z, 40.0));
  EXPECT_LE(Max(gyro, gyro.mag_x, 30.0, 33.0), std::max(2.0 * floor_x, 0.5));
}

TEST(KinematicParity, SpecificForceAgainstTheVelocityWithLatency) {
  KinematicParams prm;
  prm.relation = KinematicRelation::kSpecificForce;
  prm.component = 1;
  prm.latency_s = 0.1;
  prm.declination = 0.1;
  const int period = 10;
  const double b = 0.08;   // m/s^2 on f_y from t = 25 s
  const double psi = 0.6;  // true heading, rad; level, constant
  KinematicParity p(prm, kDt, period);
  auto a_w = [](double t) {
    return Eigen::Vector3d(0.5 * std::sin(0.9 * t), 0.3 * std::cos(1.7 * t), 0.2 * std::sin(2.1 * t));
  };
  auto v_w = [](double t) {
    return Eigen::Vector3d(-0.5 / 0.9 * std::cos(0.9 * t), 0.3 / 1.7 * std::sin(1.7 * t),
                           -0.2 / 2.1 * std::cos(2.1 * t));
  };
  const Eigen::Matrix3d R_BW = Eigen::AngleAxisd(-psi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d g(0, 0, 9.81);
  const double mag_heading = psi - prm.declination;
  std::vector<double> d;
  std::vector<double> x(11, 0.0);
  for (long k = 0; k < 5000; ++k) {
    const double t = static_cast<double>(k) * kDt;
    const Eigen::Vector3d f = R_BW * (a_w(t) - g);
    x[0] = f.x();
    x[1] = f.y() + (t >= 25.0 ? b : 0.0);
    x[2] = f.z();
    x[3] = x[4] = x[5] = 0.0;
    const double tg = static_cast<double>(k - k % period) * kDt - 0.1;  // held at 10 Hz, 0.1 s late
    const Eigen::Vector3d v = v_w(tg);
    x[6] = v.x();
    x[7] = v.y();
    x[8] = v.z();
    x[9] = 26.0 * std::cos(mag_heading);
    x[10] = -26.0 * std::sin(mag_heading);
    p.Tick(x.data());
    if (k % period == 0) {
      p.Update();
      d.push_back(p.step()(1));
    }
  }
  double quiet = 0.0, peak = 0.0;
  for (size_t i = 0; i < d.size(); ++i) {
    const double t = static_cast<double>(i) * period * kDt;
    if (!std::isfinite(d[i])) continue;
    if (t < 24.9 || t > 28.6) quiet = std::max(quiet, std::abs(d[i]));
    if (t >= 25.0 && t <= 28.5) peak = std::max(peak, d[i]);
  }
  EXPECT_LT(quiet, 0.02);
  EXPECT_GT(peak, 0.8 * b);
}

TEST(KinematicParity, BadParametersAreRefused) {
  KinematicParams prm;
  EXPECT_THROW(KinematicParity(prm, kDt, 1), InputError);  // no relation
  prm.relation = KinematicRelation::kPositionVelocity;
  prm.component = 1;
  EXPECT_THROW(KinematicParity(prm, kDt, 1), InputError);
  prm.component = 0;
  prm.window_s = 0.0;
  EXPECT_THROW(KinematicParity(prm, kDt, 1), InputError);
  prm.window_s = 1.0;
  EXPECT_THROW(KinematicParity(prm, kDt, 0), InputError);
  EXPECT_THROW(ParseKinematicRelation("gravity"), InputError);
  EXPECT_EQ(ParseKinematicRelation(KinematicRelationName(KinematicRelation::kSpecificForce)),
            KinematicRelation::kSpecificForce);
  EXPECT_EQ(KinematicInputCount(KinematicRelation::kSpecificForce), 11);
}

}  // namespace
}  // namespace helisim::fdi
