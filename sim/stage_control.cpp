// Stages 5 and 6 of the tick: the reference, the controller and the manoeuvres set the inputs; the
// wind steps.
#include "sim/stages.h"

namespace helisim::sim {
ControlStage::ControlStage(FlightController controller, ReferenceTrajectory reference,
                           std::vector<Manoeuvre> manoeuvres, const dynamics::VehicleParams& vehicle,
                           const dynamics::State& design_trim_state)
    : controller_(std::move(controller)),
      reference_(std::move(reference)),
      manoeuvres_(std::move(manoeuvres)),
      vehicle_(vehicle),
      trim_flap_(design_trim_state[dynamics::kA1], design_trim_state[dynamics::kB1]) {}

void ControlStage::Run(TickSignals& s) {
  s.ref = reference_.Sample(s.t);
  if (s.k == 0) {
    const Eigen::Vector2d flap_err(s.x[dynamics::kA1] - trim_flap_[0], s.x[dynamics::kB1] - trim_flap_[1]);
    controller_.Initialize(s.nav, s.ref, s.u_prev, flap_err);
  }
  const dynamics::Controls u_ctrl = controller_.Update(s.nav, s.ref);
  const dynamics::Controls man = ManoeuvreOffsets(manoeuvres_, s.t);
  dynamics::Controls u;
  u.col = u_ctrl.col + man.col;
  u.lat = u_ctrl.lat + man.lat;
  u.lon = u_ctrl.lon + man.lon;
  u.ped = u_ctrl.ped + man.ped;
  s.u = dynamics::Saturate(u, vehicle_);
}

WindStage::WindStage(const WindParams& params, const std::vector<GustParams>& gusts, uint64_t seed, double dt,
                     double z_ground)
    : wind_(params, gusts, seed), dt_(dt), z_ground_(z_ground) {}

void WindStage::Run(TickSignals& s) {
  const Eigen::Vector3d v_air = s.v_W - wind_.MeanWind_W();  // relative to the mean air mass
  wind_.Step(dt_, -s.x[dynamics::kPosD] + z_ground_, v_air.norm(), s.euler[2]);
  s.wind = wind_.Current(s.t);
}

}  // namespace helisim::sim
