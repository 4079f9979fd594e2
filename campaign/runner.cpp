#include "campaign/runner.h"

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include <unistd.h>

#include "common/csv.h"
#include "common/file.h"
#include "common/format.h"
#include "sensors/rng.h"
#include "sim/errors.h"
#include "sim/summary.h"

namespace fs = std::filesystem;

namespace helisim::campaign {
namespace {

constexpr int kFixedColumns = 7;
constexpr int kTailColumns = 9;

// A runs.csv record is one line: a line break inside a (quoted) field becomes a space, so that the
// journal and runs.csv can be read line by line.
std::string OneLine(std::string record) {
  for (char& ch : record)
    if (ch == '\n' || ch == '\r') ch = ' ';
  return record;
}

std::string Hex(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof(buf), "%016" PRIx64, v);
  return buf;
}

std::string JournalFirstLine(const Campaign& c) {
  return "# helisim campaign journal fingerprint=" + Hex(c.fingerprint) + " runs=" + std::to_string(c.total_runs());
}

std::string CalibrationPath(const Campaign& c, long method, const std::string& dir) {
  return dir + "/calibration_" + MethodFileName(c.methods[static_cast<size_t>(method)].name) + ".txt";
}

double ParseDouble(const std::string& s) {
  if (s == ".nan" || s == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (s == ".inf" || s == "inf") return std::numeric_limits<double>::infinity();
  if (s == "-.inf" || s == "-inf") return -std::numeric_limits<double>::infinity();
  size_t pos = 0;
  const double v = std::stod(s, &pos);
  if (pos != s.size()) throw std::invalid_argument(s);
  return v;
}

fdi::CalibrationOptions CalOptions(const Campaign& c) {
  fdi::CalibrationOptions o;
  o.false_alarms_per_hour = c.calibration.false_alarms_per_hour;
  o.margin = c.calibration.margin;
  o.min_tail_events = c.calibration.min_tail_events;
  return o;
}

/// A pool of `jobs` threads over `items`; results handed to the calling thread through `drain`,
/// which is also called every few milliseconds while waiting (for MPI polling and progress).
template <class Result>
void Pool(int jobs, const std::vector<long>& items, const std::atomic<bool>* stop, long max_items,
          const std::function<Result(long)>& work, const std::function<void(Result&&)>& take,
          const std::function<void()>& idle) {
  std::mutex mu;
  std::condition_variable cv;
  std::deque<Result> done;
  std::atomic<size_t> next{0};
  std::atomic<int> running{0};
  std::exception_ptr failure;
  const size_t limit = max_items >= 0 ? std::min(items.size(), static_cast<size_t>(max_items)) : items.size();
  auto worker = [&] {
    for (;;) {
      if (stop && stop->load()) break;
      const size_t i = next.fetch_add(1);
      if (i >= limit) break;
      try {
        Result r = work(items[i]);
        std::lock_guard<std::mutex> lock(mu);
        done.push_back(std::move(r));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!failure) failure = std::current_exception();
        next.store(limit);
      }
      cv.notify_one();
    }
    running.fetch_sub(1);
    cv.notify_one();
  };
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(std::max<size_t>(1, limit))));
  running.store(n);
  std::vector<std::thread> threads;
  for (int t = 0; t < n; ++t) threads.emplace_back(worker);
  for (;;) {
    std::deque<Result> batch;
    bool finished = false;
    {
      std::unique_lock<std::mutex> lock(mu);
      cv.wait_for(lock, std::chrono::milliseconds(20), [&] { return !done.empty() || running.load() == 0; });
      batch.swap(done);
      finished = running.load() == 0 && done.empty();
    }
    try {
      for (auto& r : batch) take(std::move(r));
      if (idle) idle();
    } catch (...) {
      // e.g. the journal cannot be written: stop handing out work, finish, rethrow
      std::lock_guard<std::mutex> lock(mu);
      if (!failure) failure = std::current_exception();
      next.store(limit);
    }
    if (finished) {
      std::lock_guard<std::mutex> lock(mu);
      if (done.empty()) break;
    }
  }
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
}

std::vector<double> ReadCalibrationFile(const Campaign& c, const std::string& path) {
  std::ifstream in(path);
  if (!in) return {};
  std::string line;
  std::getline(in, line);
  if (line != "# helisim calibration fingerprint=" + Hex(c.fingerprint))
    throw sim::UsageError(path + ": written by another campaign or scenario (fingerprint differs); use a new --out");
  std::vector<double> v;
  while (std::getline(in, line)) {
    if (line == "# end") return v;
    v.push_back(ParseDouble(line));
  }
  return {};  // torn: calibrate again
}

void WriteCalibrationFile(const Campaign& c, const std::string& path, const std::vector<double>& v) {
  std::string text = "# helisim calibration fingerprint=" + Hex(c.fingerprint) + "\n";
  for (double x : v) text += common::FormatDouble(x) + "\n";
  text += "# end\n";
  common::WriteFileAtomic(path, text);
}

/// Flies calibration runs `items` of `method` on this process's threads; the merged calibrator,
/// serialized (empty if no run gave data).
std::vector<double> CalibrateShare(const Campaign& c, long method, const std::vector<long>& items, int jobs,
                                   const RunFunction& fly, const std::atomic<bool>* stop,
                                   const std::function<void(const std::string&)>& on_run) {
  std::unique_ptr<fdi::ThresholdCalibrator> merged;
  // merge in index order, whatever order the runs end in
  std::vector<std::unique_ptr<fdi::ThresholdCalibrator>> pending(items.size());
  std::vector<char> done(items.size(), 0);  // a failed run is done with nothing to merge
  std::vector<long> position(static_cast<size_t>(c.calibration.runs), -1);
  for (size_t k = 0; k < items.size(); ++k) position[static_cast<size_t>(items[k])] = static_cast<long>(k);
  size_t next_merge = 0;
  using Out = std::pair<long, std::unique_ptr<fdi::ThresholdCalibrator>>;
  Pool<Out>(
      jobs, items, stop, -1,
      [&](long i) {
        RunContext ctx;
        std::unique_ptr<fdi::ThresholdCalibrator> cal;
        ctx.calibrator = &cal;
        ctx.stop = stop;
        const RunRecord r = fly(c, PlanCalibrationRun(c, method, i), ctx);
        return Out(i, r.status == "completed" ? std::move(cal) : nullptr);  // only completed runs count
      },
      [&](Out&& o) {
        const auto k = static_cast<size_t>(position[static_cast<size_t>(o.first)]);
        pending[k] = std::move(o.second);
        done[k] = 1;
        if (on_run) on_run("calibration run " + std::to_string(o.first));
        for (; next_merge < pending.size() && done[next_merge]; ++next_merge) {
          if (!pending[next_merge]) continue;
          if (!merged)
            merged = std::move(pending[next_merge]);
          else
            merged->Merge(*pending[next_merge]);
          pending[next_merge].reset();
        }
      },
      nullptr);
  if (stop && stop->load()) throw sim::UsageError("interrupted during calibration (resume to calibrate again)");
  return merged ? merged->Serialize() : std::vector<double>{};
}

}  // namespace

std::string MethodFileName(const std::string& method) {
  std::string s;
  for (char ch : method) s += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_') ? ch : '_';
  return s;
}

std::string RunsCsvHeader(const Campaign& c) {
  std::string h = "run,seed,method,case,fault_channel,fault_type,magnitude";
  for (const auto& p : c.parameters) {
    h += ',';
    common::AppendCsvField(&h, p.key_path);
  }
  return OneLine(std::move(h)) +
         ",status,status_reason,duration_flown,detected,detection_time_s,isolated_channel,peak_statistic,false_alarms,"
         "false_alarm_detail\n";
}

std::string FormatRunRow(const RunRecord& r) {
  std::string s = std::to_string(r.run) + "," + std::to_string(r.seed);
  auto field = [&s](const std::string& text) {
    s += ',';
    common::AppendCsvField(&s, text);
  };
  auto number = [&s](double v) { s += "," + common::FormatDouble(v); };
  field(r.method);
  field(r.fault_case);
  field(r.fault_channel);
  field(r.fault_type);
  field(r.magnitude);
  for (const auto& v : r.values) field(v);
  field(r.status);
  field(r.status_reason);
  number(r.duration_flown);
  s += r.detected ? ",1" : ",0";
  number(r.detection_time_s);
  field(r.isolated_channel);
  number(r.peak_statistic);
  s += "," + std::to_string(r.false_alarms);
  field(r.false_alarm_detail);
  return OneLine(std::move(s)) + "\n";
}

RunRecord ParseRunRow(const Campaign& c, const std::string& line) {
  const std::vector<std::string> f = common::SplitCsvLine(line);
  const size_t np = c.parameters.size();
  if (f.size() != kFixedColumns + np + kTailColumns)
    throw sim::ScenarioError("runs.csv: a row has " + std::to_string(f.size()) + " fields, expected " +
                             std::to_string(kFixedColumns + np + kTailColumns) + ": " + line.substr(0, 80));
  RunRecord r;
  try {
    r.run = std::stol(f[0]);
    r.seed = std::stoull(f[1]);
    r.method = f[2];
    r.fault_case = f[3];
    r.fault_channel = f[4];
    r.fault_type = f[5];
    r.magnitude = f[6];
    for (size_t i = 0; i < np; ++i) r.values.push_back(f[kFixedColumns + i]);
    const size_t t = kFixedColumns + np;
    r.status = f[t];
    r.status_reason = f[t + 1];
    r.duration_flown = ParseDouble(f[t + 2]);
    r.detected = f[t + 3] == "1";
    r.detection_time_s = ParseDouble(f[t + 4]);
    r.isolated_channel = f[t + 5];
    r.peak_statistic = ParseDouble(f[t + 6]);
    r.false_alarms = std::stol(f[t + 7]);
    r.false_alarm_detail = f[t + 8];
  } catch (const std::logic_error&) {
    throw sim::ScenarioError("runs.csv: a malformed row: " + line.substr(0, 80));
  }
  return r;
}

namespace {
RunRecord BaseRecord(const Campaign& c, const RunPlan& plan) {
  RunRecord r;
  r.run = plan.index;
  r.seed = plan.seed;
  r.method = c.methods[static_cast<size_t>(plan.method)].name;
  const CampaignCell& cell = c.cells[static_cast<size_t>(plan.cell)];
  r.fault_case = plan.calibration ? "calibration" : cell.CaseName();
  if (!plan.calibration) {
    r.fault_channel = cell.channel;
    r.fault_type = cell.type_label;
    r.magnitude = cell.magnitude ? common::FormatDouble(*cell.magnitude) : "";
  }
  for (const auto& p : c.parameters) {
    std::string v;
    for (const auto& kv : plan.values)
      if (kv.first == p.key_path) v = kv.second;
    r.values.push_back(v);
  }
  return r;
}
}  // namespace

RunRecord ErrorRecord(const Campaign& c, const RunPlan& plan, const std::string& reason) {
  RunRecord r = BaseRecord(c, plan);
  r.status = "error";
  r.status_reason = reason;
  return r;
}

RunRecord RecordOf(const Campaign& c, const RunPlan& plan, const sim::RunResult& res) {
  RunRecord r = BaseRecord(c, plan);
  r.status = sim::RunStatusName(res.status);
  r.status_reason = res.status_reason;
  r.duration_flown = res.duration_flown;
  double first_alarm = std::numeric_limits<double>::infinity();
  for (const auto& f : res.faults) {
    if (f.detected && (r.detection_time_s < 0 || f.detection_time_s < r.detection_time_s)) {
      r.detected = true;
      r.detection_time_s = f.detection_time_s;
    }
    r.peak_statistic = std::max(r.peak_statistic, f.peak_statistic);
    // the first alarm during a fault names the channel the monitor isolated
    if (!f.detected_by.empty()) {
      const double t = f.detected ? f.detection_time_s : 0.0;
      if (r.isolated_channel.empty() || t < first_alarm) {
        r.isolated_channel = f.detected_by;
        first_alarm = t;
      }
    }
  }
  for (const auto& fa : res.false_alarms) {
    r.false_alarms += fa.count;
    if (!r.false_alarm_detail.empty()) r.false_alarm_detail += ";";
    r.false_alarm_detail += fa.channel + ":" + std::to_string(fa.count) + ":" + common::FormatDouble(fa.peak_statistic);
  }
  return r;
}

void WriteRunsCsv(const Campaign& c, const std::string& dir) {
  const std::string jpath = dir + "/journal.csv";
  std::FILE* in = std::fopen(jpath.c_str(), "rb");
  if (!in) throw sim::OutputError(jpath + ": cannot open");
  const long total = c.total_runs();
  std::vector<long long> offset(static_cast<size_t>(total), -1);
  std::vector<uint32_t> length(static_cast<size_t>(total), 0);
  char* buf = nullptr;
  size_t cap = 0;
  long long pos = 0;
  int line_no = 0;
  ssize_t n;
  while ((n = getline(&buf, &cap, in)) > 0) {
    ++line_no;
    if (line_no > 2 && buf[n - 1] == '\n') {
      const long run = std::strtol(buf, nullptr, 10);
      if (run >= 0 && run < total && offset[static_cast<size_t>(run)] < 0) {
        offset[static_cast<size_t>(run)] = pos;
        length[static_cast<size_t>(run)] = static_cast<uint32_t>(n);
      }
    }
    pos += n;
  }
  for (long r = 0; r < total; ++r)
    if (offset[static_cast<size_t>(r)] < 0) {
      std::free(buf);
      std::fclose(in);
      throw sim::ScenarioError(jpath + ": run " + std::to_string(r) + " is missing (resume the campaign)");
    }
  const std::string tmp = dir + "/runs.csv.tmp";
  std::FILE* out = std::fopen(tmp.c_str(), "wb");
  if (!out) throw sim::OutputError(tmp + ": cannot write");
  const std::string header = RunsCsvHeader(c);
  std::fwrite(header.data(), 1, header.size(), out);
  std::string row;
  for (long r = 0; r < total; ++r) {
    row.resize(length[static_cast<size_t>(r)]);
    if (pread(fileno(in), row.data(), row.size(), offset[static_cast<size_t>(r)]) != static_cast<ssize_t>(row.size())) {
      std::fclose(out);
      std::fclose(in);
      throw sim::OutputError(jpath + ": read failed");
    }
    std::fwrite(row.data(), 1, row.size(), out);
  }
  std::free(buf);
  std::fclose(in);
  if (std::fflush(out) != 0 || std::fclose(out) != 0) throw sim::OutputError(tmp + ": write failed");
  fs::rename(tmp, dir + "/runs.csv");
}

std::vector<fdi::ChannelThreshold> ReadCalibratedThresholds(const Campaign& c, long method, const std::string& dir) {
  if (!c.calibration.enabled) return {};
  const std::string path = CalibrationPath(c, method, dir);
  const std::vector<double> v = ReadCalibrationFile(c, path);
  if (v.empty()) throw sim::ScenarioError(path + ": missing or incomplete (run the campaign first)");
  return fdi::ThresholdCalibrator::Thresholds(fdi::ThresholdCalibrator::Deserialize(v).Calibrate(CalOptions(c)));
}

std::vector<std::vector<fdi::ChannelThreshold>> CalibrateInMemory(const Campaign& c, int jobs, const RunFunction& fly) {
  std::vector<std::vector<fdi::ChannelThreshold>> out(c.methods.size());
  if (!c.calibration.enabled) return out;
  std::vector<long> all;
  for (long i = 0; i < c.calibration.runs; ++i) all.push_back(i);
  for (size_t m = 0; m < c.methods.size(); ++m) {
    const std::vector<double> v = CalibrateShare(c, static_cast<long>(m), all, jobs, fly, nullptr, nullptr);
    if (v.empty())
      throw sim::SetupError("calibration of method " + c.methods[m].name + ": no calibration run completed");
    out[m] = fdi::ThresholdCalibrator::Thresholds(fdi::ThresholdCalibrator::Deserialize(v).Calibrate(CalOptions(c)));
  }
  return out;
}

CampaignRunSummary RunCampaign(const Campaign& c, const CampaignRunOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  const int rank = opt.comm ? opt.comm->rank() : 0;
  const int size = opt.comm ? opt.comm->size() : 1;
  const std::string& dir = opt.out_dir;
  CampaignRunSummary sum;
  sum.total = c.total_runs();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(); };

  // rank 0 checks the directory; an error there must reach the other ranks too
  std::vector<long> ok{1};
  std::string dir_error;
  if (rank == 0) {
    try {
      std::error_code ec;
      if (fs::exists(dir, ec)) {
        if (!fs::is_directory(dir, ec)) throw sim::OutputError(dir + ": exists and is not a directory");
        if (!opt.resume && !fs::is_empty(dir, ec))
          throw sim::UsageError(dir + ": directory exists and is not empty (use --resume to finish a campaign there)");
      } else {
        fs::create_directories(dir, ec);
        if (ec) throw sim::OutputError(dir + ": cannot create directory: " + ec.message());
      }
      if (!opt.training_dir.empty()) {
        fs::create_directories(opt.training_dir + "/runs", ec);
        if (ec) throw sim::OutputError(opt.training_dir + ": cannot create directory: " + ec.message());
      }
      common::WriteFileAtomic(dir + "/campaign.resolved.yaml", c.resolved_yaml);
    } catch (...) {
      ok[0] = 0;
      if (opt.comm) opt.comm->Broadcast(&ok);
      throw;
    }
  }
  if (opt.comm) opt.comm->Broadcast(&ok);
  if (!ok[0]) throw sim::UsageError("rank 0 refused the output directory");

  CampaignProgress prog;
  prog.total = sum.total;
  auto report = [&] {
    prog.elapsed_s = elapsed();
    if (opt.progress && rank == 0) opt.progress(prog);
  };

  // 1. calibration, one method after the other
  sum.thresholds.assign(c.methods.size(), {});
  if (c.calibration.enabled) {
    for (size_t m = 0; m < c.methods.size(); ++m) {
      prog.stage = "calibration " + c.methods[m].name;
      report();
      const std::string path = CalibrationPath(c, static_cast<long>(m), dir);
      std::vector<double> ser;
      std::vector<long> have{0};
      if (rank == 0) {
        ser = ReadCalibrationFile(c, path);
        have[0] = ser.empty() ? 0 : 1;
      }
      if (opt.comm) opt.comm->Broadcast(&have);
      if (!have[0]) {
        std::vector<long> all;
        for (long i = 0; i < c.calibration.runs; ++i) all.push_back(i);
        const std::vector<double> local = CalibrateShare(c, static_cast<long>(m), ShareOf(all, rank, size), opt.jobs,
                                                         opt.fly, opt.stop, [&](const std::string& s) {
                                                           prog.last_status = s;
                                                           report();
                                                         });
        if (opt.comm) {
          const auto parts = opt.comm->Gather(local);
          if (rank == 0) {
            std::unique_ptr<fdi::ThresholdCalibrator> merged;
            for (const auto& p : parts) {
              if (p.empty()) continue;
              auto cal = fdi::ThresholdCalibrator::Deserialize(p);
              if (!merged)
                merged = std::make_unique<fdi::ThresholdCalibrator>(std::move(cal));
              else
                merged->Merge(cal);
            }
            ser = merged ? merged->Serialize() : std::vector<double>{};
          }
        } else {
          ser = local;
        }
        if (rank == 0 && !ser.empty()) WriteCalibrationFile(c, path, ser);
      }
      if (opt.comm) opt.comm->Broadcast(&ser);
      if (ser.empty())
        throw sim::SetupError("calibration of method " + c.methods[m].name + ": no calibration run completed");
      const fdi::CalibrationReport rep = fdi::ThresholdCalibrator::Deserialize(ser).Calibrate(CalOptions(c));
      sum.calibration.push_back(rep);
      sum.thresholds[m] = fdi::ThresholdCalibrator::Thresholds(rep);
    }
  }

  // 2. the journal and what is left to fly
  std::FILE* journal = nullptr;
  std::vector<long> pending;
  std::vector<char> done(static_cast<size_t>(sum.total), 0);
  const std::string jpath = dir + "/journal.csv";
  const std::string header = RunsCsvHeader(c);
  if (rank == 0) {
    bool fresh = true;
    if (opt.resume && fs::exists(jpath)) {
      std::FILE* in = std::fopen(jpath.c_str(), "rb");
      if (!in) throw sim::OutputError(jpath + ": cannot open");
      char* buf = nullptr;
      size_t cap = 0;
      ssize_t n;
      long long good = 0, pos = 0;
      int line_no = 0;
      while ((n = getline(&buf, &cap, in)) > 0) {
        ++line_no;
        pos += n;
        if (buf[n - 1] != '\n') break;  // torn tail
        std::string line(buf, static_cast<size_t>(n));
        if (line_no == 1 && line != JournalFirstLine(c) + "\n") {
          std::free(buf);
          std::fclose(in);
          throw sim::UsageError(
              jpath + ": written by another campaign or scenario (fingerprint or size differs); use a new --out");
        }
        if (line_no == 2 && line != header) {
          std::free(buf);
          std::fclose(in);
          throw sim::UsageError(jpath + ": its header differs from this campaign's");
        }
        if (line_no > 2) {
          const long run = std::strtol(buf, nullptr, 10);
          if (run >= 0 && run < sum.total) done[static_cast<size_t>(run)] = 1;
        }
        good = pos;
      }
      std::free(buf);
      std::fclose(in);
      if (line_no >= 2) {
        fresh = false;
        fs::resize_file(jpath, static_cast<uintmax_t>(good));
      }
    }
    if (fresh) {
      journal = std::fopen(jpath.c_str(), "wb");
      if (!journal) throw sim::OutputError(jpath + ": cannot write");
      const std::string first = JournalFirstLine(c) + "\n" + header;
      std::fwrite(first.data(), 1, first.size(), journal);
      std::fflush(journal);
    } else {
      journal = std::fopen(jpath.c_str(), "ab");
      if (!journal) throw sim::OutputError(jpath + ": cannot append");
    }
    for (long r = 0; r < sum.total; ++r)
      if (done[static_cast<size_t>(r)])
        ++sum.resumed;
      else
        pending.push_back(r);
  }
  if (opt.comm) opt.comm->Broadcast(&pending);
  prog.stage = "runs";
  prog.done = sum.resumed;
  sum.done = sum.resumed;
  report();

  // 3. fly this process's share
  const std::vector<long> share = ShareOf(pending, rank, size);
  auto append = [&](const std::string& row) {
    const long run = std::strtol(row.c_str(), nullptr, 10);
    if (run < 0 || run >= sum.total || done[static_cast<size_t>(run)]) return;  // never twice
    done[static_cast<size_t>(run)] = 1;
    if (std::fwrite(row.data(), 1, row.size(), journal) != row.size() || std::fflush(journal) != 0)
      throw sim::OutputError(jpath + ": write failed");
    ++sum.done;
    ++prog.done;
  };
  int others_done = 0;
  auto poll = [&] {
    if (!opt.comm || rank != 0) return;
    std::string row;
    bool d = false;
    while (opt.comm->Poll(&row, &d)) {
      if (d)
        ++others_done;
      else {
        append(row);
        ++prog.this_session;
      }
    }
    report();
  };
  using Out = std::pair<std::string, std::string>;  // row, status
  Pool<Out>(
      opt.jobs, share, opt.stop, opt.max_runs,
      [&](long index) {
        const RunPlan plan = PlanRun(c, index);
        RunContext ctx;
        if (c.calibration.enabled) ctx.thresholds = &sum.thresholds[static_cast<size_t>(plan.method)];
        ctx.stop = opt.stop;
        ctx.residuals = c.outputs.residuals;
        if (!opt.training_dir.empty()) {
          char name[64];
          std::snprintf(name, sizeof(name), "/runs/run_%06ld.csv", index);
          ctx.training_csv = opt.training_dir + name;
        }
        RunRecord r;
        try {
          r = opt.fly(c, plan, ctx);
        } catch (const std::exception& e) {
          r = ErrorRecord(c, plan, e.what());
        }
        return Out(FormatRunRow(r), r.status);
      },
      [&](Out&& o) {
        if (o.second == "interrupted") return;  // flown again on resume
        ++sum.flown_now;
        prog.last_status = o.second;
        if (rank == 0) {
          append(o.first);
          ++prog.this_session;
          report();
        } else {
          opt.comm->SendRow(o.first);
        }
      },
      poll);
  if (opt.comm) {
    if (rank != 0) opt.comm->SendDone();
    while (rank == 0 && others_done < size - 1) {
      poll();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    std::vector<long> n{sum.done};
    opt.comm->Broadcast(&n);
    sum.done = n[0];
  }
  if (journal) std::fclose(journal);
  sum.interrupted = opt.stop && opt.stop->load();
  sum.complete = sum.done == sum.total;
  if (rank == 0 && sum.complete) WriteRunsCsv(c, dir);
  if (opt.comm) opt.comm->Barrier();
  sum.wall_s = elapsed();
  return sum;
}

std::string SessionSummaryJson(const Campaign& c, const CampaignRunSummary& s, int jobs, int ranks,
                               const std::string& training_h5) {
  std::string extra = "  \"session\": {\"flown\": " + std::to_string(s.done - s.resumed) +
                      ", \"resumed\": " + std::to_string(s.resumed) +
                      ", \"wall_s\": " + common::FormatDouble(s.wall_s) + ", \"jobs\": " + std::to_string(jobs) +
                      ", \"ranks\": " + std::to_string(ranks) + "}";
  if (!s.calibration.empty()) {
    extra += ",\n  \"calibration\": {";
    for (size_t m = 0; m < s.calibration.size(); ++m) {
      const auto& cr = s.calibration[m];
      extra += std::string(m ? ", " : "") + common::JsonString(c.methods[m].name) +
               ": {\"hours\": " + common::FormatDouble(cr.hours) + ", \"runs\": " + std::to_string(cr.runs) +
               ", \"false_alarms_per_hour\": " + common::FormatDouble(cr.options.false_alarms_per_hour) +
               ", \"margin\": " + common::FormatDouble(cr.options.margin) + ", \"channels\": [";
      for (size_t k = 0; k < cr.channels.size(); ++k) {
        const auto& ch = cr.channels[k];
        extra += std::string(k ? ", " : "") + "{\"channel\": " + common::JsonString(ch.channel) +
                 ", \"threshold\": " + common::FormatDouble(ch.threshold) +
                 ", \"level\": " + common::FormatDouble(ch.level) + ", \"method\": " + common::JsonString(ch.method) +
                 ", \"expected_per_hour\": " + common::FormatDouble(ch.expected_per_hour) + "}";
      }
      extra += "]}";
    }
    extra += "}";
  }
  if (!training_h5.empty()) extra += ",\n  \"training\": " + common::JsonString(training_h5);
  return extra;
}

}  // namespace helisim::campaign
