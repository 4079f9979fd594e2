#pragma once
/// \file
/// Small rotation helpers shared by the model, the sensors, the navigation filter and the loop.
/// Frames as everywhere: world W = NED, body B = FRD; ZYX Euler angles (yaw, then pitch, then roll).

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace helisim::dynamics {

/// [v]x, the cross-product matrix: Skew(a) b = a x b.
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

/// ZYX Euler angles (roll, pitch, yaw) of a unit quaternion q_WB (rad; pitch in [-pi/2, pi/2]).
inline Eigen::Vector3d EulerZyx(const Eigen::Quaterniond& q) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double pitch = std::asin(std::clamp(2.0 * (w * y - z * x), -1.0, 1.0));
  const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return {roll, pitch, yaw};
}

/// q = Rz(yaw) Ry(pitch) Rx(roll), the inverse of EulerZyx.
inline Eigen::Quaterniond QuatFromEulerZyx(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

}  // namespace helisim::dynamics
