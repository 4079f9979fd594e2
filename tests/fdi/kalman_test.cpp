// Kalman baselines: observable part, steady-state predictor against analytic and independent DARE
// solutions, per-output bank.

#include "fdi/kalman.h"

#include <cmath>

#include <gtest/gtest.h>

#include "fdi/errors.h"
#include "fdi_test_util.h"

namespace helisim::fdi {
namespace {

TEST(ObservablePart, RemovesKnownUnobservableModesAndKeepsTheOutputs) {
  // states 0, 1 observed (a damped oscillator), 2 an integrator and 3 a stable mode that only feed
  // themselves (never the output), in random coordinates
  Eigen::MatrixXd A0 = Eigen::MatrixXd::Zero(4, 4);
  A0.block<2, 2>(0, 0) << 0.9, 0.3, -0.3, 0.9;
  A0(2, 2) = 1.0;
  A0(3, 3) = 0.5;
  A0(2, 0) = 0.4;  // observed -> unobservable coupling is allowed
  A0(3, 1) = -0.2;
  Eigen::MatrixXd B0(4, 2);
  B0 << 1, 0, 0, 1, 1, 1, 0.5, -1;
  Eigen::MatrixXd C0(2, 4);
  C0 << 1, 0, 0, 0, 1, 1, 0, 0;
  const Eigen::MatrixXd D = Eigen::MatrixXd::Constant(2, 2, 0.1);
  testing::Gaussian g(3);
  const Eigen::MatrixXd T0 = Eigen::MatrixXd::Identity(4, 4) + 0.4 * g.Matrix(4, 4);
  const Eigen::MatrixXd A = T0 * A0 * T0.inverse(), B = T0 * B0, C = C0 * T0.inverse();
  const ObservableSubsystem o = ObservablePart(A, B, C, D);
  ASSERT_EQ(o.dimension(), 2);
  EXPECT_LT((o.T.transpose() * o.T - Eigen::MatrixXd::Identity(2, 2)).norm(), 1e-12);
  // same outputs for a random input and initial state
  Eigen::VectorXd x = g.Matrix(4, 1), xo = o.T.transpose() * x;
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd u = g.Matrix(2, 1);
    EXPECT_LT((C * x + D * u - (o.C * xo + o.D * u)).norm(), 1e-9 * (1.0 + x.norm())) << k;
    x = A * x + B * u;
    xo = o.A * xo + o.B * u;
  }
  // fully observable system: dimension n; an output that sees nothing: dimension 0
  EXPECT_EQ(ObservablePart(A0.topLeftCorner(2, 2), B0.topRows(2), C0.leftCols(2), D).dimension(), 2);
  EXPECT_EQ(ObservablePart(A, B, Eigen::MatrixXd::Zero(1, 4), D.topRows(1)).dimension(), 0);
  // observing the integrator alone gives the integrator and what feeds it
  Eigen::MatrixXd Ci = Eigen::MatrixXd::Zero(1, 4);
  Ci(0, 2) = 1.0;
  EXPECT_EQ(ObservablePart(A0, B0, Ci, D.topRows(1)).dimension(), 3);
}

LinearGaussianSystem Scalar(double a, double b, double c, double Q, double R) {
  LinearGaussianSystem s;
  s.dt = 0.01;
  s.A = Eigen::MatrixXd::Constant(1, 1, a);
  s.B = Eigen::MatrixXd::Constant(1, 1, b);
  s.C = Eigen::MatrixXd::Constant(1, 1, c);
  s.D = Eigen::MatrixXd::Zero(1, 1);
  s.Q = Eigen::MatrixXd::Constant(1, 1, Q);
  s.R = Eigen::MatrixXd::Constant(1, 1, R);
  s.inputs = {"u"};
  s.outputs = {"y"};
  s.input_offset = Eigen::VectorXd::Constant(1, 0.5);
  s.output_offset = Eigen::VectorXd::Constant(1, -2.0);
  return s;
}

TEST(KalmanPredictorModel, ScalarSystemHasTheAnalyticGain) {
  for (const double a : {0.5, 0.95, 1.0, 1.2}) {
    const double c = 2.0, Q = 0.3, R = 0.1;
    // c^2 P^2 + (R - a^2 R - Q c^2) P - Q R = 0
    const double bq = R - a * a * R - Q * c * c;
    const double P = (-bq + std::sqrt(bq * bq + 4.0 * c * c * Q * R)) / (2.0 * c * c);
    const double K = a * P * c / (c * c * P + R);
    const StateSpaceModel m = KalmanPredictorModel(Scalar(a, 1.0, c, Q, R));
    ASSERT_EQ(m.order, 1);
    EXPECT_NEAR(m.K(0, 0) * m.C(0, 0), K * c, 1e-10) << a;  // invariant to the state's sign
    EXPECT_NEAR(m.innovation_covariance(0, 0), c * c * P + R, 1e-10);
    EXPECT_EQ(m.method, "kalman");
    EXPECT_EQ(m.output_offset(0), -2.0);
    EXPECT_EQ(m.input_offset(0), 0.5);
  }
}

// Structure-preserving doubling for the filter DARE with correlated noise (independent of the
// Riccati recursion): with A~ = A - S R^-1 C, Q~ = Q - S R^-1 S', iterate
//   W = I + G H, A+ = A W^-1 A, G+ = G + A W^-1 G A', H+ = H + A' H W^-1 A on (A~', C' R^-1 C, Q~).
Eigen::MatrixXd DoublingDare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, const Eigen::MatrixXd& Q,
                             const Eigen::MatrixXd& R, const Eigen::MatrixXd& S) {
  const Eigen::MatrixXd Ri = R.inverse();
  Eigen::MatrixXd Ak = (A - S * Ri * C).transpose();
  Eigen::MatrixXd G = C.transpose() * Ri * C;
  Eigen::MatrixXd H = Q - S * Ri * S.transpose();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(A.rows(), A.rows());
  for (int it = 0; it < 60; ++it) {
    const Eigen::MatrixXd Wi = (I + G * H).inverse();
    const Eigen::MatrixXd An = Ak * Wi * Ak;
    const Eigen::MatrixXd Gn = G + Ak * Wi * G * Ak.transpose();
    const Eigen::MatrixXd Hn = H + Ak.transpose() * H * Wi * Ak;
    Ak = An;
    G = Gn;
    H = Hn;
  }
  return H;
}

TEST(KalmanPredictorModel, MatchesAnIndependentDareSolution) {
  const auto sys = testing::RandomStableSystem(2, 2, 5);
  testing::Gaussian g(6);
  LinearGaussianSystem s;
  s.dt = 0.02;
  s.A = sys.A;
  s.B = sys.B;
  s.C = sys.C;
  s.D = sys.D;
  const Eigen::MatrixXd W = g.Matrix(6, 8);
  s.Q = 0.01 * W * W.transpose();
  s.R = (Eigen::MatrixXd(2, 2) << 0.02, 0.005, 0.005, 0.03).finished();
  s.S = 0.002 * g.Matrix(6, 2);
  s.inputs = {"u0", "u1"};
  s.outputs = {"y0", "y1"};
  s.input_offset = Eigen::VectorXd::Zero(2);
  s.output_offset = Eigen::VectorXd::Zero(2);
  const StateSpaceModel m = KalmanPredictorModel(s);
  ASSERT_EQ(m.order, 6);  // random C: observable
  // the model is in the coordinates of the observable part T' x: compare invariants
  const ObservableSubsystem o = ObservablePart(s.A, s.B, s.C, s.D);
  const Eigen::MatrixXd P = DoublingDare(s.A, s.C, s.Q, s.R, s.S);
  const Eigen::MatrixXd Sy = s.C * P * s.C.transpose() + s.R;
  const Eigen::MatrixXd K = (s.A * P * s.C.transpose() + s.S) * Sy.inverse();
  EXPECT_LT((m.innovation_covariance - Sy).norm(), 1e-9 * Sy.norm());
  EXPECT_LT((o.T * m.K - K).norm(), 1e-8 * K.norm());
  // and the library's own Riccati iteration agrees
  const Eigen::MatrixXd K2 = KalmanPredictorGain(s.A, s.C, s.Q, s.R, s.S);
  EXPECT_LT((K2 - K).norm(), 1e-8 * K.norm());
  // the one-step errors of the model on simulated data have the stated covariance
  Eigen::MatrixXd u = g.Matrix(2, 20000), y(2, 20000);
  const Eigen::MatrixXd Lq = (s.Q - s.S * s.R.inverse() * s.S.transpose()).llt().matrixL();
  const Eigen::MatrixXd Lr = s.R.llt().matrixL();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
  for (int k = 0; k < 20000; ++k) {
    const Eigen::VectorXd v = Lr * g.Matrix(2, 1);
    const Eigen::VectorXd w = s.S * s.R.inverse() * v + Lq * g.Matrix(6, 1);  // E[w v'] = S
    y.col(k) = s.C * x + s.D * u.col(k) + v;
    x = s.A * x + s.B * u.col(k) + w;
  }
  const Eigen::MatrixXd e = (y - PredictOneStep(m, u, y)).rightCols(19000);
  const Eigen::MatrixXd cov = e * e.transpose() / 19000.0;
  EXPECT_LT((cov - Sy).norm(), 0.06 * Sy.norm());
}

TEST(KalmanBank, OneFilterPerOutputOnItsObservablePart) {
  // a chain: x0 integrates x1, x1 a stable mode driven by u; y0 = x0 (sees both), y1 = x1 (not the integrator)
  LinearGaussianSystem s;
  s.dt = 0.01;
  s.A = (Eigen::MatrixXd(2, 2) << 1.0, 0.01, 0.0, 0.95).finished();
  s.B = (Eigen::MatrixXd(2, 1) << 0.0, 0.1).finished();
  s.C = Eigen::MatrixXd::Identity(2, 2);
  s.D = Eigen::MatrixXd::Zero(2, 1);
  s.Q = (Eigen::MatrixXd(2, 2) << 1e-6, 0.0, 0.0, 1e-3).finished();
  s.R = (Eigen::MatrixXd(2, 2) << 1e-4, 0.0, 0.0, 1e-4).finished();
  s.inputs = {"u"};
  s.outputs = {"pos", "vel"};
  s.input_offset = Eigen::VectorXd::Zero(1);
  s.output_offset = Eigen::VectorXd::Zero(2);
  const Bank b = KalmanBank(s);
  ASSERT_EQ(b.models.size(), 2u);
  EXPECT_EQ(b.models[0].order, 2);
  EXPECT_EQ(b.models[1].order, 1);  // the integrator is not observable from vel
  for (const auto& m : b.models) {
    EXPECT_EQ(m.outputs.size(), 1u);
    EXPECT_LT((m.A - m.K * m.C).eigenvalues().cwiseAbs().maxCoeff(), 1.0);
  }
  EXPECT_EQ(b.models[1].outputs[0], "vel");
  // an undetectable system (an integrator with no process noise, observed) has no stabilizing solution
  LinearGaussianSystem u = Scalar(1.0, 1.0, 1.0, 0.0, 0.1);
  EXPECT_THROW(KalmanPredictorModel(u), IdentificationError);
}

}  // namespace
}  // namespace helisim::fdi
