// ARX baseline: recovers a known ARX system; its model-file (deadbeat observer) form predicts exactly
// as the ARX predictor.

#include "fdi/arx.h"

#include <gtest/gtest.h>

#include "fdi/errors.h"
#include "fdi_test_util.h"

namespace helisim::fdi {
namespace {

// y[k] = D u[k] + Y1 y[k-1] + Y2 y[k-2] + U1 u[k-1] + U2 u[k-2] + e[k], q = 2, m = 2.
struct ArxSystem {
  Eigen::MatrixXd D{2, 2}, Y1{2, 2}, Y2{2, 2}, U1{2, 2}, U2{2, 2};
  ArxSystem() {
    D << 0.2, 0.0, 0.0, -0.1;
    Y1 << 0.6, 0.2, -0.1, 0.5;
    Y2 << -0.2, 0.0, 0.05, 0.1;
    U1 << 1.0, 0.3, 0.0, 0.8;
    U2 << 0.4, -0.2, 0.3, 0.0;
  }
  Experiment Simulate(long N, std::uint64_t seed, double noise) const {
    testing::Gaussian g(seed);
    Experiment ex;
    ex.u = g.Matrix(2, N);
    ex.u.row(1) = 5.0 * ex.u.row(1).array() + 3.0;  // an offset and a scale to undo
    ex.y = Eigen::MatrixXd::Zero(2, N);
    for (long k = 0; k < N; ++k) {
      Eigen::VectorXd y = D * ex.u.col(k) + noise * g.Matrix(2, 1);
      if (k >= 1) y += Y1 * ex.y.col(k - 1) + U1 * ex.u.col(k - 1);
      if (k >= 2) y += Y2 * ex.y.col(k - 2) + U2 * ex.u.col(k - 2);
      ex.y.col(k) = y;
    }
    return ex;
  }
};

TEST(Arx, RecoversAKnownArxSystem) {
  const ArxSystem sys;
  const Experiment ex = sys.Simulate(40000, 1, 0.05);
  IdentifyOptions o;
  o.okid.markov_parameters = 2;
  const StateSpaceModel m = IdentifyArxModel({ex}, 0.01, {"u0", "u1"}, {"y0", "y1"}, o);
  EXPECT_EQ(m.method, "arx");
  EXPECT_EQ(m.order, 4);
  ASSERT_EQ(m.innovation_covariance.rows(), 2);
  // raw-unit coefficients: Y_raw = Sy Y Sy^-1, U_raw = Sy U Su^-1 (K = [Y1; Y2], B - K D = [U1; U2])
  const Eigen::MatrixXd Sy = m.output_scale.asDiagonal(), Su = m.input_scale.asDiagonal();
  const Eigen::MatrixXd Syi = Sy.inverse(), Sui = Su.inverse();
  const Eigen::MatrixXd Bf = m.B - m.K * m.D;
  auto close = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).cwiseAbs().maxCoeff(); };
  EXPECT_LT(close(Sy * m.D * Sui, sys.D), 0.01);
  EXPECT_LT(close(Sy * m.K.topRows(2) * Syi, sys.Y1), 0.01);
  EXPECT_LT(close(Sy * m.K.bottomRows(2) * Syi, sys.Y2), 0.01);
  EXPECT_LT(close(Sy * Bf.topRows(2) * Sui, sys.U1), 0.01);
  EXPECT_LT(close(Sy * Bf.bottomRows(2) * Sui, sys.U2), 0.01);
  // the one-step error is the noise: covariance 0.05^2 I in raw units
  EXPECT_NEAR(m.innovation_covariance(0, 0) * m.output_scale(0) * m.output_scale(0), 0.0025, 2e-4);
  EXPECT_NEAR(m.innovation_covariance(1, 1) * m.output_scale(1) * m.output_scale(1), 0.0025, 2e-4);
  EXPECT_GT(m.fit[0].one_step_vaf, 95.0);
}

TEST(Arx, ModelFileFormPredictsExactlyAsTheArxPredictor) {
  const ArxSystem sys;
  const Experiment ex = sys.Simulate(3000, 2, 0.2);
  IdentifyOptions o;
  o.okid.markov_parameters = 4;
  const StateSpaceModel m = IdentifyArxModel({ex}, 0.01, {"u0", "u1"}, {"y0", "y1"}, o);
  ASSERT_EQ(m.order, 8);
  const Eigen::MatrixXd yh = PredictOneStep(m, ex.u, ex.y);
  // direct ARX prediction in scaled units, with data before the start at the operating point (0)
  const Eigen::MatrixXd us = m.input_scale.cwiseInverse().asDiagonal() * (ex.u.colwise() - m.input_offset);
  const Eigen::MatrixXd ys = m.output_scale.cwiseInverse().asDiagonal() * (ex.y.colwise() - m.output_offset);
  const Eigen::MatrixXd Bf = m.B - m.K * m.D;
  double worst = 0.0;
  for (Eigen::Index k = 0; k < ex.u.cols(); ++k) {
    Eigen::VectorXd p = m.D * us.col(k);
    for (int j = 1; j <= 4 && k - j >= 0; ++j)
      p += m.K.middleRows(2 * (j - 1), 2) * ys.col(k - j) + Bf.middleRows(2 * (j - 1), 2) * us.col(k - j);
    const Eigen::VectorXd raw = (m.output_scale.array() * p.array()).matrix() + m.output_offset;
    worst = std::max(worst, (raw - yh.col(k)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-10);
  // the realized A - K C is the block shift (nilpotent)
  Eigen::MatrixXd F = m.A - m.K * m.C, Fp = F;
  for (int i = 1; i < 4; ++i) Fp = Fp * F;
  EXPECT_LT(Fp.norm(), 1e-12);
}

TEST(Arx, BankHasOneModelPerOutput) {
  const ArxSystem sys;
  const Experiment ex = sys.Simulate(5000, 3, 0.05);
  IdentifyOptions o;
  o.okid.markov_parameters = 3;
  const Bank b = IdentifyArxBank({ex}, 0.01, {"u0", "u1"}, {"y0", "y1"}, o, {{"x.csv", 0.0, 50.0}});
  ASSERT_EQ(b.models.size(), 2u);
  for (int j = 0; j < 2; ++j) {
    EXPECT_EQ(b.models[j].outputs, std::vector<std::string>{j == 0 ? "y0" : "y1"});
    EXPECT_EQ(b.models[j].order, 3);
    EXPECT_EQ(b.models[j].method, "arx");
    EXPECT_EQ(b.models[j].source.size(), 1u);
    ValidateModel(b.models[j]);
  }
  o.okid.markov_parameters = 0;
  EXPECT_THROW(IdentifyArxModel({ex}, 0.01, {"u0", "u1"}, {"y0", "y1"}, o), OptionError);
}

}  // namespace
}  // namespace helisim::fdi
