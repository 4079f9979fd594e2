#pragma once
/// \file
/// The ideal (noise-free, fault-free, undelayed) measurement model of the sensor suite: the one
/// implementation of the measurement equations of suite.h, used by SensorSuite::Sample (which then
/// delays the GPS and applies each channel's noise model) and by the Kalman baseline (which
/// differentiates it).
///
///   gyro   = (I + M_g) R_SB_imu w_B                                       (rad/s, IMU frame)
///   acc    = (I + M_a) R_SB_imu (f_B + dw_B x r_imu + w_B x (w_B x r_imu))  (m/s^2, IMU frame)
///   mag    = S_soft R_SB_mag R_WB' B_W + h_hard                           (uT, magnetometer frame)
///   gps    = p_W + R_WB r_gps,   gps_v = v_W + R_WB (w_B x r_gps)        (m, m/s, W; undelayed)
///   sonar  = range along R_WB (0, 0, 1) from p_W + R_WB r_sonar to the first hit within max_range,
///            if the body z axis is within beam_half_angle of the vertical (m); else no echo
///   rpm    = omega_rotor (rad/s);   baro_alt = -(p_W,z - baro_ref_down) (m, up positive)
/// R_WB = q_WB (normalised here); R_SB = MountRotation(roll, pitch, yaw)' (sensor frame from body).

#include <array>

#include <Eigen/Core>

#include "sensors/measurement.h"
#include "sensors/truth.h"

namespace helisim::sensors {

struct SensorParams;  // suite.h

/// The constant part of the measurement equations, from the suite's parameters.
struct SensorGeometry {
  Eigen::Matrix3d R_SB_imu = Eigen::Matrix3d::Identity();  ///< IMU frame from body axes
  Eigen::Matrix3d R_SB_mag = Eigen::Matrix3d::Identity();  ///< magnetometer frame from body axes
  Eigen::Matrix3d M_gyro = Eigen::Matrix3d::Identity();    ///< -, I + gyro misalignment M_g
  Eigen::Matrix3d M_acc = Eigen::Matrix3d::Identity();     ///< -, I + accelerometer misalignment M_a
  Eigen::Matrix3d soft = Eigen::Matrix3d::Identity();      ///< -, soft-iron matrix S_soft
  Eigen::Vector3d hard = Eigen::Vector3d::Zero();          ///< uT, hard-iron offset (magnetometer frame)
  Eigen::Vector3d B_W = Eigen::Vector3d::Zero();           ///< uT, Earth field (NED)
  Eigen::Vector3d r_imu_B = Eigen::Vector3d::Zero();       ///< m, IMU mount point in B
  Eigen::Vector3d r_gps_B = Eigen::Vector3d::Zero();       ///< m, GPS antenna in B
  Eigen::Vector3d r_sonar_B = Eigen::Vector3d::Zero();     ///< m, sonar mount point in B
  double sonar_max_range = 0.0;                            ///< m, no echo beyond
  double sonar_beam_half_angle = 0.0;                      ///< rad, no echo for a larger tilt of the body z axis
};

/// The geometry of `p` (mount rotations and points, misalignments, soft and hard iron, the Earth
/// field EarthField_W(p.mag), the sonar's range and beam).
SensorGeometry SensorGeometryOf(const SensorParams& p);

/// Every group: the default of IdealReadings' `groups`.
inline constexpr std::array<bool, kNumGroups> kAllGroups = {true, true, true, true, true, true, true};

/// The ideal value of every channel at one instant, in the units of measurement.h's table.
struct IdealValues {
  std::array<double, kNumChannels> value{};  ///< indexed by Channel; 0 for a group not computed
  bool sonar_echo = false;                   ///< the sonar has an echo (else value[kSonar] = 0: no reading)
};

/// The measurement equations (file comment) at the true motion `s`. `baro_ref_down` (m, NED z) is
/// the baro's zero (the suite: p_W,z of its first sample). `world` may be null: no echo. Only the
/// groups with `groups[g]` set are computed (the ray of the sonar is cast only then).
IdealValues IdealReadings(const SensorGeometry& g, const TruthSample& s, double baro_ref_down,
                          const RangeFinderWorld* world, const std::array<bool, kNumGroups>& groups = kAllGroups);

}  // namespace helisim::sensors
