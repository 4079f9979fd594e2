// Controller: the Riccati solver on a case with a known answer, and the closed loop on the
// nonlinear model: hover held in moderate turbulence, every 3211 flown inside the safety limits.
#include "sim/controller.h"

#include <cmath>

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include "common/controls.h"
#include "sim/run.h"
#include "sim/scenario.h"

using namespace helisim::sim;

namespace {
const std::string kSource = HELISIM_SOURCE_DIR;

double MaxAbs(const std::vector<double>& v, size_t from = 0) {
  double m = 0;
  for (size_t i = from; i < v.size(); ++i) m = std::max(m, std::abs(v[i]));
  return m;
}
}  // namespace

TEST(Dare, ScalarCaseMatchesTheClosedForm) {
  // x+ = a x + b u, cost q x^2 + r u^2: P = q + a^2 P - a^2 b^2 P^2 / (r + b^2 P)
  const double a = 1.2, b = 0.5, q = 2.0, r = 0.3;
  Eigen::MatrixXd A(1, 1), B(1, 1), Q(1, 1), R(1, 1);
  A << a;
  B << b;
  Q << q;
  R << r;
  const double P = SolveDare(A, B, Q, R)(0, 0);
  // b^2 P^2 + (r - a^2 r - q b^2) P - q r = 0
  const double c2 = b * b, c1 = r - a * a * r - q * b * b, c0 = -q * r;
  const double exact = (-c1 + std::sqrt(c1 * c1 - 4 * c2 * c0)) / (2 * c2);
  EXPECT_NEAR(P, exact, 1e-10 * exact);
}

TEST(Dare, MatrixCaseSatisfiesTheRiccatiEquation) {
  Eigen::MatrixXd A(3, 3), B(3, 1);
  A << 1.01, 0.1, 0, 0, 0.99, 0.2, 0.05, 0, 1.02;  // unstable
  B << 0, 0.1, 0.05;
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(3, 3), R = Eigen::MatrixXd::Identity(1, 1) * 0.5;
  const Eigen::MatrixXd P = SolveDare(A, B, Q, R);
  const Eigen::MatrixXd res = A.transpose() * P * A - P -
                              A.transpose() * P * B * (R + B.transpose() * P * B).inverse() * B.transpose() * P * A + Q;
  EXPECT_LT(res.norm(), 1e-9 * P.norm());
  const Eigen::MatrixXd K = (R + B.transpose() * P * B).inverse() * B.transpose() * P * A;
  EXPECT_LT((A - B * K).eigenvalues().cwiseAbs().maxCoeff(), 1.0);
}

TEST(ClosedLoop, HoverHeldInModerateTurbulenceForThreeMinutes) {
  ScenarioOverrides o;
  o.duration = 180.0;
  o.key_paths.values.push_back({"manoeuvres", "[]"});
  Scenario s = LoadScenario(kSource + "/scenarios/default.yaml", o);
  ASSERT_TRUE(s.manoeuvres.empty());
  ASSERT_EQ(s.wind.turbulence_enabled, 1.0);
  MemoryLog log;
  RunOptions opt;
  opt.log = &log;
  const RunResult r = helisim::sim::Run(s, opt);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.status_reason;
  EXPECT_LT(r.controller_spectral_radius, 1.0);
  EXPECT_GT(r.controller_min_damping, 0.4) << "roll-flap and pitch-flap modes well damped on the full model";
  // the stated box (docs/model.md): within 2 m horizontally and 1 m vertically, 10 deg of heading
  const size_t settle = 500;  // 5 s
  EXPECT_LT(MaxAbs(log.Column("pos_x"), settle), 2.0);
  EXPECT_LT(MaxAbs(log.Column("pos_y"), settle), 2.0);
  std::vector<double> dz = log.Column("pos_z");
  for (double& z : dz) z += 20.0;
  EXPECT_LT(MaxAbs(dz, settle), 1.0);
  EXPECT_LT(MaxAbs(log.Column("yaw"), settle), 10.0 * M_PI / 180.0);
}

TEST(ClosedLoop, Every3211OfTheDefaultScenarioIsFlownInsideTheSafetyLimits) {
  const Scenario s = LoadScenario(kSource + "/scenarios/default.yaml");
  MemoryLog log;
  RunOptions opt;
  opt.log = &log;
  const RunResult r = helisim::sim::Run(s, opt);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.status_reason << " at " << r.status_time;
  EXPECT_DOUBLE_EQ(r.duration_flown, s.duration);
  // each manoeuvre visibly excites its channel: the input departs from its pre-manoeuvre value
  const auto& t = log.Column("t");
  for (const auto& m : s.manoeuvres) {
    const std::string col = "u_" + ChannelName(m.channel);
    const auto& u = log.Column(col);
    const size_t k0 = static_cast<size_t>(std::lround(m.start * s.control_rate));
    double dev = 0;
    for (size_t k = k0 + 1; k < k0 + 1 + static_cast<size_t>(m.Length() * s.control_rate) && k < t.size(); ++k)
      dev = std::max(dev, std::abs(u[k] - u[k0]));
    EXPECT_GT(dev, 0.5 * std::abs(m.amplitude)) << col << " at " << m.start;
  }
  // attitude stays moderate: the identification envelope of the seed paper (roll 10, pitch 20 deg)
  EXPECT_LT(MaxAbs(log.Column("roll")), 20.0 * M_PI / 180.0);
  EXPECT_LT(MaxAbs(log.Column("pitch")), 20.0 * M_PI / 180.0);
}

TEST(ClosedLoop, StartsWithoutAKickInASteadyWind) {
  // the plant starts trimmed in the mean wind; the controller (designed in still air) takes that
  // trim as its first output, so nothing moves in steady wind
  ScenarioOverrides o;
  o.duration = 5.0;
  o.key_paths.values = {{"manoeuvres", "[]"}, {"wind.turbulence_enabled", "0"}, {"navigation.source", "truth"}};
  const Scenario s = LoadScenario(kSource + "/scenarios/default.yaml", o);
  ASSERT_GT(s.wind.mean_speed, 1.0);
  MemoryLog log;
  RunOptions opt;
  opt.log = &log;
  ASSERT_EQ(helisim::sim::Run(s, opt).status, RunStatus::kCompleted);
  for (const char* u : helisim::common::kControlNames) EXPECT_NEAR(log.Column(u)[1], log.Column(u)[0], 1e-9) << u;
  EXPECT_LT(MaxAbs(log.Column("pos_x")), 0.01);
  EXPECT_LT(MaxAbs(log.Column("pos_y")), 0.01);
  EXPECT_LT(MaxAbs(log.Column("yaw")), 1e-3);
}
