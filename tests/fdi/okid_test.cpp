// OKID/ERA on known linear systems: exact recovery on noise-free data, convergence to the Kalman
// predictor with noise, several experiments, solver agreement.

#include "fdi/okid.h"

#include <gtest/gtest.h>

#include "fdi/errors.h"
#include "fdi/identify.h"
#include "fdi_test_util.h"

namespace helisim::fdi {
namespace {

using testing::Gaussian;
using testing::LinearSystem;

constexpr int kM = 3;  // inputs
constexpr int kQ = 2;  // outputs (q p = 20 > n = 6 with p = 10: output rows rank-deficient)

OkidOptions NoiseFreeOptions(int order) {
  OkidOptions o;
  o.markov_parameters = 10;
  o.order = order;
  return o;
}

// Steady-state Kalman predictor by iterating the Riccati recursion to convergence.
struct Kalman {
  Eigen::MatrixXd P, K, S;  // state error covariance, predictor gain, innovation covariance
};
Kalman SolveDare(const LinearSystem& s, double sw, double sv) {
  const Eigen::Index n = s.A.rows(), q = s.C.rows();
  const Eigen::MatrixXd Qw = sw * sw * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd Rv = sv * sv * Eigen::MatrixXd::Identity(q, q);
  Eigen::MatrixXd P = Qw;
  for (int it = 0; it < 10000; ++it) {
    const Eigen::MatrixXd S = s.C * P * s.C.transpose() + Rv;
    const Eigen::MatrixXd K = s.A * P * s.C.transpose() * S.inverse();
    const Eigen::MatrixXd Pn = s.A * P * s.A.transpose() + Qw - K * S * K.transpose();
    const double change = (Pn - P).norm();
    P = 0.5 * (Pn + Pn.transpose());
    if (change < 1e-15 * P.norm()) break;
  }
  Kalman k;
  k.P = P;
  k.S = s.C * P * s.C.transpose() + Rv;
  k.K = s.A * P * s.C.transpose() * k.S.inverse();
  return k;
}

TEST(Okid, NoiseFreeRecoversMarkovParametersEigenvaluesAndImpulseResponse) {
  const LinearSystem sys = testing::RandomStableSystem(kM, kQ, 11);
  Gaussian g(12);
  const Experiment e = testing::Simulate(sys, 1500, g, 0.0, 0.0, g.Matrix(6, 1));
  for (auto method : {LeastSquaresMethod::kNormalEquations, LeastSquaresMethod::kBlockedQr}) {
    for (auto real : {RealizationMethod::kEra, RealizationMethod::kEraDc}) {
      SCOPED_TRACE(::testing::Message() << "method " << static_cast<int>(method) << " realization "
                                        << static_cast<int>(real));
      OkidOptions o = NoiseFreeOptions(0);  // automatic order must find 6
      o.least_squares.method = method;
      o.realization = real;
      const OkidResult r = Okid({e}, o);
      // The output part is rank-deficient (q p > n): the solve must have truncated it.
      EXPECT_LT(r.observer_markov.regression_rank, r.observer_markov.regression_size);
      EXPECT_EQ(r.order, 6);
      const auto truth = testing::TrueMarkov(sys, 40);
      const auto from_obs = SystemMarkovParameters(r.observer_markov, 40);
      EXPECT_LT(testing::StackedRelativeError(from_obs, truth, 41), 1e-8);
      // impulse response of the realized model
      LinearSystem id{r.A, r.B, r.C, r.D};
      EXPECT_LT(testing::StackedRelativeError(testing::TrueMarkov(id, 60), testing::TrueMarkov(sys, 60), 61), 1e-8);
      const auto ev = testing::SortedEigenvalues(r.A);
      const auto ev_true = testing::SortedEigenvalues(sys.A);
      for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs(ev[i] - ev_true[i]), 1e-6) << i;
      // (The observer gain is not unique on noise-free data with q p > n, so it is checked in the
      // noisy test against the Kalman predictor instead.)
    }
  }
}

TEST(Okid, RecursionIncludesTheDTerm) {
  // Hand-built observer Markov parameters of a system with D != 0 and G != 0: the recursion with the
  // inner sum to k (not k-1) reproduces C A^{k-1} B exactly. Catches the published off-by-one.
  const LinearSystem s = testing::RandomStableSystem(kM, kQ, 5);
  // G = -K of a Kalman predictor with large process noise: A + G C stable and fast, so that the
  // k > p branch (which neglects A_bar^p) is accurate too.
  const Eigen::MatrixXd G = -SolveDare(s, 1.0, 0.05).K;
  const Eigen::MatrixXd Abar = s.A + G * s.C;
  const double rho = Abar.eigenvalues().cwiseAbs().maxCoeff();
  ASSERT_LT(std::pow(rho, 120), 1e-11);
  ObserverMarkovParameters obs;
  obs.p = 120;
  obs.D = s.D;
  Eigen::MatrixXd Ak = Eigen::MatrixXd::Identity(6, 6);
  Eigen::MatrixXd Bbar(6, kM + kQ);
  Bbar << s.B + G * s.D, -G;
  for (int k = 1; k <= obs.p; ++k) {
    obs.Ybar.push_back(s.C * Ak * Bbar);
    Ak = Ak * Abar;
  }
  const auto Y = SystemMarkovParameters(obs, 150);  // beyond p too
  EXPECT_LT(testing::StackedRelativeError(Y, testing::TrueMarkov(s, 150), 151), 1e-9);
  const auto Yo = ObserverGainMarkovParameters(obs, 150);
  Eigen::MatrixXd Apow = Eigen::MatrixXd::Identity(6, 6);
  for (int k = 1; k <= 150; ++k) {
    EXPECT_LT((Yo[k - 1] - s.C * Apow * G).norm(), 1e-9 * (1.0 + (s.C * Apow * G).norm())) << k;
    Apow = Apow * s.A;
  }
}

TEST(Okid, SolversAgreeOnNoisyData) {
  const LinearSystem sys = testing::RandomStableSystem(kM, kQ, 21);
  Gaussian g(22);
  const Experiment e = testing::Simulate(sys, 4000, g, 0.2, 0.2, Eigen::VectorXd::Zero(6));
  LeastSquaresOptions ne, qr;
  qr.method = LeastSquaresMethod::kBlockedQr;
  qr.block_rows = 333;  // not a divisor of the row count
  const auto a = EstimateObserverMarkov({e}, 8, ne);
  const auto b = EstimateObserverMarkov({e}, 8, qr);
  EXPECT_EQ(a.regression_rank, a.regression_size);
  EXPECT_EQ(b.regression_rank, b.regression_size);
  EXPECT_LT((a.D - b.D).norm(), 1e-8 * a.D.norm());
  for (int k = 0; k < 8; ++k) EXPECT_LT((a.Ybar[k] - b.Ybar[k]).norm(), 1e-8 * a.Ybar[k].norm()) << k;
  EXPECT_LT((a.residual_covariance - b.residual_covariance).norm(), 1e-9);
  EXPECT_EQ(a.rows, 4000 - 8);
}

TEST(Okid, SeveralExperimentsIdentifyWhatOneLongExperimentDoes) {
  const LinearSystem sys = testing::RandomStableSystem(kM, kQ, 31);
  Gaussian g(32);
  // four experiments, each from its own nonzero initial state
  std::vector<Experiment> parts;
  for (int i = 0; i < 4; ++i) parts.push_back(testing::Simulate(sys, 300, g, 0.0, 0.0, g.Matrix(6, 1)));
  const Experiment longer = testing::Simulate(sys, 1200, g, 0.0, 0.0, g.Matrix(6, 1));
  const auto truth = testing::TrueMarkov(sys, 30);
  const auto Ys = SystemMarkovParameters(EstimateObserverMarkov(parts, 10), 30);
  const auto Yl = SystemMarkovParameters(EstimateObserverMarkov({longer}, 10), 30);
  EXPECT_LT(testing::StackedRelativeError(Ys, truth, 31), 1e-8);
  EXPECT_LT(testing::StackedRelativeError(Ys, Yl, 31), 1e-8);
  // Joining the experiments end to end (wrong) puts jumps into the regression: no exact fit.
  Experiment joined;
  joined.u.resize(kM, 1200);
  joined.y.resize(kQ, 1200);
  for (int i = 0; i < 4; ++i) {
    joined.u.middleCols(300 * i, 300) = parts[i].u;
    joined.y.middleCols(300 * i, 300) = parts[i].y;
  }
  const auto Yj = SystemMarkovParameters(EstimateObserverMarkov({joined}, 10), 30);
  EXPECT_GT(testing::StackedRelativeError(Yj, truth, 31), 1e-6);

  // With noise: four experiments of 20k samples vs one of 80k give the same statistics.
  std::vector<Experiment> noisy;
  for (int i = 0; i < 4; ++i) noisy.push_back(testing::Simulate(sys, 20000, g, 0.1, 0.1, Eigen::VectorXd::Zero(6)));
  const Experiment noisy_long = testing::Simulate(sys, 80000, g, 0.1, 0.1, Eigen::VectorXd::Zero(6));
  const auto Yns = SystemMarkovParameters(EstimateObserverMarkov(noisy, 15), 30);
  const auto Ynl = SystemMarkovParameters(EstimateObserverMarkov({noisy_long}, 15), 30);
  const double es = testing::StackedRelativeError(Yns, truth, 31);
  const double el = testing::StackedRelativeError(Ynl, truth, 31);
  EXPECT_LT(es, 0.02);
  EXPECT_LT(el, 0.02);
  EXPECT_LT(es, 2.0 * el + 0.002);
}

TEST(Okid, NoisyDataConvergesToTheKalmanPredictor) {
  const LinearSystem sys = testing::RandomStableSystem(kM, kQ, 41);
  const double sw = 0.3, sv = 0.2;
  const Kalman kf = SolveDare(sys, sw, sv);
  // DARE residual check
  {
    const Eigen::MatrixXd Qw = sw * sw * Eigen::MatrixXd::Identity(6, 6);
    const Eigen::MatrixXd res = sys.A * kf.P * sys.A.transpose() + Qw - kf.K * kf.S * kf.K.transpose() - kf.P;
    ASSERT_LT(res.norm(), 1e-10 * kf.P.norm());
  }
  const Eigen::VectorXcd obs_ev = (sys.A - kf.K * sys.C).eigenvalues();
  const double rho = obs_ev.cwiseAbs().maxCoeff();
  ASSERT_LT(rho, 0.8);  // (A - K C)^p negligible for p = 30: rho^30 < 1.3e-3

  Gaussian g(42);
  const Experiment train = testing::Simulate(sys, 150000, g, sw, sv, Eigen::VectorXd::Zero(6));
  IdentifyOptions opt;
  opt.okid.markov_parameters = 30;
  opt.okid.order = 6;
  const StateSpaceModel model = IdentifyModel({train}, 0.01, {"u0", "u1", "u2"}, {"y0", "y1"}, opt);

  // fresh data: identified observer vs the true Kalman predictor on the same samples
  const Experiment fresh = testing::Simulate(sys, 60000, g, sw, sv, Eigen::VectorXd::Zero(6));
  const Eigen::MatrixXd yhat = PredictOneStep(model, fresh.u, fresh.y);
  Eigen::MatrixXd ekf(kQ, fresh.u.cols());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
  for (Eigen::Index k = 0; k < fresh.u.cols(); ++k) {
    const Eigen::VectorXd innov = fresh.y.col(k) - sys.C * x - sys.D * fresh.u.col(k);
    ekf.col(k) = innov;
    x = sys.A * x + sys.B * fresh.u.col(k) + kf.K * innov;
  }
  const Eigen::Index skip = 200;
  const Eigen::Index len = fresh.u.cols() - skip;
  const Eigen::MatrixXd eid = (fresh.y - yhat).rightCols(len);
  const Eigen::MatrixXd etr = ekf.rightCols(len);
  const Eigen::MatrixXd cov_id = eid * eid.transpose() / static_cast<double>(len);
  const Eigen::MatrixXd cov_kf = etr * etr.transpose() / static_cast<double>(len);
  // the empirical Kalman innovation covariance agrees with the DARE (sanity of the test itself)
  EXPECT_LT((cov_kf - kf.S).norm() / kf.S.norm(), 0.03);
  const double rel = (cov_id - cov_kf).norm() / cov_kf.norm();
  EXPECT_LT(rel, 0.05) << "identified\n" << cov_id << "\nKalman\n" << cov_kf;
  for (int i = 0; i < kQ; ++i) EXPECT_NEAR(cov_id(i, i) / cov_kf(i, i), 1.0, 0.05) << i;

  // stacked C A^k K, k = 0..p-1, in raw units: Sy C_s A_s^k K_s Sy^-1
  const Eigen::MatrixXd Sy = model.output_scale.asDiagonal();
  const Eigen::MatrixXd Syi = model.output_scale.cwiseInverse().asDiagonal();
  double num = 0, den = 0;
  Eigen::MatrixXd Ai = Eigen::MatrixXd::Identity(6, 6), At = Ai;
  for (int k = 0; k < 30; ++k) {
    const Eigen::MatrixXd id = Sy * model.C * Ai * model.K * Syi;
    const Eigen::MatrixXd tr = sys.C * At * kf.K;
    num += (id - tr).squaredNorm();
    den += tr.squaredNorm();
    Ai = Ai * model.A;
    At = At * sys.A;
  }
  EXPECT_LT(std::sqrt(num / den), 0.10);
  // eigenvalues of the identified observer A - K C match the Kalman predictor's
  const auto ev_id = testing::SortedEigenvalues(model.A - model.K * model.C);
  const auto ev_kf = testing::SortedEigenvalues(sys.A - kf.K * sys.C);
  for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs(ev_id[i] - ev_kf[i]), 0.05) << i;
}

TEST(Okid, OrderAtLargestGap) {
  Eigen::VectorXd sv(6);
  sv << 10, 5, 3, 1e-3, 5e-4, 1e-4;
  EXPECT_EQ(ChooseOrderLargestGap(sv, 5), 3);
  EXPECT_EQ(ChooseOrderLargestGap(sv, 2), 2);  // orders 2..max only: the gap after sv_1 is not a candidate
  EXPECT_EQ(ChooseOrderLargestGap(sv, 1), 1);
  sv << 100, 1, 0.9, 0.8, 1e-3, 1e-4;  // a dominant first value (one stiff channel) does not give order 1
  EXPECT_EQ(ChooseOrderLargestGap(sv, 5), 4);
  sv << 1, 1e-20, 0, 0, 0, 0;  // numerically rank 1 (sv_2 < 1e-8 sv_1): order 1; floors at 1e-15 sv_1
  EXPECT_EQ(ChooseOrderLargestGap(sv, 5), 1);
  EXPECT_THROW(ChooseOrderLargestGap(Eigen::VectorXd::Zero(3), 2), IdentificationError);
}

}  // namespace
}  // namespace helisim::fdi
