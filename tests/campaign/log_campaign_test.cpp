// Log campaigns (campaign/log_campaign.h) as a library: the plan is a pure function of (file, run),
// fault onsets fall inside their window between warm-up and margin, the fault-free runs are the test
// windows once each, an airborne window resolves to the log's airborne segment, a window naming an
// unknown log is refused with its line.
#include "campaign/log_campaign.h"

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "campaign/campaign.h"
#include "common/errors.h"
#include "tests/shipped_data.h"

namespace helisim::campaign {
namespace {

namespace fs = std::filesystem;

std::string WriteCampaign(const std::string& name, const std::string& test) {
  const std::string dir = ::testing::TempDir() + "/helisim_log_plan_" + std::to_string(getpid());
  fs::create_directories(dir);
  const std::string rfly = test_data::FixtureDir() + "/rflymad-hil/";
  const std::string p = dir + "/" + name;
  std::ofstream(p) << "format_version: 1\nname: plan\nseed: 9\nlogs:\n"
                   << "  maps: " << test_data::MapsDir() << "\n  files:\n"
                   << "    tc1: {path: " << rfly << "TestCase_1_cut.ulg}\n"
                   << "    tc3: {path: " << rfly << "TestCase_3_cut.ulg}\n"
                   << "  identification: [{log: tc1, from: 10, to: 14.5}]\n"
                   << "  test:\n"
                   << test << "bank: " << HELISIM_SOURCE_DIR << "/tests/data/README.md\n";
  return p;
}

std::string Identified(const std::string& name, const std::string& test, const std::string& faults) {
  std::string p = WriteCampaign(name, test);
  std::string text;
  {
    std::ifstream in(p);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  text = text.substr(0, text.find("bank:")) +
         "identify: {inputs: [u_motor1, u_motor2, u_motor3, u_motor4], outputs: [gyro_x, gyro_y]}\n" + faults;
  std::ofstream(p) << text;
  return p;
}

const std::string kFaults =
    "faults:\n  channels: [gyro_x, gyro_y]\n  types: [{type: stuck}, {type: drift, magnitudes: [0.1, 0.2]}]\n"
    "  runs_per_cell: 5\n";

TEST(LogCampaignPlan, PureInsideItsWindowAndEachTestWindowOnceFaultFree) {
  const std::string f = Identified("plan.yaml",
                                   "    - {log: tc3, from: 10, to: 14}\n"
                                   "    - {log: tc3, from: 14, to: 18.8}\n"
                                   "    - {log: tc1, from: 15, to: 18.8}\n",
                                   kFaults);
  const Campaign c = LoadCampaign(f);
  ASSERT_TRUE(c.log_base);
  EXPECT_EQ(c.cells[0].runs, 3);             // the three test windows
  EXPECT_EQ(c.total_runs(), 3 + 2 * 3 * 5);  // + channels x cells x runs_per_cell
  const Campaign again = LoadCampaign(f);
  std::set<std::string> fault_free;
  for (long i = 0; i < c.total_runs(); ++i) {
    const RunPlan p = PlanRun(c, i), q = PlanRun(again, i);
    EXPECT_EQ(p.values, q.values) << i;
    EXPECT_EQ(p.seed, q.seed);
    ASSERT_FALSE(p.values.empty());
    EXPECT_EQ(p.values[0].first, "log_window");
    const std::string w = p.values[0].second;
    if (c.cells[static_cast<size_t>(p.cell)].fault_free()) {
      EXPECT_EQ(p.values.size(), 1u);
      EXPECT_TRUE(fault_free.insert(w).second) << w;
      continue;
    }
    ASSERT_EQ(p.values.size(), 2u);
    const double onset = std::stod(p.values[1].second);
    const double from = w == "tc3:10-14" ? 10 : w == "tc3:14-18.8" ? 14 : 15;
    const double to = w == "tc3:10-14" ? 14 : 18.8;
    EXPECT_GE(onset, from + 1.0) << w;  // default warm-up 1 s
    EXPECT_LE(onset, to - 1.0) << w;    // default margin 1 s
  }
  EXPECT_EQ(fault_free.size(), 3u);
}

TEST(LogCampaignPlan, AnAirborneWindowIsTheLogsAirborneSegment) {
  const std::string f = Identified("air.yaml", "    - {log: tc3, airborne: true, from: 10}\n", kFaults);
  const Campaign c = LoadCampaign(f);
  const RunPlan p = PlanRun(c, 0);
  const std::string w = p.values[0].second;  // tc3:<from>-<to>
  const double from = std::stod(w.substr(4)), to = std::stod(w.substr(w.find('-') + 1));
  // the land detector is logged at about 1 Hz: airborne from its first sample of the cut log on
  EXPECT_GE(from, 10.0);
  EXPECT_LT(from, 11.0);
  EXPECT_GT(to, 18.8);  // the cut log (to 19.26 s) is airborne to its end
  EXPECT_LT(to, 19.27);
}

TEST(LogCampaignPlan, AWindowOfAnUnknownLogNamesItsLine) {
  const std::string f = WriteCampaign("unknown.yaml", "    - {log: tc9, from: 10, to: 14}\n");
  try {
    LoadCampaign(f);
    FAIL() << "loaded";
  } catch (const common::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(f + ":11:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a log of logs.files"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace helisim::campaign
