#pragma once
/// \file
/// The X-Cell 60 SE model helicopter as one pure function xdot = f(t, x, u, wind, params), in the
/// form of Gavrilets, Mettler & Feron, "Nonlinear model for a small-size acrobatic helicopter",
/// AIAA GNC 2001 (reprinted as Gavrilets, "Dynamic Model for a Miniature Aerobatic Helicopter",
/// Handbook of Unmanned Aerial Vehicles, Springer 2015, ch. 15). Parameter values and their
/// sources: see VehicleParams and VehicleParamSpecs(); the model equations: see Derivatives().
///
/// Frames: world W = local NED, body B = FRD at the c.g. (see dynamics/state.h).
///
/// Sign conventions (all angles in rad):
///
/// | input / state | positive means                                                                  |
/// |---------------|---------------------------------------------------------------------------------|
/// | col           | more main-rotor blade pitch, more thrust (thrust acts along -z_B, i.e. up)      |
/// | lat           | b1 grows: tip-path plane tilts right, +Y force, +L: rolls right (p > 0)         |
/// | lon           | a1 grows: tip-path plane tilts aft, -X force, +M: pitches nose up (q > 0)       |
/// | ped           | more tail-rotor pitch, more tail thrust; the tail thrust pushes the tail to the |
/// |               | left (-y_B), so +ped yaws the nose right (r > 0)                                |
/// | a1            | longitudinal flapping, + = disc tilted aft: X_mr = -T a1, M_mr = (K_beta+T h) a1 |
/// | b1            | lateral flapping, + = disc tilted right: Y_mr = T b1, L_mr = (K_beta + T h) b1  |
/// | Omega         | main rotor speed; the rotor turns clockwise seen from above (along +z_B), so   |
/// |               | the engine reaction yaws the fuselage nose left (N = -Q_e)                     |
///
/// Pure and thread-safe: no I/O, no randomness, no mutable globals.

#include <vector>

#include <Eigen/Core>

#include "dynamics/param_spec.h"
#include "dynamics/state.h"

namespace helisim::dynamics {

/// Physical parameters of the vehicle. Every in-class default is the X-Cell 60 SE value; the
/// source of each one (and whether it was verified against the Handbook chapter's Table 15.1) is
/// in VehicleParamSpecs(). Lengths of the tail components are distances from the c.g.
struct VehicleParams {
  // --- rigid body ---
  double mass = 8.2;  ///< kg, total mass
  double ixx = 0.18;  ///< kg m^2, roll inertia about the c.g.
  double iyy = 0.34;  ///< kg m^2, pitch inertia
  double izz = 0.28;  ///< kg m^2, yaw inertia
  double ixz = 0.0;   ///< kg m^2, product of inertia (J = [ixx 0 -ixz; 0 iyy 0; -ixz 0 izz])

  // --- main rotor ---
  double mr_radius = 0.775;         ///< m, main rotor radius R
  double mr_chord = 0.058;          ///< m, blade chord c
  double mr_blades = 2.0;           ///< -, number of blades (solidity sigma = n c / (pi R))
  double mr_lift_slope = 5.5;       ///< 1/rad, blade lift-curve slope a
  double mr_cd0 = 0.024;            ///< -, blade profile drag coefficient C_D0
  double mr_ct_max = 0.0055;        ///< -, thrust coefficient limit |C_T| <= C_T,max
  double mr_hub_stiffness = 54.0;   ///< N m/rad, effective hub torsional stiffness K_beta
  double mr_hub_height = 0.235;     ///< m, hub height above the c.g. h_mr
  double omega_nom = 167.0;         ///< rad/s, nominal rotor speed (governor set point)
  double mr_b_dlat = 4.2;           ///< rad/rad, lateral cyclic to b1 gain at omega_nom
  double mr_a_dlon = 4.2;           ///< rad/rad, longitudinal cyclic to a1 gain at omega_nom
  double mr_lock_fb = 0.8;          ///< -, stabilizer-bar Lock number gamma_fb (tau_e = 16/(gamma_fb Omega))
  double mr_k_mu = 0.2;             ///< -, scaling of the flapping response to speed K_mu
  double mr_wake_efficiency = 0.9;  ///< -, wake efficiency eta_w in the inflow equation
  double wake_k_lambda = 1.5;       ///< -, wake intensity on the tail surfaces (fully developed wake = 2)
  double wake_edge_width = 0.1;     ///< m, width of the smooth wake-boundary transition
  double rotor_inertia = 0.095;     ///< kg m^2, rotating inertia of the drive train at the rotor shaft

  // --- tail rotor (its hub is tr_arm behind and tr_height above the c.g.) ---
  double tr_radius = 0.13;          ///< m
  double tr_chord = 0.029;          ///< m
  double tr_blades = 2.0;           ///< -
  double tr_lift_slope = 5.0;       ///< 1/rad
  double tr_cd0 = 0.024;            ///< -
  double tr_ct_max = 0.05;          ///< -
  double tr_wake_efficiency = 1.0;  ///< -, eta_w of the tail rotor inflow equation
  double tr_gear_ratio = 4.66;      ///< -, tail rotor speed / main rotor speed n_tr
  double tr_arm = 0.91;             ///< m, tail rotor hub behind the c.g. l_tr
  double tr_height = 0.08;          ///< m, tail rotor hub above the c.g. h_tr
  double tr_pedal_offset = 0.1;     ///< rad, tail blade pitch = ped + offset

  // --- vertical fin (at the tail rotor position) and horizontal stabilizer ---
  double fin_area = 0.012;      ///< m^2
  double fin_lift_slope = 2.0;  ///< 1/rad
  double fin_tr_wash = 0.2;     ///< -, fraction of the fin in the tail-rotor wash epsilon_vf
  double ht_area = 0.01;        ///< m^2
  double ht_lift_slope = 3.0;   ///< 1/rad
  double ht_arm = 0.71;         ///< m, stabilizer behind the c.g. l_ht
  double ht_height = 0.0;       ///< m, stabilizer above the c.g.

  // --- fuselage ---
  double fus_area_x = 0.10;  ///< m^2, frontal drag area S_x
  double fus_area_y = 0.22;  ///< m^2, side drag area S_y
  double fus_area_z = 0.15;  ///< m^2, vertical drag area S_z

  // --- engine and governor ---
  double eng_p_max = 2000.0;    ///< W, power at full throttle
  double eng_p_idle = 0.0;      ///< W, power at zero throttle
  double eng_gear_ratio = 9.0;  ///< -, engine shaft speed / main rotor speed (for the aux output)
  double gov_kp = 0.01;         ///< s/rad, proportional gain on (omega_nom - Omega)
  double gov_ki = 0.02;         ///< 1/rad, integral gain on the integrated speed error
  double gov_ff0 = 0.39;        ///< -, throttle feedforward at zero collective
  double gov_ff_col = 1.91;     ///< 1/rad, throttle feedforward slope in collective

  // --- control limits (rad) ---
  double col_min = -0.183;
  double col_max = 0.183;
  double lat_max = 0.096;  ///< |lat| <= lat_max
  double lon_max = 0.096;  ///< |lon| <= lon_max
  double ped_min = -0.38;
  double ped_max = 0.38;

  // --- geometry for the simulator ---
  double skid_height = 0.20;  ///< m, c.g. height above the skid bottom (used by sim for ground impact)
};

/// Every scalar field of VehicleParams with key, unit, physical range, source and meaning.
/// Keys equal the field names. The table is a function-local constant.
const std::vector<FieldSpec<VehicleParams>>& VehicleParamSpecs();

/// Environment of the vehicle. `aerodynamics = false` turns off every aerodynamic and rotor
/// force and moment, the engine torque and the rotor-speed and governor dynamics (Omega' = 0,
/// gov_int' = 0), leaving a free rigid body under gravity (flapping still follows its ODE but
/// produces no force).
struct Environment {
  double gravity = 9.80665;    ///< m/s^2
  double air_density = 1.225;  ///< kg/m^3
  bool aerodynamics = true;
};

/// Gain (1/s) of the norm-restoring term k (1 - |q|^2) q added to the quaternion kinematics. It
/// vanishes on the unit sphere, so it changes neither the exact solution nor the rotation.
constexpr double kQuaternionNormGain = 1.0;

/// Clamps each control to [min, max] of the vehicle's limits (lat, lon: [-max, max]).
Controls Saturate(const Controls& u, const VehicleParams& p);

/// Everything a sensor model or a test needs besides the state derivative.
struct AuxOutputs {
  double thrust_mr = 0.0;                              ///< N, main rotor thrust T (along -z of the tip-path plane)
  double thrust_tr = 0.0;                              ///< N, tail rotor thrust (force on the vehicle along -y_B)
  double torque_mr = 0.0;                              ///< N m, aerodynamic torque at the main rotor shaft Q_mr
  double torque_tr = 0.0;                              ///< N m, aerodynamic torque at the tail rotor shaft Q_tr
  double inflow_ratio = 0.0;                           ///< -, main rotor induced inflow ratio lambda0
  double induced_velocity = 0.0;                       ///< m/s, v_i = lambda0 Omega R
  double power_engine = 0.0;                           ///< W, engine power
  double throttle = 0.0;                               ///< -, in [0, 1]
  Eigen::Vector3d force_B = Eigen::Vector3d::Zero();   ///< N, total external force incl. gravity
  Eigen::Vector3d moment_B = Eigen::Vector3d::Zero();  ///< N m, total external moment about the c.g.
  Eigen::Vector3d specific_force_B = Eigen::Vector3d::Zero();  ///< m/s^2, (force_B - m g_B)/m
  Eigen::Vector3d v_air_B = Eigen::Vector3d::Zero();           ///< m/s, air-relative velocity
};

/// xdot = f(t, x, u, wind, params): the whole model. Pure, thread-safe; `u` is saturated inside.
/// `t` is unused (the model is time-invariant); it is part of the signature for integrators.
///
/// Rigid body (v_B = v_WB_B, w = w_WB_B, R = R_WB from q normalised, J as in VehicleParams):
///   p_W' = R v_B,   v_B' = F_B/m + R^T g_W - w x v_B,   J w' = M_B - w x J w,
///   q' = 0.5 q (x) [0, w] + k (1 - |q|^2) q.
/// Air: v_air = v_B - R^T wind.v_W; the turbulence rates wind.w_B enter as relative rates
/// w - wind.w_B in the velocities of the tail surfaces and tail rotor (not in the flapping).
/// Main rotor (mu = |(u_a, v_a)|/(Omega R), mu_z = w_a/(Omega R), sigma = n c/(pi R)):
///   C_T = (a sigma/2) [theta0 (1/3 + mu^2/2) + (mu_z - lambda0)/2], |C_T| <= C_T,max,
///   lambda0 = C_T / (2 eta_w sqrt(mu^2 + (lambda0 - mu_z)^2)) solved by safeguarded Newton,
///   T = C_T rho pi R^2 (Omega R)^2,  C_Q = C_T (lambda0 - mu_z) + (C_D0 sigma/8)(1 + 7 mu^2/3),
///   Q_mr = C_Q rho pi R^2 (Omega R)^2 R.
/// Flapping (tau_e = 16/(gamma_fb Omega), gains scaled by (Omega/omega_nom)^2):
///   a1' = -q - a1/tau_e + (A_lon lon + (da1/dmu u_a + da1/dmu_z w_a)/(Omega R))/tau_e
///   b1' = -p - b1/tau_e + (B_lat lat - db1/dmu_v v_a/(Omega R))/tau_e
///   da1/dmu = db1/dmu_v = 2 K_mu (4 col/3 - lambda0),
///   da1/dmu_z = K_mu 16 mu_x|mu_x| / ((1 - mu^2/2)(8 |mu_x| + a sigma)).
/// Main rotor forces/moments at the hub (0, 0, -h_mr): X = -T a1, Y = T b1, Z = -T,
///   L = (K_beta + T h_mr) b1, M = (K_beta + T h_mr) a1; yaw from the drive train
///   N = -Q_e + n_tr Q_tr (engine reaction, tail-drive gearbox reaction; = -Q_mr in steady state).
/// Tail rotor at (-l_tr, 0, -h_tr): same momentum theory with theta = ped + offset, in-plane
///   speed |(u_tr, w_tr)|, axial mu_z = v_tr/(Omega_tr R_tr); force Y_tr = -T_tr, so
///   L = Y_tr h_tr, N = -Y_tr l_tr.
/// Fin (at the tail rotor) and stabilizer: F = -0.5 rho S (C_La V_inplane + |v_n|) v_n with
///   |F| <= 0.5 rho S (V_inplane^2 + v_n^2) (stall limit); v_n includes the main rotor wake
///   (K_lambda v_i) where the point is in the skewed wake, and the tail rotor wash on the fin.
/// Fuselage: F_i = -0.5 rho S_i v_i' |v'| with v' = v_air - (0, 0, f v_i), f = wake immersion.
/// Engine/governor: throttle = sat(ff0 + ff_col col + Kp (omega_nom - Omega) + Ki gov_int),
///   Q_e = (P_idle + (P_max - P_idle) throttle)/Omega, gov_int' = omega_nom - Omega (held while
///   the throttle saturates in the same direction),
///   Omega' = -r' + (Q_e - Q_mr - n_tr Q_tr)/I_rot (rotor turns along +z_B).
///
/// \param xdot  output, must not be null; \param aux  optional outputs (may be null).
void Derivatives(double t, const State& x, const Controls& u, const Wind& wind, const VehicleParams& p,
                 const Environment& env, State* xdot, AuxOutputs* aux = nullptr);

/// Result of the rotor inflow solve (exposed for tests).
struct InflowSolution {
  double lambda0 = 0.0;  ///< induced inflow ratio
  double ct = 0.0;       ///< thrust coefficient (clipped)
  int iterations = 0;    ///< Newton/bisection iterations used
  bool converged = false;
};

/// Solves lambda0 = C_T(lambda0) / (2 eta sqrt(mu^2 + (lambda0 - mu_z)^2)) with
/// C_T = (a sigma/2)[theta0 (1/3 + mu^2/2) + (mu_z - lambda0)/2] clipped to [-ct_max, ct_max].
/// Newton with a guaranteed bracket and bisection fallback; at most 60 iterations, converges to
/// |d lambda| <= 1e-15 (1 + |lambda|). `a_sigma` = lift slope x solidity.
InflowSolution SolveInflow(double theta0, double mu, double mu_z, double a_sigma, double eta, double ct_max);

}  // namespace helisim::dynamics
