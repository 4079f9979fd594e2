// `helisim baseline`: the Kalman-filter baseline bank of the seed paper's Table 5, from the simulator's
// own linearization at the scenario's hover trim (campaign/kalman_baseline.h).

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "campaign/kalman_baseline.h"
#include "fdi/io/model_io.h"
#include "logs/log_table.h"
#include "sim/scenario.h"
#include "tools/commands.h"

namespace helisim::tools {
namespace {

struct BaselineArgs {
  std::string scenario;
  std::string outputs;
  double error = 0.0;
  uint64_t error_seed = 1;
  std::string out;
};

int RunBaseline(const BaselineArgs& a) {
  const sim::Scenario s = sim::LoadScenario(a.scenario);
  const std::vector<std::string> outputs = logs::SplitNames(a.outputs);
  const fdi::Bank bank = campaign::KalmanBaselineBank(s, outputs, a.error, a.error_seed);
  fdi::WriteBankFile(bank, a.out);
  std::printf("%s: %zu model(s), method %s\n", a.out.c_str(), bank.models.size(),
              campaign::KalmanBaselineMethodName(a.error).c_str());
  for (const auto& m : bank.models) {
    std::printf("  %-8s dt %.3g s, order %d, predicted innovation std %.4g\n", m.outputs[0].c_str(), m.dt, m.order,
                m.innovation_covariance.size() ? std::sqrt(m.innovation_covariance(0, 0)) * m.output_scale[0] : 0.0);
  }
  return 0;
}

}  // namespace

void RegisterBaseline(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<BaselineArgs>();
  CLI::App* cmd = app.add_subcommand(
      "baseline",
      "Write the Kalman-filter baseline bank (seed paper Table 5): one steady-state Kalman predictor per channel "
      "from the simulator's linearization at the scenario's hover trim, with the true (or --error-perturbed) "
      "vehicle, turbulence and sensor noise parameters");
  cmd->add_option("scenario", args->scenario, "scenario YAML file")->required();
  cmd->add_option("--outputs", args->outputs, "comma-separated channels, e.g. gyro_x,acc_z,mag_y,gps_x")->required();
  cmd->add_option("--error", args->error,
                  "fraction by which every vehicle and noise parameter is off (0 = correctly tuned; 0.2 = the "
                  "paper's 20% error)");
  cmd->add_option("--error-seed", args->error_seed, "seed of the per-parameter signs of --error (default 1)");
  cmd->add_option("--out", args->out, "bank YAML file to write")->required();
  cmd->callback([args, &exit_code] { exit_code = RunBaseline(*args); });
}

}  // namespace helisim::tools
