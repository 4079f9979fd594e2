// Stage 1 of the tick: the truth at t_k, then the sensors.
#include "dynamics/rotation.h"
#include "sim/stages.h"

namespace helisim::sim {

void ObservePlant(HelicopterOde& plant, TickSignals& s) {
  const dynamics::State& x = s.x;
  s.q_WB = dynamics::AttitudeOf(x).normalized();
  s.v_W = s.q_WB * Eigen::Vector3d(x[dynamics::kVelU], x[dynamics::kVelV], x[dynamics::kVelW]);
  s.euler = dynamics::EulerZyx(s.q_WB);
  // the state's derivative under the input and the wind in force at t_k
  plant.Hold(s.u_prev, s.wind_prev);
  plant.Eval(s.t, x, &s.xdot, &s.aux, &s.contact);
  sensors::TruthSample& truth = s.truth;
  truth.tick = s.k;
  truth.t = s.t;
  truth.p_W = x.segment<3>(dynamics::kPosN);
  truth.v_W = s.v_W;
  truth.q_WB = s.q_WB;
  truth.w_B = x.segment<3>(dynamics::kP);
  truth.dw_B = s.xdot.segment<3>(dynamics::kP);
  truth.f_B = s.aux.specific_force_B;
  truth.omega_rotor = x[dynamics::kOmega];
}

SenseStage::SenseStage(HelicopterOde* plant, const sensors::SensorParams& params,
                       const std::vector<sensors::FaultSpec>& faults, double dt, uint64_t seed,
                       const sensors::RangeFinderWorld* world)
    : plant_(plant), suite_(params, dt, seed), injector_(faults, dt, seed), world_(world) {}

void SenseStage::Run(TickSignals& s) {
  ObservePlant(*plant_, s);
  s.readings = suite_.Sample(s.truth, world_);        // noise first
  injector_.Apply(s.k, s.t, &s.readings, &s.labels);  // then faults
}

}  // namespace helisim::sim
