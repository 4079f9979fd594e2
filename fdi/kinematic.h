#pragma once
/// \file
/// Kinematic parity residuals: analytical redundancy between sensors through kinematics alone (no
/// vehicle model), so that a constant offset on a sensor is not absorbed the way a dedicated
/// observer that follows its own sensor absorbs it. Eigen only; the relations know vectors, frames
/// and gravity, nothing of a simulator.
///
/// Each relation forms, at every sample (dt = sample_dt, readings held between their own samples),
/// a parity signal q(t) that is constant in the fault-free case up to noise and slowly varying
/// errors, and into which a step b on the checked sensor enters as a step of b:
///   kPositionVelocity (p, v):                q = p - int v dt
///   kVectorRotation (m_xyz, w_xyz):          q = m + int (w - w^) x m dt            (dm/dt = -w x m)
///   kSpecificForce (f_xyz, w_xyz, v_NED, m_xy): q = f + int (w - w^) x f dt, and dq/dt = R_BW dv_W/dt
///     (f = R_BW (a_W - g_W), g constant), R_BW the heading rotation from the magnetometer
///     (psi = atan2(-m_y, m_x) + declination; level-attitude approximation)
/// with w^ the gyro bias, estimated as the running mean of the gyro (1/n for the first tau seconds,
/// then an exponential average of time constant tau: a hovering vehicle's mean rate is ~0); the
/// relations that use it report nothing (NaN) before tau has elapsed.
///
/// At each update (the samples that clock it, every `period` samples) the two-window step
/// statistic of component c:
///   D = mean(q over the last T_s) - mean(q over the T_r before), R = D^2,
/// the means exact integrals of q at every sample. kSpecificForce subtracts from D the same
/// difference of mean accelerations from the velocity, R_BW [(v_0 - v_s)/T_s - (v_s - v_{s+r})/T_r],
/// with the IMU's windows delayed by the velocity's latency. A step b at the onset makes D rise to b
/// within T_s and fall back over T_r; slow errors (GPS position random walk, the gyro-bias estimate's
/// error) largely cancel between the windows. With trend_s = L > 0 the reference mean is
/// extrapolated to the test window along the trend from the mean over the T_r ending L earlier:
///   D = m_s - m_r - (m_r - m_o) (T_s + T_r) / (2 L),
/// so a constant drift rate cancels as well. R is NaN until the windows are full.
///
/// kVectorRotation tells a step of the vector sensor from a step of a gyro (a ramp of q) by a GLR
/// over the onset within the last T_s (N updates) on e_k = (mean of q over update k) - (mean of q
/// over the T_r before the window), for every onset (m = 1..N samples):
///   step along e_c: (sum e_c)^2 / m,   ramp along d_j = unit(e_j x m): (sum_i i d_j.e)^2 / sum_i i^2,
/// each maximized over m; R is the hypothesis' GLR where it exceeds every competitor's by
/// step_ratio (ramp_ratio for a gyro), else 0. Like this a drifting magnetometer is not taken for a
/// drifting yaw gyro, nor the reverse, once the data tell them apart.
///
/// Noexcept and allocation-free after construction (rings reserved).

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fdi/errors.h"
#include "fdi/kinematic_params.h"

namespace helisim::fdi {

class KinematicParity {
 public:
  /// sample_dt: s between Tick() calls; period: Tick()s between Update()s (>= 1). The windows are
  /// rounded to whole updates (at least one each). Throws InputError on invalid parameters.
  KinematicParity(const KinematicParams& params, double sample_dt, int period);

  /// One sample: in[0 .. KinematicInputCount - 1], the relation's inputs (raw units).
  void Tick(const double* in) noexcept;
  /// At an update sample (after its Tick()): R = D^2 of the checked component, NaN while the
  /// windows are not full.
  double Update() noexcept;
  /// D of every component at the last Update() (NaN before the windows are full); kVectorRotation:
  /// the step GLRs of the three components.
  const Eigen::Vector3d& step() const { return d_; }
  const KinematicParams& params() const { return p_; }
  int window_updates() const { return ns_; }
  int reference_updates() const { return nr_; }

 private:
  KinematicParams p_;
  double dt_ = 0.0, tu_ = 0.0;              // s per sample, per update
  int ns_ = 1, nr_ = 1, lag_ = 0, nl_ = 0;  // windows, the velocity's latency, the trend baseline (updates)
  long ticks_ = 0;
  Eigen::Vector3d sum_ = Eigen::Vector3d::Zero();       // int (w - w^) x m dt, or (x) the trapezoid int v dt
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();  // int q dt
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();      // w^
  Eigen::Vector3d vel_ = Eigen::Vector3d::Zero();       // the latest velocity (x only: kPositionVelocity)
  double pos_ = 0.0, prev_vel_ = 0.0;                   // kPositionVelocity: latest position, last update's v
  double heading_ = 0.0;                                // kSpecificForce: psi, rad
  Eigen::Vector3d vec_ = Eigen::Vector3d::Zero();       // kVectorRotation: the latest vector reading
  double RotationGlr() noexcept;                        // kVectorRotation's statistic
  Eigen::Vector3d d_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  // rings at the updates, newest at head: int q dt, and (kSpecificForce) the velocity
  std::vector<Eigen::Vector3d> ring_i_, ring_v_;
  int head_ = 0, count_ = 0;
  const Eigen::Vector3d& Ago(const std::vector<Eigen::Vector3d>& ring, int j) const {
    const int n = static_cast<int>(ring.size());
    return ring[static_cast<std::size_t>((head_ - j + n) % n)];
  }
};

}  // namespace helisim::fdi
