// Runs a one-output dedicated bank on a synthetic stream with a stuck sensor and checks that the
// alarm comes on the faulty sample, that a non-finite sample is rejected with a status (and
// counted), and that the alarm event reads as events.csv writes it: the installed helisim::fdi is
// complete and usable on its own.
#include <cmath>
#include <cstdio>
#include <string>

#include "fdi/monitor.h"

int main() {
  using namespace helisim::fdi;
  // y[k] = 0.9 x[k] + u noise-free first-order system: x[k+1] = 0.9 x[k] + u[k], y = x
  StateSpaceModel m;
  m.dt = 0.01;
  m.inputs = {"u"};
  m.outputs = {"y"};
  m.order = 1;
  m.markov_parameters = 1;
  m.A = Eigen::MatrixXd::Constant(1, 1, 0.9);
  m.B = Eigen::MatrixXd::Constant(1, 1, 1.0);
  m.C = Eigen::MatrixXd::Constant(1, 1, 1.0);
  m.D = Eigen::MatrixXd::Zero(1, 1);
  m.K = Eigen::MatrixXd::Constant(1, 1, 0.5);
  m.input_offset = Eigen::VectorXd::Zero(1);
  m.output_offset = Eigen::VectorXd::Zero(1);
  m.input_scale = Eigen::VectorXd::Ones(1);
  m.output_scale = Eigen::VectorXd::Ones(1);
  m.output_max_deviation = Eigen::VectorXd::Ones(1);
  Bank bank;
  bank.models = {m};
  MonitorConfig cfg;
  cfg.warmup_s = 0.1;
  cfg.residuals = {ResidualSpec{"y", {"y"}, {1.0}, 1}};
  cfg.thresholds = {ChannelThreshold{"y", 1e-6, 0.0, 1.0}};
  FdiMonitor mon(bank, cfg, m.dt);
  double x = 0.0, stuck = 0.0;
  long alarm_at = -1;
  std::string alarm_text;
  for (long k = 0; k < 200; ++k) {
    const double u = std::sin(0.1 * static_cast<double>(k));
    double y = x;
    if (k == 100) stuck = y;
    if (k >= 100) y = stuck;  // sensor stuck at its last value from sample 100
    if (k == 50 && mon.Step(Eigen::VectorXd::Constant(1, u), Eigen::VectorXd::Constant(1, NAN), EnvelopeSample{}) !=
                       StepStatus::kRejectedNonFiniteOutput)
      return 2;
    if (mon.Step(Eigen::VectorXd::Constant(1, u), Eigen::VectorXd::Constant(1, y), EnvelopeSample{}) != StepStatus::kOk)
      return 3;
    if (alarm_at < 0 && mon.alarm()[0] == AlarmLevel::kAlarm) alarm_at = k;
    for (std::size_t i = 0; i < mon.event_count(); ++i)
      if (mon.event(i).kind == MonitorEventKind::kAlarm && alarm_text.empty())
        alarm_text = std::string(EventKindName(mon.event(i).kind)) + " " + EventChannel(mon.event(i), mon) + ": " +
                     EventDetail(mon.event(i), mon);
    mon.ClearEvents();
    x = 0.9 * x + u;
  }
  std::printf("alarm at sample %ld (%s); %ld sample(s) rejected\n", alarm_at, alarm_text.c_str(),
              mon.counters().rejected());
  if (mon.counters().rejected_non_finite_output != 1 || mon.samples() != 200) return 4;
  if (alarm_text.rfind("fdi_alarm y: s~ = ", 0) != 0) return 5;
  return alarm_at >= 100 && alarm_at <= 102 ? 0 : 1;
}
