#include "sim/plant.h"

#include <Eigen/Core>

namespace helisim::sim {

using dynamics::State;

int HelicopterOde::Rhs(double t, const double* x, double* xdot) {
  Eigen::Map<const State> xs(x);
  State d;
  Eval(t, xs, &d, nullptr, nullptr);
  if (!d.allFinite()) return 1;  // recoverable: the integrator retries with a smaller step
  Eigen::Map<State> out(xdot);
  out = d;
  return 0;
}

int HelicopterOde::Roots(double, const double* x, double* g) {
  Eigen::Map<const State> xs(x);
  g[0] = dynamics::LowestSkidClearance(xs, skids_, terrain_);
  return 0;
}

void HelicopterOde::Eval(double t, const State& x, State* xdot, dynamics::AuxOutputs* aux,
                         dynamics::ContactResult* contact) const {
  dynamics::AuxOutputs a;
  dynamics::Derivatives(t, x, u_, wind_, p_, env_, xdot, &a);
  const dynamics::ContactResult c = dynamics::SkidContact(x, skids_, terrain_);
  if (c.points_in_contact > 0) {
    dynamics::AddExternalWrench(p_, c.force_B, c.moment_B, xdot);
    a.specific_force_B += c.force_B / p_.mass;  // the ground pushes on the accelerometer too
  }
  if (aux) *aux = a;
  if (contact) *contact = c;
}

}  // namespace helisim::sim
