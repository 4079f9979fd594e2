#pragma once
/// \file
/// Where a scenario's run starts: its initial point over the world, in the wind at t = 0, as the
/// dynamics' HoverStart. The loop (sim::Run) and the Kalman baseline both start from
/// dynamics::HoverOperatingPoint(HoverStartOf(...)), so they trim at the same point.

#include "dynamics/trim.h"

namespace helisim::sim {

struct Scenario;
class World;
class WindModel;

/// north, east, altitude (above the ground) and heading of s.initial; z_ground_W = the world's
/// ground below (north, east), 0 where there is none; wind_W = wind.Current(0.0).v_W, the mean wind
/// plus the gusts at t = 0 (call it before the wind model's first Step: no turbulence yet).
dynamics::HoverStart HoverStartOf(const Scenario& s, const World& world, const WindModel& wind);

}  // namespace helisim::sim
