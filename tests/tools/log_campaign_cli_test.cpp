// helisim campaign over recorded logs (campaign/log_campaign.h), on the RflyMAD fixtures of
// tests/data: the same runs.csv with --jobs 1, --jobs 2 and mpirun -np 2; resume after kill -9; an
// injected stuck fault found and named; a fault-free test set's false alarms counted; the labelled
// motor fault scored; bad windows refused with exit 2 naming the file, line and key.
#include <chrono>
#include <cmath>
#include <set>
#include <sstream>
#include <thread>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "campaign/campaign.h"
#include "campaign/runner.h"
#include "tests/shipped_data.h"
#include "tests/tools/cli_test_util.h"

namespace helisim::tools {
namespace {

namespace fs = std::filesystem;
using test_util::Sh;
using test_util::Slurp;

// One scratch folder per process (ctest runs each test in a process of its own, in parallel),
// removed when the process ends.
struct ScratchDir {
  std::string path = ::testing::TempDir() + "/helisim_log_campaign_" + std::to_string(getpid());
  ScratchDir() {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};
std::string Dir() {
  static const ScratchDir d;
  return d.path;
}

std::string Write(const std::string& name, const std::string& text) {
  const std::string p = Dir() + "/" + name;
  std::ofstream(p) << text;
  return p;
}

std::string Fixture(const std::string& f) { return test_data::FixtureDir() + "/rflymad-hil/" + f; }

// Lines 1-22; the windows start at line 9. `test` and `faults` replace the test windows and the
// fault matrix.
std::string Campaign(const std::string& test, const std::string& faults, const std::string& calibration,
                     const std::string& extra_logs = "") {
  return "format_version: 1\n"  // 1
         "name: logs\n"         // 2
         "seed: 5\n"            // 3
         "logs:\n"              // 4
         "  maps: " +
         test_data::MapsDir() +
         "\n"          // 5
         "  files:\n"  // 6
         "    tc1: {path: " +
         Fixture("TestCase_1_cut.ulg") +
         "}\n"  // 7
         "    tc3: {path: " +
         Fixture("TestCase_3_cut.ulg") +
         "}\n"                                                   // 8
         "  identification: [{log: tc1, from: 10, to: 14.5}]\n"  // 9
         "  calibration: [{log: tc1, from: 14.5, to: 18.8}]\n"   // 10
         "  test:\n" +
         test +  // 11..
         "  events: [{log: tc3, from: 15, to: 19.25, label: fault_motor1}]\n" + extra_logs +
         "identify: {inputs: [u_motor1, u_motor2, u_motor3, u_motor4], outputs: [gyro_x, gyro_y, gyro_z, acc_z]}\n"
         "monitor: " +
         std::string(HELISIM_SOURCE_DIR) + "/scenarios/banks/monitor.yaml\n" + faults + "calibration: " + calibration +
         "\n";
}

const std::string kTest =
    "    - {log: tc3, from: 10, to: 14.5}\n"
    "    - {log: tc3, from: 14.5, to: 18.8}\n";
const std::string kFaults =
    "faults:\n"
    "  channels: [gyro_x, acc_z]\n"
    "  types:\n"
    "    - {type: stuck}\n"
    "    - {type: multiplicative, magnitudes: [0.5]}\n"
    "  runs_per_cell: 3\n";
const std::string kCalibration = "{false_alarms_per_hour: 1, margin: 1.2}";

std::vector<campaign::RunRecord> Records(const std::string& file, const std::string& csv) {
  const campaign::Campaign c = campaign::LoadCampaign(file);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<campaign::RunRecord> out;
  while (std::getline(in, line)) out.push_back(campaign::ParseRunRow(c, line));
  return out;
}

class LogCampaignCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    file_ = Write("c.yaml", Campaign(kTest, kFaults, kCalibration));
    const auto r = Sh("campaign " + file_ + " --out " + Dir() + "/ref --jobs 1");
    ref_ok_ = r.code == 0;
    ref_out_ = r.out;
    ref_ = Slurp(Dir() + "/ref/runs.csv");
  }
  static std::string file_, ref_, ref_out_;
  static bool ref_ok_;
};
std::string LogCampaignCli::file_, LogCampaignCli::ref_, LogCampaignCli::ref_out_;
bool LogCampaignCli::ref_ok_ = false;

TEST_F(LogCampaignCli, WritesTheOutputsOfACampaign) {
  ASSERT_TRUE(ref_ok_) << ref_out_;
  // 2 fault-free (the test windows) + 2 channels x 2 cells x 3 + 1 labelled event
  EXPECT_EQ(test_util::CsvRows(ref_), 15);
  for (const char* f :
       {"tables.md", "tables.csv", "summary.json", "campaign.resolved.yaml", "roc.csv", "detection_probability.csv",
        "false_alarm_rate.csv", "detection_times.csv", "calibration_default.txt", "bank.yaml"})
    EXPECT_TRUE(fs::exists(Dir() + "/ref/" + f)) << f;
  const std::string header = ref_.substr(0, ref_.find('\n'));
  EXPECT_NE(header.find(",log_window,faults[0].start,"), std::string::npos) << header;
  // every fault onset inside its window, between warm-up and margin
  for (const auto& r : Records(file_, ref_)) {
    EXPECT_EQ(r.status, "completed") << r.status_reason;
    if (r.fault_channel.empty() || r.fault_type == "event") continue;
    const double onset = std::stod(r.values[1]);
    const bool first = r.values[0] == "tc3:10-14.5";
    EXPECT_TRUE(first || r.values[0] == "tc3:14.5-18.8") << r.values[0];
    EXPECT_GE(onset, first ? 11.0 : 15.5);
    EXPECT_LE(onset, first ? 13.5 : 17.8);
  }
}

TEST_F(LogCampaignCli, AnInjectedStuckFaultIsFoundAndNamed) {
  ASSERT_TRUE(ref_ok_) << ref_out_;
  int stuck = 0;
  for (const auto& r : Records(file_, ref_)) {
    if (r.fault_type != "stuck" || r.fault_channel != "gyro_x") continue;
    ++stuck;
    EXPECT_TRUE(r.detected) << "run " << r.run;
    EXPECT_EQ(r.isolated_channel.substr(0, 6), "gyro_x") << "run " << r.run;  // gyro_x or gyro_x.flat
    EXPECT_GE(r.detection_time_s, 0.0);
    EXPECT_LT(r.detection_time_s, 1.5);
  }
  EXPECT_EQ(stuck, 3);
}

TEST_F(LogCampaignCli, TheLabelledMotorFaultIsScored) {
  ASSERT_TRUE(ref_ok_) << ref_out_;
  int events = 0;
  for (const auto& r : Records(file_, ref_)) {
    if (r.fault_type != "event") continue;
    ++events;
    EXPECT_EQ(r.fault_channel, "fault_motor1");
    EXPECT_TRUE(r.detected) << r.status_reason;
    EXPECT_GT(r.detection_time_s, -0.2 - 1e-9);
    EXPECT_LT(r.detection_time_s, 0.5);
    EXPECT_FALSE(r.isolated_channel.empty());
    EXPECT_NE(r.status_reason.find("label fault_motor1 at 19.14"), std::string::npos) << r.status_reason;
  }
  EXPECT_EQ(events, 1);
  EXPECT_NE(Slurp(Dir() + "/ref/tables.md").find("## Labelled events in the logs"), std::string::npos);
}

TEST_F(LogCampaignCli, SameRunsCsvWithTwoJobsAndTwoRanks) {
  ASSERT_TRUE(ref_ok_) << ref_out_;
  const auto r2 = Sh("campaign " + file_ + " --out " + Dir() + "/j2 --jobs 2 --no-plots");
  ASSERT_EQ(r2.code, 0) << r2.out;
  EXPECT_EQ(Slurp(Dir() + "/j2/runs.csv"), ref_);
  ASSERT_EQ(std::system("command -v mpirun >/dev/null 2>&1"), 0) << "mpirun is needed for the rank comparison";
  const std::string cmd = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np 2 " +
                          std::string(HELISIM_BINARY) + " campaign " + file_ + " --out " + Dir() +
                          "/mpi --no-plots --quiet > " + Dir() + "/mpi.txt 2>&1";
  const int rc = std::system(cmd.c_str());
  ASSERT_EQ(WEXITSTATUS(rc), 0) << Slurp(Dir() + "/mpi.txt");
  EXPECT_EQ(Slurp(Dir() + "/mpi/runs.csv"), ref_);
  EXPECT_EQ(Slurp(Dir() + "/mpi/tables.csv"), Slurp(Dir() + "/ref/tables.csv"));
}

// A fault-free test set at a calibration meant to alarm (10^5 per hour): the alarms of its runs are
// counted per channel over the test hours, and the table's totals are the runs' sums.
TEST(LogCampaignFalseAlarms, AFaultFreeTestSetsFalseAlarmsAreCounted) {
  const std::string file =
      Write("fa.yaml", Campaign(kTest, "", "{false_alarms_per_hour: 100000, margin: 1.0, min_tail_events: 1}"));
  const auto r = Sh("campaign " + file + " --out " + Dir() + "/fa --no-plots");
  ASSERT_EQ(r.code, 0) << r.out;
  long alarms = 0;
  double seconds = 0;
  for (const auto& rec : Records(file, Slurp(Dir() + "/fa/runs.csv"))) {
    if (!rec.fault_channel.empty()) continue;
    alarms += rec.false_alarms;
    seconds += rec.duration_flown;
  }
  EXPECT_NEAR(seconds, 4.5 + 4.3, 0.02);  // the two test windows, one sample each side
  EXPECT_GT(alarms, 0);
  // false_alarm_rate.csv: per channel, hours = the test hours, alarms summing to the runs'
  std::istringstream in(Slurp(Dir() + "/fa/false_alarm_rate.csv"));
  std::string line;
  std::getline(in, line);
  long table = 0;
  int channels = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    ASSERT_GE(f.size(), 5u) << line;
    EXPECT_NEAR(std::stod(f[3]) * 3600.0, seconds, 1e-6) << line;
    table += std::stol(f[4]);
    ++channels;
  }
  EXPECT_EQ(channels, 4);  // one residual per output of the bank
  EXPECT_EQ(table, alarms);
}

TEST(LogCampaignResume, ResumeAfterKill9FinishesWithNothingLostOrTwice) {
  std::string faults = kFaults;
  faults.replace(faults.find("runs_per_cell: 3"), 16, "runs_per_cell: 40");
  const std::string file = Write("long.yaml", Campaign(kTest, faults, kCalibration));
  const auto ref = Sh("campaign " + file + " --out " + Dir() + "/long_ref --jobs 2 --no-plots");
  ASSERT_EQ(ref.code, 0) << ref.out;
  const std::string out = Dir() + "/killed";
  const pid_t pid = test_util::Spawn({HELISIM_BINARY, "campaign", file, "--out", out, "--jobs", "1", "--no-plots"});
  const long rows = test_util::WaitForJournalRuns(out, 10);
  kill(pid, SIGKILL);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_GE(rows, 10);
  ASSERT_FALSE(fs::exists(out + "/runs.csv")) << "finished before the kill; nothing to test";
  const auto r = Sh("campaign " + file + " --out " + out + " --resume --jobs 2 --no-plots");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(Slurp(out + "/runs.csv"), Slurp(Dir() + "/long_ref/runs.csv"));
  std::istringstream j(Slurp(out + "/journal.csv"));
  std::string line;
  std::set<long> seen;
  int n = 0;
  while (std::getline(j, line))
    if (++n > 2) EXPECT_TRUE(seen.insert(std::stol(line)).second) << "twice: " << line;
  EXPECT_EQ(static_cast<long>(seen.size()), test_util::CsvRows(Slurp(Dir() + "/long_ref/runs.csv")));
}

// Bad windows: exit 2, the campaign file's line and the key.
void ExpectRefused(const std::string& name, const std::string& text, const std::string& line_key,
                   const std::string& what) {
  const std::string file = Write(name, text);
  const auto r = Sh("campaign " + file + " --out " + Dir() + "/" + name + ".out");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(file + ":" + line_key), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(what), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(Dir() + "/" + name + ".out/journal.csv"));
}

TEST(LogCampaignBadInput, ATestWindowOutsideItsLog) {
  ExpectRefused("outside.yaml", Campaign("    - {log: tc3, from: 12, to: 40}\n", kFaults, kCalibration),
                "12:", "logs.test[0].to = 40: Violated constraint: inside the log 'tc3'");
}

TEST(LogCampaignBadInput, ALogWithoutTheBanksChannels) {
  const std::string alfa = "    alfa: {path: " + test_data::FixtureDir() + "/alfa}\n";
  std::string text = Campaign("    - {log: alfa, from: 20, to: 40}\n", kFaults, kCalibration);
  text.insert(text.find("  identification:"), alfa);  // line 9
  ExpectRefused("channels.yaml", text, "13:", "logs.test[0]: the log 'alfa'");
  EXPECT_NE(Sh("campaign " + Dir() + "/channels.yaml --out " + Dir() + "/x").out.find("has no column u_motor1"),
            std::string::npos);
}

TEST(LogCampaignBadInput, OverlappingIdentificationAndTestWindowsUnlessOnPurpose) {
  const std::string test = "    - {log: tc1, from: 12, to: 17}\n";
  ExpectRefused("overlap.yaml", Campaign(test, kFaults, kCalibration),
                "12:", "overlaps logs.identification[0] (tc1 10-14.5 s) of the same log");
  const std::string file = Write("overlap_ok.yaml", Campaign(test, kFaults, kCalibration, "  allow_overlap: true\n"));
  const auto r = Sh("campaign " + file + " --out " + Dir() + "/overlap_ok --no-plots --quiet");
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST(LogCampaignBadInput, AFaultOnsetTooCloseToAWindowsEnd) {
  std::string faults = kFaults;
  faults.insert(faults.find("  types:"), "  start: 4.0\n");  // line 19 of the file
  ExpectRefused("onset.yaml", Campaign(kTest, faults, kCalibration), "19:", "faults.start = 4: the onset at 14 s");
  // drawn onsets: a window shorter than warm-up + margin
  ExpectRefused("short.yaml", Campaign("    - {log: tc3, from: 12, to: 13.5}\n", kFaults, kCalibration),
                "12:", "no room for a fault onset");
}

}  // namespace
}  // namespace helisim::tools
