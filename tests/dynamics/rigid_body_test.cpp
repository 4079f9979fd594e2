// Rigid-body checks with the aerodynamics off: torque-free rotation conserves energy and angular
// momentum; free fall is g t^2 / 2.

#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "dynamics/vehicle.h"

namespace helisim::dynamics {
namespace {

// classical fourth-order Runge-Kutta step with fixed controls and no wind
State Rk4Step(const State& x, double dt, const VehicleParams& p, const Environment& env) {
  const Controls u;
  const Wind w;
  State k1, k2, k3, k4;
  Derivatives(0.0, x, u, w, p, env, &k1);
  Derivatives(0.0, x + 0.5 * dt * k1, u, w, p, env, &k2);
  Derivatives(0.0, x + 0.5 * dt * k2, u, w, p, env, &k3);
  Derivatives(0.0, x + dt * k3, u, w, p, env, &k4);
  return x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

Eigen::Matrix3d Inertia(const VehicleParams& p) {
  Eigen::Matrix3d J;
  J << p.ixx, 0.0, -p.ixz, 0.0, p.iyy, 0.0, -p.ixz, 0.0, p.izz;
  return J;
}

TEST(RigidBody, TorqueFreeTumblingConservesEnergyAndAngularMomentum) {
  VehicleParams p;
  p.ixz = 0.03;  // asymmetric, with a product of inertia: principal axes off the body axes
  Environment env;
  env.aerodynamics = false;
  env.gravity = 0.0;
  State x = State::Zero();
  x[kQw] = 1.0;
  x[kOmega] = p.omega_nom;
  x[kVelU] = 0.7;  // translation must stay decoupled
  x[kVelV] = -0.2;
  // spin mostly about the intermediate principal axis (unstable): the body tumbles
  x[kP] = 0.02;
  x[kQ] = 0.05;
  x[kR] = 3.0;

  const Eigen::Matrix3d J = Inertia(p);
  auto energy = [&](const State& s) {
    const Eigen::Vector3d w = s.segment<3>(kP);
    const Eigen::Vector3d v = s.segment<3>(kVelU);
    return 0.5 * w.dot(J * w) + 0.5 * p.mass * v.squaredNorm();
  };
  auto momentum_W = [&](const State& s) {
    const Eigen::Vector3d w = s.segment<3>(kP);
    return Eigen::Vector3d(AttitudeOf(s).normalized().toRotationMatrix() * (J * w));
  };
  const double e0 = energy(x);
  const Eigen::Vector3d h0 = momentum_W(x);
  const Eigen::Vector3d w0 = x.segment<3>(kP);

  const double dt = 1e-4;
  const int steps = 1000000;  // 100 s
  double max_rel_e = 0.0, max_rel_h = 0.0, max_rel_hvec = 0.0, max_w_change = 0.0;
  for (int i = 1; i <= steps; ++i) {
    x = Rk4Step(x, dt, p, env);
    if (i % 1000 == 0) {
      max_rel_e = std::max(max_rel_e, std::abs(energy(x) - e0) / e0);
      const Eigen::Vector3d h = momentum_W(x);
      max_rel_h = std::max(max_rel_h, std::abs(h.norm() - h0.norm()) / h0.norm());
      max_rel_hvec = std::max(max_rel_hvec, (h - h0).norm() / h0.norm());
      max_w_change = std::max(max_w_change, (x.segment<3>(kP) - w0).norm());
    }
  }
  std::cout << "torque-free 100 s: rel. energy error " << max_rel_e << ", |H| " << max_rel_h << ", H_W vector "
            << max_rel_hvec << "\n";
  EXPECT_LT(max_rel_e, 1e-9);
  EXPECT_LT(max_rel_h, 1e-9);
  EXPECT_LT(max_rel_hvec, 1e-9);
  EXPECT_GT(max_w_change, 1.0);  // it did tumble: the body rates changed a lot
  EXPECT_NEAR(AttitudeOf(x).norm(), 1.0, 1e-9);
}

TEST(RigidBody, FreeFallIsHalfGTSquared) {
  VehicleParams p;
  Environment env;
  env.aerodynamics = false;
  State x = State::Zero();
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(-0.5, Eigen::Vector3d::UnitX()));
  x[kQw] = q.w();
  x[kQx] = q.x();
  x[kQy] = q.y();
  x[kQz] = q.z();
  x[kPosD] = -100.0;
  x[kOmega] = p.omega_nom;
  const double dt = 1e-3;
  const int steps = 3000;
  for (int i = 0; i < steps; ++i) x = Rk4Step(x, dt, p, env);
  const double t = dt * steps;
  const double g = env.gravity;
  EXPECT_NEAR(x[kPosN], 0.0, 1e-10);
  EXPECT_NEAR(x[kPosE], 0.0, 1e-10);
  EXPECT_NEAR(x[kPosD], -100.0 + 0.5 * g * t * t, 1e-9);
  const Eigen::Vector3d v_W = AttitudeOf(x).toRotationMatrix() * x.segment<3>(kVelU);
  EXPECT_NEAR(v_W.x(), 0.0, 1e-10);
  EXPECT_NEAR(v_W.y(), 0.0, 1e-10);
  EXPECT_NEAR(v_W.z(), g * t, 1e-10);
  EXPECT_NEAR(x[kOmega], p.omega_nom, 0.0);  // rotor drive frozen without aerodynamics
  // no aerodynamic force: the accelerometer reads zero
  AuxOutputs a;
  State d;
  Derivatives(0.0, x, Controls{}, Wind{}, p, env, &d, &a);
  EXPECT_LT(a.specific_force_B.norm(), 1e-15);
  EXPECT_LT(a.moment_B.norm(), 1e-15);
}

}  // namespace
}  // namespace helisim::dynamics
