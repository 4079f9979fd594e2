// Preprocessing, the per-output bank, prediction/fit/whiteness tools and the user-error paths.

#include "fdi/identify.h"

#include <gtest/gtest.h>

#include "fdi/errors.h"
#include "fdi_test_util.h"

namespace helisim::fdi {
namespace {

using testing::Gaussian;
using testing::LinearSystem;

// raw = offset + scale * x for every channel, to check that the model file applies to raw data.
Experiment ToRaw(const Experiment& e) {
  Experiment r = e;
  r.u.row(0) = r.u.row(0) * 0.01 + Eigen::RowVectorXd::Constant(r.u.cols(), 0.5);  // e.g. a stick in [0,1]
  r.u.row(1) = r.u.row(1) * 100.0;
  r.y.row(0) = r.y.row(0) * 1e-3 + Eigen::RowVectorXd::Constant(r.y.cols(), -9.81);
  r.y.row(1) = r.y.row(1) * 1e3 + Eigen::RowVectorXd::Constant(r.y.cols(), 1000.0);
  return r;
}

TEST(Identify, ScalingIsRecordedAndTheModelAppliesToRawData) {
  const auto sys = testing::RandomStableSystem(3, 2, 91);
  Gaussian g(92);
  const Experiment raw = ToRaw(testing::Simulate(sys, 3000, g, 0.0, 0.0, Eigen::VectorXd::Zero(6)));
  IdentifyOptions o;
  o.okid.markov_parameters = 10;
  const StateSpaceModel m = IdentifyModel({raw}, 0.01, {"a", "b", "c"}, {"y0", "y1"}, o, {{"f.csv", 0, 29.99}});
  EXPECT_EQ(m.order, 6);
  EXPECT_NEAR(m.input_offset(0), raw.u.row(0).mean(), 1e-12);
  // the output offset is the mean corrected for consistency with the DC gain (small change)
  const double mean_y1 = raw.y.row(1).mean();
  EXPECT_NEAR(m.output_offset(1), mean_y1, 0.05 * m.output_scale(1));
  EXPECT_NE(m.output_offset(1), mean_y1);
  const Eigen::RowVectorXd dev0 = raw.y.row(1).array() - mean_y1;
  EXPECT_NEAR(m.output_scale(1), std::sqrt(dev0.squaredNorm() / 3000.0), 1e-9);
  const Eigen::RowVectorXd dev = raw.y.row(1).array() - m.output_offset(1);
  EXPECT_DOUBLE_EQ(m.output_max_deviation(1), dev.cwiseAbs().maxCoeff());
  // noise-free data: predictions on raw data are exact at every horizon after the warm-up
  ASSERT_EQ(m.fit.size(), 2u);
  for (const auto& f : m.fit) {
    EXPECT_GT(f.one_step_vaf, 99.9999);
    EXPECT_GT(f.k10_vaf, 99.9999);
    EXPECT_GT(f.k50_vaf, 99.9999);
  }
  const Eigen::MatrixXd p1 = PredictOneStep(m, raw.u, raw.y);
  const Eigen::MatrixXd k1 = PredictKStep(m, raw.u, raw.y, 1);
  EXPECT_TRUE((p1.array() == k1.array()).all());
  const Eigen::MatrixXd k7 = PredictKStep(m, raw.u, raw.y, 7);
  EXPECT_TRUE(std::isnan(k7(0, 5)));
  EXPECT_TRUE(std::isfinite(k7(0, 6)));
  EXPECT_EQ(FitWarmup(m, 7), 17);
  // after the observer's start-up transient the 7-step predictions are exact, per output
  for (int i = 0; i < 2; ++i) {
    const Eigen::RowVectorXd err = k7.row(i).tail(2500) - raw.y.row(i).tail(2500);
    EXPECT_LT(err.cwiseAbs().maxCoeff(), 1e-6 * m.output_scale(i)) << i;
  }
}

TEST(Identify, OffsetWindowUsesTheFirstSeconds) {
  const auto sys = testing::RandomStableSystem(3, 2, 93);
  Gaussian g(94);
  const Experiment raw = ToRaw(testing::Simulate(sys, 2000, g, 0.0, 0.0, Eigen::VectorXd::Zero(6)));
  const ChannelScaling s = ComputeScaling({raw}, 0.01, 1.0, {"a", "b", "c"});
  EXPECT_NEAR(s.input_offset(1), raw.u.row(1).head(100).mean(), 1e-12);
  EXPECT_NEAR(s.output_offset(0), raw.y.row(0).head(100).mean(), 1e-12);
}

TEST(Identify, PerOutputBankHasOneModelPerOutputDrivenByAllInputs) {
  const auto sys = testing::RandomStableSystem(3, 2, 95);
  Gaussian g(96);
  const Experiment raw = testing::Simulate(sys, 4000, g, 0.0, 0.0, Eigen::VectorXd::Zero(6));
  IdentifyOptions o;
  o.okid.markov_parameters = 12;  // q p = 12 > n = 6 for a single output
  const Bank b = IdentifyBank({raw}, 0.01, {"a", "b", "c"}, {"y0", "y1"}, o);
  ASSERT_EQ(b.models.size(), 2u);
  for (int j = 0; j < 2; ++j) {
    const auto& m = b.models[j];
    EXPECT_EQ(m.outputs, std::vector<std::string>{j == 0 ? "y0" : "y1"});
    EXPECT_EQ(m.inputs.size(), 3u);
    EXPECT_EQ(m.B.cols(), 3);
    EXPECT_EQ(m.C.rows(), 1);
    EXPECT_LE(m.order, 6);
    EXPECT_GT(m.fit[0].one_step_vaf, 99.999);
    // its Markov parameters equal row j of the MIMO system's
    LinearSystem id{m.A, m.B, m.C, m.D};
    const auto Yi = testing::TrueMarkov(id, 30);
    const auto Yt = testing::TrueMarkov(sys, 30);
    for (int k = 0; k <= 30; ++k) {
      const Eigen::MatrixXd scaled = m.output_scale(0) * Yi[k] * m.input_scale.cwiseInverse().asDiagonal();
      EXPECT_LT((scaled - Yt[k].row(j)).norm(), 1e-7 * (1.0 + Yt[k].norm())) << j << " " << k;
    }
  }
}

template <class E>
void ExpectThrowWith(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected: " << needle;
  } catch (const E& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Identify, UserErrorsAreTypedAndNamed) {
  const auto sys = testing::RandomStableSystem(3, 2, 97);
  Gaussian g(98);
  Experiment e = testing::Simulate(sys, 500, g, 0.1, 0.1, Eigen::VectorXd::Zero(6));
  IdentifyOptions o;
  o.okid.markov_parameters = 10;
  const std::vector<std::string> in{"u_col", "u_lat", "u_ped"}, out{"y0", "y1"};
  // an input that never moved
  Experiment c = e;
  c.u.row(2).setConstant(0.25);
  ExpectThrowWith<ConstantInputError>([&] { IdentifyModel({c}, 0.01, in, out, o); }, "input 'u_ped' never moved");
  try {
    IdentifyModel({c}, 0.01, in, out, o);
  } catch (const ConstantInputError& err) {
    EXPECT_EQ(err.input, "u_ped");
  }
  // two inputs that move together
  Experiment d = e;
  d.u.row(1) = 2.0 * d.u.row(0);
  ExpectThrowWith<ConstantInputError>([&] { IdentifyModel({d}, 0.01, in, out, o); }, "linearly dependent");
  // too few samples for p: 50 rows for r = 3 + 5 * 10 = 53 unknowns
  Experiment s{e.u.leftCols(60), e.y.leftCols(60)};
  ExpectThrowWith<TooFewSamplesError>([&] { IdentifyModel({s}, 0.01, in, out, o); }, "53 unknowns");
  Experiment tiny{e.u.leftCols(8), e.y.leftCols(8)};
  ExpectThrowWith<TooFewSamplesError>(
      [&] {
        IdentifyModel({e, tiny}, 0.01, in, out, o);
      },
      "experiment 1 has 8 samples, not more than p = 10");
  // option errors
  IdentifyOptions bad = o;
  bad.okid.markov_parameters = 0;
  EXPECT_THROW(IdentifyModel({e}, 0.01, in, out, bad), OptionError);
  bad = o;
  bad.okid.order = 25;  // > p q = 20
  ExpectThrowWith<OptionError>([&] { IdentifyModel({e}, 0.01, in, out, bad); }, "exceeds p q = 20");
  // all are InputErrors (exit code 2)
  EXPECT_THROW(IdentifyModel({c}, 0.01, in, out, o), InputError);
}

TEST(Identify, WhitenessTestSeparatesWhiteFromColoured) {
  Gaussian g(99);
  Eigen::VectorXd w(5000), ar(5000);
  double x = 0;
  for (int i = 0; i < 5000; ++i) {
    w(i) = g();
    x = 0.5 * x + g();
    ar(i) = x;
  }
  const WhitenessResult a = ResidualWhiteness(w, 20);
  EXPECT_TRUE(a.white);
  EXPECT_GE(a.fraction_inside, 0.85);
  EXPECT_NEAR(a.bound, 1.96 / std::sqrt(5000.0), 1e-15);
  const WhitenessResult b = ResidualWhiteness(ar, 20);
  EXPECT_FALSE(b.white);
  EXPECT_NEAR(b.autocorrelation[0], 0.5, 0.05);
  EXPECT_NEAR(b.autocorrelation[1], 0.25, 0.05);
  // chi-square quantiles (tables): 31.410 (20 dof), 18.307 (10 dof), 3.841 (1 dof, coarse)
  EXPECT_NEAR(ChiSquareQuantile(0.95, 20), 31.410, 0.05);
  EXPECT_NEAR(ChiSquareQuantile(0.95, 10), 18.307, 0.05);
  EXPECT_NEAR(ChiSquareQuantile(0.95, 1), 3.841, 0.1);
  EXPECT_THROW(ResidualWhiteness(w.head(10), 20), std::invalid_argument);
}

TEST(Identify, VafDefinition) {
  Eigen::MatrixXd y(1, 4), yh(1, 4);
  y << 1, 2, 3, 4;
  yh << 1, 2, 3, 4;
  EXPECT_DOUBLE_EQ(VarianceAccountedFor(y, yh)(0), 100.0);
  yh << 2, 3, 4, 5;  // constant offset: VAF ignores the mean error
  EXPECT_DOUBLE_EQ(VarianceAccountedFor(y, yh)(0), 100.0);
  yh << 2.5, 2.5, 2.5, 2.5;
  EXPECT_DOUBLE_EQ(VarianceAccountedFor(y, yh)(0), 0.0);
}

}  // namespace
}  // namespace helisim::fdi
