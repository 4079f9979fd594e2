// helisim fdi / calibrate / baseline as a user runs them: outputs, exit codes, bad inputs.
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/tools/cli_test_util.h"

namespace helisim::tools {
namespace {

using test_util::Sh;
using test_util::Slurp;
namespace fs = std::filesystem;

const std::string kSrc = HELISIM_SOURCE_DIR;

class FdiCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // one directory per process: ctest runs each test of this suite in a process of its own, in parallel
    dir_ = fs::temp_directory_path() / ("helisim_fdi_cli_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // one fault-free 40 s flight with the OKID bank's columns, navigation on the truth
    std::ofstream(dir_ / "flight.yaml")
        << "format_version: 1\nduration: 40\nseed: 31\nvehicle: " << kSrc
        << "/scenarios/vehicles/xcell60.yaml\n"
           "wind: {mean_speed: 3.0, mean_direction: 4.71238898, turbulence_enabled: 1, w20: 15.433}\n"
           "manoeuvres:\n  - {type: \"3211\", channel: ped, start: 20, amplitude: 0.030, unit_time: 0.4}\n"
           "navigation: {source: truth}\n";
    const auto r =
        Sh("run " + (dir_ / "flight.yaml").string() + " --out " + (dir_ / "flight").string() + " --no-plots");
    ASSERT_EQ(r.code, 0) << r.out;
    std::ofstream(dir_ / "faults.yaml") << "faults:\n  - {channel: gyro_z, type: drift, start: 21, offset: 0.08}\n"
                                        << "  - {channel: mag_x, type: stuck, start: 25, value: 0, duration: 5}\n";
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
  static std::string Bank() { return kSrc + "/scenarios/banks/okid.yaml"; }
  static std::string Thr() { return kSrc + "/scenarios/banks/okid.thresholds.yaml"; }
  static std::string Monitor() { return kSrc + "/scenarios/banks/monitor.yaml"; }
  static std::string Log() { return (dir_ / "flight" / "log.csv").string(); }
};
fs::path FdiCli::dir_;

TEST_F(FdiCli, InjectsFaultsIntoARecordedLogAndReportsThem) {
  const fs::path out = dir_ / "fdi1";
  const auto r = Sh("fdi " + Bank() + " " + Log() + " --thresholds " + Thr() + " --config " + Monitor() + " --inject " +
                    (dir_ / "faults.yaml").string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("fault drift on gyro_z at 21.00 s: detected after 0.00 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fault stuck on mag_x at 25.00 s: detected"), std::string::npos) << r.out;
  for (const char* f : {"log.csv", "events.csv", "summary.json", "fdi_gyro_z.png", "fdi_mag_x.png", "fdi_overview.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const std::string summary = Slurp(out / "summary.json");
  EXPECT_NE(summary.find("\"faults\": ["), std::string::npos);
  EXPECT_NE(summary.find("\"channel\": \"gyro_z\", \"type\": \"drift\", \"onset_s\": 21"), std::string::npos)
      << summary;
  EXPECT_NE(summary.find("\"envelope_source\": \"navigation estimate\""), std::string::npos);
  const std::string header = Slurp(out / "log.csv").substr(0, 4000);
  for (const char* col :
       {"res_gyro_z", "alarm_gyro_z", "res_gyro_z.flat", "fault_gyro_z", "fault_mag_x", "fdi_envelope"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
  // a non-empty output directory is refused without --force
  const auto again = Sh("fdi " + Bank() + " " + Log() + " --thresholds " + Thr() + " --config " + Monitor() +
                        " --out " + out.string());
  EXPECT_EQ(again.code, 2) << again.out;
}

TEST_F(FdiCli, CalibratesThresholdsThatTheMonitorReads) {
  const fs::path thr = dir_ / "thr.yaml";
  const auto r = Sh("calibrate " + Bank() + " " + Log() + " --config " + Monitor() + " --false-alarm-rate 2 --out " +
                    thr.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("gyro_z.flat"), std::string::npos);
  EXPECT_NE(r.out.find("tail"), std::string::npos) << "40 s is far too little data for an empirical level at 2/h";
  const std::string text = Slurp(thr);
  EXPECT_NE(text.find("false_alarms_per_hour: 2"), std::string::npos) << text;
  const auto use = Sh("fdi " + Bank() + " " + Log() + " --thresholds " + thr.string() + " --config " + Monitor() +
                      " --no-plots --out " + (dir_ / "fdi2").string());
  EXPECT_EQ(use.code, 0) << use.out;
  // calibrated on this very log, with margin 1.2: no alarm on it
  EXPECT_NE(use.out.find("false alarms: 0"), std::string::npos) << use.out;
}

TEST_F(FdiCli, BadInputsExitTwoNamingTheProblem) {
  // no thresholds
  auto r = Sh("fdi " + Bank() + " " + Log() + " --out " + (dir_ / "bad1").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("no thresholds"), std::string::npos) << r.out;
  // thresholds calibrated with the .flat residuals, but no collapse_window in the configuration
  r = Sh("fdi " + Bank() + " " + Log() + " --thresholds " + Thr() + " --out " + (dir_ / "bad2").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find(".flat"), std::string::npos) << r.out;
  // a faults file with a wrong key: file, line and key path
  std::ofstream(dir_ / "badfaults.yaml") << "faults:\n  - {channel: gyro_z, type: drift, start: 21, ofset: 0.05}\n";
  r = Sh("fdi " + Bank() + " " + Log() + " --thresholds " + Thr() + " --config " + Monitor() + " --inject " +
         (dir_ / "badfaults.yaml").string() + " --out " + (dir_ / "bad3").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("badfaults.yaml:2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ofset"), std::string::npos) << r.out;
  // a log without the bank's columns
  std::ofstream(dir_ / "short.csv") << "t,u_col,u_lat,u_lon,u_ped,gyro_x\n0,0,0,0,0,0\n0.01,0,0,0,0,0\n";
  r = Sh("fdi " + Bank() + " " + (dir_ / "short.csv").string() + " --thresholds " + Thr() + " --config " + Monitor() +
         " --out " + (dir_ / "bad4").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("gyro_y"), std::string::npos) << r.out;
  // a NaN in a used column: file and line
  // file line 4 = data row 3: its u_col (the second field, an input of every model) becomes nan
  std::string csv = Slurp(Log());
  size_t pos = 0;
  for (int i = 0; i < 3; ++i) pos = csv.find('\n', pos) + 1;
  const size_t f1 = csv.find(',', pos) + 1;
  csv.replace(f1, csv.find(',', f1) - f1, "nan");
  std::ofstream(dir_ / "nan.csv") << csv;
  r = Sh("fdi " + Bank() + " " + (dir_ / "nan.csv").string() + " --thresholds " + Thr() + " --config " + Monitor() +
         " --out " + (dir_ / "bad5").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("nan.csv:4"), std::string::npos) << r.out;
  // calibrate: a bad rate
  r = Sh("calibrate " + Bank() + " " + Log() + " --false-alarm-rate 0 --out " + (dir_ / "x.yaml").string());
  EXPECT_EQ(r.code, 2);
  // baseline: an unknown channel
  r = Sh("baseline " + kSrc + "/scenarios/default.yaml --outputs gyro_w --out " + (dir_ / "k.yaml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("gyro_w"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace helisim::tools
