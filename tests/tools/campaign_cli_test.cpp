// helisim campaign, flown for real (a few seconds of flight per run, a dozen runs): the same runs.csv
// with --jobs 1, --jobs 2 and mpirun -np 2; resume after kill -9; replay equals the row; a failing
// run does not stop the campaign; the HDF5 training file reads back with its labels.
#include <chrono>
#include <cmath>
#include <thread>

#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "campaign/campaign.h"
#include "campaign/runner.h"
#include "tests/campaign/campaign_test_util.h"
#include "tests/tools/cli_test_util.h"

namespace helisim::tools {
namespace {

using test_util::CsvRows;
using test_util::Sh;
using test_util::Slurp;
using test_util::Spawn;
using test_util::WaitForJournalRuns;

const char* kCampaign =
    "format_version: 1\nname: cli\nscenario: base.yaml\nseed: 3\nduration: 4\n"
    "parameters:\n"
    "  wind.w20: {dist: uniform, min: 0, max: 6}\n"
    "  vehicle.mass: {dist: list, values: [8.2, 8.0, 8.2, 8.4, 8.2, 900]}\n"  // 900 kg: cannot hover
    "  faults[0].start: {dist: uniform, min: 1.5, max: 2.5}\n"
    "faults:\n"
    "  channels: [gyro_x, gyro_z]\n"
    "  start: 2\n"
    "  types:\n"
    "    - {type: stuck, value: 0, label: stuck_zero}\n"
    "    - {type: drift, magnitudes: [0.5]}\n"
    "  runs_per_cell: 2\n"
    "fault_free_runs: 3\n"
    "calibration: {runs: 3, false_alarms_per_hour: 10}\n";

class CampaignCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new campaign::test_util::Scratch("cli");
    file_ = scratch_->Write("c.yaml", kCampaign);
    const auto r = Sh("campaign " + file_ + " --out " + scratch_->Path("ref") + " --jobs 1 --export-training " +
                      scratch_->Path("train"));
    ref_ok_ = r.code == 0;
    ref_out_ = r.out;
    ref_ = Slurp(scratch_->Path("ref") + "/runs.csv");
  }
  static void TearDownTestSuite() {
    delete scratch_;
    scratch_ = nullptr;
  }
  static campaign::test_util::Scratch* scratch_;
  static std::string file_, ref_, ref_out_;
  static bool ref_ok_;
};
campaign::test_util::Scratch* CampaignCli::scratch_ = nullptr;
std::string CampaignCli::file_, CampaignCli::ref_, CampaignCli::ref_out_;
bool CampaignCli::ref_ok_ = false;

TEST_F(CampaignCli, CompletesWithAFailingRunAndWritesItsOutputs) {
  ASSERT_TRUE(ref_ok_) << ref_out_;
  // 3 fault-free + 2 channels x 2 cells x 2 runs
  EXPECT_EQ(CsvRows(ref_), 11);
  // run 5 has the 900 kg helicopter: recorded with its reason, the others completed
  const campaign::Campaign c = campaign::LoadCampaign(file_);
  std::istringstream in(ref_);
  std::string line;
  std::getline(in, line);
  int completed = 0;
  while (std::getline(in, line)) {
    const campaign::RunRecord r = campaign::ParseRunRow(c, line);
    if (r.run == 5) {
      EXPECT_NE(r.status, "completed") << line;
      EXPECT_FALSE(r.status_reason.empty());
    } else {
      completed += r.status == "completed";
    }
  }
  EXPECT_EQ(completed, 10);
  for (const char* f :
       {"tables.md", "tables.csv", "summary.json", "campaign.resolved.yaml", "roc.csv", "detection_probability.csv",
        "false_alarm_rate.csv", "detection_times.csv", "calibration_default.txt", "roc_default.png"})
    EXPECT_TRUE(std::filesystem::exists(scratch_->Path("ref") + "/" + f)) << f;
  EXPECT_NE(Slurp(scratch_->Path("ref") + "/summary.json").find("\"runs\": 11"), std::string::npos);
}

TEST_F(CampaignCli, SameRunsCsvWithTwoJobsAndTwoRanks) {
  ASSERT_TRUE(ref_ok_) << ref_out_;
  const auto r2 = Sh("campaign " + file_ + " --out " + scratch_->Path("j2") + " --jobs 2 --no-plots");
  ASSERT_EQ(r2.code, 0) << r2.out;
  EXPECT_EQ(Slurp(scratch_->Path("j2") + "/runs.csv"), ref_);
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "mpirun not found: the MPI comparison is skipped";
  }
  const std::string cmd = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np 2 " +
                          std::string(HELISIM_BINARY) + " campaign " + file_ + " --out " + scratch_->Path("mpi") +
                          " --no-plots --quiet 2>&1";
  const int rc = std::system(cmd.c_str());
  ASSERT_EQ(WEXITSTATUS(rc), 0);
  EXPECT_EQ(Slurp(scratch_->Path("mpi") + "/runs.csv"), ref_);
  EXPECT_EQ(Slurp(scratch_->Path("mpi") + "/tables.csv"), Slurp(scratch_->Path("ref") + "/tables.csv"));
}

TEST_F(CampaignCli, ResumeAfterKill9FinishesWithNothingLostOrTwice) {
  ASSERT_TRUE(ref_ok_) << ref_out_;
  const std::string out = scratch_->Path("killed");
  const pid_t pid = Spawn({HELISIM_BINARY, "campaign", file_, "--out", out, "--jobs", "1", "--no-plots"});
  // wait for some rows in the journal, then kill -9
  const long rows = WaitForJournalRuns(out, 4);
  kill(pid, SIGKILL);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_GE(rows, 4);
  ASSERT_FALSE(std::filesystem::exists(out + "/runs.csv")) << "finished before the kill; nothing to test";
  const auto r = Sh("campaign " + file_ + " --out " + out + " --resume --jobs 2 --no-plots");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(Slurp(out + "/runs.csv"), ref_);
  // every run in the journal exactly once
  std::istringstream j(Slurp(out + "/journal.csv"));
  std::string line;
  std::set<long> seen;
  int n = 0;
  while (std::getline(j, line))
    if (++n > 2) EXPECT_TRUE(seen.insert(std::stol(line)).second) << "twice: " << line;
  EXPECT_EQ(seen.size(), 11u);
}

// A scheduler's SIGTERM (Slurm sends it before SIGKILL): the campaign stops handing out runs, ends
// the runs in flight as interrupted (they are not journaled and fly again on resume), flushes its
// journal and says how to resume, with exit code 143; the resumed campaign is the uninterrupted one.
TEST_F(CampaignCli, SigtermStopsResumablyAndResumeFinishesTheSame) {
  ASSERT_TRUE(ref_ok_) << ref_out_;
  const std::string out = scratch_->Path("sigterm");
  const std::string err = scratch_->Path("sigterm.stderr");
  const pid_t pid = Spawn({HELISIM_BINARY, "campaign", file_, "--out", out, "--jobs", "2", "--no-plots"}, err);
  const long rows = WaitForJournalRuns(out, 3);
  kill(pid, SIGTERM);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_GE(rows, 3);
  ASSERT_FALSE(std::filesystem::exists(out + "/runs.csv")) << "finished before the signal; nothing to test";
  ASSERT_TRUE(WIFEXITED(st)) << "ended by the signal instead of stopping";
  EXPECT_EQ(WEXITSTATUS(st), 143);
  EXPECT_NE(Slurp(err).find("(interrupted); finish with: helisim campaign"), std::string::npos) << Slurp(err);
  const auto r = Sh("campaign " + file_ + " --out " + out + " --resume --jobs 1 --no-plots");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(Slurp(out + "/runs.csv"), ref_);
}

// The same through mpirun, which passes the SIGTERM on to its ranks (runs a hundred times longer here,
// so that the signal, relayed by mpirun, lands before the end).
TEST_F(CampaignCli, SigtermToMpirunStopsResumably) {
  ASSERT_TRUE(ref_ok_) << ref_out_;
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun not found";
  std::string text = Slurp(file_);
  const size_t at = text.find("duration: 4\n");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 12, "duration: 400\n");
  const std::string file = scratch_->Write("long.yaml", text);
  const auto ref = Sh("campaign " + file + " --out " + scratch_->Path("long_ref") + " --jobs 2 --no-plots");
  ASSERT_EQ(ref.code, 0) << ref.out;
  const std::string out = scratch_->Path("mpi_sigterm");
  // env execs mpirun in its own process: the pid is mpirun's
  const pid_t pid =
      Spawn({"env", "OMPI_ALLOW_RUN_AS_ROOT=1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1", "mpirun", "--oversubscribe", "-np",
             "2", HELISIM_BINARY, "campaign", file, "--out", out, "--no-plots", "--quiet"});
  const long rows = WaitForJournalRuns(out, 1);
  kill(pid, SIGTERM);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_GE(rows, 1);
  ASSERT_FALSE(std::filesystem::exists(out + "/runs.csv")) << "finished before the signal; nothing to test";
  const auto resumed = Sh("campaign " + file + " --out " + out + " --resume --jobs 2 --no-plots");
  ASSERT_EQ(resumed.code, 0) << resumed.out;
  EXPECT_EQ(Slurp(out + "/runs.csv"), Slurp(scratch_->Path("long_ref") + "/runs.csv"));
}

// A disk that fills mid-campaign (a tmpfs sized to hold half of the journal): the campaign stops
// with exit code 3 naming the file, keeps the journal it wrote, and once space is freed (the tmpfs
// grown) resumes to the uninterrupted runs.csv.
TEST_F(CampaignCli, DiskFullStopsWithExit3AndResumesOnceSpaceIsFreed) {
  ASSERT_TRUE(ref_ok_) << ref_out_;
  if (geteuid() != 0) GTEST_SKIP() << "mounting a tmpfs needs root";
  const std::string mnt = scratch_->Path("tiny_disk");
  std::filesystem::create_directories(mnt);
  const auto size_of = [&](const char* f) { return std::filesystem::file_size(scratch_->Path("ref") + "/" + f); };
  const auto need = size_of("campaign.resolved.yaml") + size_of("journal.csv") / 2;
  const auto pages = (need + 4095) / 4096;
  if (std::system(
          ("mount -t tmpfs -o size=" + std::to_string(pages * 4) + "k tmpfs " + mnt + " 2>/dev/null").c_str()) != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here";
  struct Unmount {
    std::string dir;
    ~Unmount() { std::system(("umount " + dir + " 2>/dev/null").c_str()); }
  } unmount{mnt};
  const std::string out = mnt + "/c";
  const auto full = Sh("campaign " + file_ + " --out " + out + " --jobs 2 --no-plots");
  EXPECT_EQ(full.code, 3) << full.out;
  EXPECT_NE(full.out.find(out), std::string::npos) << full.out;
  ASSERT_FALSE(std::filesystem::exists(out + "/runs.csv")) << full.out;
  ASSERT_EQ(std::system(("mount -o remount,size=64m " + mnt).c_str()), 0);
  const auto resumed = Sh("campaign " + file_ + " --out " + out + " --resume --jobs 2 --no-plots");
  ASSERT_EQ(resumed.code, 0) << resumed.out;
  EXPECT_EQ(Slurp(out + "/runs.csv"), ref_);
}

TEST_F(CampaignCli, ReplayEqualsItsRow) {
  ASSERT_TRUE(ref_ok_) << ref_out_;
  for (const char* run : {"4", "9"}) {
    const std::string out = scratch_->Path(std::string("replay") + run);
    const auto r = Sh("campaign " + file_ + " --replay " + run + " --from " + scratch_->Path("ref") + " --out " + out);
    ASSERT_EQ(r.code, 0) << r.out;
    const std::string row = Slurp(out + "/row.csv");
    const std::string body = row.substr(row.find('\n') + 1);
    EXPECT_NE(ref_.find("\n" + body), std::string::npos) << body;
    for (const char* f : {"log.csv", "summary.json", "events.csv", "scenario.resolved.yaml"})
      EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  }
}

TEST_F(CampaignCli, TrainingHdf5HasLabelsWhereTheFaultsAre) {
  ASSERT_TRUE(ref_ok_) << ref_out_;
  const std::string h5 = scratch_->Path("train") + "/training.h5";
  hid_t f = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0) << h5;
  hid_t ds = H5Dopen2(f, "labels", H5P_DEFAULT);
  hid_t sp = H5Dget_space(ds);
  hsize_t d[3];
  ASSERT_EQ(H5Sget_simple_extent_ndims(sp), 3);
  H5Sget_simple_extent_dims(sp, d, nullptr);
  H5Sclose(sp);
  std::vector<uint8_t> labels(d[0] * d[1] * d[2]), mask(d[0] * d[1]);
  H5Dread(ds, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, labels.data());
  H5Dclose(ds);
  ds = H5Dopen2(f, "mask", H5P_DEFAULT);
  H5Dread(ds, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, mask.data());
  H5Dclose(ds);
  std::vector<double> time(d[1]);
  ds = H5Dopen2(f, "time", H5P_DEFAULT);
  H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, time.data());
  H5Dclose(ds);
  H5Fclose(f);
  EXPECT_EQ(d[0], 11u);
  EXPECT_EQ(d[1], 401u);  // 4 s at 100 Hz
  const campaign::Campaign c = campaign::LoadCampaign(file_);
  for (hsize_t r = 0; r < d[0]; ++r) {
    const campaign::RunPlan p = campaign::PlanRun(c, static_cast<long>(r));
    const campaign::CampaignCell& cell = c.cells[static_cast<size_t>(p.cell)];
    double start = -1;
    for (const auto& kv : p.values)
      if (kv.first == "faults[0].start") start = std::stod(kv.second);
    const int ch = cell.channel == "gyro_x" ? 0 : cell.channel == "gyro_z" ? 2 : -1;
    long ones = 0, expect = 0;
    for (hsize_t k = 0; k < d[1]; ++k) {
      if (!mask[r * d[1] + k]) continue;
      for (hsize_t j = 0; j < d[2]; ++j) {
        const bool on = labels[(r * d[1] + k) * d[2] + j] != 0;
        ones += on;
        if (on) EXPECT_EQ(static_cast<int>(j), ch) << "run " << r;
      }
      expect += ch >= 0 && time[k] >= start - 1e-9;
    }
    if (r == 5) continue;  // the failed run has no samples
    EXPECT_EQ(ones, expect) << "run " << r;
  }
}

TEST_F(CampaignCli, BadCampaignFileFailsBeforeAnyRun) {
  const std::string bad = scratch_->Write("bad.yaml",
                                          "format_version: 1\nscenario: base.yaml\nfault_free_runs: 2\n"
                                          "parameters:\n  vehicle.mass: {dist: uniform, min: 8}\n");
  const auto r = Sh("campaign " + bad + " --out " + scratch_->Path("bad_out"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("bad.yaml:5:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("max"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(scratch_->Path("bad_out") + "/journal.csv"));
}

}  // namespace
}  // namespace helisim::tools
