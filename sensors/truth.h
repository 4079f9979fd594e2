#pragma once
/// \file
/// What the sensors see: the true motion of the vehicle at one control tick, and the interface
/// the sonar uses to find the terrain (implemented by sim/ with Bullet; by tests analytically).

#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace helisim::sensors {

/// True vehicle motion at control tick `tick` (t = tick * control_dt). Filled by the loop from the
/// state and dynamics::Derivatives (AuxOutputs::specific_force_B, and w' from xdot).
struct TruthSample {
  long tick = 0;                                             ///< control tick index (0, 1, 2, ...)
  double t = 0.0;                                            ///< s
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();             ///< m, c.g. position, local NED
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();             ///< m/s, c.g. velocity over ground, NED
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< body (FRD) to world rotation
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();             ///< rad/s, body angular rate w_WB_B
  Eigen::Vector3d dw_B = Eigen::Vector3d::Zero();            ///< rad/s^2, angular acceleration
  Eigen::Vector3d f_B = Eigen::Vector3d::Zero();             ///< m/s^2, specific force at the c.g., body
                                                             ///< (level hover: (0, 0, -g))
  double omega_rotor = 0.0;                                  ///< rad/s, main rotor speed
};

/// The terrain and obstacles as the sonar sees them.
class RangeFinderWorld {
 public:
  virtual ~RangeFinderWorld() = default;
  /// Distance (m) along the ray from `origin_W` (m, W) in the unit direction `dir_W` (W) to the
  /// first hit within `max_range` (m), or nullopt if nothing is hit within it.
  virtual std::optional<double> CastRay(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                                        double max_range) const = 0;
};

}  // namespace helisim::sensors
