// End-to-end check of issue 4 on the simulator's own 3211 flight data: fly the default scenario
// (sensors and the navigation filter in the loop) with seeds 1 and 2, identify the per-output bank
// of the six IMU channels on seed 1 and validate it on seed 2 through the built `helisim` binary.
//
// Thresholds (one-step-ahead VAF on seed 2) sit below the values measured with the default p = 20
// (docs/identification.md): gyro_x 97.6, gyro_y 94.4, gyro_z 94.8, acc_x 85.2, acc_y 95.3,
// acc_z 86.9 %. Before the order rule ignored the gap after the first Hankel singular value,
// gyro_z got order 1 and -140 %, which this test rejects.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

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
  // no output of the bank falls back to a first-order model (the pathology of the plain largest gap)
  EXPECT_EQ(id.out.find(": order 1 "), std::string::npos) << id.out;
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
