#pragma once
/// \file
/// The helicopter's state vector: flat, with named indices (MuJoCo style), so that integrators,
/// loggers and linearization see one vector and the physics sees names.
///
/// Frames: world W is local NED (x north, y east, z down, origin on the ground below the start);
/// body B is FRD (x forward, y right, z down) at the centre of gravity. Quaternion q_WB rotates
/// body-frame vectors into the world frame, scalar first (w, x, y, z).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace helisim::dynamics {

enum StateIndex : int {
  kPosN = 0,
  kPosE,
  kPosD,  ///< p_WB_W: c.g. position in W (m)
  kVelU,
  kVelV,
  kVelW,  ///< v_WB_B: c.g. velocity relative to the ground, body axes (m/s)
  kQw,
  kQx,
  kQy,
  kQz,  ///< q_WB: attitude quaternion, scalar first, unit norm
  kP,
  kQ,
  kR,  ///< w_WB_B: body angular rate (rad/s)
  kA1,
  kB1,      ///< tip-path-plane flapping: a1 longitudinal (+ tilts thrust aft), b1 lateral (rad)
  kOmega,   ///< main rotor speed relative to the fuselage (rad/s), turning along +z_B
  kGovInt,  ///< governor PI integrator state (rad: integral of speed error)
  kNumStates
};

using State = Eigen::Matrix<double, kNumStates, 1>;

/// Pilot/actuator inputs as applied to the rotor (rad). The model saturates them at the vehicle's
/// control limits; `Saturate` gives the values actually used.
struct Controls {
  double col = 0.0;  ///< main rotor collective pitch (rad)
  double lat = 0.0;  ///< lateral cyclic (rad), + rolls right
  double lon = 0.0;  ///< longitudinal cyclic (rad), + tilts the disc aft (a1 > 0): pitches nose up
                     ///< (sign table: dynamics/vehicle.h)
  double ped = 0.0;  ///< tail rotor pitch command (rad), without the pedal trim offset;
                     ///< + more tail thrust (pushes the tail left): yaws the nose right
};

/// Wind at the vehicle: air-mass velocity in W (m/s) and the turbulence's angular rates in B (rad/s).
/// Control i of u in the order col, lat, lon, ped (i = 0..3; common/controls.h names them).
inline double ControlAt(const Controls& u, int i) { return i == 0 ? u.col : i == 1 ? u.lat : i == 2 ? u.lon : u.ped; }

struct Wind {
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();
};

inline Eigen::Quaterniond AttitudeOf(const State& x) { return Eigen::Quaterniond(x[kQw], x[kQx], x[kQy], x[kQz]); }

}  // namespace helisim::dynamics
