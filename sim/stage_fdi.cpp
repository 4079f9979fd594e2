// Stage 3 of the tick: the FDI bank.
#include "common/controls.h"
#include "dynamics/rotation.h"
#include "sim/errors.h"
#include "sim/scenario.h"
#include "sim/stages.h"

namespace helisim::sim {
FdiStage::FdiStage(const FdiSection& section, double dt, fdi::ThresholdCalibrator* calibrator)
    : monitor_(section.bank, section.monitor, dt),
      envelope_from_truth_(section.envelope_from_truth),
      calibrator_(calibrator) {
  for (const auto& n : monitor_.output_names()) {
    const auto c = sensors::ParseChannel(n);
    if (!c) throw SetupError("FDI model output '" + n + "' is not a sensor channel of the simulator");
    out_.push_back(static_cast<int>(*c));
  }
  for (const auto& n : monitor_.input_names()) {
    const auto i = common::ControlIndex(n);
    if (!i) throw SetupError("FDI model input '" + n + "' is not a control of the simulator");
    in_.push_back(*i);
  }
  if (calibrator_) {
    if (calibrator_->channels() != monitor_.residual_channels())
      throw SetupError("the threshold calibrator's channels differ from the monitor's residual channels");
    calibrator_->BeginRun();
  }
  u_.resize(static_cast<Eigen::Index>(in_.size()));
  y_.resize(static_cast<Eigen::Index>(out_.size()));
}

void FdiStage::Run(TickSignals& s, RunRecorder& rec) {
  s.monitor = &monitor_;
  for (size_t i = 0; i < in_.size(); ++i) u_[static_cast<Eigen::Index>(i)] = dynamics::ControlAt(s.u_prev, in_[i]);
  for (size_t j = 0; j < out_.size(); ++j)
    y_[static_cast<Eigen::Index>(j)] = s.readings.value[static_cast<size_t>(out_[j])];
  const bool nav_ok = s.nav.v_W.allFinite() && s.nav.q_WB.coeffs().allFinite();
  const bool truth = envelope_from_truth_ || !nav_ok;
  const Eigen::Vector3d& v = truth ? s.v_W : s.nav.v_W;
  const Eigen::Vector3d& e = truth ? s.euler : s.nav_euler;
  const fdi::EnvelopeSample env = fdi::MakeEnvelopeSample(v.x(), v.y(), v.z(), e[1], e[0]);
  if (monitor_.Step(u_, y_, env) != fdi::StepStatus::kOk) return;  // a non-finite sample is skipped
  if (calibrator_) calibrator_->Add(monitor_.persistent_statistic(), monitor_.residual());
  TakeMonitorEvents(&monitor_, s.t, &rec.events());
  for (size_t r = 0; r < monitor_.residual_channels().size(); ++r) {
    const int o = monitor_.isolated_output()[r];
    if (monitor_.alarm()[r] == fdi::AlarmLevel::kAlarm && o >= 0)
      s.declared[static_cast<size_t>(out_[static_cast<size_t>(o)])] = 1;
  }
  trace_.Record(monitor_, s.labels);
}

}  // namespace helisim::sim
