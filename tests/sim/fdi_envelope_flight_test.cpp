// The FDI envelope in the loop across the envelope (issue 13): a forward flight at 12 m/s leaves the
// paper's 10 m/s envelope and comes back. A fault that starts outside raises a warning, confirmed
// at the re-entry sample if it still detects; one that ends outside has its warning withdrawn.
#include <string>

#include <gtest/gtest.h>

#include "fdi_scenario.h"
#include "sim/run.h"

using namespace helisim;
using namespace helisim::sim;
using namespace helisim::sim::test_util;

namespace {

// Hover bank and thresholds in the loop, truth navigation; 200 m forward at 12 m/s from t = 5 s
// (above 10 m/s from about 11 s to 22.5 s), then back at 6 m/s.
std::string ForwardFlight(const std::string& fault) {
  return "format_version: 1\nduration: 50\nseed: 7\nvehicle: " + kSrc +
         "/scenarios/vehicles/xcell60.yaml\n"
         "wind: {mean_speed: 3.0, mean_direction: 4.71238898, turbulence_enabled: 1, w20: 15.433}\n"
         "mission: {start: 5, items: [{type: waypoint, north: 200, east: 0, altitude: 20, speed: 12, hold: 1},"
         " {type: waypoint, north: 150, east: 0, altitude: 20, heading_deg: 0, speed: 6}]}\n"
         "navigation: {source: truth}\nfaults:\n" +
         fault + "fdi:\n  bank: " + kSrc + "/scenarios/banks/okid.yaml\n  thresholds: " + kSrc +
         "/scenarios/banks/okid.thresholds.yaml\n  collapse_window: 1.0\n"
         "  envelope: {max_horizontal_speed: 10, max_vertical_speed: 2, max_pitch_deg: 20, max_roll_deg: 10}\n";
}

struct Times {
  double exit = -1, entry = -1, warning = -1, confirmation = -1, cleared = -1, alarm = -1;
};

Times EventsOn(const RunResult& r, const std::string& channel, double after) {
  Times t;
  for (const auto& e : r.events) {
    if (e.kind == "envelope_exit" && t.exit < 0 && e.t > 1.0) t.exit = e.t;
    if (e.kind == "envelope_entry" && t.exit >= 0 && t.entry < 0) t.entry = e.t;
    if (e.t < after || e.channel.rfind(channel, 0) != 0) continue;
    if (e.kind == "fdi_warning" && t.warning < 0) t.warning = e.t;
    if (e.kind == "fdi_confirmation" && t.confirmation < 0) t.confirmation = e.t;
    if (e.kind == "fdi_warning_cleared" && t.cleared < 0) t.cleared = e.t;
    if (e.kind == "fdi_alarm" && t.alarm < 0 && t.entry < 0) t.alarm = e.t;  // outside the envelope
  }
  return t;
}

}  // namespace

TEST(FdiAcrossTheEnvelope, AWarningOutsideAtTwelveMetresPerSecondIsConfirmedAtReentry) {
  const Scenario s =
      Load(ForwardFlight("  - {channel: mag_x, type: stuck, start: 15, value: 0, duration: 20}\n"), "fwd12_confirm");
  const RunResult r = sim::Run(s, RunOptions{});
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.status_reason;
  const Times t = EventsOn(r, "mag_x", 15.0);
  ASSERT_GT(t.exit, 9.0) << "the envelope is left on passing 10 m/s";
  EXPECT_LT(t.exit, 13.0);
  ASSERT_GT(t.entry, 20.0);
  ASSERT_GE(t.warning, 15.0) << "a detection outside the envelope is a warning";
  EXPECT_LT(t.warning, t.entry);
  EXPECT_LT(t.alarm, 0.0) << "no alarm outside the envelope";
  EXPECT_NEAR(t.confirmation, t.entry, 1e-9) << "confirmed at the re-entry sample";
  ASSERT_EQ(r.faults.size(), 1u);
  EXPECT_TRUE(r.faults[0].detected);
}

TEST(FdiAcrossTheEnvelope, AWarningWhoseFaultEndsOutsideIsWithdrawn) {
  const Scenario s =
      Load(ForwardFlight("  - {channel: mag_x, type: stuck, start: 15, value: 0, duration: 3}\n"), "fwd12_withdraw");
  const RunResult r = sim::Run(s, RunOptions{});
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.status_reason;
  const Times t = EventsOn(r, "mag_x", 15.0);
  ASSERT_GT(t.entry, 20.0);
  ASSERT_GE(t.warning, 15.0);
  EXPECT_GT(t.cleared, t.warning) << "the warning is withdrawn";
  EXPECT_LT(t.cleared, t.entry) << "before the re-entry";
  EXPECT_TRUE(t.confirmation < 0 || t.confirmation > t.entry) << "nothing confirmed at the re-entry";
}
