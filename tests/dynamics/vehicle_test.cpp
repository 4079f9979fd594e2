// Unit tests of dynamics/vehicle.h: parameter table, saturation, inflow solver, quaternion
// kinematics, sign conventions and the odd symmetry of lateral flapping.

#include "dynamics/vehicle.h"

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dynamics/trim.h"

namespace helisim::dynamics {
namespace {

State LevelHoverState(const VehicleParams& p) {
  State x = State::Zero();
  x[kPosD] = -10.0;
  x[kQw] = 1.0;
  x[kOmega] = p.omega_nom;
  return x;
}

TEST(VehicleParams, SpecTableCoversEveryFieldOnceAndDefaultsAreValid) {
  const auto& specs = VehicleParamSpecs();
  // VehicleParams holds only doubles: the table must list each exactly once.
  EXPECT_EQ(specs.size(), sizeof(VehicleParams) / sizeof(double));
  std::set<std::string> keys;
  std::vector<double VehicleParams::*> members;
  for (const auto& f : specs) {
    keys.insert(f.key);
    members.push_back(f.member);
    EXPECT_LE(f.min, f.max) << f.key;
    EXPECT_GT(std::string(f.unit).size(), 0u) << f.key;
    EXPECT_GT(std::string(f.source).size(), 0u) << f.key;
    EXPECT_GT(std::string(f.doc).size(), 0u) << f.key;
  }
  EXPECT_EQ(keys.size(), specs.size());
  for (size_t i = 0; i < members.size(); ++i) {
    for (size_t j = i + 1; j < members.size(); ++j) {
      EXPECT_NE(members[i], members[j]) << specs[i].key << " and " << specs[j].key;
    }
  }
  const VehicleParams p;
  EXPECT_EQ(ValidateFields(p, specs), "");
  VehicleParams bad;
  bad.mass = -1.0;
  EXPECT_NE(ValidateFields(bad, specs).find("mass"), std::string::npos);
}

TEST(VehicleParams, DerivedFiguresMatchTheHandbookChapter) {
  const VehicleParams p;
  // stabilizer-bar time constant 16/(gamma_fb Omega) = 0.12 s
  EXPECT_NEAR(16.0 / (p.mr_lock_fb * p.omega_nom), 0.12, 0.005);
  // maximum thrust about 2.5 m g (C_T,max rho pi R^2 (Omega R)^2 = 2.65 m g)
  const double vt = p.omega_nom * p.mr_radius;
  const double t_max = p.mr_ct_max * 1.225 * M_PI * p.mr_radius * p.mr_radius * vt * vt;
  EXPECT_NEAR(t_max / (p.mass * 9.80665), 2.5, 0.2);
}

TEST(Saturate, ClampsEachChannelToItsLimits) {
  const VehicleParams p;
  Controls u;
  u.col = 1.0;
  u.lat = -1.0;
  u.lon = 1.0;
  u.ped = -1.0;
  Controls s = Saturate(u, p);
  EXPECT_EQ(s.col, p.col_max);
  EXPECT_EQ(s.lat, -p.lat_max);
  EXPECT_EQ(s.lon, p.lon_max);
  EXPECT_EQ(s.ped, p.ped_min);
  u.col = -1.0;
  u.lat = 1.0;
  u.lon = -1.0;
  u.ped = 1.0;
  s = Saturate(u, p);
  EXPECT_EQ(s.col, p.col_min);
  EXPECT_EQ(s.lat, p.lat_max);
  EXPECT_EQ(s.lon, -p.lon_max);
  EXPECT_EQ(s.ped, p.ped_max);
  u.col = 0.05;
  u.lat = 0.01;
  u.lon = -0.02;
  u.ped = 0.1;
  s = Saturate(u, p);
  EXPECT_EQ(s.col, 0.05);
  EXPECT_EQ(s.lat, 0.01);
  EXPECT_EQ(s.lon, -0.02);
  EXPECT_EQ(s.ped, 0.1);
}

TEST(Derivatives, SaturatesControlsInside) {
  const VehicleParams p;
  const Environment env;
  const State x = LevelHoverState(p);
  Controls big;
  big.col = 0.5;
  big.lat = 0.5;
  big.lon = -0.5;
  big.ped = 0.9;
  State d1, d2;
  Derivatives(0.0, x, big, Wind{}, p, env, &d1);
  Derivatives(0.0, x, Saturate(big, p), Wind{}, p, env, &d2);
  EXPECT_EQ(d1, d2);
}

TEST(SolveInflow, HoverMatchesClosedForm) {
  // mu = mu_z = 0, unclipped: 2 eta lambda^2 + c1 lambda - c0 = 0.
  const double a_sigma = 5.5 * 2 * 0.058 / (M_PI * 0.775), eta = 0.9, theta = 0.1;
  const double c0 = 0.5 * a_sigma * theta / 3.0, c1 = 0.25 * a_sigma;
  const double exact = (-c1 + std::sqrt(c1 * c1 + 8.0 * eta * c0)) / (4.0 * eta);
  const InflowSolution s = SolveInflow(theta, 0.0, 0.0, a_sigma, eta, 1.0);
  EXPECT_TRUE(s.converged);
  EXPECT_NEAR(s.lambda0, exact, 1e-15);
  EXPECT_NEAR(s.ct, c0 - c1 * exact, 1e-16);
}

TEST(SolveInflow, ConvergesTightlyOverTheFlightEnvelope) {
  const double a_sigma = 5.5 * 2 * 0.058 / (M_PI * 0.775);
  int max_it = 0;
  for (double theta = -0.2; theta <= 0.2001; theta += 0.025) {
    for (double mu = 0.0; mu <= 0.4001; mu += 0.02) {
      for (double mu_z = -0.1; mu_z <= 0.1001; mu_z += 0.01) {
        const InflowSolution s = SolveInflow(theta, mu, mu_z, a_sigma, 0.9, 0.0055);
        ASSERT_TRUE(s.converged) << theta << " " << mu << " " << mu_z;
        max_it = std::max(max_it, s.iterations);
        // residual of the inflow equation and of the thrust equation with clipping
        const double ct_raw = 0.5 * a_sigma * (theta * (1.0 / 3.0 + 0.5 * mu * mu) + 0.5 * (mu_z - s.lambda0));
        const double ct = std::min(std::max(ct_raw, -0.0055), 0.0055);
        EXPECT_NEAR(s.ct, ct, 1e-16);
        const double res = 2 * 0.9 * s.lambda0 * std::sqrt(mu * mu + (s.lambda0 - mu_z) * (s.lambda0 - mu_z)) - ct;
        EXPECT_LT(std::abs(res), 1e-15) << theta << " " << mu << " " << mu_z;
        EXPECT_LE(std::abs(s.ct), 0.0055);
      }
    }
  }
  EXPECT_LE(max_it, 60);
}

TEST(Derivatives, QuaternionKinematicsPreserveTheNorm) {
  const VehicleParams p;
  const Environment env;
  State x = LevelHoverState(p);
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()));
  x[kQw] = q.w();
  x[kQx] = q.x();
  x[kQy] = q.y();
  x[kQz] = q.z();
  x[kP] = 1.3;
  x[kQ] = -0.4;
  x[kR] = 2.1;
  State d;
  Derivatives(0.0, x, Controls{}, Wind{}, p, env, &d);
  const Eigen::Vector4d qv = x.segment<4>(kQw), qd = d.segment<4>(kQw);
  EXPECT_NEAR(qv.dot(qd), 0.0, 1e-15);  // d|q|^2/dt = 2 q.q' = 0 on the unit sphere
  // the rate is 0.5 q (x) [0, w]
  const Eigen::Quaterniond w(0.0, 1.3, -0.4, 2.1);
  const Eigen::Quaterniond expect = q * w;
  EXPECT_NEAR(qd[0], 0.5 * expect.w(), 1e-15);
  EXPECT_NEAR(qd[1], 0.5 * expect.x(), 1e-15);
  EXPECT_NEAR(qd[2], 0.5 * expect.y(), 1e-15);
  EXPECT_NEAR(qd[3], 0.5 * expect.z(), 1e-15);
  // off the unit sphere the restoring term drives |q| back to 1
  x.segment<4>(kQw) *= 1.01;
  Derivatives(0.0, x, Controls{}, Wind{}, p, env, &d);
  EXPECT_LT(x.segment<4>(kQw).dot(d.segment<4>(kQw)), 0.0);
  x.segment<4>(kQw) *= 0.98 / 1.01;
  Derivatives(0.0, x, Controls{}, Wind{}, p, env, &d);
  EXPECT_GT(x.segment<4>(kQw).dot(d.segment<4>(kQw)), 0.0);
}

// Sign conventions documented in vehicle.h, checked as increments about the hover trim.
TEST(Derivatives, ControlSignConventions) {
  const VehicleParams p;
  const Environment env;
  const TrimResult t = Trim(TrimRequest{}, p, env);
  State d0;
  Derivatives(0.0, t.x, t.u, Wind{}, p, env, &d0);
  State d;
  Controls u = t.u;
  u.col += 0.02;  // more collective: accelerates up (w' < 0)
  Derivatives(0.0, t.x, u, Wind{}, p, env, &d);
  EXPECT_LT(d[kVelW], -0.5);
  u = t.u;
  u.lat += 0.01;  // + lat: b1 grows
  Derivatives(0.0, t.x, u, Wind{}, p, env, &d);
  EXPECT_GT(d[kB1], 0.1);
  u = t.u;
  u.lon += 0.01;  // + lon: a1 grows
  Derivatives(0.0, t.x, u, Wind{}, p, env, &d);
  EXPECT_GT(d[kA1], 0.1);
  u = t.u;
  u.ped += 0.02;  // + ped: nose right
  Derivatives(0.0, t.x, u, Wind{}, p, env, &d);
  EXPECT_GT(d[kR], 0.5);

  // + b1 rolls right and pushes right; + a1 pitches nose up and pushes aft
  State x = t.x;
  x[kB1] += 0.01;
  Derivatives(0.0, x, t.u, Wind{}, p, env, &d);
  EXPECT_GT(d[kP] - d0[kP], 1.0);
  EXPECT_GT(d[kVelV] - d0[kVelV], 0.05);
  x = t.x;
  x[kA1] += 0.01;
  Derivatives(0.0, x, t.u, Wind{}, p, env, &d);
  EXPECT_GT(d[kQ] - d0[kQ], 1.0);
  EXPECT_LT(d[kVelU] - d0[kVelU], -0.05);
  // the main rotor torque reaction yaws the fuselage nose left: with the tail rotor at zero
  // thrust (blade pitch 0) the yaw acceleration is negative
  u = t.u;
  u.ped = -p.tr_pedal_offset;
  Derivatives(0.0, t.x, u, Wind{}, p, env, &d);
  EXPECT_LT(d[kR], -10.0);
}

// Lateral flapping enters only through Y = T b1 and L = (K_beta + T h) b1: mirrored b1 gives
// mirrored lateral force and roll moment and leaves X, Z, M, N unchanged. This holds although the
// tail rotor makes the vehicle as a whole asymmetric.
TEST(Derivatives, LateralFlappingIsOddInRollAndEvenElsewhere) {
  const VehicleParams p;
  const Environment env;
  const State x0 = LevelHoverState(p);
  Controls u;
  u.col = 0.1;
  u.ped = 0.1;
  AuxOutputs a0, ap, am;
  State d;
  Derivatives(0.0, x0, u, Wind{}, p, env, &d, &a0);
  State xp = x0, xm = x0;
  xp[kB1] = 0.03;
  xm[kB1] = -0.03;
  Derivatives(0.0, xp, u, Wind{}, p, env, &d, &ap);
  Derivatives(0.0, xm, u, Wind{}, p, env, &d, &am);
  const double T = a0.thrust_mr;
  EXPECT_NEAR(ap.force_B.y() - a0.force_B.y(), T * 0.03, 1e-12);
  EXPECT_NEAR(am.force_B.y() - a0.force_B.y(), -T * 0.03, 1e-12);
  EXPECT_NEAR(ap.moment_B.x() - a0.moment_B.x(), (p.mr_hub_stiffness + T * p.mr_hub_height) * 0.03, 1e-12);
  EXPECT_NEAR(ap.moment_B.x() - a0.moment_B.x(), -(am.moment_B.x() - a0.moment_B.x()), 1e-12);
  for (int i : {0, 2}) {
    EXPECT_NEAR(ap.force_B[i], a0.force_B[i], 1e-12);
    EXPECT_NEAR(am.force_B[i], a0.force_B[i], 1e-12);
  }
  for (int i : {1, 2}) {
    EXPECT_NEAR(ap.moment_B[i], a0.moment_B[i], 1e-12);
    EXPECT_NEAR(am.moment_B[i], a0.moment_B[i], 1e-12);
  }
}

// Air-relative velocity: flying into a wind equals the same air speed without wind.
TEST(Derivatives, WindEntersAsAirRelativeVelocity) {
  const VehicleParams p;
  const Environment env;
  State x = LevelHoverState(p);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitY()));
  x[kQw] = q.w();
  x[kQx] = q.x();
  x[kQy] = q.y();
  x[kQz] = q.z();
  Controls u;
  u.col = 0.09;
  u.ped = 0.08;
  Wind wind;
  wind.v_W = Eigen::Vector3d(-3.0, 2.0, 0.5);
  State d_wind, d_still;
  AuxOutputs a_wind, a_still;
  Derivatives(0.0, x, u, wind, p, env, &d_wind, &a_wind);
  State y = x;
  y.segment<3>(kVelU) = -(q.toRotationMatrix().transpose() * wind.v_W);
  Derivatives(0.0, y, u, Wind{}, p, env, &d_still, &a_still);
  EXPECT_LT((a_wind.v_air_B - a_still.v_air_B).norm(), 1e-14);
  EXPECT_LT((a_wind.force_B - a_still.force_B).norm(), 1e-11);
  EXPECT_LT((a_wind.moment_B - a_still.moment_B).norm(), 1e-11);
  EXPECT_NEAR(d_wind[kOmega], d_still[kOmega], 1e-10);
  // the ground velocity differs, so does the kinematic term w x v (zero here: no rates)
  EXPECT_LT((d_wind.segment<3>(kVelU) - d_still.segment<3>(kVelU)).norm(), 1e-12);
}

TEST(Derivatives, AuxOutputsAreConsistent) {
  const VehicleParams p;
  const Environment env;
  const TrimResult t = Trim(TrimRequest{}, p, env);
  State d;
  AuxOutputs a;
  Derivatives(0.0, t.x, t.u, Wind{}, p, env, &d, &a);
  const Eigen::Vector3d g_B = AttitudeOf(t.x).toRotationMatrix().transpose() * Eigen::Vector3d(0, 0, env.gravity);
  EXPECT_LT((a.specific_force_B - (a.force_B / p.mass - g_B)).norm(), 1e-12);
  // in hover trim the accelerometer reads -g_B
  EXPECT_LT((a.specific_force_B + g_B).norm(), 1e-8);
  EXPECT_NEAR(a.induced_velocity, a.inflow_ratio * p.omega_nom * p.mr_radius, 1e-12);
  EXPECT_NEAR(a.power_engine, p.eng_p_idle + (p.eng_p_max - p.eng_p_idle) * a.throttle, 1e-9);
  // steady state: engine power = rotor shaft power (main + geared tail)
  EXPECT_NEAR(a.power_engine, (a.torque_mr + p.tr_gear_ratio * a.torque_tr) * p.omega_nom, 1e-6);
  EXPECT_GE(a.throttle, 0.0);
  EXPECT_LE(a.throttle, 1.0);
}

}  // namespace
}  // namespace helisim::dynamics
