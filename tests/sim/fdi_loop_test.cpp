// The FDI bank in the closed loop (issue "Detect it"): the shipped OKID bank and its calibrated
// thresholds (scenarios/banks/, made by scripts/make_banks.sh from flights with seeds 1-2 and 11-30),
// faults starting during the pedal 3211, navigation on the truth so the loop does not react, seeds
// never used for identification or calibration.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "fdi/io/threshold_io.h"
#include "sensors/measurement.h"
#include "sim/errors.h"
#include "sim/log.h"
#include "sim/run.h"
#include "sim/scenario.h"
#include "tests/sim/fdi_scenario.h"

namespace helisim::sim {
namespace {

using test_util::kSrc;
using test_util::Load;
using test_util::ScenarioText;
using test_util::TempPath;

const char* kChannels[] = {"gyro_x", "gyro_y", "gyro_z", "acc_x", "acc_y", "acc_z",
                           "mag_x",  "mag_y",  "mag_z",  "gps_x", "gps_y", "gps_z"};

/// Alarms raised on a channel other than `own` (either of its residuals) in [t0, t1).
int OtherAlarms(const RunResult& r, const std::string& own, double t0, double t1) {
  int n = 0;
  for (const auto& e : r.events) {
    if (e.t < t0 - 1e-9 || e.t >= t1 - 1e-9) continue;
    if (e.kind != "fdi_alarm" && e.kind != "fdi_confirmation") continue;
    if (e.channel != own && e.channel != own + ".flat") ++n;
  }
  return n;
}

struct Case {
  const char* name;
  const char* spec;            // the fault's keys after channel and start
  std::set<std::string> miss;  // channels where this fault is known to go undetected (see below)
};

// Known misses (none now): the frozen-sensor residuals <channel>.flat on the sensors' increments
// (monitor.yaml) see a stuck or scaled sensor even where the observer is a weak predictor (acc_y,
// dominated by turbulence; gps_y, hovering near 0 m in the local frame). Before them, stuck on
// acc_y, gps_y and gps_z, and zero and factor 0.5 on gps_y, went undetected.
const Case kCases[] = {
    {"stuck", "type: stuck", {}},
    {"zero", "type: stuck, value: 0", {}},
    {"drift50", "type: drift, offset: 0.5, fraction: true, reference_from: BANK", {}},
    {"mult50", "type: multiplicative, factor: 0.5", {}},
};

class FdiFaultMatrix : public ::testing::TestWithParam<int> {};

TEST_P(FdiFaultMatrix, DetectedAndIsolatedOnEachChannel) {
  const Case& c = kCases[GetParam()];
  std::string spec = c.spec;
  const auto b = spec.find("BANK");
  if (b != std::string::npos) spec.replace(b, 4, kSrc + "/scenarios/banks/okid.yaml");
  int detected = 0;
  for (const char* ch : kChannels) {
    SCOPED_TRACE(std::string(c.name) + " on " + ch);
    const std::string faults = std::string("  - {channel: ") + ch + ", start: 41, duration: 10, " + spec + "}\n";
    const Scenario s = Load(ScenarioText(faults, 21), std::string(c.name) + "_" + ch);
    const RunResult r = sim::Run(s, RunOptions{});
    ASSERT_EQ(r.status, RunStatus::kCompleted) << r.status_reason;
    ASSERT_TRUE(r.fdi);
    ASSERT_EQ(r.faults.size(), 1u);
    const FaultOutcome& f = r.faults[0];
    EXPECT_EQ(f.channel, ch);
    // isolation: while the fault is active no other channel raises an alarm
    EXPECT_EQ(OtherAlarms(r, ch, 41.0, 51.0), 0);
    if (c.miss.count(ch)) {
      EXPECT_FALSE(f.detected) << "a known miss is detected now: update docs/fdi.md and this list";
      continue;
    }
    EXPECT_TRUE(f.detected);
    EXPECT_EQ(f.detected_by, ch);
    EXPECT_GE(f.detection_time_s, 0.0);
    EXPECT_LT(f.detection_time_s, 10.0);
    detected += f.detected;
  }
  EXPECT_EQ(detected, 12 - static_cast<int>(c.miss.size()));
}

INSTANTIATE_TEST_SUITE_P(Faults, FdiFaultMatrix, ::testing::Range(0, 4),
                         [](const ::testing::TestParamInfo<int>& i) { return std::string(kCases[i.param].name); });

// A fault that starts while the vehicle is outside the identification envelope (roll above 4.5 deg
// during a lateral 3211) is only a warning, and is confirmed at the first sample back inside.
TEST(FdiLoop, FaultOutsideTheEnvelopeIsConfirmedAfterReentry) {
  const Scenario s = Load(ScenarioText("  - {channel: mag_x, type: stuck, start: 36, value: 0, duration: 15}\n", 21,
                                       "  envelope: {max_roll_deg: 4.5, source: truth}\n", "truth", "0.006", 35),
                          "envelope");
  const RunResult r = sim::Run(s, RunOptions{});
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.status_reason;
  double warning = -1, entry = -1, confirmation = -1;
  for (const auto& e : r.events) {
    if (e.t < 36.0 - 1e-9) continue;
    if (e.kind == "fdi_warning" && e.channel.rfind("mag_x", 0) == 0 && warning < 0) warning = e.t;
    if (e.kind == "envelope_entry" && warning >= 0 && entry < 0) entry = e.t;
    if (e.kind == "fdi_confirmation" && e.channel.rfind("mag_x", 0) == 0 && confirmation < 0) confirmation = e.t;
  }
  ASSERT_GE(warning, 36.0);
  EXPECT_LT(warning, 36.5);
  ASSERT_GT(entry, warning);
  EXPECT_NEAR(confirmation, entry, 1e-9) << "confirmed at the re-entry sample";
  ASSERT_EQ(r.faults.size(), 1u);
  EXPECT_TRUE(r.faults[0].detected);
  EXPECT_NEAR(r.faults[0].detection_time_s, confirmation - 36.0, 1e-9) << "the warning alone is not a detection";
}

// Thresholds calibrated at 1 false alarm per hour (seeds 11-30): on fault-free flights with other
// seeds the alarms stay within what that rate allows (24 residuals, Poisson 99.9% bound).
TEST(FdiLoop, FalseAlarmsOnOtherSeedsWithinTheCalibratedRate) {
  const fdi::ThresholdFile thr = fdi::ReadThresholdFile(kSrc + "/scenarios/banks/okid.thresholds.yaml");
  ASSERT_EQ(thr.report.options.false_alarms_per_hour, 1.0);
  int alarms = 0;
  double hours = 0.0;
  for (uint64_t seed : {101, 102, 103, 104, 105, 106}) {
    const Scenario s = Load(ScenarioText("", seed), "fa_" + std::to_string(seed));
    const RunResult r = sim::Run(s, RunOptions{});
    ASSERT_EQ(r.status, RunStatus::kCompleted);
    for (const auto& f : r.false_alarms) alarms += f.count;
    hours += (r.duration_flown - s.fdi.monitor.warmup_s) / 3600.0;
  }
  const double expected = 24 * 1.0 * hours;  // 24 residuals at the calibrated rate: 0.6
  // Poisson(0.6): P(N >= 5) < 0.001
  EXPECT_LE(alarms, 4) << "expected about " << expected << " false alarms in " << hours << " h";
}

// Reconfiguration: the roll gyro drifts by 0.2 rad/s (scenarios/examples/reconfiguration.yaml) with
// the helicopter on its navigation filter. Without reconfiguration it rolls past its safety limit;
// with it the filter takes the generalized observer's estimate of gyro_x once the FDI declares the
// sensor, and the flight goes on.
TEST(FdiLoop, ReconfigurationFliesThroughADriftingRollGyro) {
  const std::string path = kSrc + "/scenarios/examples/reconfiguration.yaml";
  const Scenario with = LoadScenario(path);
  ASSERT_TRUE(with.fdi.reconfigure);
  const RunResult a = sim::Run(with, RunOptions{});
  ScenarioOverrides o;
  o.key_paths.values = {{"fdi.reconfiguration.enabled", "false"}};
  const Scenario without = LoadScenario(path, o);
  const RunResult b = sim::Run(without, RunOptions{});
  EXPECT_EQ(b.status, RunStatus::kDiverged) << b.status_reason;
  EXPECT_EQ(a.status, RunStatus::kCompleted) << a.status_reason;
  bool reconfigured = false;
  for (const auto& e : a.events) reconfigured = reconfigured || (e.kind == "reconfiguration" && e.channel == "gyro_x");
  EXPECT_TRUE(reconfigured);
  ASSERT_FALSE(a.faults.empty());
  EXPECT_TRUE(a.faults[0].detected);
}

TEST(FdiLoop, BadFdiSectionsNameTheKey) {
  auto fails = [](const std::string& text, const std::string& needle) {
    try {
      Load(text, "bad");
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "no error for " << needle;
  };
  const std::string good = ScenarioText("", 1);
  std::string t = good;
  t.replace(t.find("collapse_window: 1.0"), 20, "collapse_window: 1.0\n  structure: sideways");
  fails(t, "fdi.structure");
  t = good;
  t.replace(t.find("okid.yaml"), 9, "nope.yaml");
  fails(t, "fdi.bank");
  t = good;
  t.replace(t.find("collapse_window: 1.0"), 20, "collapse_window: 1.0\n  detector: {type: cusum}");
  fails(t, "fdi.thresholds");  // calibrated for the threshold detector
  t = good;
  t.replace(t.find("collapse_window: 1.0"), 20, "");
  fails(t, "threshold for unknown residual channel 'gyro_x.flat'");  // no .flat residuals
  t = good;
  t.replace(t.find("collapse_window: 1.0"), 20, "collapse_window: 1.0\n  collapse_of: variance");
  fails(t, "fdi.collapse_of");
  t = good;
  t.replace(t.find("collapse_window: 1.0"), 20, "collapse_of: error");
  fails(t, "fdi.collapse_of");  // needs collapse_window
  t = good;
  t.replace(t.find("collapse_window: 1.0"), 20, "collapse_window: 1.0\n  collapse_of: error");
  fails(t, "'gyro_x.flat' was calibrated on the collapse of the sensor's increments");
  t = good;
  t.replace(t.find("collapse_window: 1.0"), 20, "collapse_window: 1.0\n  envelope: {max_roll_deg: -3}");
  fails(t, "fdi.envelope.max_roll_deg");
}

// A detector given by a key-path override (a campaign parameter) is the user's as much as one in
// the file: it must agree with the thresholds file, not be replaced by the file's silently.
TEST(FdiLoop, ADetectorOverrideIsCheckedAgainstTheThresholdsFile) {
  const std::string path = TempPath("override_detector.yaml");
  std::ofstream(path) << ScenarioText("", 1);
  ScenarioOverrides o;
  o.key_paths.values = {{"fdi.detector.type", "cusum"}};
  try {
    LoadScenario(path, o);
    ADD_FAILURE() << "the override was dropped for the file's detector";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("calibrated for the detector"), std::string::npos) << e.what();
  }
  o.key_paths.values = {{"fdi.detector.persistence", "1"}};  // the file's own value: fine
  EXPECT_EQ(LoadScenario(path, o).fdi.monitor.detector.type, fdi::DetectorType::kThreshold);
}

}  // namespace
}  // namespace helisim::sim
