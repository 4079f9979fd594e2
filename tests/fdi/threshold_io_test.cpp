// Thresholds file: round trip and every bad-input path (file:line in the message).
// Also the model file's optional keys `method` and `innovation_covariance`, and the innovation
// covariance IdentifyModel fills.

#include "fdi/io/threshold_io.h"

#include <cstdio>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>

#include "fdi/identify.h"
#include "fdi/io/model_io.h"
#include "fdi_test_util.h"

namespace helisim::fdi {
namespace {

CalibrationReport SampleReport() {
  CalibrationReport r;
  r.hours = 2.5;
  r.runs = 10;
  r.options.false_alarms_per_hour = 0.5;
  r.options.margin = 1.25;
  r.options.min_tail_events = 4.0;
  r.channels.push_back({"gyro_x", 31.25, 25.0, "empirical", 1.01, 1.43, 40.1, 1, 0.4});
  r.channels.push_back({"acc \"z\"", 12.5, 10.0, "tail", 0.9, 0.2, 9.7, 0, 0.1 / 3.0});
  return r;
}

MonitorConfig SampleConfig() {
  MonitorConfig c;
  c.structure = BankStructure::kGeneralized;
  c.detector.type = DetectorType::kCusum;
  c.detector.persistence = 3;
  c.detector.cusum_drift = 0.75;
  c.detector.glr_window = 40;
  return c;
}

TEST(ThresholdIo, RoundTrip) {
  const std::string path = ::testing::TempDir() + "/helisim_thresholds_test.yaml";
  WriteThresholdFile(path, SampleReport(), SampleConfig());
  const ThresholdFile f = ReadThresholdFile(path);
  EXPECT_EQ(f.structure, BankStructure::kGeneralized);
  EXPECT_EQ(f.detector.type, DetectorType::kCusum);
  EXPECT_EQ(f.detector.persistence, 3);
  EXPECT_EQ(f.detector.cusum_drift, 0.75);
  EXPECT_EQ(f.detector.glr_window, 40);
  EXPECT_EQ(f.report.hours, 2.5);
  EXPECT_EQ(f.report.runs, 10);
  EXPECT_EQ(f.report.options.false_alarms_per_hour, 0.5);
  EXPECT_EQ(f.report.options.margin, 1.25);
  EXPECT_EQ(f.report.options.min_tail_events, 4.0);
  ASSERT_EQ(f.report.channels.size(), 2u);
  const auto& c = f.report.channels[1];
  EXPECT_EQ(c.channel, "acc \"z\"");
  EXPECT_EQ(c.method, "tail");
  EXPECT_EQ(c.expected_per_hour, 0.1 / 3.0);  // bit-identical
  EXPECT_EQ(c.crossings_at_threshold, 0);
  ASSERT_EQ(f.thresholds.size(), 2u);
  EXPECT_EQ(f.thresholds[0].channel, "gyro_x");
  EXPECT_EQ(f.thresholds[0].threshold, 31.25);
  EXPECT_EQ(f.thresholds[0].mean, 1.01);
  EXPECT_EQ(f.thresholds[0].stddev, 1.43);
  // write -> read -> write is identical
  EXPECT_EQ(ThresholdsToYaml(f.report, SampleConfig()), ThresholdsToYaml(SampleReport(), SampleConfig()));
  std::remove(path.c_str());
}

// Replaces the first occurrence of `from` in the written text and expects a located error naming `key`.
void ExpectError(const std::string& from, const std::string& to, const std::string& key) {
  std::string text = ThresholdsToYaml(SampleReport(), SampleConfig());
  const auto pos = text.find(from);
  ASSERT_NE(pos, std::string::npos) << from << "\n" << text;
  text.replace(pos, from.size(), to);
  try {
    ThresholdsFromYaml(text, "thr.yaml");
    FAIL() << "no error for " << from << " -> " << to;
  } catch (const ThresholdFileError& e) {
    const std::string msg = e.what();
    EXPECT_TRUE(std::regex_search(msg, std::regex("^thr\\.yaml:[0-9]+:[0-9]+: "))) << msg;
    EXPECT_NE(msg.find(key), std::string::npos) << msg;
    EXPECT_EQ(e.location().file, "thr.yaml") << msg;
    EXPECT_GT(e.location().line, 0) << msg;
  }
}

TEST(ThresholdIo, BadInputsAreLocatedErrors) {
  ExpectError("format_version: 1", "format_version: 2", "format_version");
  ExpectError("format_version: 1", "format_version: one", "format_version");
  ExpectError("structure: generalized", "structure: tree", "structure");
  ExpectError("structure: generalized", "structure: [a]", "structure");
  ExpectError("structure: generalized", "structure: generalized\nextra: 1", "extra");
  ExpectError("type: cusum", "type: magic", "detector.type");
  ExpectError("persistence: 3", "persistence: 0", "detector.persistence");
  ExpectError("persistence: 3", "persistence: 2.5", "detector.persistence");
  ExpectError("cusum_drift: 0.75", "cusum_drift: -1", "detector.cusum_drift");
  ExpectError("glr_window: 40", "glr_window: 0", "detector.glr_window");
  ExpectError("glr_window: 40", "glr_window: 40, colour: red", "detector.colour");
  ExpectError(", glr_window: 40", "", "detector: missing required key 'glr_window'");
  ExpectError("false_alarms_per_hour: 0.5", "false_alarms_per_hour: 0", "false_alarms_per_hour");
  ExpectError("margin: 1.25", "margin: 0.5", "margin");
  ExpectError("margin: 1.25", "margin: lots", "margin");
  ExpectError("min_tail_events: 4", "min_tail_events: -4", "min_tail_events");
  ExpectError("hours: 2.5", "hours: -1", "hours");
  ExpectError("runs: 10", "runs: -1", "runs");
  ExpectError("runs: 10\n", "", "(top level): missing required key 'runs'");
  ExpectError("threshold: 31.25", "threshold: -3", "channels[0].threshold");
  ExpectError("threshold: 31.25", "threshold: .nan", "channels[0].threshold");
  ExpectError("method: empirical", "method: guess", "channels[0].method");
  ExpectError("stddev: 1.43", "stddev: -1", "channels[0].stddev");
  ExpectError("mean: 1.01", "mean: .inf", "channels[0].mean");
  ExpectError("crossings_at_threshold: 1", "crossings_at_threshold: -1", "channels[0].crossings_at_threshold");
  ExpectError("crossings_at_threshold: 1", "crossings_at_threshold: 1, colour: 1", "channels[0].colour");
  ExpectError("expected_per_hour: 0.4", "expected_per_hour: x", "channels[0].expected_per_hour");
  ExpectError("level: 25, ", "", "channels[0]: missing required key 'level'");
  ExpectError("\"acc \\\"z\\\"\"", "\"gyro_x\"", "appears twice");
  ExpectError("channels:", "channels: []\nold:", "old");
  EXPECT_THROW(ThresholdsFromYaml("format_version: 1\nchannels: [", "thr.yaml"), ThresholdFileError);  // syntax
  EXPECT_THROW(ThresholdsFromYaml("- 1\n- 2\n", "thr.yaml"), ThresholdFileError);                      // not a mapping
  EXPECT_THROW(ReadThresholdFile("/nonexistent/thr.yaml"), ThresholdFileError);
  std::string text = ThresholdsToYaml(SampleReport(), SampleConfig());
  text.replace(text.find("min_tail_events: 4\n"), 19, "");
  EXPECT_EQ(ThresholdsFromYaml(text, "thr.yaml").report.options.min_tail_events, 5.0);  // optional
}

// A collapse residual's threshold carries the signal it was calibrated on; a .flat channel of a file
// written before the key was calibrated on the prediction error.
TEST(ThresholdIo, CollapseSignalRoundTripAndOldFiles) {
  CalibrationReport rep = SampleReport();
  rep.channels.push_back({"gyro_x.flat", 4.5, 3.75, "tail", 1.2, 0.6, 4.2, 0, 0.04});
  rep.channels.push_back({"gyro_y.flat", 4.5, 3.75, "tail", 1.2, 0.6, 4.2, 0, 0.04});
  MonitorConfig cfg = SampleConfig();
  ResidualSpec a{"gyro_x.flat", {"gyro_x"}, {}, 100};
  a.collapse = true;
  ResidualSpec b = a;
  b.channel = "gyro_y.flat";
  b.collapse_of = CollapseSignal::kPredictionError;
  cfg.residuals = {a, b};
  const std::string text = ThresholdsToYaml(rep, cfg);
  EXPECT_NE(text.find("collapse_of: increment"), std::string::npos) << text;
  EXPECT_NE(text.find("collapse_of: error"), std::string::npos) << text;
  const ThresholdFile f = ThresholdsFromYaml(text, "thr.yaml");
  ASSERT_EQ(f.thresholds.size(), 4u);
  EXPECT_FALSE(f.thresholds[0].collapse_of.has_value());
  EXPECT_EQ(f.thresholds[2].collapse_of, CollapseSignal::kIncrement);
  EXPECT_EQ(f.thresholds[3].collapse_of, CollapseSignal::kPredictionError);
  std::string one = text;  // a file with the key: a channel without it states nothing
  one.replace(one.find(", collapse_of: increment"), 24, "");
  EXPECT_FALSE(ThresholdsFromYaml(one, "thr.yaml").thresholds[2].collapse_of.has_value());
  std::string old = one;  // a file without the key at all predates it: .flat channels were on the error
  old.replace(old.find(", collapse_of: error"), 20, "");
  const ThresholdFile of = ThresholdsFromYaml(old, "thr.yaml");
  EXPECT_EQ(of.thresholds[2].collapse_of, CollapseSignal::kPredictionError);
  EXPECT_EQ(of.thresholds[3].collapse_of, CollapseSignal::kPredictionError);
  EXPECT_FALSE(of.thresholds[0].collapse_of.has_value());
  std::string bad = text;
  bad.replace(bad.find("collapse_of: increment"), 22, "collapse_of: variance");
  try {
    ThresholdsFromYaml(bad, "thr.yaml");
    FAIL();
  } catch (const ThresholdFileError& e) {
    EXPECT_NE(std::string(e.what()).find("channels[2].collapse_of"), std::string::npos) << e.what();
  }
}

StateSpaceModel IdentifiedModel() {
  const auto sys = testing::RandomStableSystem(2, 2, 31);
  testing::Gaussian g(32);
  const Experiment e = testing::Simulate(sys, 4000, g, 0.1, 0.1, Eigen::VectorXd::Zero(6));
  IdentifyOptions o;
  o.okid.markov_parameters = 8;
  o.okid.order = 6;
  return IdentifyModel({e}, 0.02, {"u0", "u1"}, {"y0", "y1"}, o);
}

TEST(ModelIoNewKeys, RoundTripAndOldFiles) {
  const StateSpaceModel m = IdentifiedModel();
  EXPECT_EQ(m.method, "okid");
  ASSERT_EQ(m.innovation_covariance.rows(), 2);
  const std::string text = ModelToYaml(m);
  EXPECT_NE(text.find("method: okid"), std::string::npos);
  const StateSpaceModel back = ModelFromYaml(text, "mem");
  EXPECT_TRUE((back.innovation_covariance.array() == m.innovation_covariance.array()).all());
  EXPECT_EQ(back.method, "okid");
  EXPECT_EQ(ModelToYaml(back), text);
  // an empty covariance and another method
  StateSpaceModel k = m;
  k.innovation_covariance.resize(0, 0);
  k.method = "kalman";
  const StateSpaceModel kb = ModelFromYaml(ModelToYaml(k), "mem");
  EXPECT_EQ(kb.innovation_covariance.size(), 0);
  EXPECT_EQ(kb.method, "kalman");
  // a file written before the keys existed
  std::string old = text;
  const auto a = old.find("method:");
  const auto b = old.find("fit:");
  old.erase(a, b - a);
  const StateSpaceModel ob = ModelFromYaml(old, "old.yaml");
  EXPECT_EQ(ob.method, "okid");
  EXPECT_EQ(ob.innovation_covariance.size(), 0);
  // strict
  std::string bad = text;
  bad.replace(bad.find("method: okid"), 12, "method: guess");
  EXPECT_THROW(ModelFromYaml(bad, "m.yaml"), ModelFileError);
  bad = text;
  const auto ic = bad.find("innovation_covariance:");
  bad.insert(bad.find('\n', bad.find("\n", ic) + 1) + 1, "  - [1, 2]\n");  // three rows
  try {
    ModelFromYaml(bad, "m.yaml");
    FAIL();
  } catch (const ModelFileError& e) {
    EXPECT_TRUE(
        std::regex_search(std::string(e.what()),
                          std::regex("^m\\.yaml:[0-9]+:[0-9]+: innovation_covariance = a list: 3 rows, expected 2")))
        << e.what();
  }
  bad = text;
  bad.replace(bad.find("method: okid"), 12, "method: okid\nmethods: arx");
  EXPECT_THROW(ModelFromYaml(bad, "m.yaml"), ModelFileError);
}

TEST(IdentifyModel, InnovationCovarianceIsTheOneStepErrorCovariance) {
  const auto sys = testing::RandomStableSystem(2, 2, 31);
  testing::Gaussian g(32);
  const Experiment e = testing::Simulate(sys, 4000, g, 0.1, 0.1, Eigen::VectorXd::Zero(6));
  const StateSpaceModel m = IdentifiedModel();
  const Eigen::Index first = FitWarmup(m, 1);
  const Eigen::MatrixXd err =
      (m.output_scale.cwiseInverse().asDiagonal() * (e.y - PredictOneStep(m, e.u, e.y))).rightCols(e.y.cols() - first);
  const Eigen::MatrixXd c = err.colwise() - err.rowwise().mean();
  const Eigen::MatrixXd S = c * c.transpose() / static_cast<double>(c.cols());
  EXPECT_LT((S - m.innovation_covariance).norm(), 1e-12 * S.norm());
  EXPECT_GT(m.innovation_covariance.llt().info() == Eigen::Success, 0);
  // and DefaultWeight uses it: 1 / (S_jj scale_j^2)
  EXPECT_NEAR(DefaultWeight(m, 1), 1.0 / (m.innovation_covariance(1, 1) * std::pow(m.output_scale(1), 2)), 1e-12);
}

}  // namespace
}  // namespace helisim::fdi
