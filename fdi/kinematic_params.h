#pragma once
/// \file
/// The parameters of a kinematic parity residual (fdi/kinematic.h), apart so that the monitor's
/// configuration (fdi/monitor.h) needs only them.

#include <cstdint>
#include <string>

namespace helisim::fdi {

enum class KinematicRelation : uint8_t {
  kNone = 0,          ///< not a kinematic residual
  kPositionVelocity,  ///< inputs (p, v): a position against its velocity (m, m/s)
  kVectorRotation,    ///< inputs (m_x, m_y, m_z, w_x, w_y, w_z): a world-fixed vector in body axes
                      ///< against the body rate (any unit of m; rad/s)
  kSpecificForce,     ///< inputs (f_x, f_y, f_z, w_x, w_y, w_z, v_N, v_E, v_D, m_x, m_y): the
                      ///< specific force (m/s^2) against the body rate and the world velocity (m/s),
                      ///< heading from the magnetometer's horizontal components
};
/// "position_velocity" | "vector_rotation" | "specific_force" ("none" for kNone); Parse throws
/// InputError for an unknown name.
std::string KinematicRelationName(KinematicRelation r);
KinematicRelation ParseKinematicRelation(const std::string& name);
/// How many inputs (sensor channels) the relation takes, in the order documented above.
int KinematicInputCount(KinematicRelation r);

struct KinematicParams {
  KinematicRelation relation = KinematicRelation::kNone;
  int component = 0;  ///< checked component, 0..2 (x, y, z; kPositionVelocity: 0)
  /// kVectorRotation: test the gyro of `component` (a ramp of q along e_c x m) instead of the
  /// vector sensor's component (a step along e_c); only component 2 (the yaw gyro) is offered.
  bool gyro = false;
  double window_s = 1.0;          ///< T_s, s (> 0): test window (kVectorRotation: the GLR window)
  double reference_s = 2.0;       ///< T_r, s (> 0): reference window before it
  double gyro_bias_tau_s = 10.0;  ///< tau of the gyro-bias mean, s (> 0; not kPositionVelocity)
  /// L, s (>= 0; 0: off; not kVectorRotation): the reference window's mean is extrapolated to the
  /// test window along the trend from the mean over T_r ending L earlier (a slow drift, such as
  /// the gyro-bias estimate's error tilting the specific force, then cancels too)
  double trend_s = 0.0;
  double latency_s = 0.0;    ///< kSpecificForce: the velocity's delay behind the IMU, s (>= 0)
  double declination = 0.0;  ///< kSpecificForce: true minus magnetic heading, rad
  /// kVectorRotation: a step on the vector sensor is reported only where its GLR is at least this
  /// many times every competing hypothesis' (steps on the other components, ramps of the gyros), >= 1
  double step_ratio = 1.2;
  /// kVectorRotation: the same for a gyro's ramp (against the steps, and the other gyros' ramps
  /// in directions that differ from its own, |cos| < 0.9); a ramp's best step fit keeps 8/9 of its
  /// GLR, a step's best ramp fit 3/4, so 1 <= ramp_ratio < 9/8 < step_ratio is the useful range
  double ramp_ratio = 1.06;
};

}  // namespace helisim::fdi
