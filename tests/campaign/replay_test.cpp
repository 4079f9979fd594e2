// The FDI on a recorded log (campaign/replay.h) against the loop: the same detections to the tick.
#include "campaign/replay.h"

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/format.h"
#include "logs/log_table.h"
#include "sim/log.h"
#include "sim/run.h"
#include "tests/sim/fdi_scenario.h"

namespace helisim::campaign {
namespace {

using sim::CsvLogWriter;
using sim::RunOptions;
using sim::RunResult;
using sim::RunStatus;
using sim::Scenario;
using sim::test_util::Load;
using sim::test_util::ScenarioText;
using sim::test_util::TempPath;

// helisim fdi's path: the same faults injected offline into the recorded fault-free log give the
// loop's detections to the tick (navigation on the truth, so the loop does not react to them).
TEST(Replay, OfflineInjectionEqualsTheLoopToTheTick) {
  const std::string faults =
      "  - {channel: gyro_x, type: drift, start: 41, duration: 5, offset: 0.02}\n"
      "  - {channel: mag_z, type: stuck, start: 43, duration: 6}\n"
      "  - {channel: gyro_z, type: multiplicative, start: 40.5, duration: 8, factor: 0.5}\n"
      "  - {channel: gps_x, type: drift, start: 45, offset: 0.3}\n";
  const Scenario with = Load(ScenarioText(faults, 23), "offline_with");
  const RunResult loop = sim::Run(with, RunOptions{});
  ASSERT_EQ(loop.status, RunStatus::kCompleted);

  const Scenario clean = Load(ScenarioText("", 23), "offline_clean");
  const std::string csv = TempPath("offline_clean.csv");
  {
    CsvLogWriter w(csv);
    RunOptions o;
    o.log = &w;
    ASSERT_EQ(sim::Run(clean, o).status, RunStatus::kCompleted);
  }
  const logs::LogTable table = logs::LogTable::ReadCsv(csv);
  LogFdiOptions lo;
  lo.inject = with.faults;
  lo.seed = with.seed;
  const LogFdiResult off = RunFdiOnLog(table, with.fdi.bank, with.fdi.monitor, lo);
  ASSERT_EQ(off.faults.size(), loop.faults.size());
  int detected = 0;
  for (size_t i = 0; i < off.faults.size(); ++i) {
    SCOPED_TRACE(loop.faults[i].channel);
    EXPECT_EQ(off.faults[i].detected, loop.faults[i].detected);
    EXPECT_EQ(off.faults[i].detected_by, loop.faults[i].detected_by);
    EXPECT_EQ(off.faults[i].detection_time_s, loop.faults[i].detection_time_s);  // same tick: exact
    detected += loop.faults[i].detected;
  }
  EXPECT_GE(detected, 3) << "the comparison must involve real detections";
  std::vector<std::string> a, b;
  for (const auto& e : loop.events)
    if (e.kind.rfind("fdi_", 0) == 0)
      a.push_back(common::FormatDouble(e.t) + " " + e.kind + " " + e.channel + " " + e.detail);
  for (const auto& e : off.events)
    if (e.kind.rfind("fdi_", 0) == 0)
      b.push_back(common::FormatDouble(e.t) + " " + e.kind + " " + e.channel + " " + e.detail);
  EXPECT_EQ(a, b);
  std::filesystem::remove(csv);
}

// An alarm standing since before a fault's onset (here mag_x, its threshold set so low that it
// alarms from the end of the warm-up on) is not that fault's detection: detected_by names the channel
// of the first alarm raised in the fault's window.
TEST(Replay, DetectedByIgnoresAnAlarmStandingBeforeTheOnset) {
  const Scenario s =
      Load(ScenarioText("  - {channel: gyro_y, type: stuck, start: 41, duration: 10}\n", 24), "standing");
  fdi::MonitorConfig config = s.fdi.monitor;
  bool found = false;
  for (auto& th : config.thresholds)
    if (th.channel == "mag_x") {
      th.threshold = 1e-12;
      found = true;
    }
  ASSERT_TRUE(found);
  const Scenario clean = Load(ScenarioText("", 24), "standing_clean");
  const std::string csv = TempPath("standing_clean.csv");
  {
    CsvLogWriter w(csv);
    RunOptions o;
    o.log = &w;
    ASSERT_EQ(sim::Run(clean, o).status, RunStatus::kCompleted);
  }
  LogFdiOptions lo;
  lo.inject = s.faults;
  lo.seed = s.seed;
  const LogFdiResult off = RunFdiOnLog(logs::LogTable::ReadCsv(csv), s.fdi.bank, config, lo);
  std::filesystem::remove(csv);
  double mag_x_alarm = -1;
  for (const auto& e : off.events)
    if (e.kind == "fdi_alarm" && e.channel == "mag_x" && mag_x_alarm < 0) mag_x_alarm = e.t;
  ASSERT_GE(mag_x_alarm, 0.0);
  ASSERT_LT(mag_x_alarm, 41.0) << "the mag_x alarm must stand before the onset";
  ASSERT_EQ(off.faults.size(), 1u);
  EXPECT_TRUE(off.faults[0].detected);
  EXPECT_EQ(off.faults[0].detected_by, "gyro_y");
  EXPECT_GT(off.faults[0].detection_time_s, 0.0);
}

}  // namespace
}  // namespace helisim::campaign
