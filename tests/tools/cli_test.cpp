// The `helisim` command line as a user runs it: outputs of `run`, refusal of a non-empty output
// directory, `check`, and exit code 2 with a clear message for bad input.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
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

const std::string kDefault = std::string(HELISIM_SOURCE_DIR) + "/scenarios/default.yaml";

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("helisim_cli_" + std::to_string(::getpid()) + "_" +
                                        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace

TEST_F(Cli, RunWritesLogSummaryResolvedScenarioAndPlots) {
  const Result r = Sh("run " + kDefault + " --out " + dir_.string() + " --duration 22 --seed 3");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("status: completed"), std::string::npos) << r.out;
  for (const char* f : {"log.csv", "summary.json", "events.csv", "scenario.resolved.yaml", "inputs.png",
                        "velocities.png", "attitude.png", "position.png", "sensors_imu.png", "sensors_mag.png",
                        "sensors_gps.png", "sensors_other.png", "navigation.png"})
    EXPECT_TRUE(fs::exists(dir_ / f)) << f;
  const std::string summary = Slurp(dir_ / "summary.json");
  for (const char* key :
       {"\"format_version\"", "\"helisim_version\"", "\"status\": \"completed\"", "\"status_time_s\"",
        "\"status_reason\"", "\"duration_s\": 22", "\"wall_s\"", "\"real_time_factor\"", "\"integrator\"", "\"steps\"",
        "\"rhs_evals\"", "\"error_test_failures\"", "\"restarts\"", "\"seed\": 3"})
    EXPECT_NE(summary.find(key), std::string::npos) << key << "\n" << summary;
  std::ifstream log(dir_ / "log.csv");
  std::string header;
  std::getline(log, header);
  EXPECT_EQ(header,
            "t,u_col,u_lat,u_lon,u_ped,pos_x,pos_y,pos_z,vel_x,vel_y,vel_z,roll,pitch,yaw,p,q,r,a1,b1,omega_rotor,"
            "wind_x,wind_y,wind_z,gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z,gps_x,gps_y,gps_z,"
            "gps_vx,gps_vy,gps_vz,sonar,rpm,baro_alt,gps_new,mag_new,baro_new,sonar_new,est_roll,est_pitch,est_yaw,"
            "est_vel_x,est_vel_y,est_vel_z,est_pos_x,est_pos_y,est_pos_z");
  size_t rows = 0;
  std::string line;
  while (std::getline(log, line)) ++rows;
  EXPECT_EQ(rows, 2201u);  // t = 0 .. 22 s at 100 Hz
  EXPECT_NE(Slurp(dir_ / "scenario.resolved.yaml").find("seed: 3"), std::string::npos);
}

TEST_F(Cli, NoLogNoPlotsAndTheNonEmptyDirectoryRule) {
  Result r = Sh("run " + kDefault + " --out " + dir_.string() + " --duration 1 --no-log --no-plots");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "log.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "inputs.png"));
  EXPECT_TRUE(fs::exists(dir_ / "summary.json"));
  r = Sh("run " + kDefault + " --out " + dir_.string() + " --duration 1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("not empty (use --force"), std::string::npos) << r.out;
  r = Sh("run " + kDefault + " --out " + dir_.string() + " --duration 1 --force --no-plots");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(dir_ / "log.csv"));
}

TEST_F(Cli, CheckAcceptsTheDefaultAndRejectsABadFileWithExitCode2) {
  Result r = Sh("check " + kDefault);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("valid scenario"), std::string::npos) << r.out;
  fs::create_directories(dir_);
  std::ofstream(dir_ / "bad.yaml") << "duration: 10\nwind:\n  w20: -1\n";
  r = Sh("check " + (dir_ / "bad.yaml").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("bad.yaml:3:8: wind.w20 = '-1': Violated constraint: 0 <= w20 <= 50 m/s"), std::string::npos)
      << r.out;
  // a bad scenario writes nothing
  r = Sh("run " + (dir_ / "bad.yaml").string() + " --out " + (dir_ / "out").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(Cli, UsageErrorsExitWith2AndHelpWith0) {
  EXPECT_EQ(Sh("run").code, 2);
  EXPECT_EQ(Sh("frobnicate").code, 2);
  const Result h = Sh("--help");
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("run"), std::string::npos);
  EXPECT_NE(h.out.find("check"), std::string::npos);
  const Result v = Sh("run --help");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("--no-log"), std::string::npos);
}

TEST_F(Cli, CrashIsAnOutcomeWithExitCode0) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "crash.yaml")
      << "duration: 10\nvehicle: " << HELISIM_SOURCE_DIR
      << "/scenarios/vehicles/xcell60.yaml\ninitial: {altitude: 3}\n"
         "manoeuvres:\n  - {type: doublet, channel: col, start: 0.5, amplitude: -0.4, unit_time: 4}\n";
  const Result r = Sh("run " + (dir_ / "crash.yaml").string() + " --out " + (dir_ / "o").string() + " --no-plots");
  EXPECT_EQ(r.code, 0) << r.out;
  const std::string summary = Slurp(dir_ / "o" / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"crashed\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("hard touchdown"), std::string::npos) << summary;
  EXPECT_NE(Slurp(dir_ / "o" / "events.csv").find("touchdown"), std::string::npos);
}

// Flies the default scenario in the background, sends `signal` (kill's name for it) after 1.5 s, and
// checks the exit code, the status and that the log holds what was flown, in whole rows only.
static void ExpectSignalEndsTheRunInterrupted(const fs::path& dir, const std::string& signal, int exit_code) {
  fs::create_directories(dir);
  const std::string out = (dir / "o").string();
  // a background job of a non-interactive shell starts with SIGINT ignored; helisim installs its own
  const std::string cmd = "sh -c '" + std::string(HELISIM_BINARY) + " run " + kDefault + " --out " + out +
                          " --duration 100000 --no-plots > /dev/null 2>&1 & pid=$!; sleep 1.5; kill -" + signal +
                          " $pid; wait $pid; echo rc=$?'";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[256] = {0};
  std::string text;
  while (fgets(buf, sizeof(buf), p)) text += buf;
  pclose(p);
  EXPECT_NE(text.find("rc=" + std::to_string(exit_code)), std::string::npos) << text;
  const std::string summary = Slurp(fs::path(out) / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"interrupted\""), std::string::npos) << summary;
  std::ifstream log(fs::path(out) / "log.csv");
  std::string line, last;
  size_t rows = 0;
  while (std::getline(log, line)) {
    ++rows;
    last = line;
  }
  EXPECT_GT(rows, 100u);
  EXPECT_EQ(std::count(last.begin(), last.end(), ','), 53) << last;
}

TEST_F(Cli, CtrlCEndsTheRunWithWhatWasFlownAndStatusInterrupted) {
  ExpectSignalEndsTheRunInterrupted(dir_, "INT", 130);
}

// the scheduler's notice (Slurm, systemd) before SIGKILL
TEST_F(Cli, SigtermEndsTheRunLikeCtrlCWithExitCode143) {
  ExpectSignalEndsTheRunInterrupted(dir_ / "term", "TERM", 143);
}
