// The loop with sensors, faults, navigation and the world: twin runs, fault labels and events,
// take-off and landing, collision, and flying on the navigation filter as well as on the truth.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "sensors/measurement.h"
#include "sim/errors.h"
#include "sim/log.h"
#include "sim/run.h"
#include "sim/scenario.h"
#include "tests/sim/sim_test_util.h"

using namespace helisim::sim;
namespace sensors = helisim::sensors;

namespace {
const std::string kSource = HELISIM_SOURCE_DIR;

Scenario Default(double duration, std::vector<std::pair<std::string, std::string>> kp = {}) {
  return test_util::DefaultScenario(duration, std::move(kp));
}
RunResult Fly(const Scenario& s, MemoryLog* log) { return test_util::FlyScenario(s, log); }

double MaxAbsFrom(const std::vector<double>& v, size_t from, double offset = 0.0) {
  double m = 0;
  for (size_t i = from; i < v.size(); ++i) m = std::max(m, std::abs(v[i] - offset));
  return m;
}

std::string ErrorOf(const std::string& text) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("helisim_loop_bad_" + std::to_string(::getpid()) + ".yaml")).string();
  std::ofstream(path) << text;
  try {
    LoadScenario(path);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Loop, TwinRunsAreIdenticalBeforeTheOnsetAndDifferOnlyInTheFaultyChannelAtIt) {
  const Scenario clean = Default(32.0);
  const Scenario faulty = Default(32.0, {{"faults", "[{channel: gyro_z, type: drift, start: 30.0, offset: 0.05}]"}});
  MemoryLog a, b;
  Fly(clean, &a);
  Fly(faulty, &b);
  ASSERT_EQ(a.rows(), b.rows());
  const size_t onset = 3000;
  for (int c = 0; c < sensors::kNumChannels; ++c) {
    const std::string name = sensors::ChannelName(static_cast<sensors::Channel>(c));
    const auto& x = a.Column(name);
    const auto& y = b.Column(name);
    EXPECT_EQ(0, std::memcmp(x.data(), y.data(), onset * sizeof(double))) << name << " before the onset";
    if (name == "gyro_z")
      EXPECT_DOUBLE_EQ(y[onset] - x[onset], 0.05);
    else
      EXPECT_EQ(x[onset], y[onset]) << name << " at the onset";
  }
  const auto& label = b.Column("fault_gyro_z");
  EXPECT_EQ(label[onset - 1], 0.0);
  EXPECT_EQ(label[onset], 1.0);
  EXPECT_EQ(label.back(), 1.0);
  EXPECT_THROW(a.Column("fault_gyro_z"), std::out_of_range);  // a clean run has no label column
}

TEST(Loop, FaultWindowIsExactToTheTickAndListedInTheEvents) {
  const Scenario s = Default(25.0, {{"faults", "[{channel: mag, type: stuck, start: 20.0, duration: 2.5, value: 0}]"}});
  MemoryLog log;
  const RunResult r = Fly(s, &log);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.status_reason;
  const auto& lab = log.Column("fault_mag_y");
  const auto& mag = log.Column("mag_y");
  for (size_t k = 0; k < lab.size(); ++k) {
    const bool active = k >= 2000 && k < 2250;
    EXPECT_EQ(lab[k], active ? 1.0 : 0.0) << k;
    if (active) EXPECT_EQ(mag[k], 0.0) << k;
  }
  int onsets = 0, ends = 0;
  for (const auto& e : r.events) {
    if (e.kind == "fault_onset") {
      ++onsets;
      EXPECT_DOUBLE_EQ(e.t, 20.0);
    }
    if (e.kind == "fault_end") {
      ++ends;
      EXPECT_DOUBLE_EQ(e.t, 22.5);
    }
  }
  EXPECT_EQ(onsets, 3);  // one per channel of the magnetometer
  EXPECT_EQ(ends, 3);
}

TEST(Loop, TakeOffFromTheGroundHoverAndLandAgain) {
  // on the ground at t = 0, climb to 3 m, then a reference descending at 0.4 m/s back to the ground
  const Scenario s = Default(30.0, {{"initial.altitude", "0"},
                                    {"manoeuvres", "[]"},
                                    {"wind.turbulence_enabled", "0"},
                                    {"wind.mean_speed", "0"},
                                    {"setpoints", "[{t: 2, altitude: 3}, {t: 12, altitude: 3, v_down: 0.4}]"}});
  MemoryLog log;
  const RunResult r = Fly(s, &log);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.status_reason;
  const auto& z = log.Column("pos_z");
  const double skid = s.vehicle.skid_height;
  EXPECT_NEAR(z.front(), -skid, 0.01);  // resting on the skids
  EXPECT_NEAR(z[1150], -3.0, 0.3);      // hovering at 3 m before the descent
  EXPECT_NEAR(z.back(), -skid, 0.02);   // back on the skids
  bool liftoff = false, touchdown_after = false;
  for (const auto& e : r.events) {
    if (e.kind == "liftoff") liftoff = true;
    if (e.kind == "touchdown" && liftoff && e.t > 12.0) touchdown_after = true;
  }
  EXPECT_TRUE(liftoff);
  EXPECT_TRUE(touchdown_after) << "the landing is located by root finding";
}

TEST(Loop, FlyingIntoAnObstacleIsACrash) {
  const Scenario s = Default(20.0, {{"manoeuvres", "[]"},
                                    {"world.boxes", "[{name: mast, centre_W: [12, 0, -20], half_extents: [1, 1, 20]}]"},
                                    {"setpoints", "[{t: 1, v_north: 2.5}]"}});
  const RunResult r = Fly(s, nullptr);
  EXPECT_EQ(r.status, RunStatus::kCrashed);
  EXPECT_NE(r.status_reason.find("collision with box 'mast'"), std::string::npos) << r.status_reason;
  EXPECT_GT(r.status_time, 3.0);
}

TEST(Loop, TheNavigationFilterHoldsHoverAsWellAsTheTruth) {
  // the stated margin (docs/sensors-and-faults.md): within 0.5 m of the truth-fed hover's largest excursion
  MemoryLog nav_log, truth_log;
  const RunResult a = Fly(Default(90.0, {{"manoeuvres", "[]"}}), &nav_log);
  const RunResult b = Fly(Default(90.0, {{"manoeuvres", "[]"}, {"navigation.source", "truth"}}), &truth_log);
  ASSERT_EQ(a.status, RunStatus::kCompleted);
  ASSERT_EQ(b.status, RunStatus::kCompleted);
  for (const char* c : {"pos_x", "pos_y"})
    EXPECT_LT(MaxAbsFrom(nav_log.Column(c), 500), MaxAbsFrom(truth_log.Column(c), 500) + 0.5) << c;
  EXPECT_LT(MaxAbsFrom(nav_log.Column("pos_z"), 500, -20.0), MaxAbsFrom(truth_log.Column("pos_z"), 500, -20.0) + 0.5);
  // and its estimate is close to the truth
  const auto& er = nav_log.Column("est_roll");
  const auto& tr = nav_log.Column("roll");
  double worst = 0;
  for (size_t k = 500; k < er.size(); ++k) worst = std::max(worst, std::abs(er[k] - tr[k]));
  EXPECT_LT(worst, 1.0 * M_PI / 180.0);
}

TEST(Loop, BadFaultAndSensorEntriesFailWithTheLoadersMessage) {
  const std::string head = "duration: 10\nvehicle: " + kSource + "/scenarios/vehicles/xcell60.yaml\n";
  std::string msg = ErrorOf(head + "faults:\n  - {channel: gyro_w, type: stuck, start: 1}\n");
  EXPECT_NE(msg.find("faults[0].channel = 'gyro_w': unknown channel or sensor"), std::string::npos) << msg;
  msg = ErrorOf(head + "faults:\n  - {channel: acc_x, type: spikes, start: 1, rate: -2, size: 1}\n");
  EXPECT_NE(msg.find("faults[0]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("rate"), std::string::npos) << msg;
  msg = ErrorOf(head + "faults:\n  - {channel: gps_x, type: drift, start: 12, offset: 1}\n");
  EXPECT_NE(msg.find("faults[0].start = '12': the fault starts after the end of the run"), std::string::npos) << msg;
  msg = ErrorOf(head + "faults:\n  - {channel: gps_x, type: wobble, start: 1}\n");
  EXPECT_NE(msg.find("faults[0].type = 'wobble': expected one of: stuck, drift"), std::string::npos) << msg;
  msg = ErrorOf(head + "faults:\n  - {channel: gyro, type: drift, start: 1, offset: 0.5, fraction: true}\n");
  EXPECT_NE(msg.find("needs reference_max"), std::string::npos) << msg;
  msg = ErrorOf(head + "faults:\n  - {channel: gps_x, type: drift, start: 1, factor: 0.5}\n");
  EXPECT_NE(msg.find("faults[0].factor = '0.5': not a key of a drift fault (its keys: offset, rate)"),
            std::string::npos)
      << msg;
  msg = ErrorOf(head + "sensors:\n  gps: {rate_hz: 7}\n");
  EXPECT_NE(msg.find("sensors"), std::string::npos) << msg;
  EXPECT_NE(msg.find("gps.rate_hz"), std::string::npos) << msg;
  msg = ErrorOf(head + "sensors:\n  imu: {rate_hz: 100, pos_q: 1}\n");
  EXPECT_NE(msg.find("sensors.imu.pos_q: unknown key"), std::string::npos) << msg;
}

TEST(Loop, FractionOfTheReferenceMaximumSizesTheFault) {
  const Scenario s = Default(
      10.0, {{"faults", "[{channel: acc_x, type: drift, start: 5, offset: 0.5, fraction: true, reference_max: 2.0}]"}});
  const Scenario c = Default(10.0);
  MemoryLog a, b;
  Fly(s, &a);
  Fly(c, &b);
  EXPECT_DOUBLE_EQ(a.Column("acc_x")[500] - b.Column("acc_x")[500], 1.0);  // 50 % of 2 m/s^2
}
