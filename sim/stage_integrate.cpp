// Stage 7 of the tick: the integrator advances the plant to the next tick.
#include <cstdio>

#include "common/format.h"
#include "sim/stages.h"

namespace helisim::sim {

IntegrateStage::IntegrateStage(HelicopterOde* plant, const IntegratorOptions& options, double dt,
                               double max_touchdown_speed)
    : plant_(plant), integrator_(plant, options), dt_(dt), max_touchdown_speed_(max_touchdown_speed) {}

void IntegrateStage::Run(TickSignals& s, RunRecorder& rec) {
  using dynamics::State;
  s.x_next = s.x;
  const double t_next = static_cast<double>(s.k + 1) * dt_;
  plant_->Hold(s.u, s.wind);
  integrator_.Restart(s.t, s.x.data());
  const AdvanceResult adv = integrator_.AdvanceTo(t_next, s.x_next.data());
  if (!adv.ok) {
    rec.Stop(RunStatus::kIntegratorFailure, s.t,
             "integrator failed between " + common::FormatDouble(s.t) + " s and " + common::FormatDouble(t_next) +
                 " s: " + adv.message);
    s.integrate = false;
    return;
  }
  for (size_t r = 0; r < adv.root_times.size(); ++r) {
    // the clearance decreasing through zero is a touchdown, increasing a lift-off
    if (adv.root_directions[r] == 0) continue;
    const bool touchdown = adv.root_directions[r] < 0;
    if (!touchdown) {
      rec.Event(adv.root_times[r], "liftoff", "", "");
      continue;
    }
    // the sink rate at the root itself (at the next tick the contact has already braked it)
    const State xr = Eigen::Map<const State>(adv.root_states[r].data());
    const double v_td = dynamics::TouchdownSpeed(xr, plant_->skids(), plant_->terrain());
    char buf[96];
    std::snprintf(buf, sizeof(buf), "sink rate %.3f m/s", v_td);
    rec.Event(adv.root_times[r], "touchdown", "", buf);
    if (v_td > max_touchdown_speed_) {
      std::snprintf(buf, sizeof(buf), "hard touchdown at %.2f m/s (limit %.2f m/s)", v_td, max_touchdown_speed_);
      rec.Stop(RunStatus::kCrashed, adv.root_times[r], buf);
    }
  }
  // keep the quaternion on the unit sphere (the integrator restarts at the next tick anyway)
  const double qn = s.x_next.segment<4>(dynamics::kQw).norm();
  s.x_next.segment<4>(dynamics::kQw) /= qn;
  ++ticks_;
}

}  // namespace helisim::sim
