#include "dynamics/contact.h"

#include <cmath>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "dynamics/state.h"
#include "dynamics/vehicle.h"

namespace helisim::dynamics {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Free rigid body (aerodynamics off, rotor thrust 0) plus the skid contact.
struct GroundedBody {
  VehicleParams vehicle;
  Environment env;
  SkidParams skids;
  const Terrain* terrain = nullptr;

  GroundedBody() { env.aerodynamics = false; }

  State Rhs(const State& x) const {
    State xdot;
    Derivatives(0.0, x, Controls(), Wind(), vehicle, env, &xdot);
    const ContactResult c = SkidContact(x, skids, *terrain);
    AddExternalWrench(vehicle, c.force_B, c.moment_B, &xdot);
    return xdot;
  }

  // classical RK4, fixed step; the quaternion is renormalised after each step
  State Simulate(State x, double duration, double dt = 2.5e-4) const {
    const int n = static_cast<int>(std::lround(duration / dt));
    for (int i = 0; i < n; ++i) {
      const State k1 = Rhs(x);
      const State k2 = Rhs(x + 0.5 * dt * k1);
      const State k3 = Rhs(x + 0.5 * dt * k2);
      const State k4 = Rhs(x + dt * k3);
      x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      x.segment<4>(kQw).normalize();
    }
    return x;
  }
};

State RestingState(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& p_W) {
  State x = State::Zero();
  x.segment<3>(kPosN) = p_W;
  x[kQw] = q_WB.w();
  x[kQx] = q_WB.x();
  x[kQy] = q_WB.y();
  x[kQz] = q_WB.z();
  return x;
}

TEST(SkidParamsTest, DefaultsValidAndSpecsCoverEveryField) {
  const SkidParams p;
  EXPECT_EQ(ValidateSkidParams(p), "");
  EXPECT_EQ(SkidParamSpecs().size(), sizeof(SkidParams) / sizeof(double));
  SkidParams bad = p;
  bad.skid_x_rear = 0.3;  // behind the front: no
  EXPECT_NE(ValidateSkidParams(bad).find("skid_x_front"), std::string::npos);
  bad = p;
  bad.stiffness = -1.0;
  EXPECT_NE(ValidateSkidParams(bad).find("stiffness"), std::string::npos);
  VehicleParams v;
  v.skid_height = 0.31;
  EXPECT_EQ(SkidParamsFor(v).skid_height, 0.31);
}

TEST(TerrainTest, PlaneHeightAndNormal) {
  const double theta = 0.3;
  // given pointing down: flipped inside to (sin, 0, -cos), so the ground falls toward north
  const PlaneTerrain plane(Eigen::Vector3d(-std::sin(theta), 0.0, std::cos(theta)), Eigen::Vector3d(1.0, 2.0, -0.5));
  double z = 0.0;
  Eigen::Vector3d n;
  ASSERT_TRUE(plane.GroundBelow(3.0, 7.0, &z, &n));
  EXPECT_NEAR(n.z(), -std::cos(theta), 1e-15);
  EXPECT_NEAR(n.x(), std::sin(theta), 1e-15);
  EXPECT_NEAR(z, -0.5 + 2.0 * std::tan(theta), 1e-12);  // 2 m further north is lower
  EXPECT_THROW(PlaneTerrain(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero()), std::invalid_argument);
}

TEST(SkidContactTest, NoForceAboveGroundAndClearanceIsSkidGap) {
  const FlatTerrain ground(0.0);
  const SkidParams p;
  const State x = RestingState(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, -1.0));
  const ContactResult c = SkidContact(x, p, ground);
  EXPECT_EQ(c.points_in_contact, 0);
  EXPECT_EQ(c.force_B.norm(), 0.0);
  EXPECT_NEAR(LowestSkidClearance(x, p, ground), 1.0 - p.skid_height, 1e-15);

  // rolled 0.1 rad right: the right skid (y > 0) drops by skid_y sin(0.1) + ...
  const double phi = 0.1;
  const State xr =
      RestingState(Eigen::Quaterniond(Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX())), Eigen::Vector3d(0, 0, -1.0));
  const double lowest = 1.0 - (p.skid_height * std::cos(phi) + p.skid_y * std::sin(phi));
  EXPECT_NEAR(LowestSkidClearance(xr, p, ground), lowest, 1e-14);

  // sinking at 1 m/s: touchdown speed of the lowest point is 1 m/s; rolling right adds to it
  State xs = xr;
  xs.segment<3>(kVelU) =
      Eigen::Quaterniond(Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX())).inverse() * Eigen::Vector3d(0, 0, 1.0);
  EXPECT_NEAR(TouchdownSpeed(xs, p, ground), 1.0, 1e-14);
  xs[kP] = 2.0;  // rolling right at 2 rad/s: the right skid goes down at extra p (r x) . down
  EXPECT_GT(TouchdownSpeed(xs, p, ground), 1.0);
}

TEST(SkidContactTest, SpringDamperAndFrictionOnePointByHand) {
  // level, 3 mm penetration, sinking at 0.1 m/s, sliding north at 1 m/s
  const FlatTerrain ground(0.0);
  const SkidParams p;
  const double d = 0.003;
  State x = RestingState(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, -p.skid_height + d));
  x[kVelU] = 1.0;
  x[kVelW] = 0.1;
  const ContactResult c = SkidContact(x, p, ground);
  ASSERT_EQ(c.points_in_contact, 4);
  const double normal = p.stiffness * d + p.damping * 1.0 * 0.1;  // d > damping_depth: full damping
  EXPECT_NEAR(c.force_B.z(), -4.0 * normal, 1e-9);
  EXPECT_NEAR(c.force_B.x(), -4.0 * p.friction * normal * std::tanh(1.0 / p.friction_speed), 1e-9);
  EXPECT_NEAR(c.force_B.y(), 0.0, 1e-12);
  EXPECT_NEAR(c.max_penetration, d, 1e-15);
  EXPECT_NEAR(c.max_normal_speed, 0.1, 1e-15);
  // friction acts at the skid bottom, below the c.g.: it pitches the nose down (M < 0)
  EXPECT_NEAR(c.moment_B.y(),
              4.0 * p.skid_height * c.force_B.x() / 4.0 + (p.skid_x_front + p.skid_x_rear) * 2.0 * normal, 1e-9);

  // lifting off fast: the damping would pull: the force is clipped at 0 (only compressive)
  x[kVelW] = -1.0;
  EXPECT_EQ(SkidContact(x, p, ground).force_B.norm(), 0.0);

  // crash criteria
  std::string why;
  ContactResult hard = c;
  hard.max_normal_speed = p.max_touchdown_speed + 0.1;
  EXPECT_TRUE(IsContactCrash(hard, p, &why));
  EXPECT_NE(why.find("touchdown"), std::string::npos);
  hard = c;
  hard.max_penetration = p.max_penetration * 1.01;
  EXPECT_TRUE(IsContactCrash(hard, p, &why));
  EXPECT_NE(why.find("penetration"), std::string::npos);
  EXPECT_FALSE(IsContactCrash(c, p, nullptr));
}

TEST(SkidContactTest, NormalForceContinuousAtTouchdown) {
  // the damping ramps in with penetration: no jump at d = 0 even when sinking fast
  const FlatTerrain ground(0.0);
  const SkidParams p;
  State x = RestingState(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, -p.skid_height));
  x[kVelW] = 1.0;
  x[kPosD] = -p.skid_height + 1e-9;
  EXPECT_LT(SkidContact(x, p, ground).force_B.norm(), 1e-3);
}

TEST(SkidContactTest, ComesToRestAtStaticPenetrationOnFlatGround) {
  const FlatTerrain ground(0.5);  // ground 0.5 m below the origin
  GroundedBody body;
  body.terrain = &ground;
  const double m = body.vehicle.mass, g = body.env.gravity, k = body.skids.stiffness;
  // dropped from 2 cm above the ground with a small yaw, no velocity
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d p0(3.0, -4.0, 0.5 - body.skids.skid_height - 0.02);
  const State x = body.Simulate(RestingState(q, p0), 3.0);

  const ContactResult c = SkidContact(x, body.skids, ground);
  ASSERT_EQ(c.points_in_contact, 4);
  // at rest
  EXPECT_LT(x.segment<3>(kVelU).norm(), 1e-6);
  EXPECT_LT(x.segment<3>(kP).norm(), 1e-5);
  // forces balance the weight: contact force in W = (0, 0, -m g), no moment
  const Eigen::Matrix3d R_WB = AttitudeOf(x).normalized().toRotationMatrix();
  const Eigen::Vector3d f_W = R_WB * c.force_B;
  EXPECT_NEAR(f_W.z(), -m * g, 1e-4 * m * g);
  EXPECT_NEAR(f_W.head<2>().norm(), 0.0, 1e-4);
  EXPECT_LT(c.moment_B.norm(), 1e-4);
  // total penetration: sum_i d_i = m g / k, i.e. m g / (4 k) per point on average
  double sum_d = 0.0;
  for (const Eigen::Vector3d& r_B : SkidPoints_B(body.skids)) {
    sum_d += (x.segment<3>(kPosN) + R_WB * r_B).z() - 0.5;
  }
  EXPECT_NEAR(sum_d, m * g / k, 1e-3 * m * g / k);
  EXPECT_NEAR(sum_d / 4.0, m * g / (4.0 * k), 1e-6);
  // the c.g. is off-centre between front and rear skids: the nose dips by the load split
  // (front carries -x_rear/(x_front - x_rear) of the weight), pitch theta = (d_r - d_f)/(x_f - x_r)
  const SkidParams& s = body.skids;
  const double share_front = -s.skid_x_rear / (s.skid_x_front - s.skid_x_rear);
  const double d_front = share_front * m * g / (2.0 * k);
  const double d_rear = (1.0 - share_front) * m * g / (2.0 * k);
  const Eigen::Vector3d ypr = R_WB.eulerAngles(2, 1, 0);
  EXPECT_NEAR(ypr[1], -(d_front - d_rear) / (s.skid_x_front - s.skid_x_rear), 2e-4);
  // no sliding on flat ground: the skid points stay where they touched, up to the regularised
  // friction's micro-slip during the touchdown transient (the c.g. itself moves by
  // skid_height x pitch, about 0.5 mm, as the body tilts about them) ...
  const Eigen::Matrix3d R0 = q.toRotationMatrix();
  for (const Eigen::Vector3d& r_B : SkidPoints_B(body.skids)) {
    const Eigen::Vector3d moved = (x.segment<3>(kPosN) + R_WB * r_B) - (p0 + R0 * r_B);
    EXPECT_LT(moved.head<2>().norm(), 1e-4);
  }
  // ... and once at rest it stays there
  const State later = body.Simulate(x, 2.0);
  EXPECT_LT((later.segment<3>(kPosN) - x.segment<3>(kPosN)).norm(), 1e-8);
  EXPECT_NEAR(ypr[0], 0.7, 1e-5);
}

// On a plane rising toward north at angle theta, the vehicle sits nose uphill (pitched up by
// theta), skids parallel to the plane, at about the static penetration.
struct SlopeRun {
  double distance_downhill = 0.0;  // m, c.g. displacement along the slope, downhill positive
  double speed_1s = 0.0;           // m/s, downhill speed at t = 1 s
  double speed_2s = 0.0;           // m/s, at t = 2 s
};

SlopeRun SlideOnSlope(double theta) {
  const Eigen::Vector3d n_W(-std::sin(theta), 0.0, -std::cos(theta));  // up, tilted south
  const PlaneTerrain slope(n_W, Eigen::Vector3d::Zero());
  GroundedBody body;
  body.terrain = &slope;
  const double m = body.vehicle.mass, g = body.env.gravity, k = body.skids.stiffness;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()));
  const double d0 = m * g * std::cos(theta) / (4.0 * k);
  const Eigen::Vector3d p0 = n_W * (body.skids.skid_height - d0);
  // the plane is z = -tan(theta) north: downhill is toward the south and down (+z)
  const Eigen::Vector3d down_W(-std::cos(theta), 0.0, std::sin(theta));
  State x = RestingState(q, p0);
  x = body.Simulate(x, 1.0);
  SlopeRun r;
  const Eigen::Matrix3d R1 = AttitudeOf(x).normalized().toRotationMatrix();
  r.speed_1s = (R1 * x.segment<3>(kVelU)).dot(down_W);
  x = body.Simulate(x, 1.0);
  const Eigen::Matrix3d R2 = AttitudeOf(x).normalized().toRotationMatrix();
  r.speed_2s = (R2 * x.segment<3>(kVelU)).dot(down_W);
  r.distance_downhill = (x.segment<3>(kPosN) - p0).dot(down_W);
  return r;
}

TEST(SkidContactTest, HoldsBelowFrictionAngleAndSlidesBeyondIt) {
  const SkidParams p;
  const double g = 9.80665;
  const double friction_angle = std::atan(p.friction);  // 26.6 deg

  // below: only the regularisation's creep, v <= v_reg atanh(tan(theta)/mu), and not accelerating
  const double gentle = friction_angle - 10.0 * kPi / 180.0;
  const SlopeRun hold = SlideOnSlope(gentle);
  const double creep = p.friction_speed * std::atanh(std::tan(gentle) / p.friction);
  EXPECT_GE(hold.speed_2s, 0.0);
  EXPECT_LT(hold.speed_2s, 1.2 * creep);
  EXPECT_LT(std::abs(hold.speed_2s - hold.speed_1s), 0.1 * creep);
  EXPECT_LT(hold.distance_downhill, 2.0 * 1.2 * creep + 1e-3);

  // beyond: slides with a = g (sin theta - mu cos theta)
  const double steep = friction_angle + 10.0 * kPi / 180.0;
  const SlopeRun slide = SlideOnSlope(steep);
  const double a = g * (std::sin(steep) - p.friction * std::cos(steep));
  EXPECT_NEAR(slide.speed_2s, 2.0 * a, 0.05 * 2.0 * a);
  EXPECT_NEAR(slide.speed_2s - slide.speed_1s, a, 0.05 * a);
  EXPECT_NEAR(slide.distance_downhill, 0.5 * a * 4.0, 0.05 * 0.5 * a * 4.0);
  EXPECT_GT(slide.speed_2s, 100.0 * hold.speed_2s);
}

}  // namespace
}  // namespace helisim::dynamics
