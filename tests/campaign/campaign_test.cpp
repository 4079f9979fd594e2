// Campaigns: file loading, sampling, the run plan, the runner (threads, journal, resume), the tables
// and the HDF5 export. The runner tests use a synthetic run function (no flight) so that they test
// the campaign machinery exactly; the CLI tests (tests/tools/campaign_cli_test.cpp) fly.
#include "campaign/campaign.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <hdf5.h>

#include <gtest/gtest.h>

#include "campaign/export.h"
#include "campaign/report.h"
#include "campaign/runner.h"
#include "campaign_test_util.h"
#include "common/csv.h"
#include "sensors/rng.h"
#include "sim/errors.h"

namespace helisim::campaign {
namespace {

using test_util::Scratch;

std::string Slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const char* kMatrix =
    "format_version: 1\nname: t\nscenario: base.yaml\nseed: 7\n"
    "parameters:\n"
    "  vehicle.mass: {dist: normal, mean: 8.2, stddev: 0.1, min: 7.9, max: 8.5}\n"
    "  wind.w20: {dist: uniform, min: 0, max: 5}\n"
    "  faults[0].start: {dist: uniform, min: 1, max: 2}\n"
    "faults:\n"
    "  channels: [gyro_x, gyro_y]\n"
    "  start: 1.5\n"
    "  types:\n"
    "    - {type: stuck, value: 0, label: stuck_zero}\n"
    "    - {type: drift, magnitudes: [0.5, 0.1]}\n"
    "  runs_per_cell: 3\n"
    "fault_free_runs: 4\n";

TEST(Campaign, SamplesWhatTheDistributionSays) {
  const int n = 20000;
  auto moments = [&](const ParameterDistribution& p) {
    double s = 0, s2 = 0;
    for (int i = 0; i < n; ++i) {
      const double v = std::stod(SampleParameter(p, 11, "run", i));
      s += v;
      s2 += v * v;
    }
    const double m = s / n;
    return std::make_pair(m, s2 / n - m * m);
  };
  ParameterDistribution u;
  u.kind = DistributionKind::kUniform;
  u.key_path = "a";
  u.a = 2;
  u.b = 5;
  auto [mu, vu] = moments(u);
  // standard errors: sd/sqrt(n) of the mean; a few of them
  EXPECT_NEAR(mu, 3.5, 4 * std::sqrt(0.75 / n));
  EXPECT_NEAR(vu, 0.75, 0.03);
  ParameterDistribution g;
  g.kind = DistributionKind::kNormal;
  g.key_path = "b";
  g.a = -1;
  g.b = 0.5;
  auto [mg, vg] = moments(g);
  EXPECT_NEAR(mg, -1, 4 * 0.5 / std::sqrt(n));
  EXPECT_NEAR(vg, 0.25, 0.012);
  // truncation: never outside, mean of a symmetric truncation unchanged
  g.lo = -1.5;
  g.hi = -0.5;
  for (int i = 0; i < 2000; ++i) {
    const double v = std::stod(SampleParameter(g, 11, "run", i));
    ASSERT_GE(v, -1.5);
    ASSERT_LE(v, -0.5);
  }
  ParameterDistribution l;
  l.kind = DistributionKind::kLogUniform;
  l.key_path = "c";
  l.a = 1e-4;
  l.b = 1e-2;
  // log10 uniform on [-4, -2]: mean -3, variance 4/12
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double v = std::log10(std::stod(SampleParameter(l, 11, "run", i)));
    ASSERT_GE(v, -4 - 1e-12);
    ASSERT_LE(v, -2 + 1e-12);
    s += v;
    s2 += v * v;
  }
  EXPECT_NEAR(s / n, -3, 4 * std::sqrt(1.0 / 3 / n));
  EXPECT_NEAR(s2 / n - (s / n) * (s / n), 1.0 / 3, 0.015);
  ParameterDistribution ch;
  ch.kind = DistributionKind::kChoice;
  ch.key_path = "d";
  ch.values = {"x", "y"};
  ch.weights = {3, 1};
  int nx = 0;
  for (int i = 0; i < n; ++i) nx += SampleParameter(ch, 11, "run", i) == "x";
  EXPECT_NEAR(static_cast<double>(nx) / n, 0.75, 4 * std::sqrt(0.75 * 0.25 / n));
  ParameterDistribution li;
  li.kind = DistributionKind::kList;
  li.key_path = "e";
  li.values = {"1", "2", "3"};
  for (int i = 0; i < 9; ++i) EXPECT_EQ(SampleParameter(li, 11, "run", i), li.values[static_cast<size_t>(i % 3)]);
  // a pure function of (seed, stream, sample, key)
  EXPECT_EQ(SampleParameter(u, 11, "run", 5), SampleParameter(u, 11, "run", 5));
  EXPECT_NE(SampleParameter(u, 11, "run", 5), SampleParameter(u, 11, "calibration", 5));
}

TEST(Campaign, PlanIsAPureFunctionOfFileAndIndex) {
  Scratch d("plan");
  const Campaign c = LoadCampaign(
      d.Write("c.yaml", std::string(kMatrix) + "calibration: {runs: 5}\n"
                                               "methods: [{name: A, bank: bank.yaml}, {name: B, bank: bank.yaml}]\n"));
  // 4 fault-free + 2 channels x (1 + 2) cells x 3 runs, per method
  ASSERT_EQ(c.runs_per_method(), 4 + 2 * 3 * 3);
  ASSERT_EQ(c.total_runs(), 2 * c.runs_per_method());
  std::set<uint64_t> seeds;
  for (long i = 0; i < c.runs_per_method(); ++i) {
    const RunPlan a = PlanRun(c, i), b = PlanRun(c, i);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.overrides.key_paths.values, b.overrides.key_paths.values);
    seeds.insert(a.seed);
    // paired: method B's run flies the same seed and values
    const RunPlan m2 = PlanRun(c, i + c.runs_per_method());
    EXPECT_EQ(m2.method, 1);
    EXPECT_EQ(m2.seed, a.seed);
    EXPECT_EQ(m2.values, a.values);
  }
  EXPECT_EQ(seeds.size(), static_cast<size_t>(c.runs_per_method()));
  for (long i = 0; i < 5; ++i) EXPECT_EQ(seeds.count(PlanCalibrationRun(c, 0, i).seed), 0u);
  // the fault-free runs carry no faults[*] values; the fault runs do
  EXPECT_EQ(PlanRun(c, 0).values.size(), 2u);
  EXPECT_EQ(PlanRun(c, 4).values.size(), 3u);
  EXPECT_EQ(PlanRun(c, 4).overrides.key_paths.values[0].first, "faults");
  EXPECT_NE(PlanRun(c, 4).overrides.key_paths.values[0].second.find("gyro_x"), std::string::npos);
  // the scenario reads the values: mass as sampled
  const RunPlan p = PlanRun(c, 5);
  const sim::Scenario s = LoadRunScenario(c, p);
  EXPECT_EQ(s.seed, p.seed);
  EXPECT_EQ(common::FormatDouble(s.vehicle.mass), p.values[0].second);
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_EQ(common::FormatDouble(s.faults[0].start), p.values[2].second);
  EXPECT_THROW(PlanRun(c, c.total_runs()), sim::UsageError);
}

void ExpectError(const Scratch& d, const std::string& text, const std::vector<std::string>& parts) {
  const std::string path = d.Write("bad.yaml", text);
  try {
    LoadCampaign(path);
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const sim::ScenarioError& e) {
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << "\nmissing: " << p;
  }
}

TEST(Campaign, BadFilesNameFileLineAndKey) {
  Scratch d("bad");
  const std::string head = "format_version: 1\nscenario: base.yaml\n";
  ExpectError(d, head + "fault_free_runs: 2\nparameters:\n  vehicle.mass: {dist: gauss, mean: 1}\n",
              {"bad.yaml:5:", "parameters.vehicle.mass.dist", "expected one of"});
  ExpectError(d, head + "fault_free_runs: 2\nparamters: {}\n", {"bad.yaml:4:", "paramters", "unknown key"});
  ExpectError(d, head + "fault_free_runs: 2\nparameters:\n  vehicle.mass: {dist: uniform, min: 3, max: 2}\n",
              {"bad.yaml:5:", "max"});
  // a value the scenario rejects: the campaign's line and the scenario's message
  ExpectError(d, head + "fault_free_runs: 2\nparameters:\n  vehicle.mass: {dist: uniform, min: -3, max: 2}\n",
              {"bad.yaml:5:", "vehicle.mass", "rejects"});
  // a key path the scenario does not have
  ExpectError(d, head + "fault_free_runs: 2\nparameters:\n  vehicle.mas: 8\n", {"bad.yaml:5:", "vehicle.mas"});
  ExpectError(d, head + "faults: {channels: [gyro_q], start: 1, types: [{type: stuck}]}\n",
              {"bad.yaml:3:", "faults.channels", "gyro_q"});
  ExpectError(d, head + "faults:\n  channels: [gyro_x]\n  start: 1\n  types:\n    - {type: drift, factor: 2}\n",
              {"base.yaml", "factor"});
  ExpectError(d, head + "fault_free_runs: 0\n", {"no runs"});
}

/// A synthetic run function: outcomes are a function of the plan alone; run 3 of every method
/// throws (a crashing run), calibration runs feed a calibrator.
RunRecord FakeFly(const Campaign& c, const RunPlan& plan, const RunContext& ctx) {
  if (plan.calibration) {
    auto cal = std::make_unique<fdi::ThresholdCalibrator>(std::vector<std::string>{"gyro_x", "gyro_y", "gyro_z"}, 0.01);
    cal->BeginRun();
    Rng rng(plan.seed);
    for (int k = 0; k < 2000; ++k) {
      Eigen::VectorXd s(3);
      for (int j = 0; j < 3; ++j) s[j] = std::abs(rng.Normal());
      cal->Add(s, s);
    }
    cal->EndRun();
    *ctx.calibrator = std::move(cal);
    RunRecord r = ErrorRecord(c, plan, "");
    r.status = "completed";
    return r;
  }
  if (plan.index % c.runs_per_method() == 3) throw std::runtime_error("synthetic crash");
  RunRecord r = ErrorRecord(c, plan, "");
  r.status = plan.index % 7 == 5 ? "diverged" : "completed";
  r.status_reason = r.status == "diverged" ? "synthetic, with, commas" : "";
  r.duration_flown = 4.0;
  Rng rng(plan.seed);
  const CampaignCell& cell = c.cells[static_cast<size_t>(plan.cell)];
  if (!cell.fault_free()) {
    r.detected = rng.Uniform() < 0.7;
    r.detection_time_s = r.detected ? rng.Uniform(0.0, 2.0) : -1;
    r.isolated_channel = r.detected ? (rng.Uniform() < 0.9 ? cell.channel : "gyro_z") : "";
    r.peak_statistic = rng.Uniform(0, 50);
  }
  r.false_alarms = static_cast<long>(rng.Uniform() * 2);
  r.false_alarm_detail = "gyro_x:" + std::to_string(r.false_alarms) + ":" + common::FormatDouble(rng.Uniform(0, 10)) +
                         ";gyro_y:0:" + common::FormatDouble(rng.Uniform(0, 10));
  if (ctx.thresholds) r.status_reason += "thr" + std::to_string(ctx.thresholds->size());
  if (!ctx.training_csv.empty()) {
    TrainingCsvWriter w(ctx.training_csv, false);
    std::vector<sim::LogColumn> cols = {{"t", "s", ""},        {"u_col", "rad", ""}, {"u_lat", "rad", ""},
                                        {"u_lon", "rad", ""},  {"u_ped", "rad", ""}, {"gyro_x", "rad/s", ""},
                                        {"gps_new", "0/1", ""}};
    if (!cell.fault_free()) cols.push_back({"fault_" + cell.channel, "0/1", ""});
    w.Begin(cols);
    // a diverged run ends early: fewer rows
    const int rows = r.status == "diverged" ? 20 : 41;
    for (int k = 0; k < rows; ++k) {
      std::vector<double> v = {0.01 * k, 0.1, 0.2, 0.3, 0.4, std::sin(0.1 * k), static_cast<double>(k % 2)};
      if (!cell.fault_free()) v.push_back(k >= 15 ? 1.0 : 0.0);
      w.Row(v);
    }
    w.Commit();
  }
  return r;
}

CampaignRunSummary Fly(const Campaign& c, const std::string& out, int jobs, bool resume = false, long max_runs = -1,
                       const std::string& training = "") {
  CampaignRunOptions o;
  o.out_dir = out;
  o.jobs = jobs;
  o.resume = resume;
  o.fly = FakeFly;
  o.max_runs = max_runs;
  o.training_dir = training;
  return RunCampaign(c, o);
}

TEST(CampaignRunner, SameRunsCsvWhateverTheJobsAndACrashIsRecorded) {
  Scratch d("jobs");
  const Campaign c = LoadCampaign(d.Write("c.yaml", std::string(kMatrix) + "calibration: {runs: 4}\n"));
  const auto s1 = Fly(c, d.Path("j1"), 1);
  const auto s3 = Fly(c, d.Path("j3"), 3);
  ASSERT_TRUE(s1.complete);
  ASSERT_TRUE(s3.complete);
  const std::string a = Slurp(d.Path("j1") + "/runs.csv"), b = Slurp(d.Path("j3") + "/runs.csv");
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  // one row per run, sorted, the crash recorded with its reason, the rest flown
  std::istringstream in(a);
  std::string line;
  std::getline(in, line);
  long expect = 0;
  while (std::getline(in, line)) {
    const RunRecord r = ParseRunRow(c, line);
    EXPECT_EQ(r.run, expect);
    if (r.run == 3) {
      EXPECT_EQ(r.status, "error");
      EXPECT_EQ(r.status_reason, "synthetic crash");
    } else {
      EXPECT_NE(r.status, "error");
      EXPECT_NE(r.status_reason.find("thr3"), std::string::npos);  // calibrated thresholds reached the runs
    }
    ++expect;
  }
  EXPECT_EQ(expect, c.total_runs());
  ASSERT_EQ(s1.thresholds.size(), 1u);
  EXPECT_EQ(s1.thresholds[0].size(), 3u);
  // a non-empty directory is refused without --resume
  EXPECT_THROW(Fly(c, d.Path("j1"), 1), sim::UsageError);
}

TEST(CampaignRunner, ResumeLosesNothingAndFliesNothingTwice) {
  Scratch d("resume");
  const Campaign c = LoadCampaign(d.Write("c.yaml", std::string(kMatrix) + "calibration: {runs: 3}\n"));
  Fly(c, d.Path("ref"), 2);
  const auto part = Fly(c, d.Path("cut"), 2, false, 7);
  EXPECT_FALSE(part.complete);
  EXPECT_EQ(part.done, 7);
  EXPECT_FALSE(std::filesystem::exists(d.Path("cut") + "/runs.csv"));
  // a torn last line, as a kill during a write leaves it
  { std::ofstream(d.Path("cut") + "/journal.csv", std::ios::app) << "99,123,defa"; }
  const auto rest = Fly(c, d.Path("cut"), 2, true);
  EXPECT_TRUE(rest.complete);
  EXPECT_EQ(rest.resumed, 7);
  EXPECT_EQ(rest.flown_now, c.total_runs() - 7);
  EXPECT_EQ(Slurp(d.Path("cut") + "/runs.csv"), Slurp(d.Path("ref") + "/runs.csv"));
  // the journal holds each run once
  std::ifstream j(d.Path("cut") + "/journal.csv");
  std::string line;
  std::set<long> seen;
  int n = 0;
  while (std::getline(j, line))
    if (++n > 2) EXPECT_TRUE(seen.insert(std::stol(line)).second) << line;
  EXPECT_EQ(static_cast<long>(seen.size()), c.total_runs());
  // resuming another campaign in that directory is refused
  const Campaign other = LoadCampaign(d.Write("o.yaml", std::string(kMatrix) + "calibration: {runs: 4}\n"));
  EXPECT_THROW(Fly(other, d.Path("cut"), 1, true), sim::UsageError);
}

// runs.csv and the journal are read line by line: a line break inside a field is written as a space
// (the field quoted by common/csv.h as before), and the row reads back.
TEST(CampaignRunner, ALineBreakInAFieldIsWrittenAsASpace) {
  RunRecord r;
  r.run = 3;
  r.seed = 42;
  r.method = "okid";
  r.fault_case = "fault_free";
  r.status = "error";
  r.status_reason = "set-up failed:\nline two, \"quoted\"\r\n";
  const std::string row = FormatRunRow(r);
  EXPECT_EQ(row.find('\n'), row.size() - 1) << row;
  EXPECT_EQ(row.find('\r'), std::string::npos) << row;
  EXPECT_NE(row.find(",error,\"set-up failed: line two, \"\"quoted\"\"  \","), std::string::npos) << row;
  const RunRecord back = ParseRunRow(Campaign{}, row.substr(0, row.size() - 1));
  EXPECT_EQ(back.status_reason, "set-up failed: line two, \"quoted\"  ");
  EXPECT_EQ(back.method, "okid");
  EXPECT_EQ(back.seed, 42u);
}

TEST(CampaignReport, TablesAgreeWithRunsCsv) {
  Scratch d("tables");
  const Campaign c = LoadCampaign(d.Write("c.yaml", kMatrix));
  Fly(c, d.Path("o"), 2);
  const CampaignReport rep = BuildCampaignReport(c, d.Path("o"), {});
  WriteCampaignTables(c, rep, d.Path("o"));
  // recount from runs.csv by hand
  std::istringstream in(Slurp(d.Path("o") + "/runs.csv"));
  std::string line;
  std::getline(in, line);
  std::map<std::string, std::array<double, 4>> cnt;  // case/channel -> runs, detected, sum t, false alarms
  long ff_alarms_x = 0;
  while (std::getline(in, line)) {
    const RunRecord r = ParseRunRow(c, line);
    if (r.fault_channel.empty()) {
      if (r.status != "error") ff_alarms_x += r.false_alarms;  // all on gyro_x in FakeFly
      continue;
    }
    auto& e = cnt[r.fault_case + "/" + r.fault_channel];
    e[0] += 1;
    e[1] += r.detected;
    e[2] += r.detected ? r.detection_time_s : 0;
    e[3] += r.false_alarms;
  }
  ASSERT_EQ(rep.cells.size(), cnt.size());
  for (const auto& a : rep.cells) {
    const auto& e = cnt.at(a.fault_case + "/" + a.channel);
    EXPECT_EQ(a.runs, static_cast<long>(e[0]));
    EXPECT_EQ(a.detected, static_cast<long>(e[1]));
    EXPECT_EQ(a.false_alarms, static_cast<long>(e[3]));
    if (a.detected > 0) {
      EXPECT_NEAR(a.mean_time(), e[2] / e[1], 1e-12);
    }
    EXPECT_EQ(a.undetected() + a.detected + a.failed, a.runs);
  }
  for (const auto& f : rep.false_alarms)
    if (f.channel == "gyro_x") EXPECT_EQ(f.alarms, ff_alarms_x);
  // tables.csv holds the same numbers
  std::istringstream t(Slurp(d.Path("o") + "/tables.csv"));
  std::getline(t, line);
  int rows = 0;
  while (std::getline(t, line)) {
    const auto f = common::SplitCsvLine(line);
    const auto& e = cnt.at(f[1] + "/" + f[2]);
    EXPECT_EQ(std::stol(f[3]), static_cast<long>(e[0]));
    EXPECT_EQ(std::stol(f[5]), static_cast<long>(e[1]));
    ++rows;
  }
  EXPECT_EQ(rows, static_cast<int>(cnt.size()));
  const std::string md = Slurp(d.Path("o") + "/tables.md");
  EXPECT_NE(md.find("| Mean detection time (s) |"), std::string::npos);
  EXPECT_NE(md.find("GYRO_X"), std::string::npos);
}

TEST(CampaignReport, PoissonAndWilsonIntervals) {
  // chi-square quantiles against tabulated values
  EXPECT_NEAR(ChiSquareQuantile(0.975, 2), 7.377758908, 1e-6);
  EXPECT_NEAR(ChiSquareQuantile(0.025, 10), 3.246972780, 1e-6);
  FalseAlarmAggregate f;
  f.alarms = 0;
  f.hours = 1.0;
  EXPECT_NEAR(f.rate_hi(), 3.688879454, 1e-6);  // the "rule of three" bound for zero events
  EXPECT_EQ(f.rate_lo(), 0.0);
  const auto w = WilsonInterval(5, 10);
  EXPECT_NEAR(w.first, 0.2366, 1e-4);
  EXPECT_NEAR(w.second, 0.7634, 1e-4);
}

TEST(CampaignExport, Hdf5ReadsBackWithLabelsAndMask) {
  Scratch d("h5");
  const Campaign c = LoadCampaign(d.Write("c.yaml", kMatrix));
  Fly(c, d.Path("o"), 2, false, -1, d.Path("train"));
  const std::string h5 = BuildTrainingHdf5(c, d.Path("o"), d.Path("train"));
  hid_t f = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  auto dims = [&](const char* name) {
    hid_t ds = H5Dopen2(f, name, H5P_DEFAULT);
    hid_t sp = H5Dget_space(ds);
    std::vector<hsize_t> d3(static_cast<size_t>(H5Sget_simple_extent_ndims(sp)));
    H5Sget_simple_extent_dims(sp, d3.data(), nullptr);
    H5Sclose(sp);
    H5Dclose(ds);
    return d3;
  };
  const auto ld = dims("labels");
  ASSERT_EQ(ld.size(), 3u);
  const hsize_t R = ld[0], S = ld[1], C = ld[2];
  EXPECT_EQ(R, static_cast<hsize_t>(c.total_runs()));
  EXPECT_EQ(S, 41u);
  std::vector<uint8_t> labels(R * S * C), mask(R * S);
  hid_t ds = H5Dopen2(f, "labels", H5P_DEFAULT);
  ASSERT_GE(H5Dread(ds, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, labels.data()), 0);
  H5Dclose(ds);
  ds = H5Dopen2(f, "mask", H5P_DEFAULT);
  ASSERT_GE(H5Dread(ds, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, mask.data()), 0);
  H5Dclose(ds);
  std::vector<double> sens(R * S * C);
  ds = H5Dopen2(f, "sensors", H5P_DEFAULT);
  ASSERT_GE(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, sens.data()), 0);
  H5Dclose(ds);
  H5Fclose(f);
  // channel index of gyro_x / gyro_y in sensor_names order (ChannelName order: gyro first)
  for (hsize_t r = 0; r < R; ++r) {
    const RunPlan p = PlanRun(c, static_cast<long>(r));
    const CampaignCell& cell = c.cells[static_cast<size_t>(p.cell)];
    const bool crashed = r == 3;
    const bool diverged = !crashed && r % 7 == 5;
    const hsize_t rows = crashed ? 0 : diverged ? 20 : 41;
    for (hsize_t k = 0; k < S; ++k) {
      ASSERT_EQ(mask[r * S + k], k < rows ? 1 : 0) << "run " << r << " sample " << k;
      for (hsize_t j = 0; j < 2; ++j) {
        const bool faulty = !cell.fault_free() && cell.channel == (j == 0 ? "gyro_x" : "gyro_y");
        ASSERT_EQ(labels[(r * S + k) * C + j], (k < rows && faulty && k >= 15) ? 1 : 0) << r << " " << k << " " << j;
      }
      if (k < rows)
        EXPECT_DOUBLE_EQ(sens[(r * S + k) * C + 0], std::sin(0.1 * static_cast<double>(k)));
      else
        EXPECT_TRUE(std::isnan(sens[(r * S + k) * C + 0]));
    }
  }
}

}  // namespace
}  // namespace helisim::campaign
