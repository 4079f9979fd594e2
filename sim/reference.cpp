#include "sim/reference.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace helisim::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The speed-change phase's peak acceleration and its jerk and constant-acceleration times.
void AccelTimes(double v, double a, double j, double* a_peak, double* tj, double* ta) {
  if (v * j <= a * a) {  // the acceleration limit is not reached
    *a_peak = std::sqrt(v * j);
    *tj = *a_peak / j;
    *ta = 0.0;
  } else {
    *a_peak = a;
    *tj = a / j;
    *ta = v / a - *tj;
  }
}

double WrapPi(double a) { return std::remainder(a, 2.0 * M_PI); }

}  // namespace

double SCurve::AccelDuration(double v, double a, double j) {
  if (!(v > 0.0)) return 0.0;
  double ap, tj, ta;
  AccelTimes(v, a, j, &ap, &tj, &ta);
  return 2.0 * tj + ta;
}

void SCurve::AccelSample(double v, double a, double j, double tau, double* s, double* vel, double* acc) {
  if (!(v > 0.0)) {
    *s = *vel = *acc = 0.0;
    return;
  }
  double ap, tj, ta;
  AccelTimes(v, a, j, &ap, &tj, &ta);
  const double T = 2.0 * tj + ta;
  const double v1 = 0.5 * j * tj * tj, s1 = j * tj * tj * tj / 6.0;
  const double v2 = v1 + ap * ta, s2 = s1 + v1 * ta + 0.5 * ap * ta * ta;
  if (tau <= 0.0) {
    *s = *vel = *acc = 0.0;
  } else if (tau < tj) {
    *acc = j * tau;
    *vel = 0.5 * j * tau * tau;
    *s = j * tau * tau * tau / 6.0;
  } else if (tau < tj + ta) {
    const double u = tau - tj;
    *acc = ap;
    *vel = v1 + ap * u;
    *s = s1 + v1 * u + 0.5 * ap * u * u;
  } else if (tau < T) {
    const double u = tau - tj - ta;
    *acc = ap - j * u;
    *vel = v2 + ap * u - 0.5 * j * u * u;
    *s = s2 + v2 * u + 0.5 * ap * u * u - j * u * u * u / 6.0;
  } else {
    *acc = 0.0;
    *vel = v;
    *s = 0.5 * v * T + v * (tau - T);  // the phase is symmetric: mean speed v/2
  }
}

SCurve::SCurve(double distance, double v, double a, double j) : d_(std::max(0.0, distance)), a_(a), j_(j) {
  if (!(d_ > 0.0) || !(v > 0.0) || !(a > 0.0) || !(j > 0.0)) {
    d_ = 0.0;
    return;
  }
  // accelerating to v and back to rest takes v * AccelDuration(v) of distance
  auto needed = [&](double vv) { return vv * AccelDuration(vv, a, j); };
  if (needed(v) > d_) {
    double lo = 0.0, hi = v;
    for (int i = 0; i < 100; ++i) {
      const double mid = 0.5 * (lo + hi);
      (needed(mid) > d_ ? hi : lo) = mid;
    }
    v = lo;
  }
  v_ = v;
  t_acc_ = AccelDuration(v, a, j);
  t_cruise_ = std::max(0.0, (d_ - needed(v)) / v);
}

void SCurve::Sample(double tau, double* s, double* v, double* a) const {
  if (d_ == 0.0) {
    *s = *v = *a = 0.0;
    return;
  }
  const double T = duration();
  tau = std::clamp(tau, 0.0, T);
  if (tau < t_acc_) {
    AccelSample(v_, a_, j_, tau, s, v, a);
  } else if (tau < t_acc_ + t_cruise_) {
    *s = 0.5 * v_ * t_acc_ + v_ * (tau - t_acc_);
    *v = v_;
    *a = 0.0;
  } else {
    double sd, vd, ad;
    AccelSample(v_, a_, j_, T - tau, &sd, &vd, &ad);
    *s = d_ - sd;
    *v = vd;
    *a = -ad;
  }
}

ReferenceTrajectory::ReferenceTrajectory(const Eigen::Vector3d& p0, double heading0) {
  Piece p;
  p.kind = Kind::kHold;
  p.t0 = -kInf;
  p.p0 = p0;
  p.h0 = heading0;
  pieces_.push_back(p);
}

ReferenceSample ReferenceTrajectory::Sample(double t) const {
  // the last piece started at or before t
  auto it =
      std::upper_bound(pieces_.begin() + 1, pieces_.end(), t, [](double tt, const Piece& p) { return tt < p.t0; });
  const Piece& p = *(it - 1);
  ReferenceSample r;
  r.p_W = p.p0;
  r.heading = p.h0;
  const double tau = t - p.t0;
  switch (p.kind) {
    case Kind::kHold:
      break;
    case Kind::kMove: {
      double s, v, a;
      p.curve.Sample(tau, &s, &v, &a);
      r.p_W = p.p0 + s * p.dir;
      r.v_W = v * p.dir;
      r.a_W = a * p.dir;
      break;
    }
    case Kind::kTurn: {
      double s, v, a;
      p.curve.Sample(tau, &s, &v, &a);
      const double sign = p.dh < 0 ? -1.0 : 1.0;
      r.heading = WrapPi(p.h0 + sign * s);
      r.yaw_rate = sign * v;
      break;
    }
    case Kind::kVelocity: {
      double s, v, a;
      SCurve::AccelSample(p.dv_mag, p.a, p.j, tau, &s, &v, &a);
      r.p_W = p.p0 + p.dir * tau + s * p.dv;
      r.v_W = p.dir + v * p.dv;
      r.a_W = a * p.dv;
      break;
    }
    case Kind::kCruise:
      r.p_W = p.p0 + p.dir * tau;
      r.v_W = p.dir;
      break;
  }
  return r;
}

double ReferenceTrajectory::EndTime() const {
  const Piece& p = pieces_.back();
  return p.kind == Kind::kHold ? (std::isfinite(p.t0) ? p.t0 : 0.0) : p.t0 + p.duration;
}
double ReferenceTrajectory::end_time() const { return EndTime(); }
Eigen::Vector3d ReferenceTrajectory::EndPosition() const { return Sample(EndTime()).p_W; }
Eigen::Vector3d ReferenceTrajectory::EndVelocity() const { return Sample(EndTime()).v_W; }
double ReferenceTrajectory::EndHeading() const { return Sample(EndTime()).heading; }

void ReferenceTrajectory::Push(const Piece& p) { pieces_.push_back(p); }

void ReferenceTrajectory::Move(double t0, const Eigen::Vector3d& to, double speed, double climb_rate,
                               const ReferenceLimits& l) {
  const ReferenceSample from = Sample(t0);
  const Eigen::Vector3d d = to - from.p_W;
  const double len = d.norm();
  if (len < 1e-9) return;
  const double c = d.head<2>().norm() / len, sn = std::abs(d.z()) / len;
  auto lim = [&](double horiz, double vert) {
    return std::min(c > 1e-12 ? horiz / c : kInf, sn > 1e-12 ? vert / sn : kInf);
  };
  Piece p;
  p.kind = Kind::kMove;
  p.t0 = t0;
  p.p0 = from.p_W;
  p.dir = d / len;
  p.h0 = from.heading;
  p.curve = SCurve(len, lim(speed, std::min(climb_rate, l.max_climb_rate)), lim(l.max_acceleration, l.max_vertical_acc),
                   lim(l.max_jerk, l.max_vertical_jerk));
  p.duration = p.curve.duration();
  Push(p);
}

void ReferenceTrajectory::Turn(double t0, double heading, const ReferenceLimits& l) {
  const ReferenceSample from = Sample(t0);
  const double dh = WrapPi(heading - from.heading);
  if (std::abs(dh) < 1e-9) return;
  Piece p;
  p.kind = Kind::kTurn;
  p.t0 = t0;
  p.p0 = from.p_W;
  p.h0 = from.heading;
  p.dh = dh;
  p.curve = SCurve(std::abs(dh), l.max_yaw_rate, l.max_yaw_acc, l.max_yaw_jerk);
  p.duration = p.curve.duration();
  Push(p);
}

void ReferenceTrajectory::ChangeVelocity(double t0, const Eigen::Vector3d& v1, const ReferenceLimits& l) {
  const ReferenceSample from = Sample(t0);
  const Eigen::Vector3d dv = v1 - from.v_W;
  const double mag = dv.norm();
  Piece p;
  p.t0 = t0;
  p.p0 = from.p_W;
  p.h0 = from.heading;
  p.dir = from.v_W;
  if (mag < 1e-12) {
    p.kind = v1.norm() > 0 ? Kind::kCruise : Kind::kHold;
    p.dir = v1;
    Push(p);
    return;
  }
  const double c = dv.head<2>().norm() / mag, sn = std::abs(dv.z()) / mag;
  auto lim = [&](double horiz, double vert) {
    return std::min(c > 1e-12 ? horiz / c : kInf, sn > 1e-12 ? vert / sn : kInf);
  };
  p.kind = Kind::kVelocity;
  p.dv = dv / mag;
  p.dv_mag = mag;
  p.a = lim(l.max_acceleration, l.max_vertical_acc);
  p.j = lim(l.max_jerk, l.max_vertical_jerk);
  p.duration = SCurve::AccelDuration(mag, p.a, p.j);
  Push(p);
}

void ReferenceTrajectory::AddSetpoint(double t0, const Eigen::Vector3d& p, const Eigen::Vector3d& v, double heading,
                                      const ReferenceLimits& limits) {
  ReferenceSample cur = Sample(t0);
  if (cur.v_W.norm() > 0.0) {  // stop the motion in force first
    ChangeVelocity(t0, Eigen::Vector3d::Zero(), limits);
    t0 = std::max(t0, EndTime());
    cur = Sample(t0);
  } else if (pieces_.size() > 1 && EndTime() > t0) {
    t0 = EndTime();  // a move still under way: the next one follows it
  }
  Move(t0, p, limits.max_speed, limits.max_climb_rate, limits);
  t0 = std::max(t0, EndTime());
  Turn(t0, heading, limits);
  t0 = std::max(t0, EndTime());
  if (v.norm() > 0.0) ChangeVelocity(t0, v, limits);
}

void ReferenceTrajectory::AddMission(const Mission& mission, const ReferenceLimits& l) {
  double t = std::max(mission.start, EndTime());
  auto after = [&](double hold) { t = std::max(t, EndTime()) + hold; };
  // a straight leg to p (held the item's hold time there), a waypoint of the plot
  auto leg = [&](const MissionItem& it, const Eigen::Vector3d& p, double speed, double climb_rate) {
    Move(t, p, speed, climb_rate, l);
    after(it.hold);
    waypoints_.push_back(p);
  };
  for (const MissionItem& it : mission.items) {
    switch (it.type) {
      case MissionItemType::kWaypoint: {
        const ReferenceSample cur = Sample(t);
        const Eigen::Vector3d d = it.p_W - cur.p_W;
        double h = cur.heading;
        if (it.has_heading)
          h = it.heading;
        else if (d.head<2>().norm() > 1.0)
          h = std::atan2(d.y(), d.x());
        Turn(t, h, l);
        after(0.0);
        Move(t, it.p_W, it.speed, it.climb_rate, l);
        after(it.hold);
        waypoints_.push_back(it.p_W);
        break;
      }
      case MissionItemType::kForwardBackward:
        for (int r = 0; r < it.repeat; ++r) {
          const ReferenceSample cur = Sample(t);
          const Eigen::Vector3d fwd(std::cos(cur.heading), std::sin(cur.heading), 0.0);
          const Eigen::Vector3d far = cur.p_W + it.distance * fwd;
          leg(it, far, it.speed, l.max_climb_rate);
          leg(it, cur.p_W, it.speed, l.max_climb_rate);
        }
        break;
      case MissionItemType::kUpDown:
        for (int r = 0; r < it.repeat; ++r) {
          const ReferenceSample cur = Sample(t);
          const Eigen::Vector3d top = cur.p_W - Eigen::Vector3d(0, 0, it.height);
          leg(it, top, l.max_speed, it.climb_rate);
          leg(it, cur.p_W, l.max_speed, it.climb_rate);
        }
        break;
    }
  }
}

}  // namespace helisim::sim
