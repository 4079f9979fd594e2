// helisim.identify, the Model and Bank objects, helisim.load_model and helisim.FdiMonitor.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <variant>

#include "common/format.h"
#include "common/yaml.h"
#include "fdi/arx.h"
#include "fdi/errors.h"
#include "fdi/identify.h"
#include "fdi/io/model_io.h"
#include "fdi/monitor.h"
#include "logs/errors.h"
#include "logs/log_table.h"
#include "python/src/bindings.h"
#include "sim/fdi_config.h"
#include "tools/log_experiment.h"

namespace helisim::python {

namespace {

using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

py::list FitList(const fdi::StateSpaceModel& m) {
  py::list out;
  for (size_t i = 0; i < m.fit.size(); ++i) {
    py::dict d;
    d["output"] = i < m.outputs.size() ? m.outputs[i] : std::string();
    d["one_step_vaf"] = m.fit[i].one_step_vaf;
    d["k10_vaf"] = m.fit[i].k10_vaf;
    d["k50_vaf"] = m.fit[i].k50_vaf;
    out.append(d);
  }
  return out;
}

py::list SourceList(const fdi::StateSpaceModel& m) {
  py::list out;
  for (const auto& s : m.source) {
    py::dict d;
    d["file"] = s.file;
    d["from"] = s.from_s;
    d["to"] = s.to_s;
    out.append(d);
  }
  return out;
}

// ---- identify: the logic of `helisim identify` on files or on arrays ----

// Arrays become the CSV text a log of them would be (shortest round-trip numbers, so the values
// are the same doubles), read by the same reader as a file: the same checks and messages.
logs::LogTable TableOfArrays(const std::string& origin, const std::vector<std::string>& names,
                             const std::vector<std::vector<double>>& columns) {
  std::string text;
  for (size_t j = 0; j < names.size(); ++j) text += (j ? "," : "") + names[j];
  text += '\n';
  const size_t n = columns.empty() ? 0 : columns[0].size();
  for (const auto& c : columns)
    if (c.size() != n)
      throw fdi::InputError(origin + ": the columns have different lengths (" + std::to_string(c.size()) + " and " +
                            std::to_string(n) + " samples)");
  for (size_t k = 0; k < n; ++k) {
    for (size_t j = 0; j < columns.size(); ++j) {
      if (j) text += ',';
      common::AppendShortest(&text, columns[j][k]);
    }
    text += '\n';
  }
  return logs::LogTable::ParseCsv(text, origin);
}

/// One log: a path, or (origin, names, columns) of arrays.
using LogSource =
    std::variant<std::string, std::tuple<std::string, std::vector<std::string>, std::vector<std::vector<double>>>>;

py::object Identify(const std::vector<LogSource>& sources, const std::vector<std::string>& inputs,
                    const std::vector<std::string>& outputs, bool per_output, int markov, int order,
                    const std::string& realization, double offset_window, const std::string& method,
                    std::optional<double> from, std::optional<double> to, const std::vector<int>& decimate) {
  if (sources.empty()) throw fdi::OptionError("identify: no log given");
  if (inputs.empty() || outputs.empty()) throw fdi::OptionError("identify: give at least one input and one output");
  if (decimate.size() != outputs.size()) throw fdi::OptionError("identify: one decimation factor per output");
  fdi::IdentifyOptions opt;
  opt.okid.markov_parameters = markov;
  if (order < 0) throw fdi::OptionError("order must be a positive integer or 'auto', got " + std::to_string(order));
  opt.okid.order = order;
  if (realization == "era") {
    opt.okid.realization = fdi::RealizationMethod::kEra;
  } else if (realization == "era-dc") {
    opt.okid.realization = fdi::RealizationMethod::kEraDc;
  } else {
    throw fdi::OptionError("realization must be 'era' or 'era-dc', got '" + realization + "'");
  }
  opt.offset_window_s = offset_window;
  if (method != "okid" && method != "arx")
    throw fdi::OptionError("method must be 'okid' or 'arx', got '" + method + "'");
  const bool arx = method == "arx";
  if (!per_output && std::any_of(decimate.begin(), decimate.end(), [&](int d) { return d != decimate[0]; }))
    throw fdi::OptionError("decimation per output needs per_output=True (one model runs at one rate)");
  for (int d : decimate)
    if (d < 1) throw fdi::OptionError("decimate: " + std::to_string(d) + " is not a positive integer");

  fdi::Bank bank;
  {
    py::gil_scoped_release release;
    std::vector<tools::LogExperiment> logs;
    for (const auto& s : sources) {
      if (const auto* path = std::get_if<std::string>(&s)) {
        logs.push_back(tools::ExperimentOf(logs::LogTable::ReadCsv(*path), inputs, outputs, from, to));
      } else {
        const auto& [origin, names, columns] = std::get<1>(s);
        logs.push_back(tools::ExperimentOf(TableOfArrays(origin, names, columns), inputs, outputs, from, to));
      }
    }
    const double dt = logs.front().dt;
    for (const auto& l : logs) tools::CheckSameSamplePeriod(logs.front(), l);
    std::vector<fdi::Experiment> data;
    std::vector<fdi::SourceRange> ranges;
    for (const auto& l : logs) {
      data.push_back(l.data);
      ranges.push_back(l.source);
    }
    auto experiments = [&](int n, const std::vector<Eigen::Index>& rows) {
      std::vector<fdi::Experiment> out;
      for (const auto& e : data) out.push_back(tools::Decimated(tools::OutputRows(e, rows), n));
      return out;
    };
    if (per_output) {
      bank.models.resize(outputs.size());
      for (size_t j = 0; j < outputs.size(); ++j) {
        const auto ex = experiments(decimate[j], {static_cast<Eigen::Index>(j)});
        bank.models[j] = arx ? fdi::IdentifyArxModel(ex, dt * decimate[j], inputs, {outputs[j]}, opt, ranges)
                             : fdi::IdentifyModel(ex, dt * decimate[j], inputs, {outputs[j]}, opt, ranges);
      }
    } else {
      std::vector<Eigen::Index> all;
      for (size_t j = 0; j < outputs.size(); ++j) all.push_back(static_cast<Eigen::Index>(j));
      const auto ex = experiments(decimate[0], all);
      bank.models.push_back(arx ? fdi::IdentifyArxModel(ex, dt * decimate[0], inputs, outputs, opt, ranges)
                                : fdi::IdentifyModel(ex, dt * decimate[0], inputs, outputs, opt, ranges));
    }
  }
  if (per_output) return py::cast(std::move(bank));
  return py::cast(std::move(bank.models[0]));
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fdi::ModelFileError(path + ": cannot open the file", {path, 0, 0, ""});
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

py::object LoadModel(const std::string& path) {
  fdi::Bank bank = fdi::ReadModelOrBankFile(path);
  const bool is_bank = common::YamlMap::LoadDocument(ReadText(path), path).Has("models");
  if (is_bank) return py::cast(std::move(bank));
  return py::cast(std::move(bank.models[0]));
}

// ---- the monitor ----

fdi::EnvelopeSample EnvelopeOf(const std::optional<std::vector<double>>& e) {
  if (!e) return {};
  if (e->size() != 4)
    throw fdi::OptionError("envelope: 4 values (horizontal_speed m/s, vertical_speed m/s, pitch rad, roll rad), got " +
                           std::to_string(e->size()));
  return {(*e)[0], (*e)[1], (*e)[2], (*e)[3]};
}

py::dict EventDict(const fdi::MonitorEvent& e, const fdi::FdiMonitor& m) {
  py::dict d;
  d["sample"] = e.sample;
  d["t"] = e.t;
  d["kind"] = fdi::EventKindName(e.kind);
  d["channel"] = fdi::EventChannel(e, m);
  d["detail"] = fdi::EventDetail(e, m);
  d["statistic"] = e.statistic;
  d["threshold"] = e.threshold;
  return d;
}

class PyMonitor {
 public:
  /// config_path / config_yaml: the monitor configuration (as helisim fdi --config); thresholds_path
  /// (as --thresholds) or thresholds (channel, threshold, mean, stddev) given directly.
  PyMonitor(const fdi::Bank& bank, std::optional<std::string> config_path, std::optional<std::string> config_yaml,
            std::optional<std::string> thresholds_path,
            std::optional<std::vector<std::tuple<std::string, double, double, double>>> thresholds,
            std::optional<double> sample_dt)
      : bank_(bank) {
    double dt = std::numeric_limits<double>::infinity();
    for (const auto& m : bank.models) dt = std::min(dt, m.dt);
    if (sample_dt) dt = *sample_dt;
    if (!(dt > 0) || !std::isfinite(dt)) throw fdi::OptionError("sample_dt must be > 0 s");
    fdi::MonitorConfig c;
    bool explicit_detector = false;
    if (config_path) {
      c = sim::LoadFdiConfigFile(*config_path, bank, dt, &explicit_detector).monitor;
    } else if (config_yaml) {
      common::YamlMap m = common::YamlMap::LoadString(*config_yaml, "<config>");
      explicit_detector = m.Has("detector");
      if (m.Has("bank")) m.Fail("bank", "the bank is the monitor's first argument; remove this key");
      sim::FdiSection f;
      sim::ReadFdiSection(m, dt, &f, &bank);
      c = f.monitor;
    }
    if (thresholds_path) sim::ApplyThresholdFile(*thresholds_path, explicit_detector, &c);
    if (thresholds) {
      c.thresholds.clear();
      for (const auto& [ch, thr, mean, sd] : *thresholds) c.thresholds.push_back({ch, thr, mean, sd, std::nullopt});
    }
    monitor_ = std::make_unique<fdi::FdiMonitor>(bank, c, dt);
    dt_ = dt;
  }

  std::string Step(const Eigen::VectorXd& u, const Eigen::VectorXd& y, const std::optional<std::vector<double>>& env) {
    return fdi::StepStatusName(monitor_->Step(u, y, EnvelopeOf(env)));
  }

  /// N samples at once (rows): u N x m, y N x q, envelope N x 4 or None.
  py::dict Run(const Matrix& u, const Matrix& y, const std::optional<Matrix>& env) {
    const Eigen::Index n = u.rows();
    const auto& mon = *monitor_;
    const Eigen::Index m = static_cast<Eigen::Index>(mon.input_names().size());
    const Eigen::Index q = static_cast<Eigen::Index>(mon.output_names().size());
    const Eigen::Index r = static_cast<Eigen::Index>(mon.residual_channels().size());
    if (u.cols() != m || y.cols() != q || y.rows() != n)
      throw fdi::OptionError("run: u must be N x " + std::to_string(m) + " (input_names) and y N x " +
                             std::to_string(q) + " (output_names), got " + std::to_string(u.rows()) + " x " +
                             std::to_string(u.cols()) + " and " + std::to_string(y.rows()) + " x " +
                             std::to_string(y.cols()));
    if (env && (env->rows() != n || env->cols() != 4))
      throw fdi::OptionError("run: envelope must be N x 4 (horizontal_speed, vertical_speed, pitch, roll)");
    Matrix res(n, r), stat(n, r), pstat(n, r), pred(n, q);
    Eigen::Matrix<uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> alarm(n, r);
    Eigen::Matrix<uint8_t, Eigen::Dynamic, 1> status(n);
    std::vector<fdi::MonitorEvent> events;
    {
      py::gil_scoped_release release;
      Eigen::VectorXd uk(m), yk(q);
      for (Eigen::Index k = 0; k < n; ++k) {
        uk = u.row(k).transpose();
        yk = y.row(k).transpose();
        const fdi::EnvelopeSample e =
            env ? fdi::EnvelopeSample{(*env)(k, 0), (*env)(k, 1), (*env)(k, 2), (*env)(k, 3)} : fdi::EnvelopeSample{};
        status(k) = static_cast<uint8_t>(monitor_->Step(uk, yk, e));
        res.row(k) = mon.residual().transpose();
        stat.row(k) = mon.statistic().transpose();
        pstat.row(k) = mon.persistent_statistic().transpose();
        pred.row(k) = mon.prediction().transpose();
        for (Eigen::Index j = 0; j < r; ++j) alarm(k, j) = static_cast<uint8_t>(mon.alarm()[static_cast<size_t>(j)]);
        for (std::size_t i = 0; i < monitor_->event_count(); ++i) events.push_back(monitor_->event(i));
        monitor_->ClearEvents();
      }
    }
    py::dict d;
    d["residual"] = res;
    d["statistic"] = stat;
    d["persistent_statistic"] = pstat;
    d["alarm"] = alarm;
    d["prediction"] = pred;
    d["status"] = status;
    py::list ev;
    for (const auto& e : events) ev.append(EventDict(e, mon));
    d["events"] = ev;
    return d;
  }

  py::list TakeEvents() {
    py::list out;
    for (const auto& e : monitor_->TakeEvents()) out.append(EventDict(e, *monitor_));
    return out;
  }

  const fdi::FdiMonitor& monitor() const { return *monitor_; }
  double dt() const { return dt_; }
  const fdi::Bank& bank() const { return bank_; }

 private:
  fdi::Bank bank_;
  std::unique_ptr<fdi::FdiMonitor> monitor_;
  double dt_ = 0.0;
};

}  // namespace

void BindFdi(py::module_& m) {
  using fdi::StateSpaceModel;
  py::class_<StateSpaceModel>(
      m, "Model",
      "An identified discrete-time model and observer (fdi/model.h): on scaled deviations u~ = (u - input_offset) / "
      "input_scale, y~ = (y - output_offset) / output_scale,\n"
      "  x[k+1] = A x[k] + B u~[k] + K (y~[k] - C x[k] - D u~[k]),  y^~[k] = C x[k] + D u~[k].\n"
      "Shapes: A n x n, B n x m, C q x n, D q x m, K n x q (n = order, m inputs, q outputs). Offsets and "
      "scales in the raw units of each log column.")
      .def_readonly("dt", &StateSpaceModel::dt, "s, sample period")
      .def_readonly("inputs", &StateSpaceModel::inputs, "m input names (log columns)")
      .def_readonly("outputs", &StateSpaceModel::outputs, "q output names (log columns)")
      .def_readonly("order", &StateSpaceModel::order, "n")
      .def_readonly("markov_parameters", &StateSpaceModel::markov_parameters, "p")
      .def_readonly("A", &StateSpaceModel::A, "n x n")
      .def_readonly("B", &StateSpaceModel::B, "n x m")
      .def_readonly("C", &StateSpaceModel::C, "q x n")
      .def_readonly("D", &StateSpaceModel::D, "q x m")
      .def_readonly("K", &StateSpaceModel::K, "n x q, predictor gain (= -G of the seed paper)")
      .def_readonly("input_offset", &StateSpaceModel::input_offset, "m, raw units (operating point)")
      .def_readonly("output_offset", &StateSpaceModel::output_offset, "q, raw units")
      .def_readonly("input_scale", &StateSpaceModel::input_scale, "m, raw units per model unit")
      .def_readonly("output_scale", &StateSpaceModel::output_scale, "q, raw units per model unit")
      .def_readonly("output_max_deviation", &StateSpaceModel::output_max_deviation,
                    "q, max |y - output_offset| over the identification data (raw units)")
      .def_readonly("hankel_singular_values", &StateSpaceModel::hankel_singular_values, "descending (-)")
      .def_readonly("innovation_covariance", &StateSpaceModel::innovation_covariance,
                    "q x q, scaled units (empty if unknown)")
      .def_readonly("method", &StateSpaceModel::method, "okid, arx or kalman")
      .def_property_readonly("fit", &FitList,
                             "per output: one_step_vaf, k10_vaf, k50_vaf (%) on the identification data")
      .def_property_readonly("source", &SourceList, "the logs used: file, from and to (s)")
      .def(
          "save",
          [](const StateSpaceModel& s, const std::filesystem::path& path) { fdi::WriteModelFile(s, path.string()); },
          py::arg("path"), "Writes the model file (the format helisim identify writes).")
      .def("to_yaml", &fdi::ModelToYaml, "The model file's text.")
      .def(
          "predict",
          [](const StateSpaceModel& s, const Matrix& u, const Matrix& y) -> Matrix {
            py::gil_scoped_release release;
            return fdi::PredictOneStep(s, u.transpose(), y.transpose()).transpose();
          },
          py::arg("u"), py::arg("y"),
          "One-step-ahead predictions y^[k | k-1] (N x q, raw units) of raw inputs u (N x m) and outputs y (N x q), "
          "observer started at x = 0.")
      .def("__repr__", [](const StateSpaceModel& s) {
        std::string outs;
        for (const auto& o : s.outputs) outs += (outs.empty() ? "" : ",") + o;
        return "<helisim.Model " + s.method + " order " + std::to_string(s.order) + ", dt " +
               common::FormatDouble(s.dt) + " s, outputs " + outs + ">";
      });

  py::class_<fdi::Bank>(m, "Bank",
                        "A bank of models (the seed paper's Figure 2: one observer per output, driven by all "
                        "inputs and that output). Indexable: bank[j] is a Model.")
      .def(py::init([](std::vector<StateSpaceModel> models) {
             fdi::Bank b;
             b.models = std::move(models);
             return b;
           }),
           py::arg("models"), "A bank of these models (each checked when saved or monitored).")
      .def_readonly("models", &fdi::Bank::models)
      .def("__len__", [](const fdi::Bank& b) { return b.models.size(); })
      .def(
          "__getitem__",
          [](const fdi::Bank& b, long i) {
            const long n = static_cast<long>(b.models.size());
            if (i < 0) i += n;
            if (i < 0 || i >= n) throw py::index_error("bank index out of range");
            return b.models[static_cast<size_t>(i)];
          },
          py::arg("index"))
      .def_property_readonly(
          "outputs",
          [](const fdi::Bank& b) {
            std::vector<std::string> out;
            for (const auto& mm : b.models) out.insert(out.end(), mm.outputs.begin(), mm.outputs.end());
            return out;
          },
          "every model's outputs, in bank order")
      .def(
          "save", [](const fdi::Bank& b, const std::filesystem::path& path) { fdi::WriteBankFile(b, path.string()); },
          py::arg("path"), "Writes the bank file (the format helisim identify --per-output writes).")
      .def("to_yaml", &fdi::BankToYaml, "The bank file's text.")
      .def("__repr__",
           [](const fdi::Bank& b) { return "<helisim.Bank of " + std::to_string(b.models.size()) + " models>"; });

  m.def("_identify", &Identify, py::arg("sources"), py::arg("inputs"), py::arg("outputs"), py::arg("per_output"),
        py::arg("markov"), py::arg("order"), py::arg("realization"), py::arg("offset_window"), py::arg("method"),
        py::arg("from_"), py::arg("to"), py::arg("decimate"));
  m.def("_load_model", &LoadModel, py::arg("path"));
  m.def(
      "_envelope_samples",
      [](const Eigen::VectorXd& vn, const Eigen::VectorXd& ve, const Eigen::VectorXd& vd, const Eigen::VectorXd& pitch,
         const Eigen::VectorXd& roll) -> Matrix {
        const Eigen::Index n = vn.size();
        if (ve.size() != n || vd.size() != n || pitch.size() != n || roll.size() != n)
          throw fdi::OptionError("envelope_samples: the five arrays must have one length");
        Matrix e(n, 4);
        for (Eigen::Index k = 0; k < n; ++k) {
          const fdi::EnvelopeSample s = fdi::MakeEnvelopeSample(vn(k), ve(k), vd(k), pitch(k), roll(k));
          e.row(k) << s.horizontal_speed, s.vertical_speed, s.pitch, s.roll;
        }
        return e;
      },
      py::arg("v_north"), py::arg("v_east"), py::arg("v_down"), py::arg("pitch"), py::arg("roll"));

  py::class_<PyMonitor>(m, "_Monitor")
      .def(
          py::init<const fdi::Bank&, std::optional<std::string>, std::optional<std::string>, std::optional<std::string>,
                   std::optional<std::vector<std::tuple<std::string, double, double, double>>>,
                   std::optional<double>>(),
          py::arg("bank"), py::arg("config_path"), py::arg("config_yaml"), py::arg("thresholds_path"),
          py::arg("thresholds"), py::arg("sample_dt"))
      .def("step", &PyMonitor::Step, py::arg("u"), py::arg("y"), py::arg("envelope"))
      .def("run", &PyMonitor::Run, py::arg("u"), py::arg("y"), py::arg("envelope"))
      .def("take_events", &PyMonitor::TakeEvents)
      .def_property_readonly("sample_dt", &PyMonitor::dt)
      .def_property_readonly("bank", &PyMonitor::bank)
      .def_property_readonly("input_names", [](const PyMonitor& p) { return p.monitor().input_names(); })
      .def_property_readonly("output_names", [](const PyMonitor& p) { return p.monitor().output_names(); })
      .def_property_readonly("residual_channels", [](const PyMonitor& p) { return p.monitor().residual_channels(); })
      .def_property_readonly("residual", [](const PyMonitor& p) { return Eigen::VectorXd(p.monitor().residual()); })
      .def_property_readonly("statistic", [](const PyMonitor& p) { return Eigen::VectorXd(p.monitor().statistic()); })
      .def_property_readonly("persistent_statistic",
                             [](const PyMonitor& p) { return Eigen::VectorXd(p.monitor().persistent_statistic()); })
      .def_property_readonly("prediction", [](const PyMonitor& p) { return Eigen::VectorXd(p.monitor().prediction()); })
      .def_property_readonly("alarm",
                             [](const PyMonitor& p) {
                               const auto& a = p.monitor().alarm();
                               Eigen::Matrix<uint8_t, Eigen::Dynamic, 1> v(static_cast<Eigen::Index>(a.size()));
                               for (size_t i = 0; i < a.size(); ++i)
                                 v(static_cast<Eigen::Index>(i)) = static_cast<uint8_t>(a[i]);
                               return v;
                             })
      .def_property_readonly("isolated_output", [](const PyMonitor& p) { return p.monitor().isolated_output(); })
      .def_property_readonly("inside_envelope", [](const PyMonitor& p) { return p.monitor().inside_envelope(); })
      .def_property_readonly("samples", [](const PyMonitor& p) { return p.monitor().samples(); })
      .def_property_readonly("thresholds",
                             [](const PyMonitor& p) {
                               py::dict d;
                               for (const auto& t : p.monitor().config().thresholds)
                                 d[py::str(t.channel)] = t.threshold;
                               return d;
                             })
      .def_property_readonly("counters", [](const PyMonitor& p) {
        const auto& c = p.monitor().counters();
        py::dict d;
        d["accepted"] = c.accepted;
        d["rejected_wrong_size"] = c.rejected_wrong_size;
        d["rejected_non_finite_input"] = c.rejected_non_finite_input;
        d["rejected_non_finite_output"] = c.rejected_non_finite_output;
        d["rejected_non_finite_envelope"] = c.rejected_non_finite_envelope;
        d["events_dropped"] = c.events_dropped;
        return d;
      });
}

}  // namespace helisim::python
