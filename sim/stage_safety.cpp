// Stage 4 of the tick: the safety limits (a crash or a divergence ends the run), an interrupt.
#include <cmath>
#include <cstdio>

#include "sim/scenario.h"
#include "sim/stages.h"

namespace helisim::sim {

SafetyStage::SafetyStage(const SafetyLimits& limits, const InitialCondition& initial, const dynamics::SkidParams& skids,
                         const World& world, const std::atomic<bool>* interrupt, long n_ticks)
    : limits_(limits),
      north0_(initial.north),
      east0_(initial.east),
      skids_(skids),
      world_(world),
      interrupt_(interrupt),
      n_ticks_(n_ticks) {}

void SafetyStage::Run(TickSignals& s, RunRecorder& rec) {
  const double t = s.t;
  const dynamics::State& x = s.x;
  const NavEstimate& nav = s.nav;
  char buf[256];
  std::string why;
  const bool nav_finite =
      nav.p_W.allFinite() && nav.v_W.allFinite() && nav.q_WB.coeffs().allFinite() && nav.w_B.allFinite();
  if (!nav_finite) {
    rec.Stop(RunStatus::kDiverged, t,
             "the navigation estimate is not finite (a sensor fault drove the filter out of range)");
  } else if (!x.allFinite()) {
    rec.Stop(RunStatus::kDiverged, t, "non-finite state");
  } else if (dynamics::IsContactCrash(s.contact, skids_, &why)) {
    std::snprintf(buf, sizeof(buf), "ground impact at %.2f m/s vertical, %.2f m/s horizontal: ", s.v_W.z(),
                  std::hypot(s.v_W.x(), s.v_W.y()));
    rec.Stop(RunStatus::kCrashed, t, buf + why);
  } else if (world_.CollidesWithObstacle(x.segment<3>(dynamics::kPosN), s.q_WB, CollisionBox{}, &why)) {
    rec.Stop(RunStatus::kCrashed, t, "collision with " + why);
  } else if (std::abs(s.euler[0]) > limits_.max_tilt || std::abs(s.euler[1]) > limits_.max_tilt) {
    std::snprintf(buf, sizeof(buf), "attitude beyond limit: roll %.1f deg, pitch %.1f deg (limit %.1f deg)",
                  s.euler[0] * 180 / M_PI, s.euler[1] * 180 / M_PI, limits_.max_tilt * 180 / M_PI);
    rec.Stop(RunStatus::kDiverged, t, buf);
  } else if (const double rate = x.segment<3>(dynamics::kP).cwiseAbs().maxCoeff(); rate > limits_.max_rate) {
    std::snprintf(buf, sizeof(buf), "body rate %.2f rad/s beyond limit %.2f rad/s", rate, limits_.max_rate);
    rec.Stop(RunStatus::kDiverged, t, buf);
  } else if (s.v_W.norm() > limits_.max_speed) {
    std::snprintf(buf, sizeof(buf), "speed %.1f m/s beyond limit %.1f m/s", s.v_W.norm(), limits_.max_speed);
    rec.Stop(RunStatus::kDiverged, t, buf);
  } else if (const double dist = std::hypot(x[dynamics::kPosN] - north0_, x[dynamics::kPosE] - east0_);
             dist > limits_.max_distance) {
    std::snprintf(buf, sizeof(buf), "%.0f m from the start, beyond limit %.0f m", dist, limits_.max_distance);
    rec.Stop(RunStatus::kDiverged, t, buf);
  } else if (x[dynamics::kOmega] < limits_.min_rotor_speed) {
    std::snprintf(buf, sizeof(buf), "rotor speed %.1f rad/s below limit %.1f rad/s", x[dynamics::kOmega],
                  limits_.min_rotor_speed);
    rec.Stop(RunStatus::kDiverged, t, buf);
  } else if (interrupt_ && interrupt_->load(std::memory_order_relaxed)) {
    rec.Stop(RunStatus::kInterrupted, t, "interrupted by the user");
  }
  s.integrate = s.k < n_ticks_ && !rec.stopped();
}

}  // namespace helisim::sim
