#pragma once
/// \file
/// Ground contact of the skid landing gear: the interface dynamics/ asks of the world (Terrain),
/// and a pure spring-damper-friction model of four skid contact points (SkidContact).
///
/// Frames: world W = local NED (z down), body B = FRD at the c.g. (see dynamics/state.h).
/// Pure and thread-safe as long as the Terrain given is: no I/O, no randomness, no globals.
///
/// Skid model, per contact point i at r_i = (x_i, y_i, skid_height) in B (x_i in {skid_x_front,
/// skid_x_rear}, y_i = +-skid_y), with p_i = p_W + R_WB r_i, the ground below it z_g(n_i, e_i) with
/// unit normal n (pointing up, n_z < 0), the point's velocity v_i = R_WB (v_B + w_B x r_i):
///   clearance     h_i = n . (p_i - s_i),   s_i = (n_i, e_i, z_g)   (signed, > 0 above the ground)
///   penetration   d_i = max(0, -h_i),  rate d_i' = -n . v_i
///   normal force  N_i = max(0, k d_i + c min(1, d_i/d_ramp) d_i')        (only compressive;
///                 the damping ramps in over d_ramp so the force is continuous at touchdown)
///   tangential    v_t = v_i - (n . v_i) n,
///   friction      F_t = -mu N_i tanh(|v_t|/v_reg) v_t/|v_t|               (smooth Coulomb; 0 at v_t = 0)
///   force on body F_i = N_i n + F_t (W), moment r_i x R_WB^T F_i (B, about the c.g.).
/// For a plane the clearance is exact; on curved terrain it uses the local tangent plane below
/// the point. The regularised friction holds the vehicle on a slope of angle theta < atan(mu)
/// only up to a creep speed v_reg atanh(tan(theta)/mu); its stiffness mu N / v_reg sets the
/// fastest eigenvalue a step size must resolve.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dynamics/param_spec.h"
#include "dynamics/state.h"
#include "dynamics/vehicle.h"

namespace helisim::dynamics {

/// What dynamics asks of the world: the terrain under a point.
class Terrain {
 public:
  virtual ~Terrain() = default;
  /// Height of the ground surface below/above horizontal point (north, east) (m, NED). On
  /// success writes the surface point's down coordinate z_ground_W (m, NED: the ground is at
  /// altitude -z_ground_W) and the unit surface normal normal_W (NED, pointing up: z < 0) and
  /// returns true; returns false (outputs untouched) if there is no ground there. Where surfaces
  /// overlap (a box on the terrain) the highest one counts. Both pointers must be non-null.
  virtual bool GroundBelow(double north, double east, double* z_ground_W, Eigen::Vector3d* normal_W) const = 0;
};

/// Flat horizontal ground at z = z0 (NED, m) everywhere; normal (0, 0, -1).
class FlatTerrain : public Terrain {
 public:
  explicit FlatTerrain(double z0 = 0.0) : z0_(z0) {}
  bool GroundBelow(double north, double east, double* z_ground_W, Eigen::Vector3d* normal_W) const override;

 private:
  double z0_;
};

/// An infinite tilted plane through point_W with unit normal normal_W (NED, m). The normal is
/// normalised and flipped to point up. Throws std::invalid_argument if it is zero or horizontal
/// (a vertical plane has no height).
class PlaneTerrain : public Terrain {
 public:
  PlaneTerrain(const Eigen::Vector3d& normal_W, const Eigen::Vector3d& point_W);
  bool GroundBelow(double north, double east, double* z_ground_W, Eigen::Vector3d* normal_W) const override;

 private:
  Eigen::Vector3d n_W_;
  Eigen::Vector3d p_W_;
};

/// Skid landing gear parameters. Defaults: X-Cell 60 class model helicopter (skid geometry
/// assumed from photographs of the class; stiffness chosen for about 5 mm static deflection).
struct SkidParams {
  double skid_x_front = 0.20;        ///< m, front contact points ahead of the c.g. (x_B)
  double skid_x_rear = -0.25;        ///< m, rear contact points (x_B, negative = behind the c.g.)
  double skid_y = 0.17;              ///< m, half track: contact points at y_B = +-skid_y
  double skid_height = 0.20;         ///< m, skid bottom below the c.g. (z_B); = VehicleParams::skid_height
  double stiffness = 4000.0;         ///< N/m, normal stiffness k per contact point
  double damping = 90.0;             ///< N s/m, normal damping c per contact point
  double damping_depth = 0.002;      ///< m, penetration d_ramp over which the damping ramps in
  double friction = 0.5;             ///< -, Coulomb friction coefficient mu (skid on grass/concrete)
  double friction_speed = 0.01;      ///< m/s, regularisation speed v_reg of the tanh friction
  double max_penetration = 0.05;     ///< m, penetration of any point beyond which it is a crash
  double max_touchdown_speed = 1.5;  ///< m/s, speed into the ground of a contacting point beyond
                                     ///< which it is a crash
};

/// Every scalar field of SkidParams with key, unit, range, source and meaning (keys = field names).
const std::vector<FieldSpec<SkidParams>>& SkidParamSpecs();

/// ValidateFields(p, SkidParamSpecs()) plus the cross-field constraint skid_x_front > skid_x_rear.
/// Empty string when valid, else "key = v. Violated constraint: ..." for the first violation.
std::string ValidateSkidParams(const SkidParams& p);

/// SkidParams with skid_height taken from the vehicle (the one place the vehicle file sets it).
SkidParams SkidParamsFor(const VehicleParams& vehicle, SkidParams base = SkidParams());

/// Sum of the four skid points' contact forces.
struct ContactResult {
  Eigen::Vector3d force_B = Eigen::Vector3d::Zero();   ///< N, total contact force, body axes
  Eigen::Vector3d moment_B = Eigen::Vector3d::Zero();  ///< N m, total moment about the c.g., body axes
  int points_in_contact = 0;                           ///< points with penetration > 0
  double max_penetration = 0.0;                        ///< m, largest penetration d_i (0 if none in contact)
  double max_normal_speed = 0.0;                       ///< m/s, largest speed into the ground d_i' among points in
                                                       ///< contact (0 if none, or all moving out)
};

/// Body-frame positions r_i of the four contact points, order: front-left, front-right,
/// rear-left, rear-right (FRD, m).
std::array<Eigen::Vector3d, 4> SkidPoints_B(const SkidParams& p);

/// The skid contact wrench at state x (equations in the file comment). Uses x's position,
/// attitude (normalised here), body velocity and body rate only. Points without ground below
/// them contribute nothing.
ContactResult SkidContact(const State& x, const SkidParams& p, const Terrain& terrain);

/// Clearance returned by LowestSkidClearance when no point has ground below it (m).
constexpr double kNoGroundClearance = 1.0e6;

/// Signed clearance of the lowest skid point above the ground, min_i h_i (m; < 0 when
/// penetrating): a continuous root function for touchdown (it crosses zero when the first point
/// touches). kNoGroundClearance if no point has ground below it.
double LowestSkidClearance(const State& x, const SkidParams& p, const Terrain& terrain);

/// Speed into the ground of the lowest skid point (m/s; > 0 moving toward the ground), -n . v_i:
/// the touchdown speed when evaluated at the touchdown root of LowestSkidClearance (where no
/// point is yet in contact, so ContactResult::max_normal_speed is still 0). 0 if no ground.
double TouchdownSpeed(const State& x, const SkidParams& p, const Terrain& terrain);

/// True if the contact is a crash: max_penetration > p.max_penetration or max_normal_speed >
/// p.max_touchdown_speed. Writes a one-line reason into `why` (may be null) when true.
bool IsContactCrash(const ContactResult& c, const SkidParams& p, std::string* why);

/// Adds an external wrench (force and moment in B, about the c.g.) to a state derivative
/// computed by Derivatives(): v_B' += F/m, w_B' += J^-1 M with J as in VehicleParams. Exact,
/// since the rigid-body equations are linear in F and M.
void AddExternalWrench(const VehicleParams& vehicle, const Eigen::Vector3d& force_B, const Eigen::Vector3d& moment_B,
                       State* xdot);

}  // namespace helisim::dynamics
