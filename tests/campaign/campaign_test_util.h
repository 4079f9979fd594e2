#pragma once
// Shared by the campaign tests: a scratch directory with a small bank, a short base scenario with an
// fdi: section, and campaign files written from text.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <unistd.h>

#include "common/controls.h"
#include "fdi/io/model_io.h"
#include "fdi/model.h"

namespace helisim::campaign::test_util {

/// A bank of zero-order predictors (y^ = output offset) for `outputs`: residual R = ((y - offset) /
/// scale)^2. Crude, but it detects stuck-at-zero and drift faults, and costs nothing.
inline fdi::Bank ZeroOrderBank(const std::vector<std::string>& outputs, const std::vector<double>& offsets,
                               const std::vector<double>& scales) {
  fdi::Bank bank;
  for (size_t j = 0; j < outputs.size(); ++j) {
    fdi::StateSpaceModel m;
    m.dt = 0.01;
    m.inputs = {common::kControlNames.begin(), common::kControlNames.end()};
    m.outputs = {outputs[j]};
    m.order = 1;
    m.markov_parameters = 1;
    m.A = Eigen::MatrixXd::Zero(1, 1);
    m.B = Eigen::MatrixXd::Zero(1, 4);
    m.C = Eigen::MatrixXd::Zero(1, 1);
    m.D = Eigen::MatrixXd::Zero(1, 4);
    m.K = Eigen::MatrixXd::Zero(1, 1);
    m.input_offset = Eigen::VectorXd::Zero(4);
    m.input_scale = Eigen::VectorXd::Ones(4);
    m.output_offset = Eigen::VectorXd::Constant(1, offsets[j]);
    m.output_scale = Eigen::VectorXd::Constant(1, scales[j]);
    m.output_max_deviation = Eigen::VectorXd::Constant(1, 5 * scales[j]);
    m.hankel_singular_values = Eigen::VectorXd::Ones(1);
    bank.models.push_back(m);
  }
  return bank;
}

struct Scratch {
  std::filesystem::path dir;
  explicit Scratch(const std::string& name) {
    dir = std::filesystem::temp_directory_path() / ("helisim_campaign_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    fdi::WriteBankFile(ZeroOrderBank({"gyro_x", "gyro_y", "gyro_z"}, {0, 0, 0}, {0.05, 0.05, 0.05}),
                       (dir / "bank.yaml").string());
    Write("base.yaml", std::string("format_version: 1\nname: campaign-test\nseed: 1\nduration: 4\n") +
                           "vehicle: " + HELISIM_SOURCE_DIR + "/scenarios/vehicles/xcell60.yaml\n" +
                           "wind: {mean_speed: 1.0, turbulence_enabled: 1, w20: 5}\n"
                           "navigation: {source: truth}\n"
                           "fdi: {bank: bank.yaml, warmup: 0.5, clear: 0.5}\n");
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
  std::string Path(const std::string& name) const { return (dir / name).string(); }
};

}  // namespace helisim::campaign::test_util
