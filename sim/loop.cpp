#include "sim/loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>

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

ReferenceTrajectory PlanReference(const Scenario& s, double z_ground) {
  std::vector<Setpoint> sps = s.setpoints;
  for (auto& sp : sps) sp.p_W.z() += z_ground;  // set-point altitudes are above the local ground
  // on the ground the reference starts where the c.g. rests (not at the ground itself), so that a
  // take-off's climb starts from the skids rather than from pushing them into the ground
  Eigen::Vector3d p0 = sps[0].p_W;
  if (s.moving_reference() && s.initial.altitude <= s.vehicle.skid_height + dynamics::kOnGroundMargin)
    p0.z() = std::min(p0.z(), z_ground - s.vehicle.skid_height);
  ReferenceTrajectory ref(p0, sps[0].heading);
  if (sps[0].v_W.norm() > 0.0) ref.AddSetpoint(0.0, sps[0].p_W, sps[0].v_W, sps[0].heading, s.reference);
  for (size_t i = 1; i < sps.size(); ++i)
    ref.AddSetpoint(sps[i].t0, sps[i].p_W, sps[i].v_W, sps[i].heading, s.reference);
  if (!s.mission.empty()) {
    Mission m = s.mission;
    for (auto& it : m.items) it.p_W.z() += z_ground;
    ref.AddMission(m, s.reference);
  }
  return ref;
}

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
  // The reference trajectory (set-point altitudes are above the local ground), then the
  // controller: designed about trims in still air at heading 0 (it works in the heading frame), at
  // hover and at every node of the gain grid the reference's velocity will visit (sampled at the
  // ticks), each checked stable on the full linearization and designed once per process.
  const ReferenceTrajectory reference = PlanReference(s, z_ground);
  auto schedule = std::make_shared<GainSchedule>(s.controller, s.vehicle, s.environment, dt, s.initial.altitude);
  if (!reference.constant()) {
    std::vector<Eigen::Vector3d> v_H;
    v_H.reserve(static_cast<size_t>(n_ticks_) + 1);
    for (long k = 0; k <= n_ticks_; ++k) {
      const ReferenceSample r = reference.Sample(static_cast<double>(k) * dt);
      const double c = std::cos(r.heading), sn = std::sin(r.heading);
      v_H.emplace_back(c * r.v_W.x() + sn * r.v_W.y(), -sn * r.v_W.x() + c * r.v_W.y(), r.v_W.z());
    }
    schedule->Require(v_H);
  }
  const ControllerDesign* hover_design =
      schedule->At({schedule->grid().HoverIndex(0), schedule->grid().HoverIndex(1), schedule->grid().HoverIndex(2)});
  dynamics::State design_trim_x = dynamics::State::Zero();
  design_trim_x[dynamics::kA1] = hover_design->flap_trim[0];
  design_trim_x[dynamics::kB1] = hover_design->flap_trim[1];
  FlightController controller(s.controller, s.tracking, schedule, s.vehicle, dt);

  dynamics::State& x = s_.x;
  x = hover.x0;
  control_ = std::make_unique<ControlStage>(std::move(controller), reference, s.manoeuvres, s.vehicle, design_trim_x);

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

const FlightController& ClosedLoop::controller() const { return control_->controller(); }
long ClosedLoop::ticks() const { return integrate_->ticks(); }
IntegratorStats ClosedLoop::integrator_stats() const { return integrate_->stats(); }
std::string ClosedLoop::navigation_stats() const { return navigate_->UpdateStats(); }

}  // namespace helisim::sim
