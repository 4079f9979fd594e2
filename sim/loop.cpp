#include "sim/loop.h"

#include <algorithm>
#include <chrono>

#include "dynamics/linearize.h"
#include "sensors/suite.h"
#include "sim/errors.h"
#include "sim/run.h"
#include "sim/scenario.h"
#include "sim/start.h"

namespace helisim::sim {
namespace {

using Clock = std::chrono::steady_clock;

class StageTimer {
 public:
  explicit StageTimer(bool on) : on_(on) {
    if (on_) last_ = Clock::now();
  }
  void Lap(double* acc) {
    if (!on_) return;
    const auto now = Clock::now();
    *acc += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  bool on_;
  Clock::time_point last_;
};

}  // namespace

ClosedLoop::ClosedLoop(const Scenario& s, const Options& o) : sc_(s), o_(o), n_ticks_(s.ticks()) {
  const double dt = s.dt();
  world_ = std::make_unique<World>(s.world);

  // Trim in hover at the initial point (the altitude is above the terrain there), in the mean wind;
  // the initial state there, or resting on the skids.
  double z_ground = 0.0;
  Eigen::Vector3d normal;
  if (!world_->GroundBelow(s.initial.north, s.initial.east, &z_ground, &normal)) z_ground = 0.0;
  wind_ = std::make_unique<WindStage>(s.wind, s.gusts, DeriveSeed(s.seed, "wind"), dt, z_ground);
  const dynamics::HoverStart start = HoverStartOf(s, *world_, wind_->model());
  dynamics::HoverPoint hover;
  try {
    hover = dynamics::HoverOperatingPoint(start, s.vehicle, s.environment);
  } catch (const dynamics::TrimError& e) {
    throw SetupError(std::string("hover trim failed: ") + e.what());
  }
  trim_ = hover.trim;
  // The controller is designed about trim in still air at heading 0 (it works in the heading frame).
  dynamics::TrimRequest design_req;
  design_req.altitude = s.initial.altitude;
  dynamics::TrimResult design_trim;
  try {
    design_trim = dynamics::Trim(design_req, s.vehicle, s.environment);
  } catch (const dynamics::TrimError& e) {
    throw SetupError(std::string("hover trim for controller design failed: ") + e.what());
  }
  const dynamics::LinearModel lin =
      dynamics::Linearize(design_trim.x, design_trim.u, dynamics::Wind{}, s.vehicle, s.environment);
  HoverController controller(s.controller, design_trim, lin, s.vehicle, dt);

  dynamics::State& x = s_.x;
  x = hover.x0;
  std::vector<Setpoint> setpoints = s.setpoints;
  for (auto& sp : setpoints) sp.p_W.z() += z_ground;  // set-point altitudes are above the local ground
  control_ = std::make_unique<ControlStage>(std::move(controller), std::move(setpoints), s.manoeuvres, s.vehicle,
                                            design_trim.x);

  plant_ = std::make_unique<HelicopterOde>(s.vehicle, s.environment, s.skids, *world_);
  integrate_ = std::make_unique<IntegrateStage>(plant_.get(), s.integrator, dt, s.skids.max_touchdown_speed);
  sense_ = std::make_unique<SenseStage>(plant_.get(), s.sensors, s.faults, dt, s.seed, world_.get());

  NavigateStage::Options nav;
  nav.from_truth = s.nav_from_truth;
  nav.params = s.navigation;
  nav.mag_field_W = sensors::EarthField_W(s.sensors.mag);
  nav.dt = dt;
  nav.baro_reference = -x[dynamics::kPosD];  // the baro is zeroed at the start altitude
  nav.sonar_out_of_range_value = s.sensors.sonar.out_of_range_value;
  if (s.fdi.enabled && s.fdi.reconfigure) nav.reconfiguration_model = &s.fdi.reconfiguration_model;
  navigate_ = std::make_unique<NavigateStage>(nav);
  if (s.fdi.enabled) fdi_ = std::make_unique<FdiStage>(s.fdi, dt, o.calibrator);
  safety_ = std::make_unique<SafetyStage>(s.safety, s.initial, s.skids, *world_, o.interrupt, n_ticks_);
  log_ = std::make_unique<LogStage>(s, o.log);
  log_->Begin();

  s_.u_prev = dynamics::Saturate(trim_.u, s.vehicle);  // in force before t_0
  s_.wind_prev = wind_->model().Current(0.0);
}

ClosedLoop::~ClosedLoop() = default;

bool ClosedLoop::Tick() {
  if (ended_) return false;
  TickSignals& s = s_;
  StageTimer timer(o_.profile);
  s.t = static_cast<double>(s.k) * sc_.dt();

  sense_->Run(s);
  timer.Lap(&times_.sensors);
  navigate_->Run(s, rec_);
  timer.Lap(&times_.navigation);
  if (fdi_) fdi_->Run(s, rec_);
  timer.Lap(&times_.fdi);
  safety_->Run(s, rec_);
  timer.Lap(&times_.other);
  if (s.integrate) {
    control_->Run(s);
    timer.Lap(&times_.control);
    wind_->Run(s);
    timer.Lap(&times_.wind);
    integrate_->Run(s, rec_);
    timer.Lap(&times_.integrate);
  }
  if (o_.log) {
    log_->Run(s);
    timer.Lap(&times_.log);
  }

  duration_flown_ = rec_.stopped() && rec_.status_time() > s.t ? rec_.status_time() : s.t;
  if (s.integrate) {
    s.x = s.x_next;
    s.u_prev = s.u;
    s.wind_prev = s.wind;
  }
  ++s.k;
  ended_ = rec_.stopped() || s.k > n_ticks_;
  return !ended_;
}

void ClosedLoop::RunToEnd() {
  while (Tick()) {
  }
  Finish();
}

void ClosedLoop::Finish() {
  if (finished_) return;
  finished_ = true;
  rec_.Complete(duration_flown_);
  log_->End();
  std::vector<RunEvent>& events = rec_.events();
  for (const auto& e : sense_->injector().events()) events.push_back({e.t, e.kind, e.channel, e.detail});
  if (fdi_ && o_.calibrator) o_.calibrator->EndRun();
  std::stable_sort(events.begin(), events.end(), [](const RunEvent& a, const RunEvent& b) { return a.t < b.t; });
  events.push_back({rec_.status_time(), "status", "", RunStatusName(rec_.status()) + ": " + rec_.status_reason()});
}

const HoverController& ClosedLoop::controller() const { return control_->controller(); }
long ClosedLoop::ticks() const { return integrate_->ticks(); }
IntegratorStats ClosedLoop::integrator_stats() const { return integrate_->stats(); }
std::string ClosedLoop::navigation_stats() const { return navigate_->UpdateStats(); }

}  // namespace helisim::sim
