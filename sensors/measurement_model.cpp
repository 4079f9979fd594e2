#include "sensors/measurement_model.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <Eigen/Geometry>

#include "sensors/suite.h"

namespace helisim::sensors {
namespace {

// I + M: axis i senses mis_ij of axis j
Eigen::Matrix3d Misalignment(double xy, double xz, double yx, double yz, double zx, double zy) {
  Eigen::Matrix3d m;
  m << 1.0, xy, xz, yx, 1.0, yz, zx, zy, 1.0;
  return m;
}

void Put3(Channel c0, const Eigen::Vector3d& v, IdealValues* out) {
  for (int k = 0; k < 3; ++k) out->value[c0 + k] = v[k];
}

}  // namespace

SensorGeometry SensorGeometryOf(const SensorParams& p) {
  SensorGeometry g;
  const auto& i = p.imu;
  const auto& m = p.mag;
  g.R_SB_imu = MountRotation(i.roll, i.pitch, i.yaw).transpose();
  g.R_SB_mag = MountRotation(m.roll, m.pitch, m.yaw).transpose();
  g.M_gyro = Misalignment(i.gyro_mis_xy, i.gyro_mis_xz, i.gyro_mis_yx, i.gyro_mis_yz, i.gyro_mis_zx, i.gyro_mis_zy);
  g.M_acc = Misalignment(i.acc_mis_xy, i.acc_mis_xz, i.acc_mis_yx, i.acc_mis_yz, i.acc_mis_zx, i.acc_mis_zy);
  g.soft << m.soft_xx, m.soft_xy, m.soft_xz, m.soft_yx, m.soft_yy, m.soft_yz, m.soft_zx, m.soft_zy, m.soft_zz;
  g.hard = Eigen::Vector3d(m.hard_x, m.hard_y, m.hard_z);
  g.B_W = EarthField_W(m);
  g.r_imu_B = Eigen::Vector3d(i.pos_x, i.pos_y, i.pos_z);
  g.r_gps_B = Eigen::Vector3d(p.gps.pos_x, p.gps.pos_y, p.gps.pos_z);
  g.r_sonar_B = Eigen::Vector3d(p.sonar.pos_x, p.sonar.pos_y, p.sonar.pos_z);
  g.sonar_max_range = p.sonar.max_range;
  g.sonar_beam_half_angle = p.sonar.beam_half_angle;
  return g;
}

IdealValues IdealReadings(const SensorGeometry& g, const TruthSample& s, double baro_ref_down,
                          const RangeFinderWorld* world, const std::array<bool, kNumGroups>& groups) {
  IdealValues out;
  const Eigen::Matrix3d R_WB = s.q_WB.normalized().toRotationMatrix();
  if (groups[kGroupGyro]) Put3(kGyroX, g.M_gyro * (g.R_SB_imu * s.w_B), &out);
  if (groups[kGroupAcc]) {
    // specific force at the IMU: at the c.g. plus the tangential and centripetal terms of the lever arm
    const Eigen::Vector3d f_imu = s.f_B + s.dw_B.cross(g.r_imu_B) + s.w_B.cross(s.w_B.cross(g.r_imu_B));
    Put3(kAccX, g.M_acc * (g.R_SB_imu * f_imu), &out);
  }
  if (groups[kGroupMag]) Put3(kMagX, g.soft * (g.R_SB_mag * (R_WB.transpose() * g.B_W)) + g.hard, &out);
  if (groups[kGroupGps]) {
    Put3(kGpsX, s.p_W + R_WB * g.r_gps_B, &out);
    Put3(kGpsVx, s.v_W + R_WB * s.w_B.cross(g.r_gps_B), &out);
  }
  if (groups[kGroupSonar]) {
    const Eigen::Vector3d dir_W = R_WB.col(2);
    const double tilt = std::acos(std::clamp(dir_W.z(), -1.0, 1.0));
    std::optional<double> hit;
    if (world != nullptr && tilt <= g.sonar_beam_half_angle) {
      hit = world->CastRay(s.p_W + R_WB * g.r_sonar_B, dir_W, g.sonar_max_range);
    }
    out.sonar_echo = hit && *hit <= g.sonar_max_range;
    if (out.sonar_echo) out.value[kSonar] = *hit;
  }
  if (groups[kGroupRpm]) out.value[kRpm] = s.omega_rotor;
  if (groups[kGroupBaro]) out.value[kBaroAlt] = -(s.p_W.z() - baro_ref_down);
  return out;
}

}  // namespace helisim::sensors
