#include "dynamics/linearize.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "dynamics/rotation.h"

namespace helisim::dynamics {

namespace {

// exp(phi/2) as a unit quaternion
Eigen::Quaterniond QuatExp(const Eigen::Vector3d& phi) {
  const double a = phi.norm();
  if (a < 1e-8) {
    const Eigen::Vector3d v = 0.5 * (1.0 - a * a / 24.0) * phi;
    return Eigen::Quaterniond(1.0 - a * a / 8.0, v.x(), v.y(), v.z()).normalized();
  }
  const Eigen::Vector3d v = std::sin(0.5 * a) / a * phi;
  return Eigen::Quaterniond(std::cos(0.5 * a), v.x(), v.y(), v.z());
}

// inverse of QuatExp on the shortest path
Eigen::Vector3d QuatLog(Eigen::Quaterniond q) {
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v / q.w();
  return 2.0 * std::atan2(s, q.w()) / s * v;
}

// inverse right Jacobian of SO(3): dtheta' = JrInv(dtheta) w for q = q0 exp(dtheta/2)
Eigen::Matrix3d RightJacobianInverse(const Eigen::Vector3d& phi) {
  const double a = phi.norm();
  const Eigen::Matrix3d S = Skew(phi);
  double c;
  if (a < 1e-5) {
    c = 1.0 / 12.0 + a * a / 720.0;
  } else {
    c = 1.0 / (a * a) - (1.0 + std::cos(a)) / (2.0 * a * std::sin(a));
  }
  return Eigen::Matrix3d::Identity() + 0.5 * S + c * S * S;
}

// error-state derivative at the state x whose rotation error is dtheta, with controls u
Eigen::VectorXd ErrorRateAt(const State& x, const Eigen::Vector3d& dtheta, const Controls& u, const Wind& wind,
                            const VehicleParams& p, const Environment& env) {
  State xd;
  Derivatives(0.0, x, u, wind, p, env, &xd);
  Eigen::VectorXd e(kNumErrorStates);
  e.segment<3>(0) = xd.segment<3>(kPosN);
  e.segment<3>(3) = xd.segment<3>(kVelU);
  e.segment<3>(6) = RightJacobianInverse(dtheta) * x.segment<3>(kP);
  e.segment<7>(9) = xd.segment<7>(kP);  // p, q, r, a1, b1, Omega, gov_int
  return e;
}

// error-state derivative at x0 (+) dx with controls u
Eigen::VectorXd ErrorRate(const State& x0, const Eigen::VectorXd& dx, const Controls& u, const Wind& wind,
                          const VehicleParams& p, const Environment& env) {
  return ErrorRateAt(ApplyError(x0, dx), dx.segment<3>(6), u, wind, p, env);
}

}  // namespace

State ApplyError(const State& x0, const Eigen::VectorXd& dx16) {
  State x = x0;
  x.segment<3>(kPosN) += dx16.segment<3>(0);
  x.segment<3>(kVelU) += dx16.segment<3>(3);
  const Eigen::Quaterniond q = (AttitudeOf(x0).normalized() * QuatExp(dx16.segment<3>(6))).normalized();
  x[kQw] = q.w();
  x[kQx] = q.x();
  x[kQy] = q.y();
  x[kQz] = q.z();
  x.segment<7>(kP) += dx16.segment<7>(9);
  return x;
}

Eigen::VectorXd ErrorBetween(const State& x0, const State& x) {
  Eigen::VectorXd e(kNumErrorStates);
  e.segment<3>(0) = x.segment<3>(kPosN) - x0.segment<3>(kPosN);
  e.segment<3>(3) = x.segment<3>(kVelU) - x0.segment<3>(kVelU);
  e.segment<3>(6) = QuatLog(AttitudeOf(x0).normalized().conjugate() * AttitudeOf(x).normalized());
  e.segment<7>(9) = x.segment<7>(kP) - x0.segment<7>(kP);
  return e;
}

double ErrorStateStep(const State& x0, int j) {
  // 1e-6 times the element's size (at least 1)
  double scale = 1.0;
  if (j < 6) scale = std::max(1.0, std::abs(x0[kPosN + j]));
  if (j >= 9) scale = std::max(1.0, std::abs(x0[kP + (j - 9)]));
  return 1e-6 * scale;
}

Eigen::VectorXd ControlsToVector(const Controls& u) {
  Eigen::VectorXd v(kNumInputs);
  v << u.col, u.lat, u.lon, u.ped;
  return v;
}

Controls ControlsFromVector(const Eigen::VectorXd& v) {
  Controls u;
  u.col = v[0];
  u.lat = v[1];
  u.lon = v[2];
  u.ped = v[3];
  return u;
}

LinearModel Linearize(const State& x0, const Controls& u0, const Wind& wind, const VehicleParams& p,
                      const Environment& env) {
  LinearModel m;
  m.A.resize(kNumErrorStates, kNumErrorStates);
  m.B.resize(kNumErrorStates, kNumInputs);
  m.state_names = {"pos_n",    "pos_e", "pos_d", "vel_u", "vel_v", "vel_w", "dtheta_x", "dtheta_y",
                   "dtheta_z", "p",     "q",     "r",     "a1",    "b1",    "omega",    "gov_int"};
  m.input_names = {"col", "lat", "lon", "ped"};

  const Eigen::VectorXd e0 = ErrorBetween(x0, x0);  // zero; keeps the scaling code uniform
  for (int j = 0; j < kNumErrorStates; ++j) {
    const double h = ErrorStateStep(x0, j);
    Eigen::VectorXd dp = e0, dm = e0;
    dp[j] += h;
    dm[j] -= h;
    m.A.col(j) = (ErrorRate(x0, dp, u0, wind, p, env) - ErrorRate(x0, dm, u0, wind, p, env)) / (2.0 * h);
  }
  const Eigen::VectorXd uv = ControlsToVector(u0);
  for (int j = 0; j < kNumInputs; ++j) {
    const double h = 1e-6;
    Eigen::VectorXd up = uv, um = uv;
    up[j] += h;
    um[j] -= h;
    m.B.col(j) = (ErrorRate(x0, e0, ControlsFromVector(up), wind, p, env) -
                  ErrorRate(x0, e0, ControlsFromVector(um), wind, p, env)) /
                 (2.0 * h);
  }
  return m;
}

Wind WindPlus(const Wind& w, const WindVector& d) {
  Wind out = w;
  out.v_W += d.head<3>();
  out.w_B += d.tail<3>();
  return out;
}

double WindStep(const Wind& w, int i) { return 1e-6 * std::max(1.0, i < 3 ? std::abs(w.v_W[i]) : 0.0); }

Eigen::MatrixXd LinearizeWind(const State& x0, const Controls& u0, const Wind& wind, const VehicleParams& p,
                              const Environment& env) {
  Eigen::MatrixXd E(kNumErrorStates, kNumWindInputs);
  const Eigen::Vector3d no_rotation = Eigen::Vector3d::Zero();
  for (int i = 0; i < kNumWindInputs; ++i) {
    const double h = WindStep(wind, i);
    WindVector d = WindVector::Zero();
    d[i] = h;
    E.col(i) = (ErrorRateAt(x0, no_rotation, u0, WindPlus(wind, d), p, env) -
                ErrorRateAt(x0, no_rotation, u0, WindPlus(wind, -d), p, env)) /
               (2.0 * h);
  }
  return E;
}

}  // namespace helisim::dynamics
