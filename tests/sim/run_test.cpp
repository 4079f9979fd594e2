// The closed loop: determinism, the input/state pairing of the log, outcomes (crash, divergence,
// interruption) as results, and the CSV writer's round-trip floats.
#include "sim/run.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "sensors/rng.h"
#include "sim/errors.h"
#include "sim/log.h"
#include "sim/scenario.h"
#include "tests/sim/sim_test_util.h"

using namespace helisim::sim;

namespace {
const std::string kSource = HELISIM_SOURCE_DIR;

Scenario Short(double duration, std::vector<std::pair<std::string, std::string>> kp = {}) {
  return test_util::DefaultScenario(duration, std::move(kp));
}
RunResult Fly(const Scenario& s, MemoryLog* log) { return test_util::FlyScenario(s, log); }
}  // namespace

TEST(Run, SameSeedSameLogDifferentSeedDifferentWind) {
  const Scenario a = Short(5.0);
  MemoryLog l1, l2, l3;
  Fly(a, &l1);
  Fly(a, &l2);
  ASSERT_EQ(l1.rows(), 501u);
  for (const auto& c : l1.columns()) {
    const auto& x = l1.Column(c.name);
    const auto& y = l2.Column(c.name);
    ASSERT_EQ(x.size(), y.size());
    EXPECT_EQ(0, std::memcmp(x.data(), y.data(), x.size() * sizeof(double))) << c.name;
  }
  ScenarioOverrides o;
  o.duration = 5.0;
  o.seed = 2;
  Fly(LoadScenario(kSource + "/scenarios/default.yaml", o), &l3);
  EXPECT_NE(l1.Column("wind_x")[300], l3.Column("wind_x")[300]);
}

TEST(Run, RowKHoldsTheInputInForceAtTk) {
  // a 3211 starting at 2 s: its first pulse is applied over [2.00, 2.01), so it first appears in the
  // row of t = 2.01; the row of t = 2.00 still holds the input applied over [1.99, 2.00)
  const Scenario s =
      Short(4.0, {{"manoeuvres", "[{type: \"3211\", channel: ped, start: 2, amplitude: 0.05, unit_time: 0.2}]"}});
  MemoryLog log;
  const RunResult r = Fly(s, &log);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.status_reason;
  const auto& u = log.Column("u_ped");
  const auto& t = log.Column("t");
  EXPECT_DOUBLE_EQ(t[200], 2.0);
  EXPECT_LT(std::abs(u[200] - u[199]), 0.01);
  EXPECT_GT(u[201] - u[200], 0.04);
  // row 0 holds the trim input, in force before the start
  EXPECT_DOUBLE_EQ(log.Column("u_col")[0], r.trim.u.col);
  EXPECT_DOUBLE_EQ(log.Column("u_ped")[0], r.trim.u.ped);
  // the true state in row 0 is the trim state at the initial point
  EXPECT_DOUBLE_EQ(log.Column("pos_z")[0], -20.0);
  EXPECT_DOUBLE_EQ(log.Column("omega_rotor")[0], r.trim.x[helisim::dynamics::kOmega]);
}

TEST(Run, GroundImpactIsACrashOutcome) {
  const Scenario s =
      Short(10.0, {{"initial.altitude", "3"},
                   {"manoeuvres", "[{type: doublet, channel: col, start: 0.5, amplitude: -0.4, unit_time: 4}]"}});
  MemoryLog log;
  const RunResult r = Fly(s, &log);
  EXPECT_EQ(r.status, RunStatus::kCrashed);
  // the touchdown is located by the integrator's root finding, between ticks, and judged by its sink rate
  EXPECT_NE(r.status_reason.find("hard touchdown"), std::string::npos) << r.status_reason;
  EXPECT_GT(r.status_time, 0.5);
  EXPECT_LT(r.status_time, 5.0);
  // the log ends at the last tick before the impact, nothing after it
  EXPECT_LE(log.Column("t").back(), r.status_time);
  EXPECT_GT(log.Column("t").back() + 0.01, r.status_time);
  EXPECT_DOUBLE_EQ(r.duration_flown, r.status_time);
}

TEST(Run, AttitudeBeyondTheSafetyLimitIsADivergenceOutcome) {
  const Scenario s =
      Short(10.0, {{"safety.max_tilt_deg", "1"},
                   {"manoeuvres", "[{type: \"3211\", channel: lat, start: 1, amplitude: 0.02, unit_time: 0.5}]"}});
  const RunResult r = Fly(s, nullptr);
  EXPECT_EQ(r.status, RunStatus::kDiverged);
  EXPECT_NE(r.status_reason.find("attitude beyond limit"), std::string::npos) << r.status_reason;
}

TEST(Run, StopFlagEndsTheRunAsInterrupted) {
  const Scenario s = Short(10.0);
  std::atomic<bool> stop{true};
  RunOptions opt;
  opt.stop = &stop;
  const RunResult r = helisim::sim::Run(s, opt);
  EXPECT_EQ(r.status, RunStatus::kInterrupted);
  EXPECT_EQ(r.status_time, 0.0);
}

TEST(Run, TicksAreReachedExactlyAndCounted) {
  const Scenario s = Short(2.0);
  MemoryLog log;
  const RunResult r = Fly(s, &log);
  EXPECT_EQ(r.ticks, 200);
  const auto& t = log.Column("t");
  for (size_t k = 0; k < t.size(); ++k) EXPECT_EQ(t[k], static_cast<double>(k) * 0.01);
  EXPECT_EQ(r.integrator.restarts, 199);
  EXPECT_GT(r.integrator.rhs_evals, 0);
}

TEST(CsvLog, FloatsReadBackBitIdentical) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("helisim_csv_roundtrip_" + std::to_string(::getpid()) + ".csv"))
          .string();
  helisim::Rng rng(7);
  std::vector<std::vector<double>> rows;
  {
    CsvLogWriter w(path);
    w.Begin({{"a", "", ""}, {"b", "", ""}, {"c", "", ""}});
    for (int i = 0; i < 2000; ++i) {
      // one draw per statement: the operands of '*' are evaluated in an unspecified order
      const double mantissa = rng.Normal();
      const double exponent = rng.Uniform(-300, 300);
      const double b = rng.Uniform();
      std::vector<double> r = {mantissa * std::pow(10.0, exponent), b, 1.0 / (i + 1)};
      rows.push_back(r);
      w.Row(r);
    }
    w.End();
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "a,b,c");
  for (const auto& r : rows) {
    ASSERT_TRUE(std::getline(in, line));
    std::stringstream ss(line);
    std::string cell;
    for (double v : r) {
      std::getline(ss, cell, ',');
      const double back = std::strtod(cell.c_str(), nullptr);
      EXPECT_EQ(0, std::memcmp(&back, &v, sizeof(double))) << cell;
    }
  }
  std::filesystem::remove(path);
}

TEST(CsvLog, UnwritablePathThrows) {
  CsvLogWriter w("/nonexistent-dir/x.csv");
  EXPECT_THROW(w.Begin({{"t", "s", ""}}), OutputError);
}

TEST(Run, DefaultIntegratorMatchesATightReferenceOnTheHelicopter) {
  // the measurement behind the default (docs/model.md "Integrator choice"), on 10 s of turbulent hover
  // with a collective 3211: the built-in Dormand-Prince 5(4) at rtol 1e-4 against ARKODE's at
  // rtol 1e-12 (an independent implementation of the same table)
  // navigation on the truth: the sensors' quantization would turn a 1e-12 difference of the state
  // into a one-LSB step and the closed loop would carry it; this measures the integrator alone
  Scenario s = Short(25.0, {{"navigation.source", "truth"}});
  ASSERT_EQ(s.integrator.method, IntegratorMethod::kDopri5);
  Scenario ref = s;
  ref.integrator.method = IntegratorMethod::kArkodeErk;
  ref.integrator.rtol = 1e-12;
  ref.integrator.atol = 1e-14;
  MemoryLog a, b;
  Fly(s, &a);
  Fly(ref, &b);
  double pos = 0, att = 0;
  for (const char* c : {"pos_x", "pos_y", "pos_z"})
    for (size_t i = 0; i < a.rows(); ++i) pos = std::max(pos, std::abs(a.Column(c)[i] - b.Column(c)[i]));
  for (const char* c : {"roll", "pitch", "yaw"})
    for (size_t i = 0; i < a.rows(); ++i) att = std::max(att, std::abs(a.Column(c)[i] - b.Column(c)[i]));
  EXPECT_LT(pos, 1e-6);  // m: a thousandth of the DGPS noise
  EXPECT_LT(att, 1e-6);  // rad
}
