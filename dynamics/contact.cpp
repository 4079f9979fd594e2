#include "dynamics/contact.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace helisim::dynamics {

namespace {

constexpr const char* kSrcAssumed = "assumed: X-Cell 60 class skid gear (no published figure); see dynamics/contact.h";
constexpr const char* kSrcChosen = "implementation choice (see dynamics/contact.h)";

// One contact point evaluated against the terrain.
struct PointContact {
  bool has_ground = false;
  double clearance = 0.0;    // m, n . (p - s), > 0 above the ground
  Eigen::Vector3d normal_W;  // up-pointing unit normal
};

PointContact EvalPoint(const Eigen::Vector3d& p_W, const Terrain& terrain) {
  PointContact c;
  double z_g = 0.0;
  Eigen::Vector3d n_W;
  if (!terrain.GroundBelow(p_W.x(), p_W.y(), &z_g, &n_W)) return c;
  c.has_ground = true;
  c.normal_W = n_W;
  // s = (north, east, z_g): p - s = (0, 0, z_p - z_g)
  c.clearance = n_W.z() * (p_W.z() - z_g);
  return c;
}

}  // namespace

bool FlatTerrain::GroundBelow(double /*north*/, double /*east*/, double* z_ground_W, Eigen::Vector3d* normal_W) const {
  *z_ground_W = z0_;
  *normal_W = Eigen::Vector3d(0.0, 0.0, -1.0);
  return true;
}

PlaneTerrain::PlaneTerrain(const Eigen::Vector3d& normal_W, const Eigen::Vector3d& point_W)
    : n_W_(normal_W), p_W_(point_W) {
  const double len = n_W_.norm();
  if (!(len > 0.0) || !std::isfinite(len)) {
    throw std::invalid_argument("PlaneTerrain: normal must be a finite non-zero vector");
  }
  n_W_ /= len;
  if (n_W_.z() > 0.0) n_W_ = -n_W_;
  if (n_W_.z() > -1e-6) {
    throw std::invalid_argument("PlaneTerrain: a vertical plane has no height");
  }
}

bool PlaneTerrain::GroundBelow(double north, double east, double* z_ground_W, Eigen::Vector3d* normal_W) const {
  // n . ((north, east, z) - p) = 0
  *z_ground_W = p_W_.z() - (n_W_.x() * (north - p_W_.x()) + n_W_.y() * (east - p_W_.y())) / n_W_.z();
  *normal_W = n_W_;
  return true;
}

const std::vector<FieldSpec<SkidParams>>& SkidParamSpecs() {
  using P = SkidParams;
  static const std::vector<FieldSpec<P>> specs = {
      {"skid_x_front", &P::skid_x_front, "m", -5.0, 5.0, kSrcAssumed,
       "front skid contact points ahead of the c.g. (x_B); must exceed skid_x_rear"},
      {"skid_x_rear", &P::skid_x_rear, "m", -5.0, 5.0, kSrcAssumed,
       "rear skid contact points (x_B, negative = behind the c.g.)"},
      {"skid_y", &P::skid_y, "m", 0.01, 5.0, kSrcAssumed, "half track: points at y_B = +-skid_y"},
      {"skid_height", &P::skid_height, "m", 0.0, 5.0, "X-Cell 60 vehicle file (VehicleParams::skid_height)",
       "skid bottom below the c.g. (z_B)"},
      {"stiffness", &P::stiffness, "N/m", 1.0, 1e7, kSrcChosen,
       "normal stiffness per point (default: 5 mm static deflection under m g / 4 at 8.2 kg)"},
      {"damping", &P::damping, "N s/m", 0.0, 1e6, kSrcChosen,
       "normal damping per point (default: about 0.5 of critical in heave, roll and pitch)"},
      {"damping_depth", &P::damping_depth, "m", 1e-6, 1.0, kSrcChosen,
       "penetration over which the damping ramps in (force continuous at touchdown)"},
      {"friction", &P::friction, "-", 0.0, 2.0, "typical skid on grass or concrete", "Coulomb friction coefficient mu"},
      {"friction_speed", &P::friction_speed, "m/s", 1e-5, 1.0, kSrcChosen,
       "regularisation speed of the tanh friction (creep on a slope ~ v_reg atanh(tan/mu))"},
      {"max_penetration", &P::max_penetration, "m", 1e-4, 1.0, kSrcChosen,
       "penetration of any point beyond which the run ends as crashed (10 x static)"},
      {"max_touchdown_speed", &P::max_touchdown_speed, "m/s", 0.01, 50.0,
       "typical limit of model-helicopter skid gear (hard landing)",
       "speed into the ground of a contacting point beyond which the run ends as crashed"},
  };
  return specs;
}

std::string ValidateSkidParams(const SkidParams& p) {
  std::string error = ValidateFields(p, SkidParamSpecs());
  if (error.empty() && !(p.skid_x_front > p.skid_x_rear)) {
    error = "skid_x_front = " + std::to_string(p.skid_x_front) +
            ". Violated constraint: skid_x_front > skid_x_rear = " + std::to_string(p.skid_x_rear);
  }
  return error;
}

SkidParams SkidParamsFor(const VehicleParams& vehicle, SkidParams base) {
  base.skid_height = vehicle.skid_height;
  return base;
}

std::array<Eigen::Vector3d, 4> SkidPoints_B(const SkidParams& p) {
  return {Eigen::Vector3d(p.skid_x_front, -p.skid_y, p.skid_height),
          Eigen::Vector3d(p.skid_x_front, p.skid_y, p.skid_height),
          Eigen::Vector3d(p.skid_x_rear, -p.skid_y, p.skid_height),
          Eigen::Vector3d(p.skid_x_rear, p.skid_y, p.skid_height)};
}

ContactResult SkidContact(const State& x, const SkidParams& p, const Terrain& terrain) {
  ContactResult out;
  const Eigen::Matrix3d R_WB = AttitudeOf(x).normalized().toRotationMatrix();
  const Eigen::Vector3d p_WB_W = x.segment<3>(kPosN);
  const Eigen::Vector3d v_B = x.segment<3>(kVelU);
  const Eigen::Vector3d w_B = x.segment<3>(kP);

  for (const Eigen::Vector3d& r_B : SkidPoints_B(p)) {
    const Eigen::Vector3d p_W = p_WB_W + R_WB * r_B;
    const PointContact c = EvalPoint(p_W, terrain);
    if (!c.has_ground || c.clearance >= 0.0) continue;
    const Eigen::Vector3d& n = c.normal_W;
    const Eigen::Vector3d v_W = R_WB * (v_B + w_B.cross(r_B));
    const double d = -c.clearance;
    const double d_dot = -n.dot(v_W);
    const double ramp = std::min(1.0, d / p.damping_depth);
    const double normal = std::max(0.0, p.stiffness * d + p.damping * ramp * d_dot);

    // smooth Coulomb friction: -mu N tanh(|v_t|/v_reg) v_t/|v_t|
    const Eigen::Vector3d v_t = v_W - n.dot(v_W) * n;
    const double speed_t = v_t.norm();
    Eigen::Vector3d f_t = Eigen::Vector3d::Zero();
    if (speed_t > 0.0) {
      const double s = speed_t / p.friction_speed;
      // tanh(s)/s -> 1 as s -> 0; written to stay accurate near 0
      const double tanh_over_s = s < 1e-8 ? 1.0 : std::tanh(s) / s;
      f_t = -(p.friction * normal * tanh_over_s / p.friction_speed) * v_t;
    }

    const Eigen::Vector3d f_B = R_WB.transpose() * (normal * n + f_t);
    out.force_B += f_B;
    out.moment_B += r_B.cross(f_B);
    ++out.points_in_contact;
    out.max_penetration = std::max(out.max_penetration, d);
    out.max_normal_speed = std::max(out.max_normal_speed, d_dot);
  }
  return out;
}

double LowestSkidClearance(const State& x, const SkidParams& p, const Terrain& terrain) {
  const Eigen::Matrix3d R_WB = AttitudeOf(x).normalized().toRotationMatrix();
  const Eigen::Vector3d p_WB_W = x.segment<3>(kPosN);
  double lowest = kNoGroundClearance;
  for (const Eigen::Vector3d& r_B : SkidPoints_B(p)) {
    const PointContact c = EvalPoint(p_WB_W + R_WB * r_B, terrain);
    if (c.has_ground) lowest = std::min(lowest, c.clearance);
  }
  return lowest;
}

double TouchdownSpeed(const State& x, const SkidParams& p, const Terrain& terrain) {
  const Eigen::Matrix3d R_WB = AttitudeOf(x).normalized().toRotationMatrix();
  const Eigen::Vector3d p_WB_W = x.segment<3>(kPosN);
  const Eigen::Vector3d v_B = x.segment<3>(kVelU);
  const Eigen::Vector3d w_B = x.segment<3>(kP);
  double lowest = kNoGroundClearance;
  double speed = 0.0;
  for (const Eigen::Vector3d& r_B : SkidPoints_B(p)) {
    const PointContact c = EvalPoint(p_WB_W + R_WB * r_B, terrain);
    if (c.has_ground && c.clearance < lowest) {
      lowest = c.clearance;
      speed = -c.normal_W.dot(R_WB * (v_B + w_B.cross(r_B)));
    }
  }
  return speed;
}

bool IsContactCrash(const ContactResult& c, const SkidParams& p, std::string* why) {
  char buf[160];
  if (c.max_penetration > p.max_penetration) {
    if (why) {
      std::snprintf(buf, sizeof(buf), "skid penetration %.3f m beyond max_penetration %.3f m", c.max_penetration,
                    p.max_penetration);
      *why = buf;
    }
    return true;
  }
  if (c.max_normal_speed > p.max_touchdown_speed) {
    if (why) {
      std::snprintf(buf, sizeof(buf), "touchdown at %.2f m/s into the ground beyond max_touchdown_speed %.2f m/s",
                    c.max_normal_speed, p.max_touchdown_speed);
      *why = buf;
    }
    return true;
  }
  return false;
}

void AddExternalWrench(const VehicleParams& vehicle, const Eigen::Vector3d& force_B, const Eigen::Vector3d& moment_B,
                       State* xdot) {
  Eigen::Matrix3d J;
  J << vehicle.ixx, 0.0, -vehicle.ixz, 0.0, vehicle.iyy, 0.0, -vehicle.ixz, 0.0, vehicle.izz;
  xdot->segment<3>(kVelU) += force_B / vehicle.mass;
  xdot->segment<3>(kP) += J.partialPivLu().solve(moment_B);
}

}  // namespace helisim::dynamics
