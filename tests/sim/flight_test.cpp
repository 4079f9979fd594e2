// Flight across the envelope (issue 13): set-point steps as smooth limited trajectories, a square of
// waypoints at 10 m/s in moderate turbulence, a climb and descent, a turn in hover, take-off to
// landing, and the gain schedule's margins at every design point. All in the default scenario's
// wind (3 m/s from the west, moderate Dryden turbulence) on the navigation filter.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include <gtest/gtest.h>

#include "dynamics/linearize.h"
#include "dynamics/trim.h"
#include "sim/controller.h"
#include "sim/reference.h"
#include "sim/scenario.h"
#include "sim_test_util.h"

using namespace helisim::sim;
using helisim::sim::test_util::DefaultScenario;
using helisim::sim::test_util::FlyScenario;

namespace {

constexpr double kDeg = M_PI / 180.0;

double MaxTilt(const MemoryLog& log) {
  const auto& roll = log.Column("roll");
  const auto& pitch = log.Column("pitch");
  double m = 0.0;
  for (size_t i = 0; i < roll.size(); ++i) m = std::max({m, std::abs(roll[i]), std::abs(pitch[i])});
  return m;
}

// Horizontal distance of the true position from (n, e) at row i.
double Distance(const MemoryLog& log, size_t i, double n, double e) {
  return std::hypot(log.Column("pos_x")[i] - n, log.Column("pos_y")[i] - e);
}

struct Tracking {
  double cross_rms = 0.0, cross_max = 0.0;
  double speed_err_max = 0.0;  // on the straight parts (reference at its cruise speed)
  int straight = 0, moving = 0;
};

// Cross-track error: the true position's horizontal offset from the reference, across the
// reference's direction of motion, while it moves horizontally faster than 1 m/s.
Tracking Track(const MemoryLog& log, double cruise) {
  Tracking t;
  const auto &x = log.Column("pos_x"), &y = log.Column("pos_y");
  const auto &vx = log.Column("vel_x"), &vy = log.Column("vel_y");
  const auto &rx = log.Column("ref_pos_x"), &ry = log.Column("ref_pos_y");
  const auto &rvx = log.Column("ref_vel_x"), &rvy = log.Column("ref_vel_y");
  double sum2 = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double rs = std::hypot(rvx[i], rvy[i]);
    if (rs < 1.0) continue;
    const double ux = rvx[i] / rs, uy = rvy[i] / rs;
    const double cross = -(x[i] - rx[i]) * uy + (y[i] - ry[i]) * ux;
    sum2 += cross * cross;
    t.cross_max = std::max(t.cross_max, std::abs(cross));
    ++t.moving;
    if (std::abs(rs - cruise) < 1e-6) {
      t.speed_err_max = std::max(t.speed_err_max, std::abs(std::hypot(vx[i], vy[i]) - rs));
      ++t.straight;
    }
  }
  if (t.moving) t.cross_rms = std::sqrt(sum2 / t.moving);
  return t;
}

const char* const kSquare =
    "[{type: waypoint, north: 60, east: 0, altitude: 20, speed: 10, hold: 2},"
    " {type: waypoint, north: 60, east: 60, altitude: 20, speed: 10, hold: 2},"
    " {type: waypoint, north: 0, east: 60, altitude: 20, speed: 10, hold: 2},"
    " {type: waypoint, north: 0, east: 0, altitude: 20, speed: 10, hold: 2}]";
const char* const kSquareLimits = "{max_acceleration: 3, max_jerk: 4}";

}  // namespace

TEST(SCurve, ReachesTheDistanceWithinItsLimits) {
  for (double d : {0.5, 10.0, 60.0, 200.0}) {
    const SCurve c(d, 10.0, 3.0, 4.0);
    double s, v, a, vmax = 0, amax = 0, s_prev = 0, v_prev = 0, a_prev = 0, jmax = 0;
    const double dt = 1e-3;
    for (double t = 0; t <= c.duration() + 1.0; t += dt) {
      c.Sample(t, &s, &v, &a);
      vmax = std::max(vmax, v);
      amax = std::max(amax, std::abs(a));
      if (t > 0) jmax = std::max(jmax, std::abs(a - a_prev) / dt);
      EXPECT_NEAR((s - s_prev), 0.5 * (v + v_prev) * dt, 1e-6) << "speed is the derivative of distance";
      s_prev = s;
      v_prev = v;
      a_prev = a;
    }
    c.Sample(c.duration(), &s, &v, &a);
    EXPECT_NEAR(s, d, 1e-9);
    EXPECT_NEAR(v, 0.0, 1e-9);
    EXPECT_LE(vmax, 10.0 + 1e-9);
    EXPECT_LE(amax, 3.0 + 1e-9);
    EXPECT_LE(jmax, 4.0 + 1e-3);
  }
}

TEST(Reference, AHoverIsConstantAndAStepBecomesALimitedMove) {
  ReferenceTrajectory hover(Eigen::Vector3d(1, 2, -20), 0.3);
  EXPECT_TRUE(hover.constant());
  EXPECT_EQ(hover.Sample(55.0).p_W, Eigen::Vector3d(1, 2, -20));
  ReferenceLimits l;
  ReferenceTrajectory step(Eigen::Vector3d(0, 0, -20), 0.0);
  step.AddSetpoint(5.0, Eigen::Vector3d(200, 0, -20), Eigen::Vector3d::Zero(), 0.0, l);
  EXPECT_EQ(step.Sample(5.0).p_W, Eigen::Vector3d(0, 0, -20));
  double vmax = 0, amax = 0;
  for (double t = 0; t < 80; t += 0.01) {
    const ReferenceSample r = step.Sample(t);
    vmax = std::max(vmax, r.v_W.norm());
    amax = std::max(amax, r.a_W.norm());
  }
  EXPECT_NEAR(vmax, l.max_speed, 1e-9);
  EXPECT_NEAR(amax, l.max_acceleration, 1e-9);
  EXPECT_NEAR((step.Sample(80.0).p_W - Eigen::Vector3d(200, 0, -20)).norm(), 0.0, 1e-9);
}

class Steps : public ::testing::TestWithParam<double> {};

TEST_P(Steps, FlownWithoutDivergenceToWithinAMetreUnderThirtyDegreesOfTilt) {
  const double d = GetParam();
  const double duration = 15.0 + d / 5.0 + 5.0;
  const Scenario s = DefaultScenario(
      duration, {{"manoeuvres", "[]"}, {"setpoints", "[{t: 5, north: " + std::to_string(d) + ", altitude: 20}]"}});
  MemoryLog log;
  const RunResult r = FlyScenario(s, &log);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.status_reason;
  EXPECT_LT(MaxTilt(log), 30.0 * kDeg);
  // the last 5 s: within 1 m of the target on average, and reached it
  const size_t n = log.Column("t").size();
  double mn = 0, me = 0, closest = 1e9;
  for (size_t i = n - 500; i < n; ++i) {
    mn += log.Column("pos_x")[i] / 500.0;
    me += log.Column("pos_y")[i] / 500.0;
    closest = std::min(closest, Distance(log, i, d, 0.0));
  }
  EXPECT_LT(std::hypot(mn - d, me), 1.0) << "mean position over the last 5 s";
  EXPECT_LT(closest, 1.0);
}

INSTANTIATE_TEST_SUITE_P(Distances, Steps, ::testing::Values(10.0, 50.0, 200.0));

TEST(Mission, SquareOfFourSixtyMetreLegsAtTenMetresPerSecondInModerateTurbulence) {
  const Scenario s = DefaultScenario(70.0, {{"manoeuvres", "[]"},
                                            {"reference", kSquareLimits},
                                            {"mission", std::string("{start: 3, items: ") + kSquare + "}"}});
  MemoryLog log;
  const RunResult r = FlyScenario(s, &log);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.status_reason;
  const Tracking t = Track(log, 10.0);
  EXPECT_GT(t.straight, 300) << "some seconds at the cruise speed";
  EXPECT_LT(t.cross_rms, 1.0);
  EXPECT_LT(t.speed_err_max, 1.0);
  EXPECT_LT(MaxTilt(log), 30.0 * kDeg);
  // nose along each leg: north, east, south, west; the last leg's heading is west (-90 deg)
  EXPECT_NEAR(log.Column("yaw").back(), -M_PI / 2, 5 * kDeg);
  EXPECT_LT(Distance(log, log.Column("t").size() - 1, 0.0, 0.0), 2.0);
}

TEST(Mission, ClimbTwentyMetresAtTwoMetresPerSecondAndDescendBack) {
  const Scenario s = DefaultScenario(
      40.0,
      {{"manoeuvres", "[]"}, {"mission", "{start: 3, items: [{type: up_down, height: 20, climb_rate: 2, hold: 5}]}"}});
  MemoryLog log;
  const RunResult r = FlyScenario(s, &log);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.status_reason;
  const auto &z = log.Column("pos_z"), &rz = log.Column("ref_pos_z"), &vz = log.Column("vel_z");
  double err = 0, vmax = 0, top = 0;
  for (size_t i = 0; i < z.size(); ++i) {
    err = std::max(err, std::abs(z[i] - rz[i]));
    vmax = std::max(vmax, std::abs(vz[i]));
    top = std::max(top, -z[i]);
  }
  EXPECT_NEAR(top, 40.0, 1.0);
  EXPECT_LT(err, 1.0) << "altitude within 1 m of the reference throughout";
  EXPECT_GT(vmax, 1.8);
  EXPECT_NEAR(-z.back(), 20.0, 1.0);
}

TEST(Mission, HalfTurnInHover) {
  const Scenario s = DefaultScenario(
      25.0, {{"manoeuvres", "[]"},
             {"mission", "{start: 3, items: [{type: waypoint, north: 0, east: 0, altitude: 20, heading_deg: 180}]}"}});
  MemoryLog log;
  const RunResult r = FlyScenario(s, &log);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.status_reason;
  double dist = 0;
  for (size_t i = 0; i < log.Column("t").size(); ++i) dist = std::max(dist, Distance(log, i, 0, 0));
  EXPECT_LT(dist, 2.0) << "the hover box held through the turn";
  EXPECT_NEAR(std::abs(log.Column("yaw").back()), M_PI, 3 * kDeg);
}

TEST(Mission, TakeOffFlyTheSquareAndLandUnderTheTouchdownLimit) {
  const std::string items =
      std::string("[{type: waypoint, north: 0, east: 0, altitude: 20, climb_rate: 2, hold: 2},") + (kSquare + 1);
  std::string with_landing =
      items.substr(0, items.size() - 1) + ", {type: waypoint, north: 0, east: 0, altitude: 0, climb_rate: 0.5}]";
  // light turbulence (15 kt): in moderate turbulence on the skids the vehicle tips before it lifts
  // off, as it did before trajectories existed (docs/model.md)
  const Scenario s = DefaultScenario(135.0, {{"manoeuvres", "[]"},
                                             {"initial.altitude", "0"},
                                             {"wind.w20", "7.7"},
                                             {"reference", kSquareLimits},
                                             {"mission", "{start: 2, items: " + with_landing + "}"}});
  MemoryLog log;
  const RunResult r = FlyScenario(s, &log);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.status_reason;  // a hard touchdown would be a crash
  bool liftoff = false, touchdown = false;
  for (const auto& e : r.events) {
    if (e.kind == "liftoff") liftoff = true;
    if (e.kind == "touchdown" && liftoff) touchdown = true;
  }
  EXPECT_TRUE(liftoff);
  EXPECT_TRUE(touchdown);
  EXPECT_NEAR(log.Column("pos_z").back(), -s.vehicle.skid_height, 0.05) << "on the skids at the end";
  const Tracking t = Track(log, 10.0);
  EXPECT_LT(t.cross_rms, 1.0);
}

TEST(GainSchedule, TheClosedLoopIsStableWithMarginAtEveryDesignPoint) {
  const Scenario s = DefaultScenario(1.0);
  GainSchedule g(s.controller, s.vehicle, s.environment, s.dt(), s.initial.altitude);
  g.RequireAll();
  const auto designs = g.designs();
  ASSERT_EQ(designs.size(), g.grid().forward.size() * g.grid().lateral.size() * g.grid().down.size());
  for (const ControllerDesign* d : designs) {
    EXPECT_LT(d->spectral_radius, 1.0) << d->v_H.transpose();
    EXPECT_GT(d->min_damping, 0.3) << d->v_H.transpose();
  }
}

TEST(Mission, ThePapersForwardBackwardAndUpDownFlightsStayInsideItsEnvelope) {
  const std::string dir = std::string(HELISIM_SOURCE_DIR) + "/scenarios/paper/";
  for (const char* f : {"forward_backward.yaml", "up_down.yaml"}) {
    const Scenario s = LoadScenario(dir + f);
    MemoryLog log;
    const RunResult r = FlyScenario(s, &log);
    ASSERT_EQ(r.status, RunStatus::kCompleted) << f << ": " << r.status_reason;
    int exits = 0;
    for (const auto& e : r.events) exits += e.kind == "envelope_exit";
    EXPECT_EQ(exits, 0) << f;
    double vh = 0, vz = 0;
    for (size_t i = 0; i < log.Column("t").size(); ++i) {
      vh = std::max(vh, std::hypot(log.Column("ref_vel_x")[i], log.Column("ref_vel_y")[i]));
      vz = std::max(vz, std::abs(log.Column("ref_vel_z")[i]));
    }
    EXPECT_NEAR(std::string(f) == "up_down.yaml" ? vz : vh, std::string(f) == "up_down.yaml" ? 1.5 : 8.0, 1e-9) << f;
  }
}

namespace {

// The closed loop of a design's controller (gain, integrators, flapping predictor) on the full
// 16-state linearization of another trim, as DesignController checks it on its own.
void ClosedLoopOn(const ControllerDesign& c, const helisim::dynamics::LinearModel& lin, double dt, double* radius,
                  double* damping) {
  Eigen::MatrixXd Afd, Bfd;
  DiscretizeZoh(lin.A, lin.B, dt, &Afd, &Bfd);
  constexpr int N = 22, iz = 16, ih = 20;
  Eigen::MatrixXd Kx = Eigen::MatrixXd::Zero(4, N);
  Kx.leftCols(12) = -c.K.leftCols(12);
  Kx.middleCols(ih, 2) = -c.K.middleCols(12, 2);
  Kx.middleCols(iz, 4) = -c.K.rightCols(4);
  Eigen::MatrixXd Acl = Eigen::MatrixXd::Zero(N, N);
  Acl.topLeftCorner(16, 16) = Afd;
  Acl.topRows(16) += Bfd * Kx;
  Acl.block(iz, 0, 3, 3) = dt * Eigen::Matrix3d::Identity();
  Acl(iz + 3, 8) = dt;
  Acl.block(iz, iz, 4, 4) += Eigen::Matrix4d::Identity();
  Acl.block(ih, 0, 2, 12) = c.flap_A.leftCols(12);
  Acl.block(ih, ih, 2, 2) = c.flap_A.middleCols(12, 2);
  Acl.middleRows(ih, 2) += c.flap_B * Kx;
  const Eigen::VectorXcd ev = Acl.eigenvalues();
  *radius = ev.cwiseAbs().maxCoeff();
  *damping = 1.0;
  for (int i = 0; i < ev.size(); ++i) {
    const std::complex<double> sc = std::log(ev[i]) / dt;
    if (std::abs(sc.imag()) > 1e-9 && std::abs(sc) > 1e-9) *damping = std::min(*damping, -sc.real() / std::abs(sc));
  }
}

}  // namespace

// What the schedule buys, measured: the hover design's controller held at forward speeds, against
// the design at each speed, on that speed's full linearization (docs/model.md "Flying the
// envelope"). On this model the hover gain alone stays stable with its damping across -12..12 m/s;
// the schedule's part is the trim it feeds forward (collective and attitude change with speed).
TEST(GainSchedule, TheHoverGainStaysStableAcrossSpeedsAndTheScheduleFeedsTheTrimForward) {
  const Scenario s = DefaultScenario(1.0);
  GainSchedule g(s.controller, s.vehicle, s.environment, s.dt(), s.initial.altitude);
  g.RequireAll();
  const GainGrid& grid = g.grid();
  const ControllerDesign& hover = *g.At({grid.HoverIndex(0), grid.HoverIndex(1), grid.HoverIndex(2)});
  for (int i = 0; i < static_cast<int>(grid.forward.size()); ++i) {
    const double u = grid.forward[i];
    helisim::dynamics::TrimRequest req;
    req.speed = u;
    req.altitude = s.initial.altitude;
    const helisim::dynamics::TrimResult trim = helisim::dynamics::Trim(req, s.vehicle, s.environment);
    const helisim::dynamics::LinearModel lin =
        helisim::dynamics::Linearize(trim.x, trim.u, helisim::dynamics::Wind{}, s.vehicle, s.environment);
    double r_hover, z_hover;
    ClosedLoopOn(hover, lin, s.dt(), &r_hover, &z_hover);
    const ControllerDesign& own = *g.At({i, grid.HoverIndex(1), grid.HoverIndex(2)});
    std::printf(
        "forward %5.1f m/s: hover gain radius %.5f damping %.3f | scheduled radius %.5f damping %.3f | "
        "trim pitch %.2f deg, col %.4f rad, lon %.4f rad\n",
        u, r_hover, z_hover, own.spectral_radius, own.min_damping, own.tilt_trim[1] / kDeg, own.u_trim.col,
        own.u_trim.lon);
    EXPECT_LT(own.spectral_radius, 1.0);
    EXPECT_GT(own.min_damping, 0.5) << u;
    EXPECT_LT(r_hover, 1.0) << u;
    if (std::abs(u) >= 8.0)
      EXPECT_GT(hover.u_trim.col - own.u_trim.col, 0.015) << "collective to feed forward at " << u;
  }
}
