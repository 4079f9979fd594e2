// End-to-end check of issue 4 on the simulator's own 3211 flight data: fly the default scenario
// (sensors and the navigation filter in the loop) with seeds 1 and 2, identify the per-output bank
// of the six IMU channels on seed 1 and validate it on seed 2 through the built `helisim` binary.
//
// Thresholds (one-step-ahead VAF on seed 2) sit below the values measured with the defaults (p = 20,
// combined realization, --order auto by held-out prediction error; docs/identification.md):
// gyro_x 98.1, gyro_y 96.2, gyro_z 95.4, acc_x 85.7, acc_y 97.1, acc_z 86.9 %. (Before issue 14 the
// order came from the largest Hankel gap, which once gave gyro_z order 1 and -140 %; with the
// combined realization order 1 is a good model for acc_y and acc_z, so the order itself is not
// asserted.)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/tools/cli_test_util.h"

namespace fs = std::filesystem;
namespace test_util = helisim::tools::test_util;

namespace {

using test_util::Result;
using test_util::Sh;
using test_util::Slurp;

// Value of `key` in the JSON object of output `name` written by `helisim validate --json`.
double OutputValue(const std::string& json, const std::string& name, const std::string& key) {
  const std::size_t at = json.find("\"name\": \"" + name + "\"");
  if (at == std::string::npos) return std::nan("");
  const std::size_t k = json.find("\"" + key + "\": ", at);
  if (k == std::string::npos) return std::nan("");
  return std::strtod(json.c_str() + k + key.size() + 4, nullptr);
}

const std::string kDefault = std::string(HELISIM_SOURCE_DIR) + "/scenarios/default.yaml";

class SimIdentify : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("helisim_simid_" + std::to_string(::getpid()) + "_" +
                                        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace

TEST_F(SimIdentify, PerOutputBankPredictsTheImuOnFreshFlightData) {
  for (int seed : {1, 2}) {
    const Result r = Sh("run " + kDefault + " --out " + (dir_ / ("s" + std::to_string(seed))).string() +
                        " --duration 200 --no-plots --seed " + std::to_string(seed));
    ASSERT_EQ(r.code, 0) << r.out;
    ASSERT_NE(r.out.find("status: completed"), std::string::npos) << r.out;
  }
  const std::string bank = (dir_ / "bank.yaml").string();
  const Result id = Sh("identify " + (dir_ / "s1" / "log.csv").string() +
                       " --inputs u_col,u_lat,u_lon,u_ped --outputs gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z"
                       " --per-output --out " +
                       bank);
  ASSERT_EQ(id.code, 0) << id.out;
  const std::string json = (dir_ / "validation.json").string();
  const Result v = Sh("validate " + bank + " " + (dir_ / "s2" / "log.csv").string() + " --json " + json);
  ASSERT_EQ(v.code, 0) << v.out;
  const std::string js = Slurp(json);
  const std::map<std::string, double> one_step_min = {{"gyro_x", 95.0}, {"gyro_y", 90.0}, {"gyro_z", 90.0},
                                                      {"acc_x", 75.0},  {"acc_y", 90.0},  {"acc_z", 80.0}};
  for (const auto& [name, lo] : one_step_min) {
    const double vaf = OutputValue(js, name, "one_step_vaf");
    EXPECT_GT(vaf, lo) << name << "\n" << v.out;
    EXPECT_LT(vaf, 100.0) << name;
  }
  // gyro_x (roll rate, well damped in the loop) keeps its fit over 10 and 50 steps
  EXPECT_GT(OutputValue(js, "gyro_x", "k10_vaf"), 80.0) << v.out;
  EXPECT_GT(OutputValue(js, "gyro_x", "k50_vaf"), 80.0) << v.out;
}

// Issue 14 on short flights of the default scenario (100 s: the first four 3211s), identified on seeds
// 141 and 142 together and validated on seed 143 (seeds used nowhere else in the tests): with the
// default settings (combined realization, --order auto by held-out prediction error), one model on
// the six IMU channels reaches, per channel, ARX's one-step VAF (the same six outputs, p = 20) minus 2
// points; the per-output bank reaches ARX's per-output bank minus 3 points; no automatic model is
// below 50% one step ahead on the gyros and acc_y.
TEST_F(SimIdentify, AutomaticOrderModelsMatchArxOnFreshFlightData) {
  for (int seed : {141, 142, 143}) {
    const Result r = Sh("run " + kDefault + " --out " + (dir_ / ("s" + std::to_string(seed))).string() +
                        " --duration 100 --no-plots --seed " + std::to_string(seed));
    ASSERT_EQ(r.code, 0) << r.out;
  }
  const std::string logs = (dir_ / "s141" / "log.csv").string() + " " + (dir_ / "s142" / "log.csv").string();
  const std::string io = " --inputs u_col,u_lat,u_lon,u_ped --outputs gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z";
  const std::vector<std::string> outputs = {"gyro_x", "gyro_y", "gyro_z", "acc_x", "acc_y", "acc_z"};
  // one-step VAF per output on seed 143 of the model identified with `options`
  auto fresh_vaf = [&](const std::string& name, const std::string& options, std::string* printed) {
    const std::string model = (dir_ / (name + ".yaml")).string();
    const Result id = Sh("identify " + logs + io + options + " --out " + model);
    EXPECT_EQ(id.code, 0) << id.out;
    if (printed) *printed = id.out;
    const std::string json = (dir_ / (name + ".json")).string();
    const Result v = Sh("validate " + model + " " + (dir_ / "s143" / "log.csv").string() + " --json " + json);
    EXPECT_EQ(v.code, 0) << v.out;
    std::map<std::string, double> vaf;
    const std::string js = Slurp(json);
    for (const auto& o : outputs) vaf[o] = OutputValue(js, o, "one_step_vaf");
    return vaf;
  };
  std::string printed;
  const auto full = fresh_vaf("full", "", &printed);
  // identify prints the order table of --order auto
  EXPECT_NE(printed.find("order choice:"), std::string::npos) << printed;
  EXPECT_NE(printed.find("<- chosen"), std::string::npos) << printed;
  const auto full_arx = fresh_vaf("full_arx", " --method arx", nullptr);
  const auto bank = fresh_vaf("bank", " --per-output", nullptr);
  const auto bank_arx = fresh_vaf("bank_arx", " --per-output --method arx", nullptr);
  for (const auto& o : outputs) {
    std::cout << o << ": six-output model " << full.at(o) << "% (ARX " << full_arx.at(o) << "%), bank " << bank.at(o)
              << "% (ARX " << bank_arx.at(o) << "%)\n";
    EXPECT_GT(full.at(o), full_arx.at(o) - 2.0) << o << "\n" << printed;
    EXPECT_GT(bank.at(o), bank_arx.at(o) - 3.0) << o;
    if (o.rfind("gyro_", 0) == 0 || o == "acc_y") {
      EXPECT_GT(full.at(o), 50.0) << o;
      EXPECT_GT(bank.at(o), 50.0) << o;
    }
  }

  // A model that predicts its own data worse than their mean (the seed paper's separate gain fit at
  // order 2 on this closed loop) is an error naming the outputs and what to try; nothing is written
  // unless --keep-poor-fit.
  const std::string poor = (dir_ / "poor.yaml").string();
  const Result bad = Sh("identify " + logs + io + " --order 2 --observer-gain separate --out " + poor);
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("worse than their mean"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("gyro_x"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("--observer-gain combined"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(poor));
  const Result kept = Sh("identify " + logs + io + " --order 2 --observer-gain separate --keep-poor-fit --out " + poor);
  EXPECT_EQ(kept.code, 0) << kept.out;
  EXPECT_TRUE(fs::exists(poor));

  // The 10 Hz GPS on the 100 Hz log is identified at its own rate, on its fresh rows, unasked.
  const std::string gps = (dir_ / "gps.yaml").string();
  const Result g = Sh("identify " + logs + " --inputs u_col,u_lat,u_lon,u_ped --outputs gps_x --out " + gps);
  ASSERT_EQ(g.code, 0) << g.out;
  EXPECT_NE(g.out.find("identified every 10 rows (dt = 0.1 s)"), std::string::npos) << g.out;
  EXPECT_NE(g.out.find("gps_new"), std::string::npos) << g.out;
  const Result gv = Sh("validate " + gps + " " + (dir_ / "s143" / "log.csv").string());
  EXPECT_EQ(gv.code, 0) << gv.out;
  EXPECT_NE(gv.out.find("scored every 10 rows, on its fresh samples only"), std::string::npos) << gv.out;
}
