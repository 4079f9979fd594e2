// The stages of the tick, each built alone and called on hand-made signals (sim/stages.h).
#include "sim/stages.h"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dynamics/rotation.h"
#include "dynamics/trim.h"
#include "sim/errors.h"
#include "sim/loop.h"
#include "sim/scenario.h"
#include "tests/sim/sim_test_util.h"

namespace helisim::sim {
namespace {

using test_util::DefaultScenario;

/// Signals at a hover trim state (20 m above flat ground, heading 0, still air).
struct Hover {
  Scenario sc = DefaultScenario(10.0, {{"wind.turbulence_enabled", "0"}, {"wind.mean_speed", "0"}});
  World world{sc.world};
  HelicopterOde plant{sc.vehicle, sc.environment, sc.skids, world};
  dynamics::TrimResult trim;
  TickSignals s;
  Hover() {
    dynamics::TrimRequest req;
    req.altitude = 20.0;
    trim = dynamics::Trim(req, sc.vehicle, sc.environment);
    s.x = trim.x;
    s.x[dynamics::kPosD] = -20.0;
    s.u_prev = trim.u;
  }
};

TEST(SenseStage, ObservesTheTruthAndIdealSensorsReadIt) {
  Hover h;
  h.s.x[dynamics::kP] = 0.1;  // a roll rate the gyro must read
  sensors::SensorParams ideal = h.sc.sensors;
  ideal.noise = sensors::IdealChannelNoise();
  ideal.imu = sensors::ImuParams{};  // at the c.g., aligned
  SenseStage stage(&h.plant, ideal, {}, h.sc.dt(), 1, &h.world);
  stage.Run(h.s);
  EXPECT_NEAR(h.s.readings.value[sensors::kGyroX], 0.1, 1e-12);
  EXPECT_NEAR(h.s.truth.w_B.x(), 0.1, 1e-15);
  EXPECT_NEAR(h.s.truth.p_W.z(), -20.0, 1e-15);
  // the derivative is taken under u_prev: at trim with no roll rate the vehicle would be at rest,
  // here the roll rate makes the attitude change
  EXPECT_GT(std::abs(h.s.xdot[dynamics::kQx]), 0.01);
  // hover: the accelerometer's specific force balances gravity (up, -z in FRD)
  EXPECT_NEAR(h.s.readings.value[sensors::kAccZ], -h.sc.environment.gravity, 0.05 * h.sc.environment.gravity);
  EXPECT_EQ(h.s.labels[sensors::kGyroX], 0);
}

TEST(SenseStage, FaultsAreAppliedAfterTheNoiseWithTheirLabels) {
  Hover h;
  sensors::FaultSpec f;
  f.target = "gyro_x";
  f.type = sensors::FaultType::kStuck;
  f.start = 0.02;
  f.has_value = true;
  f.value = 0.5;
  SenseStage stage(&h.plant, h.sc.sensors, {f}, h.sc.dt(), 1, &h.world);
  for (long k = 0; k < 4; ++k) {
    h.s.k = k;
    h.s.t = static_cast<double>(k) * h.sc.dt();
    stage.Run(h.s);
    EXPECT_EQ(h.s.labels[sensors::kGyroX], k >= 2 ? 1 : 0) << "tick " << k;
    if (k >= 2) EXPECT_EQ(h.s.readings.value[sensors::kGyroX], 0.5);
    EXPECT_EQ(h.s.labels[sensors::kGyroY], 0);
  }
}

TEST(NavigateStage, TruthPassesThrough) {
  Hover h;
  SenseStage sense(&h.plant, h.sc.sensors, {}, h.sc.dt(), 1, &h.world);
  sense.Run(h.s);
  NavigateStage::Options o;
  o.from_truth = true;
  o.params = h.sc.navigation;
  o.mag_field_W = sensors::EarthField_W(h.sc.sensors.mag);
  o.dt = h.sc.dt();
  NavigateStage nav(o);
  RunRecorder rec;
  nav.Run(h.s, rec);
  EXPECT_EQ(h.s.nav.p_W, h.s.truth.p_W);
  EXPECT_EQ(h.s.nav.v_W, h.s.v_W);
  EXPECT_EQ(h.s.nav.q_WB.coeffs(), h.s.q_WB.coeffs());
  EXPECT_EQ(h.s.nav_euler, h.s.euler);
  EXPECT_EQ(nav.UpdateStats(), "");
}

TEST(NavigateStage, FilterIsAlignedOnTheTruthAtTheFirstTickAndLostOnANonFiniteReading) {
  Hover h;
  SenseStage sense(&h.plant, h.sc.sensors, {}, h.sc.dt(), 1, &h.world);
  NavigateStage::Options o;
  o.params = h.sc.navigation;
  o.mag_field_W = sensors::EarthField_W(h.sc.sensors.mag);
  o.dt = h.sc.dt();
  o.baro_reference = 20.0;
  NavigateStage nav(o);
  RunRecorder rec;
  sense.Run(h.s);
  nav.Run(h.s, rec);
  EXPECT_LT((h.s.nav.p_W - h.s.truth.p_W).norm(), 1e-12);
  h.s.k = 1;
  h.s.t = h.sc.dt();
  sense.Run(h.s);
  h.s.readings.value[sensors::kGyroZ] = std::nan("");
  nav.Run(h.s, rec);
  EXPECT_FALSE(h.s.nav.p_W.allFinite()) << "a non-finite reading loses the estimate";
  EXPECT_TRUE(rec.events().empty());
}

TEST(FdiStage, StepsOnTheInputsInForceRejectsANonFiniteSampleAndDeclaresAnAlarmedChannel) {
  const Scenario sc = LoadScenario(std::string(HELISIM_SOURCE_DIR) + "/scenarios/examples/fdi.yaml");
  ASSERT_TRUE(sc.fdi.enabled);
  FdiSection section = sc.fdi;
  bool found = false;
  for (auto& th : section.monitor.thresholds) {
    th.threshold = 1e300;  // nothing else alarms
    if (th.channel == "gyro_x") {
      th.threshold = 1e-12;  // anything the observer does not predict exactly is an alarm
      found = true;
    }
  }
  ASSERT_TRUE(found);
  FdiStage stage(section, sc.dt(), nullptr);
  TickSignals s;
  RunRecorder rec;
  s.nav.q_WB = Eigen::Quaterniond::Identity();
  for (int c = 0; c < sensors::kNumChannels; ++c) s.readings.value[static_cast<size_t>(c)] = 0.01 * c;
  s.readings.value[sensors::kGyroY] = std::nan("");
  stage.Run(s, rec);
  EXPECT_EQ(stage.monitor().samples(), 0) << "a NaN reading on a monitored channel: the sample is not taken";
  EXPECT_EQ(s.monitor, &stage.monitor());
  const double warmup = section.monitor.warmup_s;
  for (long k = 0; k < static_cast<long>(warmup / sc.dt()) + 5; ++k) {
    s.k = k;
    s.t = static_cast<double>(k) * sc.dt();
    for (int c = 0; c < sensors::kNumChannels; ++c)
      s.readings.value[static_cast<size_t>(c)] = 0.01 * c + 0.001 * std::sin(0.3 * static_cast<double>(k + c));
    stage.Run(s, rec);
  }
  EXPECT_GT(stage.monitor().samples(), 100);
  EXPECT_EQ(s.declared[sensors::kGyroX], 1) << "the alarmed residual declares its channel";
  EXPECT_EQ(s.declared[sensors::kGyroY], 0);
  bool alarm_event = false;
  for (const auto& e : rec.events()) alarm_event |= e.kind == "fdi_alarm" && e.channel == "gyro_x";
  EXPECT_TRUE(alarm_event);
}

TEST(SafetyStage, EachLimitStopsTheRunWithItsStatusAndTheFirstStopCounts) {
  Hover h;
  std::atomic<bool> interrupt{false};
  SafetyStage safety(h.sc.safety, h.sc.initial, h.sc.skids, h.world, &interrupt, 100);
  auto check = [&](TickSignals s, RunStatus want, const std::string& reason_part) {
    RunRecorder rec;
    s.q_WB = dynamics::AttitudeOf(s.x).normalized();
    s.euler = dynamics::EulerZyx(s.q_WB);
    s.v_W = s.q_WB * s.x.segment<3>(dynamics::kVelU);
    safety.Run(s, rec);
    EXPECT_TRUE(rec.stopped()) << reason_part;
    EXPECT_EQ(rec.status(), want) << rec.status_reason();
    EXPECT_NE(rec.status_reason().find(reason_part), std::string::npos) << rec.status_reason();
    EXPECT_FALSE(s.integrate);
  };
  TickSignals ok = h.s;
  ok.nav.q_WB = Eigen::Quaterniond::Identity();
  {
    RunRecorder rec;
    ok.q_WB = dynamics::AttitudeOf(ok.x).normalized();
    ok.euler = dynamics::EulerZyx(ok.q_WB);
    safety.Run(ok, rec);
    EXPECT_FALSE(rec.stopped()) << rec.status_reason();
    EXPECT_TRUE(ok.integrate);
    ok.k = 100;  // the last tick: checked, not integrated
    safety.Run(ok, rec);
    EXPECT_FALSE(ok.integrate);
  }
  TickSignals tilt = ok;
  tilt.x.segment<4>(dynamics::kQw) << std::cos(0.6), std::sin(0.6), 0, 0;  // roll 68.8 deg
  check(tilt, RunStatus::kDiverged, "attitude beyond limit: roll 68.8 deg");
  TickSignals rate = ok;
  rate.x[dynamics::kR] = 7.0;
  check(rate, RunStatus::kDiverged, "body rate 7.00 rad/s beyond limit");
  TickSignals far = ok;
  far.x[dynamics::kPosN] = 2500.0;
  check(far, RunStatus::kDiverged, "2500 m from the start");
  TickSignals slow = ok;
  slow.x[dynamics::kOmega] = 50.0;
  check(slow, RunStatus::kDiverged, "rotor speed 50.0 rad/s below limit");
  TickSignals lost = ok;
  lost.nav.p_W.x() = std::nan("");
  check(lost, RunStatus::kDiverged, "navigation estimate is not finite");
  TickSignals nan_state = ok;
  nan_state.x[dynamics::kVelU] = std::nan("");
  check(nan_state, RunStatus::kDiverged, "non-finite state");
  interrupt = true;
  check(ok, RunStatus::kInterrupted, "interrupted by the user");

  RunRecorder rec;
  rec.Stop(RunStatus::kCrashed, 1.0, "first");
  rec.Stop(RunStatus::kDiverged, 2.0, "second");
  EXPECT_EQ(rec.status(), RunStatus::kCrashed);
  EXPECT_EQ(rec.status_time(), 1.0);
  EXPECT_EQ(rec.status_reason(), "first");
}

TEST(IntegrateStage, HoverTrimStaysAtRestAndATickIsExact) {
  Hover h;
  IntegrateStage integrate(&h.plant, h.sc.integrator, h.sc.dt(), h.sc.skids.max_touchdown_speed);
  RunRecorder rec;
  h.s.u = h.trim.u;
  h.s.integrate = true;
  integrate.Run(h.s, rec);
  EXPECT_TRUE(h.s.integrate);
  EXPECT_FALSE(rec.stopped());
  EXPECT_EQ(integrate.ticks(), 1);
  // the trim is an equilibrium: over one tick the state moves by O(trim residual)
  EXPECT_LT((h.s.x_next - h.s.x).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(h.s.x_next.segment<4>(dynamics::kQw).norm(), 1.0, 1e-15);
}

TEST(IntegrateStage, AHardTouchdownIsLocatedBetweenTicksAndEndsTheRun) {
  Hover h;
  // 2 cm above the ground on the skids, sinking at 3 m/s: the touchdown comes within the tick
  h.s.x[dynamics::kPosD] = -(h.sc.vehicle.skid_height + 0.02);
  h.s.x[dynamics::kVelW] = 3.0;
  IntegrateStage integrate(&h.plant, h.sc.integrator, h.sc.dt(), h.sc.skids.max_touchdown_speed);
  RunRecorder rec;
  h.s.u = h.trim.u;
  integrate.Run(h.s, rec);
  ASSERT_EQ(rec.events().size(), 1u);
  EXPECT_EQ(rec.events()[0].kind, "touchdown");
  EXPECT_GT(rec.events()[0].t, 0.0);
  EXPECT_LT(rec.events()[0].t, h.sc.dt());
  EXPECT_TRUE(rec.stopped());
  EXPECT_EQ(rec.status(), RunStatus::kCrashed);
  double v = 0.0;
  ASSERT_EQ(std::sscanf(rec.status_reason().c_str(), "hard touchdown at %lf m/s", &v), 1) << rec.status_reason();
  EXPECT_NEAR(v, 3.0, 0.1) << "the sink rate at the root, not the braked one of the next tick";
  EXPECT_EQ(rec.status_time(), rec.events()[0].t);
}

TEST(ControlStage, HoldsTrimAtTheTrimPointAndAddsTheManoeuvres) {
  Hover h;
  const dynamics::LinearModel lin =
      dynamics::Linearize(h.trim.x, h.trim.u, dynamics::Wind{}, h.sc.vehicle, h.sc.environment);
  const HoverController hover(h.sc.controller, h.trim, lin, h.sc.vehicle, h.sc.dt());
  const ReferenceTrajectory ref(Eigen::Vector3d(0, 0, -20.0), 0.0);
  Manoeuvre m;
  m.type = ManoeuvreType::kDoublet;
  m.channel = Channel::kPed;
  m.start = 0.0;
  m.amplitude = 0.05;
  m.unit_time = 0.5;
  ControlStage control(hover.flight(), ref, {m}, h.sc.vehicle, h.trim.x);
  h.s.nav.p_W = h.s.x.segment<3>(dynamics::kPosN);
  h.s.nav.q_WB = dynamics::AttitudeOf(h.s.x).normalized();
  h.s.nav.v_W = h.s.nav.q_WB * h.s.x.segment<3>(dynamics::kVelU);
  control.Run(h.s);
  EXPECT_NEAR(h.s.u.col, h.trim.u.col, 1e-6);
  EXPECT_NEAR(h.s.u.lat, h.trim.u.lat, 1e-6);
  EXPECT_NEAR(h.s.u.lon, h.trim.u.lon, 1e-6);
  EXPECT_NEAR(h.s.u.ped, h.trim.u.ped + 0.05, 1e-6) << "the doublet's first half on the pedal";
}

TEST(LogStage, TheRowHoldsTheSignalsUnderTheSchemasNames) {
  Hover h;
  MemoryLog log;
  LogStage stage(h.sc, &log);
  stage.Begin();
  h.s.t = 1.25;
  h.s.u_prev.lon = 0.0123;
  h.s.v_W = Eigen::Vector3d(1, 2, 3);
  h.s.readings.value[sensors::kMagY] = 17.5;
  h.s.readings.fresh[sensors::kGroupBaro] = true;
  h.s.nav_euler = Eigen::Vector3d(0.1, 0.2, 0.3);
  h.s.nav.p_W = Eigen::Vector3d(4, 5, 6);
  stage.Run(h.s);
  EXPECT_EQ(log.Column(logcol::kTime)[0], 1.25);
  EXPECT_EQ(log.Column("u_lon")[0], 0.0123);
  EXPECT_EQ(log.Column(logcol::kVelY)[0], 2.0);
  EXPECT_EQ(log.Column(logcol::kPosZ)[0], -20.0);
  EXPECT_EQ(log.Column("mag_y")[0], 17.5);
  EXPECT_EQ(log.Column(logcol::Fresh(sensors::kGroupBaro))[0], 1.0);
  EXPECT_EQ(log.Column(logcol::Fresh(sensors::kGroupGps))[0], 0.0);
  EXPECT_EQ(log.Column(logcol::kEstPitch)[0], 0.2);
  EXPECT_EQ(log.Column(logcol::kEstPosY)[0], 5.0);
}

TEST(ClosedLoop, TicksUntilTheEndAndRecordsTheStatusOnce) {
  const Scenario sc = DefaultScenario(0.05);
  ClosedLoop loop(sc, {});
  int ticks = 0;
  while (loop.Tick()) ++ticks;
  loop.Finish();
  EXPECT_EQ(ticks + 1, 6) << "ticks 0..5 of a 0.05 s run";
  EXPECT_EQ(loop.ticks(), 5) << "the last tick is not integrated";
  EXPECT_EQ(loop.duration_flown(), 0.05);
  EXPECT_EQ(loop.recorder().status(), RunStatus::kCompleted);
  EXPECT_EQ(loop.recorder().events().back().kind, "status");
  EXPECT_EQ(loop.recorder().events().back().detail, "completed: flew the whole scenario");
  EXPECT_FALSE(loop.Tick());
}

}  // namespace
}  // namespace helisim::sim
