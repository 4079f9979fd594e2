#pragma once
/// \file
/// The helicopter as the integrator sees it: dynamics::Derivatives with the controls and the wind
/// held between ticks, the skids' contact with the terrain (a penalty contact), and the lowest
/// skid's clearance as a root function, so that the integrator locates every touchdown and lift-off.

#include "dynamics/contact.h"
#include "dynamics/state.h"
#include "dynamics/vehicle.h"
#include "sim/integrator.h"

namespace helisim::sim {

class HelicopterOde final : public OdeSystem {
 public:
  /// The parameters and the terrain are referenced, not copied: they must outlive the object.
  HelicopterOde(const dynamics::VehicleParams& p, const dynamics::Environment& env, const dynamics::SkidParams& skids,
                const dynamics::Terrain& terrain)
      : p_(p), env_(env), skids_(skids), terrain_(terrain) {}
  int size() const override { return dynamics::kNumStates; }
  int Rhs(double t, const double* x, double* xdot) override;
  int NumRoots() const override { return 1; }
  int Roots(double t, const double* x, double* g) override;

  /// f(t, x) with the held inputs and the contact wrench; aux and contact (either may be null)
  /// receive what the sensors and the safety checks need. The contact force acts on the
  /// accelerometers too (it is added to aux->specific_force_B).
  void Eval(double t, const dynamics::State& x, dynamics::State* xdot, dynamics::AuxOutputs* aux,
            dynamics::ContactResult* contact) const;
  /// Holds the controls and the wind until the next call.
  void Hold(const dynamics::Controls& u, const dynamics::Wind& w) {
    u_ = u;
    wind_ = w;
  }

  const dynamics::VehicleParams& vehicle() const { return p_; }
  const dynamics::SkidParams& skids() const { return skids_; }
  const dynamics::Terrain& terrain() const { return terrain_; }

 private:
  const dynamics::VehicleParams& p_;
  const dynamics::Environment& env_;
  const dynamics::SkidParams& skids_;
  const dynamics::Terrain& terrain_;
  dynamics::Controls u_;
  dynamics::Wind wind_;
};

}  // namespace helisim::sim
