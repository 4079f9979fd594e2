// helisim.load_scenario and helisim.run: one closed-loop run in this process, its log as columns.
#include <atomic>
#include <memory>
#include <optional>

#include "common/file.h"
#include "common/format.h"
#include "fdi/monitor.h"
#include "python/src/bindings.h"
#include "sensors/faults.h"
#include "sensors/measurement.h"
#include "sim/log.h"
#include "sim/run.h"
#include "sim/scenario.h"
#include "sim/summary.h"
#include "tools/cli_util.h"
#include "tools/fdi_plots.h"
#include "tools/run_plots.h"

namespace helisim::python {

namespace {

/// Keeps the log in memory, one vector per column, and (from Python's main thread) looks at
/// Python's signals every `check_every` rows: a Ctrl-C stops the run like the command line's.
class ColumnLog final : public sim::LogSink {
 public:
  ColumnLog(bool keep, bool check_signals, std::atomic<bool>* stop, long expected_rows)
      : keep_(keep), check_signals_(check_signals), stop_(stop), expected_rows_(expected_rows) {}

  void Begin(const std::vector<sim::LogColumn>& columns) override {
    columns_ = columns;
    if (!keep_) return;
    data_.assign(columns.size(), {});
    for (auto& c : data_) c.reserve(static_cast<size_t>(expected_rows_));
  }
  void Row(const std::vector<double>& values) override {
    if (keep_)
      for (size_t i = 0; i < values.size(); ++i) data_[i].push_back(values[i]);
    if (check_signals_ && ++rows_ % kCheckEvery == 0 && !interrupt_) {
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {
        interrupt_ = std::make_unique<py::error_already_set>();
        stop_->store(true);
      }
    }
  }

  const std::vector<sim::LogColumn>& columns() const { return columns_; }
  std::vector<std::vector<double>>& data() { return data_; }
  /// The exception a signal handler raised (KeyboardInterrupt), if one did.
  std::unique_ptr<py::error_already_set>& interrupt() { return interrupt_; }

 private:
  static constexpr long kCheckEvery = 200;
  bool keep_, check_signals_;
  std::atomic<bool>* stop_;
  long expected_rows_;
  long rows_ = 0;
  std::vector<sim::LogColumn> columns_;
  std::vector<std::vector<double>> data_;
  std::unique_ptr<py::error_already_set> interrupt_;
};

sim::Scenario Load(const std::string& path, const std::vector<std::pair<std::string, std::string>>& overrides,
                   std::optional<uint64_t> seed, std::optional<double> duration) {
  sim::ScenarioOverrides o;
  o.seed = seed;
  o.duration = duration;
  o.key_paths = ToOverrides(overrides);
  py::gil_scoped_release release;
  return sim::LoadScenario(path, o);
}

py::dict Fly(const sim::Scenario& sc, std::optional<std::string> out, bool keep_log, bool write_log, bool plots,
             bool force, bool check_signals) {
  std::atomic<bool> stop{false};
  ColumnLog columns(keep_log, check_signals, &stop, sc.ticks() + 1);
  std::unique_ptr<sim::CsvLogWriter> csv;
  sim::MemoryLog memory;
  sim::TeeLog tee;
  sim::RunResult r;
  std::vector<std::string> written;
  {
    py::gil_scoped_release release;
    if (out) {
      tools::PrepareOutDir(*out, force);
      common::WriteFileAtomic(*out + "/scenario.resolved.yaml", sc.resolved_yaml);
      if (write_log) {
        csv = std::make_unique<sim::CsvLogWriter>(*out + "/log.csv");
        tee.Add(csv.get());
      }
      if (plots) tee.Add(&memory);
    }
    if (keep_log || check_signals) tee.Add(&columns);
    sim::RunOptions opt;
    opt.log = tee.empty() ? nullptr : &tee;
    opt.stop = &stop;
    r = sim::Run(sc, opt);
    csv.reset();  // log.csv complete before the summary says so
    if (out) {
      common::WriteFileAtomic(*out + "/summary.json", sim::SummaryJson(sc, r, HELISIM_VERSION));
      common::WriteFileAtomic(*out + "/events.csv", sim::EventsCsv(r));
      written = {"scenario.resolved.yaml", "summary.json", "events.csv"};
      if (write_log) written.push_back("log.csv");
      if (plots) {
        for (const auto& p : tools::WriteRunPlots(sc, memory, *out)) written.push_back(p);
        if (r.fdi)
          for (const auto& p : tools::WriteFdiPlots(memory, fdi::ResidualChannels(sc.fdi.bank, sc.fdi.monitor),
                                                    sc.fdi.monitor.thresholds, r.faults, r.false_alarms, *out,
                                                    " - " + sc.name + " (seed " + std::to_string(sc.seed) + ")"))
            written.push_back(p);
      }
    }
  }
  if (columns.interrupt()) throw std::move(*columns.interrupt());

  py::dict d;
  py::list names, units, docs, data;
  auto& cols = columns.data();
  for (size_t i = 0; i < columns.columns().size(); ++i) {
    const auto& c = columns.columns()[i];
    names.append(c.name);
    units.append(c.unit);
    docs.append(c.doc);
    if (keep_log) data.append(MoveToArray(std::move(cols[i])));
  }
  d["names"] = names;
  d["units"] = units;
  d["docs"] = docs;
  d["data"] = keep_log ? py::object(data) : py::object(py::none());
  py::list events;
  for (const auto& e : r.events) events.append(py::make_tuple(e.t, e.kind, e.channel, e.detail));
  d["events"] = events;
  d["summary_json"] = sim::SummaryJson(sc, r, HELISIM_VERSION);
  d["events_csv"] = sim::EventsCsv(r);
  d["files"] = written;
  return d;
}

}  // namespace

void BindSim(py::module_& m) {
  py::class_<sim::Scenario>(m, "Scenario",
                            "A loaded and validated scenario (everything a run is a pure function of). Made by "
                            "helisim.load_scenario; flown by helisim.run.")
      .def_readonly("file", &sim::Scenario::file, "the scenario file it came from")
      .def_readonly("name", &sim::Scenario::name)
      .def_readonly("seed", &sim::Scenario::seed, "master seed")
      .def_readonly("duration", &sim::Scenario::duration, "s of flight")
      .def_readonly("control_rate", &sim::Scenario::control_rate, "Hz: sensors, navigation, FDI, controller, log")
      .def_property_readonly("dt", &sim::Scenario::dt, "s, the control tick 1 / control_rate")
      .def_property_readonly("ticks", &sim::Scenario::ticks,
                             "control intervals in duration (the log has ticks + 1 rows)")
      .def_readonly("resolved_yaml", &sim::Scenario::resolved_yaml,
                    "the scenario with every default filled in (scenario.resolved.yaml)")
      .def_property_readonly(
          "has_fdi", [](const sim::Scenario& s) { return s.fdi.enabled; }, "the scenario has an fdi: section")
      .def_property_readonly(
          "thresholds",
          [](const sim::Scenario& s) {
            py::dict d;
            for (const auto& t : s.fdi.monitor.thresholds) d[py::str(t.channel)] = t.threshold;
            return d;
          },
          "with an fdi: section, {residual channel: threshold} of the monitor in the loop (the residual's units)")
      .def_property_readonly(
          "fault_channels",
          [](const sim::Scenario& s) {
            std::vector<std::string> out;
            for (int c : sim::FaultyChannels(s)) out.push_back(sensors::ChannelName(static_cast<sensors::Channel>(c)));
            return out;
          },
          "sensor channels some fault of the scenario targets (each has a fault_<channel> log column)")
      .def("__repr__", [](const sim::Scenario& s) {
        return "<helisim.Scenario '" + s.name + "' from " + s.file + ": seed " + std::to_string(s.seed) + ", " +
               common::FormatDouble(s.duration) + " s at " + common::FormatDouble(s.control_rate) + " Hz>";
      });

  m.def("_load_scenario", &Load, py::arg("path"), py::arg("overrides"), py::arg("seed") = py::none(),
        py::arg("duration") = py::none());
  m.def("_fly", &Fly, py::arg("scenario"), py::arg("out"), py::arg("keep_log"), py::arg("write_log"), py::arg("plots"),
        py::arg("force"), py::arg("check_signals"));
}

}  // namespace helisim::python
