// OKID on closed-loop data of an open-loop unstable plant (issue 14): a known LTI plant with a mode
// that only the process noise drives, in a loop with a known observer-based controller, process and
// measurement noise. The combined realization ([Y_k, Yo_k] by one Hankel matrix) recovers the
// open-loop eigenvalues and the Kalman predictor's one-step error covariance; the seed paper's
// separate gain fit (G = pinv(O) [Yo]) is reported for comparison. And the automatic order (held-out
// one-step prediction error) on systems whose order is known.

#include <cmath>
#include <complex>
#include <iostream>
#include <sstream>

#include <gtest/gtest.h>

#include "fdi/identify.h"
#include "fdi/model.h"
#include "fdi/okid.h"
#include "fdi_test_util.h"

namespace helisim::fdi {
namespace {

using testing::Gaussian;
using testing::LinearSystem;

// Steady-state gain of the Riccati recursion P = A P A' + Q - K (C P C' + R) K', K = A P C' (C P C' + R)^-1.
Eigen::MatrixXd Dare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R, Eigen::MatrixXd* P_out = nullptr) {
  Eigen::MatrixXd P = Q;
  for (int it = 0; it < 100000; ++it) {
    const Eigen::MatrixXd S = C * P * C.transpose() + R;
    const Eigen::MatrixXd K = A * P * C.transpose() * S.inverse();
    Eigen::MatrixXd Pn = A * P * A.transpose() + Q - K * S * K.transpose();
    Pn = 0.5 * (Pn + Pn.transpose());
    const double change = (Pn - P).norm();
    P = Pn;
    if (change < 1e-14 * P.norm()) break;
  }
  if (P_out) *P_out = P;
  return A * P * C.transpose() * (C * P * C.transpose() + R).inverse();
}

// The plant: an unstable real mode (1.04), a lightly damped pair (0.85 +- 0.3i) and a slow mode (0.97)
// that the inputs do not reach (a disturbance state: only the process noise drives it), all observed,
// in random coordinates. Two inputs, two outputs, D = 0.
struct Plant {
  LinearSystem sys;
  Eigen::MatrixXd Kp;  // Kalman predictor gain
  Eigen::MatrixXd S;   // innovation covariance C P C' + R
  double sw = 0.2, sv = 0.1;
};

Plant MakePlant() {
  Gaussian g(1401);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(4, 4);
  L(0, 0) = 1.04;
  L.block<2, 2>(1, 1) << 0.85, 0.3, -0.3, 0.85;
  L(3, 3) = 0.97;
  const Eigen::MatrixXd T = Eigen::MatrixXd::Identity(4, 4) + 0.3 * g.Matrix(4, 4);
  Eigen::MatrixXd Bm = g.Matrix(4, 2);
  Bm.row(3).setZero();
  Eigen::MatrixXd Cm = g.Matrix(2, 4);
  Cm.col(3) *= 2.0;  // the disturbance state is clearly visible in the outputs
  Plant p;
  p.sys.A = T * L * T.inverse();
  p.sys.B = T * Bm;
  p.sys.C = Cm * T.inverse();
  p.sys.D = Eigen::MatrixXd::Zero(2, 2);
  Eigen::MatrixXd P;
  p.Kp = Dare(p.sys.A, p.sys.C, p.sw * p.sw * Eigen::MatrixXd::Identity(4, 4),
              p.sv * p.sv * Eigen::MatrixXd::Identity(2, 2), &P);
  p.S = p.sys.C * P * p.sys.C.transpose() + p.sv * p.sv * Eigen::MatrixXd::Identity(2, 2);
  return p;
}

// The loop: the controller runs the plant's own Kalman predictor x^ and applies u = -F x^ + r with an
// LQR gain F and a white reference r (the excitation); u_k depends on the outputs up to k-1 only.
// Returns the logged u, y and the true predictor's innovations y - C x^.
struct LoopData {
  Experiment e;
  Eigen::MatrixXd innovation;
};

LoopData RunLoop(const Plant& p, Eigen::Index N, Gaussian& g) {
  const LinearSystem& s = p.sys;
  // LQR by duality: F' = Dare(A', B', C'C, I)
  const Eigen::MatrixXd F =
      Dare(s.A.transpose(), s.B.transpose(), s.C.transpose() * s.C, Eigen::MatrixXd::Identity(2, 2)).transpose();
  LoopData d;
  d.e.u.resize(2, N);
  d.e.y.resize(2, N);
  d.innovation.resize(2, N);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4), xh = Eigen::VectorXd::Zero(4);
  for (Eigen::Index k = 0; k < N; ++k) {
    Eigen::VectorXd r(2), v(2), w(4);
    for (Eigen::Index i = 0; i < 2; ++i) r(i) = g();
    for (Eigen::Index i = 0; i < 2; ++i) v(i) = p.sv * g();
    for (Eigen::Index i = 0; i < 4; ++i) w(i) = p.sw * g();
    const Eigen::VectorXd u = -F * xh + r;
    const Eigen::VectorXd y = s.C * x + v;
    d.e.u.col(k) = u;
    d.e.y.col(k) = y;
    d.innovation.col(k) = y - s.C * xh;
    xh = s.A * xh + s.B * u + p.Kp * (y - s.C * xh);
    x = s.A * x + s.B * u + w;
  }
  return d;
}

double LargestRelativeEigenvalueError(const Eigen::MatrixXd& A_id, const Eigen::MatrixXd& A_true) {
  const auto a = testing::SortedEigenvalues(A_id);
  const auto b = testing::SortedEigenvalues(A_true);
  double worst = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]) / std::abs(b[i]));
  return worst;
}

std::string Eigenvalues(const Eigen::MatrixXd& A) {
  std::ostringstream os;
  for (const auto& z : testing::SortedEigenvalues(A)) os << " " << z;
  return os.str();
}

TEST(OkidClosedLoop, CombinedRealizationRecoversTheUnstablePlantAndItsKalmanPredictor) {
  const Plant plant = MakePlant();
  {
    // the test's own premises: unstable open loop, a stable loop, a Kalman predictor that forgets
    // within p = 50 steps
    ASSERT_GT(plant.sys.A.eigenvalues().cwiseAbs().maxCoeff(), 1.03);
    ASSERT_LT(std::pow((plant.sys.A - plant.Kp * plant.sys.C).eigenvalues().cwiseAbs().maxCoeff(), 50), 1e-3);
  }
  Gaussian g(1402);
  const LoopData train = RunLoop(plant, 100000, g);
  const LoopData fresh = RunLoop(plant, 40000, g);
  const Eigen::Index skip = 200, len = fresh.e.u.cols() - skip;
  const Eigen::MatrixXd et = fresh.innovation.rightCols(len);
  const Eigen::MatrixXd cov_kf = et * et.transpose() / static_cast<double>(len);
  ASSERT_LT((cov_kf - plant.S).norm() / plant.S.norm(), 0.03);  // the loop's predictor is the Kalman one

  double combined_cov_error = 0.0;
  for (GainRealization gain : {GainRealization::kCombined, GainRealization::kSeparate}) {
    const bool combined = gain == GainRealization::kCombined;
    IdentifyOptions opt;
    opt.okid.markov_parameters = 50;
    opt.okid.order = 4;
    opt.okid.gain = gain;
    OkidResult details;
    const StateSpaceModel model = IdentifyModel({train.e}, 0.01, {"u0", "u1"}, {"y0", "y1"}, opt, {}, &details);
    const Eigen::MatrixXd yhat = PredictOneStep(model, fresh.e.u, fresh.e.y);
    const Eigen::MatrixXd eid = (fresh.e.y - yhat).rightCols(len);
    const Eigen::MatrixXd cov_id = eid * eid.transpose() / static_cast<double>(len);
    const double cov_error = (cov_id - cov_kf).norm() / cov_kf.norm();
    const double eig_error = LargestRelativeEigenvalueError(model.A, plant.sys.A);
    const double radius = (model.A - model.K * model.C).eigenvalues().cwiseAbs().maxCoeff();
    std::cout << (combined ? "combined" : "separate") << ": eigenvalues" << Eigenvalues(model.A) << " (true"
              << Eigenvalues(plant.sys.A) << "), largest relative error " << eig_error
              << "; one-step covariance relative error " << cov_error << "; observer radius " << radius
              << (details.observer_from_riccati ? " (Riccati fallback)" : "") << "\n";
    ::testing::Test::RecordProperty(combined ? "combined_eigenvalue_error" : "separate_eigenvalue_error",
                                    std::to_string(eig_error));
    ::testing::Test::RecordProperty(combined ? "combined_covariance_error" : "separate_covariance_error",
                                    std::to_string(cov_error));
    if (!combined) {
      // reported only: the separate fit realizes (A, B, C) from the system Markov parameters, which
      // do not see the disturbance state, so it cannot be better than the combined one
      EXPECT_GE(cov_error, combined_cov_error - 0.01);
      continue;
    }
    combined_cov_error = cov_error;
    EXPECT_LT(eig_error, 0.02) << Eigenvalues(model.A);
    EXPECT_LT(cov_error, 0.05) << "identified\n" << cov_id << "\nKalman\n" << cov_kf;
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(cov_id(i, i) / cov_kf(i, i), 1.0, 0.05) << i;
    EXPECT_LT(radius, 1.0);
    EXPECT_FALSE(details.observer_from_riccati);
  }
}

// The automatic order on the known 6-state test system: the true order on clean data, within +-2 of
// it with noise; the record names every candidate and the pick.
TEST(OkidOrder, AutomaticOrderFindsTheTrueOrder) {
  const LinearSystem sys = testing::RandomStableSystem(3, 2, 1411);
  {
    Gaussian g(1412);
    const Experiment clean = testing::Simulate(sys, 3000, g, 0.0, 0.0, g.Matrix(6, 1));
    OkidOptions o;
    o.markov_parameters = 10;
    o.order = 0;
    const OkidResult r = Okid({clean}, o);
    EXPECT_EQ(r.order, 6);
    const OrderSelection& s = r.order_selection;
    EXPECT_EQ(s.chosen_order, 6);
    ASSERT_FALSE(s.candidates.empty());
    EXPECT_EQ(s.candidates.front().order, 1);
    EXPECT_FALSE(s.reason.empty());
    EXPECT_GT(s.holdout_samples, 0);
  }
  for (double noise : {0.05, 0.2}) {
    for (GainRealization gain : {GainRealization::kCombined, GainRealization::kSeparate}) {
      Gaussian g(1413);
      const Experiment a = testing::Simulate(sys, 12000, g, noise, noise, Eigen::VectorXd::Zero(6));
      const Experiment b = testing::Simulate(sys, 12000, g, noise, noise, Eigen::VectorXd::Zero(6));
      OkidOptions o;
      o.markov_parameters = 20;
      o.order = 0;
      o.gain = gain;
      const OkidResult r = Okid({a, b}, o);
      EXPECT_NEAR(r.order, 6, 2) << "noise " << noise << " gain " << static_cast<int>(gain) << ": "
                                 << r.order_selection.reason;
      EXPECT_LT((r.A - r.K * r.C).eigenvalues().cwiseAbs().maxCoeff(), 1.0);
    }
  }
}

}  // namespace
}  // namespace helisim::fdi
