// helisim.campaign, helisim.campaign_runs and helisim.load_training.
#include <atomic>
#include <memory>
#include <optional>

#include "campaign/campaign.h"
#include "campaign/export.h"
#include "campaign/report.h"
#include "campaign/runner.h"
#include "common/file.h"
#include "python/src/bindings.h"
#include "python/src/training_data.h"
#include "sim/errors.h"
#include "tools/campaign_plots.h"

namespace helisim::python {

namespace {

std::vector<std::pair<std::string, std::string>> KeyPaths(const sim::ScenarioOverrides& o) {
  return o.key_paths.values;
}

py::list CampaignRuns(const std::string& path) {
  campaign::Campaign c;
  {
    py::gil_scoped_release release;
    c = campaign::LoadCampaign(path);
  }
  py::list out;
  for (long i = 0; i < c.total_runs(); ++i) {
    const campaign::RunPlan p = campaign::PlanRun(c, i);
    py::dict d;
    d["run"] = p.index;
    d["seed"] = p.overrides.seed ? *p.overrides.seed : p.seed;
    d["method"] = c.methods[static_cast<size_t>(p.method)].name;
    d["case"] = c.cells[static_cast<size_t>(p.cell)].CaseName();
    d["scenario"] = c.scenario_file;
    d["duration"] = p.overrides.duration ? py::object(py::float_(*p.overrides.duration)) : py::object(py::none());
    d["overrides"] = KeyPaths(p.overrides);
    out.append(d);
  }
  return out;
}

py::dict RunCampaign(const std::string& path, const std::string& out, int jobs, bool resume,
                     std::optional<std::string> training, bool plots, py::object progress, bool check_signals) {
  if (jobs < 1 || jobs > 256) throw sim::UsageError("jobs must be in 1..256, got " + std::to_string(jobs));
  std::atomic<bool> stop{false};
  std::unique_ptr<py::error_already_set> interrupt;
  campaign::CampaignRunOptions opt;
  opt.out_dir = out;
  opt.jobs = jobs;
  opt.resume = resume;
  opt.training_dir = training.value_or("");
  opt.stop = &stop;
  opt.progress = [&](const campaign::CampaignProgress& p) {
    if (progress.is_none() && !check_signals) return;
    py::gil_scoped_acquire gil;
    if (check_signals && !interrupt && PyErr_CheckSignals() != 0) {
      interrupt = std::make_unique<py::error_already_set>();
      stop.store(true);
      return;
    }
    if (progress.is_none() || interrupt) return;
    py::dict d;
    d["done"] = p.done;
    d["total"] = p.total;
    d["this_session"] = p.this_session;
    d["elapsed_s"] = p.elapsed_s;
    d["stage"] = p.stage;
    d["last_status"] = p.last_status;
    try {
      progress(d);
    } catch (py::error_already_set& e) {  // the callback's exception ends the campaign and is raised
      interrupt = std::make_unique<py::error_already_set>(std::move(e));
      stop.store(true);
    }
  };
  campaign::Campaign c;
  campaign::CampaignRunSummary s;
  std::string summary_text, h5;
  {
    py::gil_scoped_release release;
    c = campaign::LoadCampaign(path);
    s = campaign::RunCampaign(c, opt);
    if (s.complete) {
      const campaign::CampaignReport rep = campaign::BuildCampaignReport(c, out, s.thresholds);
      campaign::WriteCampaignTables(c, rep, out);
      if (plots && c.outputs.plots) tools::WriteCampaignPlots(c, rep, out);
      if (training) h5 = campaign::BuildTrainingHdf5(c, out, *training);
      campaign::WriteCampaignSummary(c, rep, campaign::SessionSummaryJson(c, s, jobs, /*ranks=*/1, h5), out);
      summary_text = common::ReadWholeFile(out + "/summary.json");
    }
  }
  if (interrupt) throw std::move(*interrupt);
  py::dict d;
  d["name"] = c.name;
  d["out"] = out;
  d["total"] = s.total;
  d["done"] = s.done;
  d["flown_now"] = s.flown_now;
  d["resumed"] = s.resumed;
  d["complete"] = s.complete;
  d["interrupted"] = s.interrupted;
  d["wall_s"] = s.wall_s;
  d["summary_json"] = summary_text;
  d["training"] = h5;
  return d;
}

template <class T>
py::array_t<T> ArrayOf(campaign::TrainingArray<T>&& a) {
  auto* owned = new std::vector<T>(std::move(a.values));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  std::vector<py::ssize_t> shape(a.shape.begin(), a.shape.end());
  return py::array_t<T>(shape, owned->data(), free_when_done);
}

py::dict LoadTraining(const std::string& path) {
  // HDF5 (Debian's serial build) is not thread-safe: read with the GIL held, one reader at a time
  campaign::TrainingData t = campaign::ReadTrainingHdf5(path);
  py::dict d;
  d["campaign"] = t.campaign;
  d["format_version"] = t.format_version;
  d["control_rate"] = t.control_rate;
  d["time"] = ArrayOf(std::move(t.time));
  d["inputs"] = ArrayOf(std::move(t.inputs));
  d["sensors"] = ArrayOf(std::move(t.sensors));
  d["residuals"] = t.residuals.shape.empty() ? py::object(py::none()) : py::object(ArrayOf(std::move(t.residuals)));
  d["fresh"] = ArrayOf(std::move(t.fresh));
  d["labels"] = ArrayOf(std::move(t.labels));
  d["mask"] = ArrayOf(std::move(t.mask));
  d["run"] = ArrayOf(std::move(t.run));
  d["seed"] = ArrayOf(std::move(t.seed));
  d["detection_time_s"] = ArrayOf(std::move(t.detection_time_s));
  d["input_names"] = t.input_names;
  d["input_units"] = t.input_units;
  d["sensor_names"] = t.sensor_names;
  d["sensor_units"] = t.sensor_units;
  d["fresh_names"] = t.fresh_names;
  d["residual_names"] = t.residual_names;
  d["method"] = t.method;
  d["case"] = t.fault_case;
  d["fault_channel"] = t.fault_channel;
  d["status"] = t.status;
  return d;
}

}  // namespace

void BindCampaign(py::module_& m) {
  m.def("_campaign_runs", &CampaignRuns, py::arg("path"));
  m.def("_campaign", &RunCampaign, py::arg("path"), py::arg("out"), py::arg("jobs"), py::arg("resume"),
        py::arg("training"), py::arg("plots"), py::arg("progress"), py::arg("check_signals"));
  m.def("_load_training", &LoadTraining, py::arg("path"));
}

}  // namespace helisim::python
