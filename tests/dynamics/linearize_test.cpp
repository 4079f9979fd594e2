// Linearization: error-state maps, analytic entries of A, agreement of the linear model with
// the nonlinear model for small perturbations, the eigenvalue structure at hover, and the wind
// input matrix against the air-relative velocity.

#include "dynamics/linearize.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <iostream>

#include <Eigen/Eigenvalues>

#include <gtest/gtest.h>

#include "dynamics/trim.h"

namespace helisim::dynamics {
namespace {

TEST(ErrorState, ApplyAndErrorBetweenAreInverse) {
  State x0 = State::Zero();
  const Eigen::Quaterniond q(Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -1, 0.2).normalized()));
  x0 << 1, 2, -3, 4, 5, 6, q.w(), q.x(), q.y(), q.z(), 0.1, 0.2, 0.3, 0.01, -0.02, 160, 2.0;
  Eigen::VectorXd dx(kNumErrorStates);
  dx << 0.1, -0.2, 0.3, 0.4, -0.5, 0.6, 0.3, -0.7, 0.9, 0.01, 0.02, 0.03, 0.004, 0.005, 1.5, -0.5;
  const State x = ApplyError(x0, dx);
  EXPECT_NEAR(AttitudeOf(x).norm(), 1.0, 1e-15);
  EXPECT_LT((ErrorBetween(x0, x) - dx).norm(), 1e-13);
  EXPECT_LT(ErrorBetween(x0, x0).norm(), 1e-15);
  // the rotation error is a body-frame rotation: q = q0 * exp(dtheta/2)
  Eigen::VectorXd rot = Eigen::VectorXd::Zero(kNumErrorStates);
  rot[8] = 0.5;
  const Eigen::Quaterniond expect = q * Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  EXPECT_LT(AttitudeOf(ApplyError(x0, rot)).angularDistance(expect), 1e-14);
  // a sign-flipped quaternion is the same attitude: zero rotation error
  State xf = x0;
  xf.segment<4>(kQw) *= -1.0;
  EXPECT_LT(ErrorBetween(x0, xf).segment<3>(6).norm(), 1e-15);
}

TEST(Linearize, AnalyticEntriesAtHover) {
  const VehicleParams p;
  const Environment env;
  const TrimResult t = Trim(TrimRequest{}, p, env);
  const LinearModel m = Linearize(t.x, t.u, Wind{}, p, env);
  ASSERT_EQ(m.A.rows(), 16);
  ASSERT_EQ(m.A.cols(), 16);
  ASSERT_EQ(m.B.rows(), 16);
  ASSERT_EQ(m.B.cols(), 4);
  ASSERT_EQ(m.state_names.size(), 16u);
  ASSERT_EQ(m.input_names.size(), 4u);
  const Eigen::Matrix3d R = AttitudeOf(t.x).toRotationMatrix();
  // position rate = R v_B; nothing depends on position
  EXPECT_LT((m.A.block<3, 3>(0, 3) - R).norm(), 1e-8);
  EXPECT_LT(m.A.leftCols<3>().norm(), 1e-12);
  // rotation error rate = body rates
  EXPECT_LT((m.A.block<3, 3>(6, 9) - Eigen::Matrix3d::Identity()).norm(), 1e-8);
  // gravity: rotating the body by dtheta changes g_B by g_B x dtheta
  const Eigen::Vector3d g_B = R.transpose() * Eigen::Vector3d(0, 0, env.gravity);
  Eigen::Matrix3d g_skew;
  g_skew << 0, -g_B.z(), g_B.y(), g_B.z(), 0, -g_B.x(), -g_B.y(), g_B.x(), 0;
  EXPECT_LT((m.A.block<3, 3>(3, 6) - g_skew).norm(), 1e-6);
  // flapping: b1' = -p - b1/tau_e + B_lat lat/tau_e
  const double inv_tau = p.mr_lock_fb * p.omega_nom / 16.0;
  EXPECT_NEAR(m.A(13, 9), -1.0, 1e-7);
  EXPECT_NEAR(m.A(12, 10), -1.0, 1e-7);
  EXPECT_NEAR(m.A(13, 13), -inv_tau, 1e-6);
  EXPECT_NEAR(m.B(13, 1), p.mr_b_dlat * inv_tau, 1e-5);
  EXPECT_NEAR(m.B(12, 2), p.mr_a_dlon * inv_tau, 1e-5);
  // roll moment from b1: (K_beta + T h) / I_xx (I_xz = 0)
  EXPECT_NEAR(m.A(9, 13), (p.mr_hub_stiffness + t.aux.thrust_mr * p.mr_hub_height) / p.ixx, 1e-4);
}

// RK4 for the nonlinear model with fixed controls
State Rk4(const State& x, const Controls& u, double dt, const VehicleParams& p, const Environment& env) {
  const Wind w;
  State k1, k2, k3, k4;
  Derivatives(0.0, x, u, w, p, env, &k1);
  Derivatives(0.0, x + 0.5 * dt * k1, u, w, p, env, &k2);
  Derivatives(0.0, x + 0.5 * dt * k2, u, w, p, env, &k3);
  Derivatives(0.0, x + dt * k3, u, w, p, env, &k4);
  return x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// Tolerances: the remainder is second order, about 0.1 % (hover) and 0.3 % (10 m/s) for the
// state perturbation below and 1 % for the control step; the tests allow 0.5 %, 1 % and 3 %.
// Propagates the perturbation dx0 (and control step du) for 0.2 s with the nonlinear model
// and with the linear model; returns max_t |dx_nl - dx_lin| / max_t |dx_nl| (norm over all 16
// SI components).
double LinearPredictionError(const TrimResult& t, const Eigen::VectorXd& dx0, const Eigen::Vector4d& du,
                             const VehicleParams& p, const Environment& env) {
  const LinearModel m = Linearize(t.x, t.u, Wind{}, p, env);
  Controls u = t.u;
  u.col += du[0];
  u.lat += du[1];
  u.lon += du[2];
  u.ped += du[3];
  // the trim reference drifts along the trajectory when it moves (forward flight): propagate it
  State x = ApplyError(t.x, dx0), xr = t.x;
  Eigen::VectorXd z = dx0;
  const double dt = 1e-3;
  double max_err = 0.0, max_dev = 0.0;
  for (int i = 0; i < 200; ++i) {
    x = Rk4(x, u, dt, p, env);
    xr = Rk4(xr, t.u, dt, p, env);
    auto f = [&](const Eigen::VectorXd& s) -> Eigen::VectorXd { return m.A * s + m.B * du; };
    const Eigen::VectorXd k1 = f(z), k2 = f(z + 0.5 * dt * k1), k3 = f(z + 0.5 * dt * k2), k4 = f(z + dt * k3);
    z += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    const Eigen::VectorXd e_nl = ErrorBetween(xr, x);
    max_err = std::max(max_err, (e_nl - z).norm());
    max_dev = std::max(max_dev, e_nl.norm());
  }
  return max_err / max_dev;
}

TEST(Linearize, PredictsSmallPerturbationsOfTheNonlinearModel) {
  const VehicleParams p;
  const Environment env;
  const TrimResult hover = Trim(TrimRequest{}, p, env);
  TrimRequest r;
  r.speed = 10.0;
  const TrimResult cruise = Trim(r, p, env);

  Eigen::VectorXd dx = Eigen::VectorXd::Zero(kNumErrorStates);
  dx[6] = 1e-3;   // roll
  dx[3] = 0.05;   // u
  dx[4] = -0.05;  // v
  dx[5] = 0.05;   // w
  dx[11] = 0.01;  // r
  const Eigen::Vector4d no_step = Eigen::Vector4d::Zero();
  const double e_hover = LinearPredictionError(hover, dx, no_step, p, env);
  const double e_cruise = LinearPredictionError(cruise, dx, no_step, p, env);
  // halving the perturbation must halve the error ratio (second-order remainder)
  const double e_hover_half = LinearPredictionError(hover, 0.5 * dx, no_step, p, env);
  const Eigen::Vector4d step(0.002, 0.001, -0.001, 0.002);
  const double e_step = LinearPredictionError(cruise, Eigen::VectorXd::Zero(16), step, p, env);
  const double e_step_half = LinearPredictionError(cruise, Eigen::VectorXd::Zero(16), 0.5 * step, p, env);
  std::cout << "relative linear prediction error over 0.2 s: hover " << e_hover << " (half size " << e_hover_half
            << "), 10 m/s " << e_cruise << ", 10 m/s control step " << e_step << " (half size " << e_step_half << ")\n";
  EXPECT_LT(e_hover, 0.005);
  EXPECT_LT(e_cruise, 0.01);
  EXPECT_LT(e_step, 0.03);
  EXPECT_LT(e_hover_half, 0.6 * e_hover);
  EXPECT_LT(e_step_half, 0.6 * e_step);
}

// The forces see the air-relative velocity v_B - R_BW v_W: a wind change dv_W acts on every
// non-kinematic rate as the body velocity change -R_BW dv_W does, E_v = -A_v R_BW. The kinematic
// rows (position and rotation) do not see the wind.
TEST(Linearize, WindInputActsThroughTheAirRelativeVelocity) {
  const VehicleParams p;
  const Environment env;
  TrimRequest req;
  req.speed = 5.0;
  req.heading = 0.7;
  req.wind_W = Eigen::Vector3d(2.0, -1.0, 0.3);
  const TrimResult t = Trim(req, p, env);
  Wind w;
  w.v_W = req.wind_W;
  const LinearModel lin = Linearize(t.x, t.u, w, p, env);
  const Eigen::MatrixXd E = LinearizeWind(t.x, t.u, w, p, env);
  ASSERT_EQ(E.rows(), kNumErrorStates);
  ASSERT_EQ(E.cols(), kNumWindInputs);
  const Eigen::Matrix3d R_BW = AttitudeOf(t.x).normalized().toRotationMatrix().transpose();
  const Eigen::MatrixXd expect = -lin.A.middleCols(3, 3) * R_BW;
  for (int r : {3, 4, 5, 9, 10, 11, 12, 13, 14, 15}) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(E(r, c), expect(r, c), 1e-5 * (1.0 + std::abs(expect(r, c)))) << "row " << r << " col " << c;
    }
  }
  for (int r : {0, 1, 2, 6, 7, 8}) EXPECT_EQ(E.row(r).norm(), 0.0) << "row " << r;
  EXPECT_GT(E.block(3, 0, 3, 3).norm(), 0.01);  // the drag of the air
  EXPECT_GT(E.block(9, 3, 3, 3).norm(), 0.01);  // rotational gusts move the rotor
  // the steps
  EXPECT_EQ(WindStep(w, 0), 2e-6);
  EXPECT_EQ(WindStep(w, 2), 1e-6);
  EXPECT_EQ(WindStep(w, 4), 1e-6);
  EXPECT_EQ(ErrorStateStep(t.x, 15), 1e-6 * std::max(1.0, std::abs(t.x[kGovInt])));
  EXPECT_EQ(ErrorStateStep(t.x, 14), 1e-6 * t.x[kOmega]);
  EXPECT_EQ(ErrorStateStep(t.x, 7), 1e-6);
}

TEST(Linearize, HoverEigenvaluesShowFlapCoupledRollAndPitchModes) {
  const VehicleParams p;
  const Environment env;
  const TrimResult t = Trim(TrimRequest{}, p, env);
  const LinearModel m = Linearize(t.x, t.u, Wind{}, p, env);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(m.A);
  const Eigen::VectorXcd ev = es.eigenvalues();
  std::cout << "hover eigenvalues:";
  for (int i = 0; i < ev.size(); ++i) std::cout << " (" << ev[i].real() << ", " << ev[i].imag() << ")";
  std::cout << "\n";

  // four neutral modes: the three positions and the heading
  int zeros = 0;
  for (int i = 0; i < ev.size(); ++i) zeros += std::abs(ev[i]) < 1e-6 ? 1 : 0;
  EXPECT_EQ(zeros, 4);

  // rotor-fuselage roll and pitch modes of the two-state approximation
  // s^2 + s/tau_e + (K_beta + T h)/I = 0, with the stabilizer-bar time constant tau_e
  const double inv_tau = p.mr_lock_fb * p.omega_nom / 16.0;
  const double k = p.mr_hub_stiffness + t.aux.thrust_mr * p.mr_hub_height;
  auto mode = [&](double inertia) {
    return std::complex<double>(-0.5 * inv_tau, std::sqrt(k / inertia - 0.25 * inv_tau * inv_tau));
  };
  for (const auto& expected : {mode(p.ixx), mode(p.iyy)}) {
    double best = 1e9;
    for (int i = 0; i < ev.size(); ++i) best = std::min(best, std::abs(ev[i] - expected));
    EXPECT_LT(best, 0.02 * std::abs(expected)) << expected;
  }
  // nothing fast is unstable
  for (int i = 0; i < ev.size(); ++i) {
    if (std::abs(ev[i]) > 0.5) {
      EXPECT_LT(ev[i].real(), 0.0) << ev[i];
    }
  }
}

}  // namespace
}  // namespace helisim::dynamics
