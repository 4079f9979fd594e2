// Trim: hover and forward flight against the figures printed in the Handbook chapter
// (Gavrilets 2015, ch. 15), plus invariances of the trim itself.

#include "dynamics/trim.h"

#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

namespace helisim::dynamics {
namespace {

constexpr double kRad2Deg = 180.0 / M_PI;

double RollOf(const State& x) {
  const Eigen::Quaterniond q = AttitudeOf(x);
  return std::atan2(2 * (q.w() * q.x() + q.y() * q.z()), 1 - 2 * (q.x() * q.x() + q.y() * q.y()));
}
double PitchOf(const State& x) {
  const Eigen::Quaterniond q = AttitudeOf(x);
  return std::asin(2 * (q.w() * q.y() - q.z() * q.x()));
}

void Print(const char* name, const TrimResult& t) {
  std::cout << name << ": col " << t.u.col << " lat " << t.u.lat << " lon " << t.u.lon << " ped " << t.u.ped
            << " rad; roll " << RollOf(t.x) * kRad2Deg << " pitch " << PitchOf(t.x) * kRad2Deg << " deg; a1 "
            << t.x[kA1] << " b1 " << t.x[kB1] << "; T " << t.aux.thrust_mr << " N, T_tr " << t.aux.thrust_tr << " N, Q "
            << t.aux.torque_mr << " N m, v_i " << t.aux.induced_velocity << " m/s, throttle " << t.aux.throttle
            << ", residual " << t.max_residual << ", iterations " << t.iterations << "\n";
}

TEST(Trim, HoverMatchesTheHandbookFigures) {
  const VehicleParams p;
  const Environment env;
  const TrimResult t = Trim(TrimRequest{}, p, env);
  Print("hover", t);

  State d;
  Derivatives(0.0, t.x, t.u, Wind{}, p, env, &d);
  for (int i = kVelU; i < kNumStates; ++i) EXPECT_LT(std::abs(d[i]), 1e-8) << "state " << i;
  EXPECT_LT(d.segment<3>(kPosN).norm(), 1e-10);
  EXPECT_LT(t.max_residual, 1e-10);
  EXPECT_NEAR(t.x[kPosD], -10.0, 0.0);
  EXPECT_NEAR(t.x[kOmega], p.omega_nom, 0.0);

  // Thrust balances the weight plus the downwash drag of the fuselage (0.5 rho S_z v_i^2) and of
  // the stalled stabilizer in the wake (0.5 rho S_ht (K_lambda v_i)^2): about +2.6 % of m g.
  const double W = p.mass * env.gravity;
  const double v_i = t.aux.induced_velocity;
  const double rho = env.air_density;
  const double downwash_drag = 0.5 * rho * (p.fus_area_z * v_i * v_i + p.ht_area * std::pow(p.wake_k_lambda * v_i, 2));
  const double weight_along_z = W * std::cos(RollOf(t.x)) * std::cos(PitchOf(t.x));
  EXPECT_NEAR(t.aux.thrust_mr, weight_along_z + downwash_drag, 1e-3 * W);
  EXPECT_GT(t.aux.thrust_mr, W);
  EXPECT_LT(t.aux.thrust_mr, 1.04 * W);

  // hover torque about 6.3 N m; induced velocity 4.2 (printed) to 4.4 m/s (eta_w = 0.9 formula)
  EXPECT_NEAR(t.aux.torque_mr, 6.3, 0.63);
  EXPECT_GE(v_i, 4.1);
  EXPECT_LE(v_i, 4.5);
  EXPECT_NEAR(t.aux.inflow_ratio, 0.033, 0.0033);
  // the tail rotor cancels the main rotor torque; the tail thrust to the left needs a roll to
  // the right of a few degrees
  EXPECT_NEAR(t.aux.thrust_tr * p.tr_arm, t.aux.torque_mr, 0.1 * t.aux.torque_mr);
  EXPECT_GT(RollOf(t.x), 0.0);
  EXPECT_LT(RollOf(t.x), 8.0 / kRad2Deg);
  EXPECT_LT(std::abs(PitchOf(t.x)), 1.0 / kRad2Deg);
}

TEST(Trim, ForwardFlightAt14_5MetresPerSecondPitchesNoseDown) {
  const VehicleParams p;
  const Environment env;
  TrimRequest r;
  r.speed = 14.5;
  const TrimResult t = Trim(r, p, env);
  Print("14.5 m/s", t);
  EXPECT_LT(t.max_residual, 1e-10);
  const double pitch_deg = PitchOf(t.x) * kRad2Deg;
  EXPECT_LT(pitch_deg, -6.0);
  EXPECT_GT(pitch_deg, -14.0);
  // ground velocity as requested
  const Eigen::Vector3d v_W = AttitudeOf(t.x).toRotationMatrix() * t.x.segment<3>(kVelU);
  EXPECT_LT((v_W - Eigen::Vector3d(14.5, 0.0, 0.0)).norm(), 1e-12);
  // induced velocity falls with speed (translational lift)
  const TrimResult h = Trim(TrimRequest{}, p, env);
  EXPECT_LT(t.aux.induced_velocity, 0.5 * h.aux.induced_velocity);
}

TEST(Trim, HeadingDoesNotChangeControlsOrBodyAttitude) {
  const VehicleParams p;
  const Environment env;
  TrimRequest r;
  r.speed = 8.0;
  r.climb_rate = 1.0;
  const TrimResult a = Trim(r, p, env);
  r.heading = 2.0;
  const TrimResult b = Trim(r, p, env);
  EXPECT_NEAR(a.u.col, b.u.col, 1e-9);
  EXPECT_NEAR(a.u.lat, b.u.lat, 1e-9);
  EXPECT_NEAR(a.u.lon, b.u.lon, 1e-9);
  EXPECT_NEAR(a.u.ped, b.u.ped, 1e-9);
  EXPECT_NEAR(RollOf(a.x), RollOf(b.x), 1e-9);
  EXPECT_NEAR(PitchOf(a.x), PitchOf(b.x), 1e-9);
  EXPECT_LT((a.x.segment<3>(kVelU) - b.x.segment<3>(kVelU)).norm(), 1e-9);
  const Eigen::Vector3d v_W = AttitudeOf(b.x).toRotationMatrix() * b.x.segment<3>(kVelU);
  EXPECT_LT((v_W - Eigen::Vector3d(8.0 * std::cos(2.0), 8.0 * std::sin(2.0), -1.0)).norm(), 1e-12);
}

TEST(Trim, HoverInAHeadwindEqualsForwardFlightInStillAir) {
  const VehicleParams p;
  const Environment env;
  TrimRequest fwd;
  fwd.speed = 6.0;
  const TrimResult a = Trim(fwd, p, env);
  TrimRequest windy;
  windy.wind_W = Eigen::Vector3d(-6.0, 0.0, 0.0);  // wind from the north at 6 m/s
  const TrimResult b = Trim(windy, p, env);
  EXPECT_NEAR(a.u.col, b.u.col, 1e-9);
  EXPECT_NEAR(a.u.lon, b.u.lon, 1e-9);
  EXPECT_NEAR(a.u.lat, b.u.lat, 1e-9);
  EXPECT_NEAR(a.u.ped, b.u.ped, 1e-9);
  EXPECT_NEAR(PitchOf(a.x), PitchOf(b.x), 1e-9);
  EXPECT_LT((a.aux.v_air_B - b.aux.v_air_B).norm(), 1e-9);
  EXPECT_LT(b.x.segment<3>(kVelU).norm(), 1e-12);  // hovering over the ground
}

TEST(Trim, ClimbNeedsMoreCollectiveAndPower) {
  const VehicleParams p;
  const Environment env;
  const TrimResult h = Trim(TrimRequest{}, p, env);
  TrimRequest r;
  r.climb_rate = 2.0;
  const TrimResult c = Trim(r, p, env);
  EXPECT_GT(c.u.col, h.u.col);
  // momentum theory: the climb power increment is at least about T * V_c / 2
  EXPECT_GT(c.aux.power_engine - h.aux.power_engine, 0.5 * h.aux.thrust_mr * 2.0);
}

TEST(Trim, ThrowsWhenNoTrimExists) {
  const VehicleParams p;
  const Environment env;
  TrimRequest r;
  r.climb_rate = 40.0;  // far beyond the power and collective available
  EXPECT_THROW(Trim(r, p, env), TrimError);
  r = TrimRequest{};
  r.speed = std::nan("");
  EXPECT_THROW(Trim(r, p, env), TrimError);
  Environment off;
  off.aerodynamics = false;
  EXPECT_THROW(Trim(TrimRequest{}, p, off), TrimError);
}

}  // namespace
}  // namespace helisim::dynamics
