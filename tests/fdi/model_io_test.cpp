// Model and bank files: bit-identical round trip, strict reading with located errors.

#include "fdi/io/model_io.h"

#include <cmath>
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "fdi/errors.h"
#include "fdi/identify.h"
#include "fdi_test_util.h"

namespace helisim::fdi {
namespace {

StateSpaceModel SmallModel() {
  const auto sys = testing::RandomStableSystem(3, 2, 77);
  testing::Gaussian g(78);
  const Experiment e = testing::Simulate(sys, 3000, g, 0.1, 0.1, Eigen::VectorXd::Zero(6));
  Experiment raw = e;
  raw.u = (raw.u.array() * 3.0 + 10.0).matrix();  // an operating point and a scale to record
  raw.y.row(1) = raw.y.row(1) * 1e-3;
  IdentifyOptions o;
  o.okid.markov_parameters = 8;
  o.okid.order = 6;
  return IdentifyModel({raw}, 0.02, {"u_a", "u b", "u:c"}, {"y0", "y\"1"}, o, {{"a log.csv", 0.0, 59.98}});
}

TEST(ModelIo, RoundTripIsBitIdentical) {
  const StateSpaceModel m = SmallModel();
  const std::string text = ModelToYaml(m);
  const StateSpaceModel back = ModelFromYaml(text, "mem");
  EXPECT_EQ(ModelToYaml(back), text);
  // every double bit-identical
  EXPECT_TRUE((back.A.array() == m.A.array()).all());
  EXPECT_TRUE((back.K.array() == m.K.array()).all());
  EXPECT_TRUE((back.hankel_singular_values.array() == m.hankel_singular_values.array()).all());
  EXPECT_EQ(back.inputs, m.inputs);
  EXPECT_EQ(back.outputs, m.outputs);
  EXPECT_EQ(back.fit[1].k50_vaf, m.fit[1].k50_vaf);
  EXPECT_EQ(back.source[0].file, "a log.csv");
  EXPECT_EQ(back.source[0].to_s, 59.98);
  EXPECT_NE(text.find("observer: \"x[k+1] = A x[k] + B u[k] + K (y[k] - C x[k] - D u[k])\""), std::string::npos);

  Bank bank;
  bank.models = {m, back};
  const std::string btext = BankToYaml(bank);
  const Bank bback = BankFromYaml(btext, "mem");
  ASSERT_EQ(bback.models.size(), 2u);
  EXPECT_EQ(BankToYaml(bback), btext);

  const std::string path = ::testing::TempDir() + "/helisim_model_io_test.yaml";
  WriteModelFile(m, path);
  EXPECT_EQ(ModelToYaml(ReadModelFile(path)), text);
  EXPECT_EQ(ReadModelOrBankFile(path).models.size(), 1u);
  WriteBankFile(bank, path);
  EXPECT_EQ(ReadModelOrBankFile(path).models.size(), 2u);
  EXPECT_THROW(ReadModelFile(path), ModelFileError);  // a bank is not a model
  std::remove(path.c_str());
}

TEST(ModelIo, FormatDoubleIsShortestRoundTrip) {
  for (double v : {0.1, 1.0 / 3.0, -2.5e-300, 1e300, 5e-324, 123456789.0, -0.0}) {
    const std::string s = common::FormatDouble(v);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
  }
  EXPECT_EQ(common::FormatDouble(0.1), "0.1");
  EXPECT_EQ(common::FormatDouble(std::nan("")), ".nan");
}

void ExpectError(const std::string& text, const std::string& needle) {
  try {
    ModelFromYaml(text, "m.yaml");
    ADD_FAILURE() << "no error for " << needle;
  } catch (const ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("m.yaml:"), std::string::npos) << e.what();
  }
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

TEST(ModelIo, StrictReadingNamesKeyAndLine) {
  const std::string text = ModelToYaml(SmallModel());
  ExpectError(text + "extra_key: 1\n", "extra_key: unknown key");
  ExpectError(Replace(text, "markov_parameters: 8\n", ""), "(top level): missing required key 'markov_parameters'");
  ExpectError(Replace(text, "order: 6", "order: six"), "order = 'six': expected an integer");
  ExpectError(Replace(text, "dt: 0.02", "dt: -1"), "dt = '-1': must be > 0");
  ExpectError(Replace(text, "order: 6", "order: 5"), "A = a list: 6 rows, expected 5");
  ExpectError(Replace(text, "format_version: 1", "format_version: 2"), "not supported");
  ExpectError(Replace(text, "K (y[k]", "G (y[k]"), "unsupported observer convention");
  ExpectError(Replace(text, "input_scale: [", "input_scale: [0, "), "input_scale = a list: 4 entries, expected 3");
  ExpectError("A: [1, 2\n", "YAML syntax error");
  // a bad matrix entry names its row and column
  const auto a = text.find("A:\n  - [");
  ASSERT_NE(a, std::string::npos);
  std::string bad = text;
  bad.insert(a + 8, "x");
  ExpectError(bad, "A[0][0] = 'x");
  EXPECT_THROW(ReadModelFile("/nonexistent/model.yaml"), ModelFileError);
  EXPECT_THROW(BankFromYaml("format_version: 1\nmodels: []\n", "b.yaml"), ModelFileError);
}

// The identification record of --order auto (candidates, scores, reason) reads back bit-identical,
// and its keys are read as strictly as the rest.
TEST(ModelIo, IdentificationRecordRoundTripsAndIsStrict) {
  StateSpaceModel m = SmallModel();
  m.identification.decimation = 10;
  m.identification.rate_reason = "gps_x holds its samples";
  OrderSelection& s = m.identification.order_selection;
  s.rule = "smallest order within 2% of the best";
  s.holdout_fraction = 0.25;
  s.tolerance = 0.02;
  s.holdout_samples = 1234;
  s.best_order = 6;
  s.best_score = 0.125;
  s.chosen_order = 6;
  s.reason = "order 6 has the lowest score";
  s.candidates.push_back({5, 0.5, {50.0, 51.5}, 0.7, true});
  s.candidates.push_back({6, 0.125, {87.5, 88.0}, 0.6, true});
  s.candidates.push_back({7, std::nan(""), {}, 1.2, false});
  const std::string text = ModelToYaml(m);
  EXPECT_NE(text.find("identification:"), std::string::npos);
  EXPECT_NE(text.find("observer_gain: \"combined\""), std::string::npos);
  const StateSpaceModel back = ModelFromYaml(text, "mem");
  EXPECT_EQ(ModelToYaml(back), text);
  const OrderSelection& b = back.identification.order_selection;
  ASSERT_EQ(b.candidates.size(), 3u);
  EXPECT_EQ(b.candidates[1].holdout_vaf[1], 88.0);
  EXPECT_FALSE(b.candidates[2].usable);
  EXPECT_EQ(back.identification.decimation, 10);
  EXPECT_EQ(b.reason, s.reason);
  ExpectError(Replace(text, "observer_gain: \"combined\"", "observer_gain: \"both\""),
              "identification.observer_gain = 'both'");
  ExpectError(Replace(text, "chosen_order: 6", "chosen_order: x"), "chosen_order = 'x'");
  ExpectError(Replace(text, "rate_reason:", "rate_raison:"), "rate_raison: unknown key");
}

}  // namespace
}  // namespace helisim::fdi
