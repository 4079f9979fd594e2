#include "fdi/kinematic.h"

#include <algorithm>
#include <cmath>

namespace helisim::fdi {

std::string KinematicRelationName(KinematicRelation r) {
  switch (r) {
    case KinematicRelation::kNone:
      return "none";
    case KinematicRelation::kPositionVelocity:
      return "position_velocity";
    case KinematicRelation::kVectorRotation:
      return "vector_rotation";
    case KinematicRelation::kSpecificForce:
      return "specific_force";
  }
  return "?";
}

KinematicRelation ParseKinematicRelation(const std::string& name) {
  if (name == "position_velocity") return KinematicRelation::kPositionVelocity;
  if (name == "vector_rotation") return KinematicRelation::kVectorRotation;
  if (name == "specific_force") return KinematicRelation::kSpecificForce;
  throw InputError("unknown kinematic relation '" + name + "' (position_velocity, vector_rotation, specific_force)");
}

int KinematicInputCount(KinematicRelation r) {
  switch (r) {
    case KinematicRelation::kNone:
      return 0;
    case KinematicRelation::kPositionVelocity:
      return 2;
    case KinematicRelation::kVectorRotation:
      return 6;
    case KinematicRelation::kSpecificForce:
      return 11;
  }
  return 0;
}

KinematicParity::KinematicParity(const KinematicParams& params, double sample_dt, int period) : p_(params) {
  if (p_.relation == KinematicRelation::kNone) throw InputError("kinematic parity: no relation given");
  if (!(sample_dt > 0.0) || !std::isfinite(sample_dt)) throw InputError("kinematic parity: sample_dt must be > 0");
  if (period < 1) throw InputError("kinematic parity: period must be >= 1 sample");
  const int max_component = p_.relation == KinematicRelation::kPositionVelocity ? 0 : 2;
  if (p_.component < 0 || p_.component > max_component)
    throw InputError("kinematic parity: component must be in 0.." + std::to_string(max_component));
  if (!(p_.window_s > 0.0) || !std::isfinite(p_.window_s) || !(p_.reference_s > 0.0) || !std::isfinite(p_.reference_s))
    throw InputError("kinematic parity: window and reference must be > 0 s");
  if (!(p_.gyro_bias_tau_s > 0.0) || !std::isfinite(p_.gyro_bias_tau_s))
    throw InputError("kinematic parity: gyro_bias_tau must be > 0 s");
  if (!(p_.trend_s >= 0.0) || !std::isfinite(p_.trend_s)) throw InputError("kinematic parity: trend must be >= 0 s");
  if (!(p_.latency_s >= 0.0) || !std::isfinite(p_.latency_s))
    throw InputError("kinematic parity: latency must be >= 0 s");
  if (!std::isfinite(p_.declination)) throw InputError("kinematic parity: declination must be finite");
  if (!(p_.step_ratio >= 1.0) || !std::isfinite(p_.step_ratio) || !(p_.ramp_ratio >= 1.0) ||
      !std::isfinite(p_.ramp_ratio))
    throw InputError("kinematic parity: step_ratio and ramp_ratio must be >= 1");
  if (p_.gyro && p_.relation != KinematicRelation::kVectorRotation)
    throw InputError("kinematic parity: only vector_rotation tests a gyro");
  dt_ = sample_dt;
  tu_ = sample_dt * period;
  ns_ = std::max(1, static_cast<int>(std::lround(p_.window_s / tu_)));
  nr_ = std::max(1, static_cast<int>(std::lround(p_.reference_s / tu_)));
  lag_ = p_.relation == KinematicRelation::kSpecificForce ? static_cast<int>(std::lround(p_.latency_s / tu_)) : 0;
  nl_ = p_.trend_s > 0.0 && p_.relation != KinematicRelation::kVectorRotation
            ? std::max(1, static_cast<int>(std::lround(p_.trend_s / tu_)))
            : 0;
  const std::size_t n = static_cast<std::size_t>(ns_ + nr_ + nl_ + lag_ + 1);
  ring_i_.assign(n, Eigen::Vector3d::Zero());
  if (p_.relation == KinematicRelation::kSpecificForce) ring_v_.assign(n, Eigen::Vector3d::Zero());
}

void KinematicParity::Tick(const double* in) noexcept {
  Eigen::Vector3d q;
  if (p_.relation == KinematicRelation::kPositionVelocity) {
    // both held at their sensor's rate: integrated at the updates (trapezoid), see Update()
    vel_.x() = in[1];
    pos_ = in[0];
    return;
  }
  {
    const Eigen::Vector3d m(in[0], in[1], in[2]);
    const Eigen::Vector3d w(in[3], in[4], in[5]);
    // the gyro bias: the running mean, then an exponential average of time constant tau
    ++ticks_;
    const double alpha = std::max(dt_ / p_.gyro_bias_tau_s, 1.0 / static_cast<double>(ticks_));
    bias_ += alpha * (w - bias_);
    sum_ += dt_ * (w - bias_).cross(m);
    q = m + sum_;
    vec_ = m;
    if (p_.relation == KinematicRelation::kSpecificForce) {
      vel_ = Eigen::Vector3d(in[6], in[7], in[8]);
      heading_ = std::atan2(-in[10], in[9]) + p_.declination;
    }
  }
  integral_ += dt_ * q;
}

double KinematicParity::Update() noexcept {
  if (p_.relation == KinematicRelation::kPositionVelocity) {
    // q_n = p_n - sum of (v_i + v_i-1) / 2 T over the updates: exact for a velocity linear between
    // samples; q is held between updates, so its integral grows by T q_n
    if (ticks_ > 0) sum_.x() += 0.5 * (vel_.x() + prev_vel_) * tu_;
    prev_vel_ = vel_.x();
    ++ticks_;  // counts updates here
    integral_.x() += tu_ * (pos_ - sum_.x());
  }
  const int n = static_cast<int>(ring_i_.size());
  head_ = (head_ + 1) % n;
  ring_i_[static_cast<std::size_t>(head_)] = integral_;
  if (!ring_v_.empty()) ring_v_[static_cast<std::size_t>(head_)] = vel_;
  count_ = std::min(count_ + 1, n);
  // the gyro-bias mean settles over its time constant: nothing is reported before
  const bool settling =
      p_.relation != KinematicRelation::kPositionVelocity && static_cast<double>(ticks_) * dt_ < p_.gyro_bias_tau_s;
  if (count_ < n || settling) {
    d_.setConstant(std::numeric_limits<double>::quiet_NaN());
    return std::numeric_limits<double>::quiet_NaN();
  }
  if (p_.relation == KinematicRelation::kVectorRotation) return RotationGlr();
  // the mean of the parity over `len` updates starting j0 updates ago: of q, less (kSpecificForce)
  // the mean acceleration from the velocity in body axes; the IMU's windows `lag_` updates earlier
  const double c = std::cos(heading_), sn = std::sin(heading_);
  auto mean = [&](int j0, int len) -> Eigen::Vector3d {
    const double t = len * tu_;
    Eigen::Vector3d m = (Ago(ring_i_, lag_ + j0) - Ago(ring_i_, lag_ + j0 + len)) / t;
    if (!ring_v_.empty()) {
      const Eigen::Vector3d a = (Ago(ring_v_, j0) - Ago(ring_v_, j0 + len)) / t;
      m -= Eigen::Vector3d(c * a.x() + sn * a.y(), -sn * a.x() + c * a.y(), a.z());
    }
    return m;
  };
  const Eigen::Vector3d m_r = mean(ns_, nr_);
  d_ = mean(0, ns_) - m_r;
  if (nl_ > 0) d_ -= (m_r - mean(ns_ + nl_, nr_)) * (0.5 * (ns_ + nr_) / nl_);
  const double d = d_(p_.component);
  return d * d;
}

double KinematicParity::RotationGlr() noexcept {
  const double tr = nr_ * tu_;
  const Eigen::Vector3d ref = (Ago(ring_i_, ns_) - Ago(ring_i_, ns_ + nr_)) / tr;
  Eigen::Vector3d d[3];  // the gyros' ramp directions unit(e_j x m)
  for (int j = 0; j < 3; ++j) {
    d[j] = Eigen::Vector3d::Unit(j).cross(vec_);
    const double n = d[j].norm();
    d[j] = n > 0.0 ? Eigen::Vector3d(d[j] / n) : Eigen::Vector3d::Zero();
  }
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
  double step[3] = {0, 0, 0}, ramp[3] = {0, 0, 0};
  for (int j = 0; j < ns_; ++j) {  // onset j updates ago: m = j + 1 samples
    const Eigen::Vector3d e = (Ago(ring_i_, j) - Ago(ring_i_, j + 1)) / tu_ - ref;
    a += e;
    b -= static_cast<double>(j) * e;
    const double m = j + 1.0;
    const Eigen::Vector3d w = b + m * a;  // sum_i i e_i, i = 1 at the onset
    const double w2 = m * (m + 1.0) * (2.0 * m + 1.0) / 6.0;
    for (int c = 0; c < 3; ++c) {
      step[c] = std::max(step[c], a(c) * a(c) / m);
      const double r = d[c].dot(w);
      ramp[c] = std::max(ramp[c], r * r / w2);
    }
  }
  d_ = Eigen::Vector3d(step[0], step[1], step[2]);
  const int c = p_.component;
  double rival = 0.0;
  if (p_.gyro) {
    for (int k = 0; k < 3; ++k) rival = std::max(rival, step[k]);
    for (int k = 0; k < 3; ++k)
      if (k != c && std::abs(d[k].dot(d[c])) < 0.9) rival = std::max(rival, ramp[k]);
    return ramp[c] >= p_.ramp_ratio * rival ? ramp[c] : 0.0;
  }
  for (int k = 0; k < 3; ++k) {
    if (k != c) rival = std::max(rival, step[k]);
    rival = std::max(rival, ramp[k]);
  }
  return step[c] >= p_.step_ratio * rival ? step[c] : 0.0;
}

}  // namespace helisim::fdi
