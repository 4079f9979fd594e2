#include "dynamics/trim.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace helisim::dynamics {

namespace {

constexpr int kNumUnknowns = 9;  // col, lat, lon, ped, roll, pitch, a1, b1, gov_int
using Vec9 = Eigen::Matrix<double, kNumUnknowns, 1>;
using Mat9 = Eigen::Matrix<double, kNumUnknowns, kNumUnknowns>;

struct Setup {
  Eigen::Vector3d v_W;     // ground velocity
  Eigen::Vector3d wind_W;  // wind
  double heading;
  double altitude;
};

void Unpack(const Vec9& z, const Setup& s, const VehicleParams& p, State* x, Controls* u) {
  u->col = z[0];
  u->lat = z[1];
  u->lon = z[2];
  u->ped = z[3];
  const Eigen::Quaterniond q = Eigen::AngleAxisd(s.heading, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(z[5], Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(z[4], Eigen::Vector3d::UnitX());
  x->setZero();
  (*x)[kPosD] = -s.altitude;
  x->segment<3>(kVelU) = q.toRotationMatrix().transpose() * s.v_W;
  (*x)[kQw] = q.w();
  (*x)[kQx] = q.x();
  (*x)[kQy] = q.y();
  (*x)[kQz] = q.z();
  (*x)[kA1] = z[6];
  (*x)[kB1] = z[7];
  (*x)[kOmega] = p.omega_nom;
  (*x)[kGovInt] = z[8];
}

Vec9 Residual(const Vec9& z, const Setup& s, const VehicleParams& p, const Environment& env) {
  State x, xd;
  Controls u;
  Unpack(z, s, p, &x, &u);
  Wind wind;
  wind.v_W = s.wind_W;
  Derivatives(0.0, x, u, wind, p, env, &xd);
  Vec9 r;
  r << xd[kVelU], xd[kVelV], xd[kVelW], xd[kP], xd[kQ], xd[kR], xd[kA1], xd[kB1], xd[kOmega];
  return r;
}

// Newton with central-difference Jacobian and backtracking line search. Returns true when
// max|r| < tol; z is updated in place.
bool Newton(Vec9* z, const Setup& s, const VehicleParams& p, const Environment& env, double tol, int max_iter,
            int* iterations, double* final_res) {
  Vec9 r = Residual(*z, s, p, env);
  for (int it = 0; it < max_iter; ++it) {
    if (r.lpNorm<Eigen::Infinity>() < tol) {
      *final_res = r.lpNorm<Eigen::Infinity>();
      return true;
    }
    ++*iterations;
    Mat9 J;
    for (int j = 0; j < kNumUnknowns; ++j) {
      const double h = 1e-7 * (1.0 + std::abs((*z)[j]));
      Vec9 zp = *z, zm = *z;
      zp[j] += h;
      zm[j] -= h;
      J.col(j) = (Residual(zp, s, p, env) - Residual(zm, s, p, env)) / (2.0 * h);
    }
    const Eigen::FullPivLU<Mat9> lu(J);
    if (lu.rank() < kNumUnknowns) break;
    const Vec9 dz = lu.solve(-r);
    const double f0 = r.squaredNorm();
    double alpha = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 30; ++ls) {
      const Vec9 zt = *z + alpha * dz;
      const Vec9 rt = Residual(zt, s, p, env);
      if (rt.allFinite() && rt.squaredNorm() < (1.0 - 1e-4 * alpha) * f0) {
        *z = zt;
        r = rt;
        accepted = true;
        break;
      }
      alpha *= 0.5;
    }
    if (!accepted) break;
  }
  *final_res = r.lpNorm<Eigen::Infinity>();
  return *final_res < tol;
}

}  // namespace

TrimResult Trim(const TrimRequest& req, const VehicleParams& p, const Environment& env) {
  if (!std::isfinite(req.speed) || !std::isfinite(req.lateral_speed) || !std::isfinite(req.heading) ||
      !std::isfinite(req.climb_rate) || !req.wind_W.allFinite() || !std::isfinite(req.altitude)) {
    throw TrimError("Invalid trim request: all fields must be finite.");
  }
  if (!env.aerodynamics) {
    throw TrimError("Invalid trim request: no trim exists with env.aerodynamics = false.");
  }
  Eigen::Vector3d v_W(req.speed * std::cos(req.heading), req.speed * std::sin(req.heading), -req.climb_rate);
  if (req.lateral_speed != 0.0)
    v_W += Eigen::Vector3d(-std::sin(req.heading), std::cos(req.heading), 0.0) * req.lateral_speed;

  // continuation from hover in the air and ground velocities
  const double v_max = std::max((v_W - req.wind_W).norm(), v_W.norm());
  const int steps = std::max(1, static_cast<int>(std::ceil(v_max / 4.0)));

  Vec9 z;
  z << 0.09, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0;  // near hover
  int iterations = 0;
  double res = 0.0;
  constexpr double kTol = 1e-10;
  for (int k = 1; k <= steps; ++k) {
    const double f = static_cast<double>(k) / steps;
    const Setup s{f * v_W, f * req.wind_W, req.heading, req.altitude};
    const bool last = (k == steps);
    const bool ok = Newton(&z, s, p, env, last ? kTol : 1e-6, 60, &iterations, &res);
    if (!ok && (last || !z.allFinite())) {
      std::ostringstream os;
      os << "Trim did not converge: speed = " << req.speed << " m/s, climb_rate = " << req.climb_rate
         << " m/s, continuation step " << k << "/" << steps << ", max residual = " << res << " after " << iterations
         << " Newton iterations.";
      throw TrimError(os.str());
    }
  }

  TrimResult out;
  const Setup s{v_W, req.wind_W, req.heading, req.altitude};
  Unpack(z, s, p, &out.x, &out.u);
  const Controls sat = Saturate(out.u, p);
  if (sat.col != out.u.col || sat.lat != out.u.lat || sat.lon != out.u.lon || sat.ped != out.u.ped) {
    std::ostringstream os;
    os << "Trim needs controls beyond their limits: col = " << out.u.col << ", lat = " << out.u.lat
       << ", lon = " << out.u.lon << ", ped = " << out.u.ped << " rad.";
    throw TrimError(os.str());
  }
  Wind wind;
  wind.v_W = req.wind_W;
  State xd;
  Derivatives(0.0, out.x, out.u, wind, p, env, &xd, &out.aux);
  double m = (xd.segment<3>(kPosN) - v_W).lpNorm<Eigen::Infinity>();
  m = std::max(m, xd.segment(kVelU, kNumStates - kVelU).lpNorm<Eigen::Infinity>());
  if (!(m < kTol)) {
    std::ostringstream os;
    os << "Trim did not converge: residual of the full state derivative = " << m
       << " (throttle saturated? throttle = " << out.aux.throttle << ").";
    throw TrimError(os.str());
  }
  out.max_residual = m;
  out.iterations = iterations;
  return out;
}

HoverPoint HoverOperatingPoint(const HoverStart& start, const VehicleParams& p, const Environment& env) {
  TrimRequest req;
  req.heading = start.heading;
  req.altitude = start.altitude - start.z_ground_W;
  req.wind_W = start.wind_W;
  HoverPoint hp;
  hp.trim = Trim(req, p, env);
  State& x = hp.x0;
  x = hp.trim.x;
  x[kPosN] = start.north;
  x[kPosE] = start.east;
  x[kPosD] = start.z_ground_W - start.altitude;
  hp.on_ground = start.altitude <= p.skid_height + kOnGroundMargin;
  if (hp.on_ground) {
    // resting on the skids, rotor at speed, controls at trim (ready to take off)
    x[kPosD] = start.z_ground_W - p.skid_height + kRestingSkidPenetration;
    for (int i = 0; i < 3; ++i) x[kVelU + i] = 0.0;
  }
  return hp;
}

}  // namespace helisim::dynamics
