// Trim: hover and forward flight against the figures printed in the Handbook chapter
// (Gavrilets 2015, ch. 15), plus invariances of the trim itself; the hover operating point a run
// starts from, in the air and resting on the skids.

#include "dynamics/trim.h"

#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "dynamics/contact.h"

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

// A start over a hill (ground 12.5 m above the datum), 7 m above it, in a wind from the south-west.
HoverStart HillStart(double altitude) {
  HoverStart st;
  st.north = 40.0;
  st.east = -3.0;
  st.altitude = altitude;
  st.heading = 0.5;
  st.z_ground_W = -12.5;
  st.wind_W = Eigen::Vector3d(2.0, 1.5, 0.0);
  return st;
}

TEST(HoverOperatingPoint, InTheAirIsTheTrimAtTheStartPoint) {
  const VehicleParams p;
  const Environment env;
  const HoverStart st = HillStart(7.0);
  const HoverPoint hp = HoverOperatingPoint(st, p, env);
  EXPECT_FALSE(hp.on_ground);
  EXPECT_LT(hp.trim.max_residual, 1e-10);
  // the trim of the request the start stands for: hover at the heading in the wind, 19.5 m above the datum
  TrimRequest req;
  req.heading = st.heading;
  req.altitude = 19.5;
  req.wind_W = st.wind_W;
  const TrimResult t = Trim(req, p, env);
  EXPECT_EQ(hp.trim.x, t.x);
  EXPECT_EQ(hp.trim.u.col, t.u.col);
  EXPECT_EQ(hp.trim.u.ped, t.u.ped);
  // x0: the trim state at the start point, nothing else changed
  EXPECT_EQ(hp.x0[kPosN], 40.0);
  EXPECT_EQ(hp.x0[kPosE], -3.0);
  EXPECT_EQ(hp.x0[kPosD], -19.5);
  EXPECT_EQ(hp.x0.segment(kVelU, kNumStates - kVelU), t.x.segment(kVelU, kNumStates - kVelU));
  // an equilibrium there: hovering over the ground
  Wind w;
  w.v_W = st.wind_W;
  State d;
  Derivatives(0.0, hp.x0, hp.trim.u, w, p, env, &d);
  EXPECT_LT(d.segment<3>(kPosN).norm(), 1e-10);
  EXPECT_LT(d.segment(kVelU, kNumStates - kVelU).lpNorm<Eigen::Infinity>(), 1e-10);
  // just above the on-ground margin is still in the air
  const HoverPoint above = HoverOperatingPoint(HillStart(p.skid_height + kOnGroundMargin + 1e-3), p, env);
  EXPECT_FALSE(above.on_ground);
  EXPECT_DOUBLE_EQ(above.x0[kPosD], -12.5 - (p.skid_height + kOnGroundMargin + 1e-3));
}

TEST(HoverOperatingPoint, OnTheGroundRestsOnTheSkidsAtRest) {
  const VehicleParams p;
  const Environment env;
  const SkidParams skids = SkidParamsFor(p);
  const FlatTerrain ground(-12.5);
  for (double altitude : {0.0, p.skid_height, p.skid_height + kOnGroundMargin}) {
    SCOPED_TRACE(altitude);
    const HoverPoint hp = HoverOperatingPoint(HillStart(altitude), p, env);
    EXPECT_TRUE(hp.on_ground);
    EXPECT_LT(hp.trim.max_residual, 1e-10);
    EXPECT_EQ(hp.x0[kPosN], 40.0);
    EXPECT_EQ(hp.x0[kPosE], -3.0);
    EXPECT_NEAR(hp.x0[kPosD], -12.5 - p.skid_height + kRestingSkidPenetration, 1e-12);
    // at rest relative to the ground
    EXPECT_EQ(hp.x0[kVelU], 0.0);
    EXPECT_EQ(hp.x0[kVelV], 0.0);
    EXPECT_EQ(hp.x0[kVelW], 0.0);
    // the skids touch (the trim's small roll and pitch put the lowest point some mm deeper than the
    // c.g. height says), no crash; attitude, rates, flapping and rotor those of the trim
    const double clearance = LowestSkidClearance(hp.x0, skids, ground);
    EXPECT_LT(clearance, -kRestingSkidPenetration / 2);
    EXPECT_GT(clearance, -skids.max_penetration / 2);
    const ContactResult c = SkidContact(hp.x0, skids, ground);
    EXPECT_GE(c.points_in_contact, 2);
    EXPECT_FALSE(IsContactCrash(c, skids, nullptr));
    EXPECT_EQ(hp.x0.segment(kQw, kNumStates - kQw), hp.trim.x.segment(kQw, kNumStates - kQw));
  }
}

TEST(HoverOperatingPoint, ThrowsTheTrimError) {
  VehicleParams heavy;
  heavy.mass = 60.0;
  EXPECT_THROW(HoverOperatingPoint(HillStart(7.0), heavy, Environment{}), TrimError);
}

}  // namespace
}  // namespace helisim::dynamics
