// helisim campaign: Monte Carlo campaigns on threads (--jobs) or MPI ranks (mpirun)
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include <unistd.h>

#include "campaign/campaign.h"
#include "campaign/export.h"
#include "campaign/log_campaign.h"
#include "campaign/mpi.h"
#include "campaign/report.h"
#include "campaign/runner.h"
#include "common/file.h"
#include "fdi/io/model_io.h"
#include "sim/errors.h"
#include "sim/run.h"
#include "sim/summary.h"
#include "tools/campaign_plots.h"
#include "tools/commands.h"
#include "tools/interrupt.h"
#include "tools/run_plots.h"

namespace fs = std::filesystem;

namespace helisim::tools {
namespace {

struct CampaignArgs {
  std::string file;
  std::string out;
  int jobs = 1;
  bool resume = false;
  long replay = -1;
  std::string from;
  std::string training;
  bool no_plots = false;
  long stop_after = -1;
  bool quiet = false;
};

std::string Duration(double s) {
  char buf[32];
  if (!(s >= 0) || s > 1e7) return "--:--";
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600)
    std::snprintf(buf, sizeof(buf), "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(buf, sizeof(buf), "%02ld:%02ld", t / 60, t % 60);
  return buf;
}

/// A bar on a terminal (stderr), plain lines every 10 % (or 30 s) otherwise.
class Progress {
 public:
  explicit Progress(bool quiet) : tty_(isatty(fileno(stderr)) != 0), quiet_(quiet) {}
  void operator()(const campaign::CampaignProgress& p) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    if (p.stage != "runs") {
      if (p.stage != last_stage_) std::fprintf(stderr, "%s%s ...\n", tty_ && bar_shown_ ? "\n" : "", p.stage.c_str());
      last_stage_ = p.stage;
      return;
    }
    if (last_stage_ != "runs") {
      last_stage_ = "runs";
      start_done_ = p.done;
      t0_ = now;
    }
    const double el = std::chrono::duration<double>(now - t0_).count();
    const long session = p.done - start_done_;
    const double rate = el > 0 ? session / el : 0.0;
    const double eta = rate > 0 ? (p.total - p.done) / rate : -1;
    const double frac = p.total > 0 ? static_cast<double>(p.done) / static_cast<double>(p.total) : 1.0;
    if (tty_) {
      if (std::chrono::duration<double>(now - last_).count() < 0.1 && p.done != p.total) return;
      last_ = now;
      const int width = 30, full = static_cast<int>(frac * width);
      std::string bar(static_cast<size_t>(full), '#');
      bar.append(static_cast<size_t>(width - full), '.');
      std::fprintf(stderr, "\r[%s] %ld/%ld runs  %.1f runs/s  elapsed %s  ETA %s ", bar.c_str(), p.done, p.total, rate,
                   Duration(el).c_str(), Duration(eta).c_str());
      bar_shown_ = true;
      if (p.done == p.total) std::fprintf(stderr, "\n");
    } else {
      const int decile = static_cast<int>(frac * 10);
      if (decile == last_decile_ && std::chrono::duration<double>(now - last_).count() < 30 && p.done != p.total)
        return;
      if (p.done == last_done_) return;
      last_decile_ = decile;
      last_ = now;
      last_done_ = p.done;
      std::fprintf(stderr, "campaign: %ld/%ld runs (%.0f %%), %.1f runs/s, elapsed %s, ETA %s\n", p.done, p.total,
                   100 * frac, rate, Duration(el).c_str(), Duration(eta).c_str());
    }
  }
  void Finish() {
    if (tty_ && bar_shown_) std::fprintf(stderr, "\n");
    bar_shown_ = false;
  }

 private:
  bool tty_, quiet_;
  bool bar_shown_ = false;
  std::string last_stage_;
  long start_done_ = 0, last_done_ = -1;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now(), last_ = t0_;
};

void PrepareDir(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw sim::OutputError(dir + ": exists and is not a directory");
    if (!fs::is_empty(dir, ec)) throw sim::UsageError(dir + ": directory exists and is not empty");
  } else {
    fs::create_directories(dir, ec);
    if (ec) throw sim::OutputError(dir + ": cannot create directory: " + ec.message());
  }
}

std::string ThresholdsYaml(const std::vector<fdi::ChannelThreshold>& t) {
  std::string s = "# calibrated thresholds of the campaign run (channel: threshold, mean, stddev)\n";
  for (const auto& c : t)
    s += c.channel + ": {threshold: " + common::FormatDouble(c.threshold) + ", mean: " + common::FormatDouble(c.mean) +
         ", stddev: " + common::FormatDouble(c.stddev) + "}\n";
  return s;
}

int DoReplay(const CampaignArgs& a, const campaign::Campaign& c) {
  const campaign::RunPlan plan = campaign::PlanRun(c, a.replay);
  std::vector<fdi::ChannelThreshold> thresholds;
  if (c.calibration.enabled) {
    if (!a.from.empty()) {
      thresholds = campaign::ReadCalibratedThresholds(c, plan.method, a.from);
    } else {
      std::fprintf(stderr, "campaign: calibrating again (%ld runs per method; --from DIR reads a campaign's)\n",
                   c.calibration.runs);
      thresholds = campaign::CalibrateInMemory(c, a.jobs)[static_cast<size_t>(plan.method)];
    }
  }
  PrepareDir(a.out);
  campaign::RunContext ctx;
  ctx.thresholds = c.calibration.enabled ? &thresholds : nullptr;
  const sim::Scenario sc = campaign::PrepareCampaignScenario(c, plan, ctx);
  common::WriteFileAtomic(a.out + "/scenario.resolved.yaml", sc.resolved_yaml);
  if (c.calibration.enabled) common::WriteFileAtomic(a.out + "/thresholds.yaml", ThresholdsYaml(thresholds));
  auto csv = std::make_unique<sim::CsvLogWriter>(a.out + "/log.csv");
  sim::MemoryLog memory;
  sim::TeeLog tee;
  tee.Add(csv.get());
  if (!a.no_plots) tee.Add(&memory);
  InterruptScope interrupt;
  sim::RunOptions opt;
  opt.log = &tee;
  opt.stop = interrupt.flag();
  std::printf("helisim: replaying run %ld of %s (method %s, %s, seed %llu)\n", a.replay, a.file.c_str(),
              c.methods[static_cast<size_t>(plan.method)].name.c_str(),
              c.cells[static_cast<size_t>(plan.cell)].CaseName().c_str(), static_cast<unsigned long long>(plan.seed));
  const sim::RunResult r = sim::Run(sc, opt);
  csv.reset();
  common::WriteFileAtomic(a.out + "/summary.json", sim::SummaryJson(sc, r, HELISIM_VERSION));
  common::WriteFileAtomic(a.out + "/events.csv", sim::EventsCsv(r));
  common::WriteFileAtomic(a.out + "/row.csv",
                          campaign::RunsCsvHeader(c) + campaign::FormatRunRow(campaign::RecordOf(c, plan, r)));
  if (!a.no_plots) WriteRunPlots(sc, memory, a.out);
  std::printf("status: %s (%s); outputs in %s/ (row.csv is the run's runs.csv row)\n",
              sim::RunStatusName(r.status).c_str(), r.status_reason.c_str(), a.out.c_str());
  return r.status == sim::RunStatus::kInterrupted ? interrupt.exit_code() : 0;
}

int DoCampaign(const CampaignArgs& a) {
  const bool mpi = campaign::LaunchedByMpirun();
  const char* env_rank = std::getenv("OMPI_COMM_WORLD_RANK");
  const bool lead = !env_rank || std::string(env_rank) == "0";
  // every rank validates the file before MPI starts (a bad file ends every rank the same way)
  campaign::Campaign c;
  try {
    c = campaign::LoadCampaign(a.file);
  } catch (...) {
    if (!lead) std::exit(2);  // rank 0 reports it
    throw;
  }
  if (a.replay >= 0) {
    if (c.log_base)
      throw sim::UsageError(a.file +
                            ": --replay flies a scenario; a log campaign's run is a window of a log: "
                            "run helisim fdi on it (its log_window and faults[0].start are in runs.csv)");
    return DoReplay(a, c);
  }
  std::unique_ptr<campaign::CampaignComm> comm = mpi ? campaign::StartMpiIfLaunched(nullptr, nullptr) : nullptr;
  const int rank = comm ? comm->rank() : 0;
  const int size = comm ? comm->size() : 1;

  InterruptScope interrupt;
  Progress progress(a.quiet || rank != 0);
  if (rank == 0 && !a.quiet)
    std::fprintf(stderr,
                 "campaign %s: %ld runs (%zu methods x %ld), %ld calibration runs per method, %d jobs x %d ranks\n",
                 c.name.c_str(), c.total_runs(), c.methods.size(), c.runs_per_method(),
                 c.calibration.enabled ? c.calibration.runs : 0L, a.jobs, size);
  campaign::CampaignRunOptions opt;
  opt.out_dir = a.out;
  opt.jobs = a.jobs;
  opt.resume = a.resume;
  opt.training_dir = a.training;
  opt.stop = interrupt.flag();
  opt.comm = comm.get();
  opt.max_runs = a.stop_after;
  opt.progress = [&progress](const campaign::CampaignProgress& p) { progress(p); };
  campaign::CampaignRunSummary s;
  try {
    s = campaign::RunCampaign(c, opt);
  } catch (const std::exception& e) {
    if (comm && size > 1) {
      std::fprintf(stderr, "helisim: error on rank %d: %s\n", rank, e.what());
      campaign::AbortMpi(2);
    }
    throw;
  }
  progress.Finish();
  if (rank != 0) return s.interrupted ? interrupt.exit_code() : 0;

  if (!s.complete) {
    std::fprintf(stderr, "campaign: %ld of %ld runs done%s; finish with: helisim campaign %s --out %s --resume\n",
                 s.done, s.total, s.interrupted ? " (interrupted)" : "", a.file.c_str(), a.out.c_str());
    return s.interrupted ? interrupt.exit_code() : 0;
  }
  if (c.log_base) {
    // the bank the log campaign ran (identified on its identification windows, or the given one)
    const auto data = campaign::LogData(c);
    fdi::WriteBankFile(data->bank, a.out + "/bank.yaml");
    std::printf("log campaign: bank %s, written to %s/bank.yaml\n", data->identification.c_str(), a.out.c_str());
  }
  const campaign::CampaignReport rep = campaign::BuildCampaignReport(c, a.out, s.thresholds);
  campaign::WriteCampaignTables(c, rep, a.out);
  std::vector<std::string> plots;
  if (c.outputs.plots && !a.no_plots) plots = WriteCampaignPlots(c, rep, a.out);
  const std::string h5 = a.training.empty() ? "" : campaign::BuildTrainingHdf5(c, a.out, a.training);
  const std::string extra = campaign::SessionSummaryJson(c, s, a.jobs, size, h5);
  campaign::WriteCampaignSummary(c, rep, extra, a.out);
  std::string status;
  for (const auto& [k, v] : rep.status_counts) status += (status.empty() ? "" : ", ") + k + " " + std::to_string(v);
  std::printf("campaign %s: %ld runs (%s); %ld flown now in %.1f s wall (%.1f runs/s)\n", c.name.c_str(), rep.runs,
              status.c_str(), s.done - s.resumed, s.wall_s, s.wall_s > 0 ? (s.done - s.resumed) / s.wall_s : 0.0);
  std::printf(
      "outputs in %s/: runs.csv, tables.md, tables.csv, detection_probability.csv, false_alarm_rate.csv, roc.csv, "
      "detection_times.csv, summary.json, campaign.resolved.yaml%s%s\n",
      a.out.c_str(), plots.empty() ? "" : ", PNG plots", h5.empty() ? "" : (", " + h5).c_str());
  return 0;
}

}  // namespace

void RegisterCampaign(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<CampaignArgs>();
  CLI::App* cmd = app.add_subcommand(
      "campaign", "Fly a Monte Carlo campaign (threads with --jobs; MPI ranks under mpirun) and write its tables");
  cmd->add_option("campaign", a->file, "Campaign YAML file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", a->out, "Output directory (refused if not empty, unless --resume)")->required();
  cmd->add_option("--jobs", a->jobs, "Worker threads per process")->check(CLI::Range(1, 256));
  cmd->add_flag("--resume", a->resume, "Finish an interrupted campaign in --out (nothing lost, nothing flown twice)");
  cmd->add_option("--replay", a->replay, "Fly run RUN again with full logs and plots into --out")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--from", a->from, "With --replay: the campaign's directory (its calibrated thresholds)");
  cmd->add_option("--export-training", a->training,
                  "Write labelled time series per run and training.h5 into this directory");
  cmd->add_flag("--no-plots", a->no_plots, "Do not draw PNG plots");
  cmd->add_flag("--quiet", a->quiet, "No progress output");
  cmd->add_option("--stop-after", a->stop_after, "Stop after flying this many runs (tests of --resume)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([a, &exit_code] { exit_code = DoCampaign(*a); });
}

}  // namespace helisim::tools
