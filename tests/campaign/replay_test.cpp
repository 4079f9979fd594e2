// The FDI on a recorded log (campaign/replay.h) against the loop: the same detections to the tick.
#include "campaign/replay.h"

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/format.h"
#include "fdi/io/threshold_io.h"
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

// Flies `clean` into a log, then runs `with`'s bank and monitor on it offline with `with`'s faults
// injected (as `helisim fdi --inject` does).
LogFdiResult OfflineOnTheCleanLog(const Scenario& with, const Scenario& clean, const std::string& name) {
  const std::string csv = TempPath(name + ".csv");
  {
    CsvLogWriter w(csv);
    RunOptions o;
    o.log = &w;
    EXPECT_EQ(sim::Run(clean, o).status, RunStatus::kCompleted);
  }
  const logs::LogTable table = logs::LogTable::ReadCsv(csv);
  std::filesystem::remove(csv);
  LogFdiOptions lo;
  lo.inject = with.faults;
  lo.seed = with.seed;
  return RunFdiOnLog(table, with.fdi.bank, with.fdi.monitor, lo);
}

// The FDI events as comparable lines: "t kind channel detail".
std::vector<std::string> FdiEventLines(const std::vector<sim::RunEvent>& events) {
  std::vector<std::string> out;
  for (const auto& e : events)
    if (e.kind.rfind("fdi_", 0) == 0)
      out.push_back(common::FormatDouble(e.t) + " " + e.kind + " " + e.channel + " " + e.detail);
  return out;
}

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

  const LogFdiResult off = OfflineOnTheCleanLog(with, Load(ScenarioText("", 23), "offline_clean"), "offline_clean");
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
  EXPECT_EQ(FdiEventLines(loop.events), FdiEventLines(off.events));
}

// The same with the kinematic parity residuals (fdi.kinematic): their extra outputs (the GPS
// velocity) come from the log's columns, and offline equals the loop to the tick.
TEST(Replay, KinematicResidualsOfflineEqualTheLoopToTheTick) {
  const std::string kin =
      "  kinematic: {channels: [gps_z, acc_z, mag_x, gyro_z], latency: 0.1, declination: -0.0122, window: {mag: 2}}\n";
  const std::string faults =
      "  - {channel: gps_z, type: drift, start: 45, duration: 5, offset: 0.1}\n"
      "  - {channel: mag_x, type: drift, start: 42, duration: 6, offset: 0.5}\n"
      "  - {channel: gyro_z, type: drift, start: 52, duration: 5, offset: 0.05}\n";
  auto load = [&](const std::string& f, const std::string& name) {
    std::string text = ScenarioText(f, 23, kin);
    const std::string thr = "  thresholds: " + sim::test_util::kSrc + "/scenarios/banks/okid.thresholds.yaml\n";
    text.erase(text.find(thr), thr.size());
    Scenario s = Load(text, name);
    s.fdi.monitor.thresholds =
        fdi::ReadThresholdFile(sim::test_util::kSrc + "/scenarios/banks/okid.thresholds.yaml").thresholds;
    for (const auto& [ch, th] : std::vector<std::pair<std::string, double>>{
             {"gps_z.kin", 0.04 * 0.04}, {"acc_z.kin", 0.15 * 0.15}, {"mag_x.kin", 9.0}, {"gyro_z.kin", 36.0}})
      s.fdi.monitor.thresholds.push_back({ch, th, 0.0, 1.0});
    return s;
  };
  const Scenario with = load(faults, "offline_kin_with");
  const RunResult loop = sim::Run(with, RunOptions{});
  ASSERT_EQ(loop.status, RunStatus::kCompleted);
  const LogFdiResult off = OfflineOnTheCleanLog(with, load("", "offline_kin_clean"), "offline_kin_clean");
  ASSERT_EQ(off.faults.size(), loop.faults.size());
  int by_kin = 0;
  for (size_t i = 0; i < off.faults.size(); ++i) {
    SCOPED_TRACE(loop.faults[i].channel);
    EXPECT_EQ(off.faults[i].detected, loop.faults[i].detected);
    EXPECT_EQ(off.faults[i].detected_by, loop.faults[i].detected_by);
    EXPECT_EQ(off.faults[i].detection_time_s, loop.faults[i].detection_time_s);
  }
  for (const auto& e : loop.events) by_kin += e.kind == "fdi_alarm" && e.channel.find(".kin") != std::string::npos;
  EXPECT_EQ(FdiEventLines(loop.events), FdiEventLines(off.events));
  EXPECT_GE(by_kin, 2) << "the comparison must involve kinematic detections";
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
