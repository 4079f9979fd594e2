#include "sim/start.h"

#include <Eigen/Core>

#include "sim/scenario.h"
#include "sim/wind.h"
#include "sim/world.h"

namespace helisim::sim {

dynamics::HoverStart HoverStartOf(const Scenario& s, const World& world, const WindModel& wind) {
  dynamics::HoverStart start;
  start.north = s.initial.north;
  start.east = s.initial.east;
  start.altitude = s.initial.altitude;
  start.heading = s.initial.heading;
  Eigen::Vector3d normal;
  if (!world.GroundBelow(s.initial.north, s.initial.east, &start.z_ground_W, &normal)) start.z_ground_W = 0.0;
  start.wind_W = wind.Current(0.0).v_W;
  return start;
}

}  // namespace helisim::sim
