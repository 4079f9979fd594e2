#include "dynamics/vehicle.h"

#include <algorithm>
#include <cmath>

namespace helisim::dynamics {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Sources, in one place so that the table below stays readable.
constexpr const char* kSrcTable = "Gavrilets 2001 / Handbook Tab. 15.1 (verified in the chapter)";
constexpr const char* kSrcImpl = "Gavrilets 2001 X-Cell 60 SE (seen in two or more public implementations)";
constexpr const char* kSrcBoth = "Gavrilets 2001 / Handbook Tab. 15.1 and public implementations";
constexpr const char* kSrcAssumed = "assumed (not in the sources)";

double Clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

// Smooth immersion (0..1) of a point in the main rotor wake. The wake is the rotor disc
// translated down and convected by the air: at depth `depth` below the disc, reached after
// depth / wake_down_speed seconds, its centre has moved by -(u_a, v_a) times that time relative to
// the hub. (x_H, y_H) is the point's horizontal position relative to the hub. C1 smoothstep over
// a band of width `edge` centred on the wake boundary. `inv_down` = 1 / wake_down_speed, <= 0 when
// the wake does not go down (then nothing is immersed).
double WakeImmersion(double x_H, double y_H, double depth, double u_a, double v_a, double inv_down, double radius,
                     double edge) {
  if (depth <= 0.0 || inv_down <= 0.0) return 0.0;
  const double k = depth * inv_down;
  const double dx = x_H + k * u_a;
  const double dy = y_H + k * v_a;
  const double dist2 = dx * dx + dy * dy;
  const double outer = radius + 0.5 * edge, inner = radius - 0.5 * edge;
  if (dist2 >= outer * outer) return 0.0;
  if (inner > 0.0 && dist2 <= inner * inner) return 1.0;
  const double s = Clamp((outer - std::sqrt(dist2)) / edge, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

// Normal force of a lifting surface: lift plus cross-flow drag, limited to the force at a normal
// force coefficient of 1 on the total dynamic pressure (stall). v_inplane >= 0.
double SurfaceForce(double rho, double area, double lift_slope, double v_inplane, double v_n) {
  const double f = -0.5 * rho * area * (lift_slope * v_inplane + std::abs(v_n)) * v_n;
  const double lim = 0.5 * rho * area * (v_inplane * v_inplane + v_n * v_n);
  return Clamp(f, -lim, lim);
}

struct RotorOut {
  double thrust;   // N
  double torque;   // N m
  double lambda0;  // -
  double v_i;      // m/s
};

// Momentum-theory rotor (Gavrilets form) for blade pitch theta0 and hub-frame velocity ratios.
RotorOut Rotor(double theta0, double mu, double mu_z, double radius, double sigma, double lift_slope, double cd0,
               double ct_max, double eta, double v_tip, double rho) {
  const InflowSolution s = SolveInflow(theta0, mu, mu_z, lift_slope * sigma, eta, ct_max);
  const double q_area = rho * kPi * radius * radius * v_tip * v_tip;  // N
  const double cq = s.ct * (s.lambda0 - mu_z) + cd0 * sigma / 8.0 * (1.0 + 7.0 / 3.0 * mu * mu);
  return RotorOut{s.ct * q_area, cq * q_area * radius, s.lambda0, s.lambda0 * v_tip};
}

}  // namespace

const std::vector<FieldSpec<VehicleParams>>& VehicleParamSpecs() {
  using P = VehicleParams;
  static const std::vector<FieldSpec<P>> specs = {
      {"mass", &P::mass, "kg", 0.1, 1000.0, kSrcImpl, "total mass"},
      {"ixx", &P::ixx, "kg m^2", 1e-4, 1000.0, kSrcImpl, "roll moment of inertia about the c.g."},
      {"iyy", &P::iyy, "kg m^2", 1e-4, 1000.0, kSrcImpl, "pitch moment of inertia"},
      {"izz", &P::izz, "kg m^2", 1e-4, 1000.0, kSrcImpl, "yaw moment of inertia"},
      {"ixz", &P::ixz, "kg m^2", -100.0, 100.0, kSrcAssumed,
       "product of inertia (0: not given by Gavrilets); must keep J positive definite"},
      {"mr_radius", &P::mr_radius, "m", 0.05, 10.0, kSrcImpl, "main rotor radius R"},
      {"mr_chord", &P::mr_chord, "m", 0.005, 1.0, kSrcTable, "main rotor blade chord"},
      {"mr_blades", &P::mr_blades, "-", 1.0, 8.0, "Handbook Tab. 15.1 (implied by sigma = 2c/(pi R))",
       "number of main rotor blades"},
      {"mr_lift_slope", &P::mr_lift_slope, "1/rad", 1.0, 7.0, kSrcImpl, "main rotor blade lift-curve slope a"},
      {"mr_cd0", &P::mr_cd0, "-", 0.0, 0.2, kSrcTable, "main rotor blade profile drag C_D0"},
      {"mr_ct_max", &P::mr_ct_max, "-", 1e-4, 0.05, kSrcTable,
       "main rotor thrust coefficient limit (2.65 m g at omega_nom)"},
      {"mr_hub_stiffness", &P::mr_hub_stiffness, "N m/rad", 0.0, 1e4, kSrcTable,
       "effective hub torsional stiffness K_beta"},
      {"mr_hub_height", &P::mr_hub_height, "m", 0.0, 3.0, kSrcImpl, "hub height above the c.g."},
      {"omega_nom", &P::omega_nom, "rad/s", 10.0, 1000.0, kSrcImpl,
       "nominal main rotor speed (1595 rpm), governor set point"},
      {"mr_b_dlat", &P::mr_b_dlat, "rad/rad", 0.0, 20.0, kSrcImpl,
       "lateral cyclic to b1 gain B_dlat at omega_nom (scales with (Omega/omega_nom)^2)"},
      {"mr_a_dlon", &P::mr_a_dlon, "rad/rad", 0.0, 20.0, kSrcImpl,
       "longitudinal cyclic to a1 gain A_dlon at omega_nom (scales with (Omega/omega_nom)^2)"},
      {"mr_lock_fb", &P::mr_lock_fb, "-", 0.05, 20.0, kSrcImpl,
       "stabilizer-bar Lock number gamma_fb; tau_e = 16/(gamma_fb Omega) = 0.12 s"},
      {"mr_k_mu", &P::mr_k_mu, "-", 0.0, 2.0, kSrcImpl, "scaling of the flapping response to speed K_mu"},
      {"mr_wake_efficiency", &P::mr_wake_efficiency, "-", 0.3, 1.5, kSrcImpl,
       "main rotor wake efficiency eta_w (v_i = 4.4 m/s in hover)"},
      {"wake_k_lambda", &P::wake_k_lambda, "-", 0.0, 2.0, kSrcTable,
       "main rotor wake intensity factor K_lambda at the tail surfaces"},
      {"wake_edge_width", &P::wake_edge_width, "m", 1e-3, 1.0, kSrcAssumed,
       "width of the smooth transition at the main rotor wake boundary"},
      {"rotor_inertia", &P::rotor_inertia, "kg m^2", 1e-4, 100.0,
       "Handbook ch. 15 (estimate 2.5 x I_beta = 2.5 x 0.038)",
       "rotating inertia of the rotor and drive train at the main shaft"},
      {"tr_radius", &P::tr_radius, "m", 0.01, 3.0, kSrcImpl, "tail rotor radius"},
      {"tr_chord", &P::tr_chord, "m", 0.002, 0.5, kSrcTable, "tail rotor blade chord"},
      {"tr_blades", &P::tr_blades, "-", 1.0, 8.0, kSrcAssumed, "number of tail rotor blades"},
      {"tr_lift_slope", &P::tr_lift_slope, "1/rad", 1.0, 7.0, kSrcTable, "tail rotor blade lift-curve slope"},
      {"tr_cd0", &P::tr_cd0, "-", 0.0, 0.2, kSrcBoth, "tail rotor blade profile drag"},
      {"tr_ct_max", &P::tr_ct_max, "-", 1e-4, 0.2, kSrcTable, "tail rotor thrust coefficient limit"},
      {"tr_wake_efficiency", &P::tr_wake_efficiency, "-", 0.3, 1.5, kSrcAssumed,
       "tail rotor wake efficiency (ideal momentum theory)"},
      {"tr_gear_ratio", &P::tr_gear_ratio, "-", 0.5, 20.0, kSrcImpl, "tail rotor / main rotor speed ratio n_tr"},
      {"tr_arm", &P::tr_arm, "m", 0.05, 20.0, kSrcImpl, "tail rotor hub distance behind the c.g."},
      {"tr_height", &P::tr_height, "m", -2.0, 3.0, kSrcImpl, "tail rotor hub height above the c.g."},
      {"tr_pedal_offset", &P::tr_pedal_offset, "rad", -0.5, 0.5, kSrcTable,
       "tail blade pitch = pedal command + offset"},
      {"fin_area", &P::fin_area, "m^2", 0.0, 10.0, kSrcImpl,
       "vertical fin area (fin placed at the tail rotor hub, as Gavrilets)"},
      {"fin_lift_slope", &P::fin_lift_slope, "1/rad", 0.0, 7.0, kSrcTable, "fin lift-curve slope"},
      {"fin_tr_wash", &P::fin_tr_wash, "-", 0.0, 1.0, kSrcTable, "fraction of the fin in the tail rotor wash"},
      {"ht_area", &P::ht_area, "m^2", 0.0, 10.0, kSrcImpl, "horizontal stabilizer area"},
      {"ht_lift_slope", &P::ht_lift_slope, "1/rad", 0.0, 7.0, kSrcTable, "horizontal stabilizer lift-curve slope"},
      {"ht_arm", &P::ht_arm, "m", 0.0, 20.0, kSrcImpl, "stabilizer distance behind the c.g."},
      {"ht_height", &P::ht_height, "m", -2.0, 3.0, kSrcAssumed,
       "stabilizer height above the c.g. (sets its depth in the rotor wake)"},
      {"fus_area_x", &P::fus_area_x, "m^2", 0.0, 50.0, kSrcImpl, "fuselage frontal drag area"},
      {"fus_area_y", &P::fus_area_y, "m^2", 0.0, 50.0, kSrcImpl, "fuselage side drag area"},
      {"fus_area_z", &P::fus_area_z, "m^2", 0.0, 50.0, kSrcImpl, "fuselage vertical drag area"},
      {"eng_p_max", &P::eng_p_max, "W", 1.0, 1e6, kSrcImpl, "engine power at full throttle"},
      {"eng_p_idle", &P::eng_p_idle, "W", 0.0, 1e6, kSrcImpl, "engine power at zero throttle"},
      {"eng_gear_ratio", &P::eng_gear_ratio, "-", 1.0, 50.0, kSrcTable, "engine shaft / main rotor speed ratio"},
      {"gov_kp", &P::gov_kp, "s/rad", 0.0, 10.0, kSrcImpl, "governor proportional gain"},
      {"gov_ki", &P::gov_ki, "1/rad", 0.0, 10.0, kSrcImpl, "governor integral gain"},
      {"gov_ff0", &P::gov_ff0, "-", 0.0, 1.0, "derived here: throttle for zero-collective power at omega_nom",
       "throttle feedforward at zero collective"},
      {"gov_ff_col", &P::gov_ff_col, "1/rad", -20.0, 20.0,
       "derived here: hover trim throttle minus gov_ff0, over hover collective",
       "throttle feedforward slope in collective"},
      {"col_min", &P::col_min, "rad", -0.5, 0.5, "Handbook Tab. 15.1 (limit 0.183 rad; symmetric range assumed)",
       "collective lower limit"},
      {"col_max", &P::col_max, "rad", -0.5, 0.5, kSrcTable, "collective upper limit"},
      {"lat_max", &P::lat_max, "rad", 0.0, 0.5, kSrcTable, "lateral cyclic limit |lat|"},
      {"lon_max", &P::lon_max, "rad", 0.0, 0.5, kSrcTable, "longitudinal cyclic limit |lon|"},
      {"ped_min", &P::ped_min, "rad", -1.0, 1.0, "Handbook Tab. 15.1 (limit 0.38 rad; symmetric range assumed)",
       "pedal lower limit"},
      {"ped_max", &P::ped_max, "rad", -1.0, 1.0, kSrcTable, "pedal upper limit"},
      {"skid_height", &P::skid_height, "m", 0.0, 5.0, "estimate (X-Cell 60 proportions; not in the sources)",
       "c.g. height above the skid bottom"},
  };
  return specs;
}

Controls Saturate(const Controls& u, const VehicleParams& p) {
  Controls s;
  s.col = Clamp(u.col, p.col_min, p.col_max);
  s.lat = Clamp(u.lat, -p.lat_max, p.lat_max);
  s.lon = Clamp(u.lon, -p.lon_max, p.lon_max);
  s.ped = Clamp(u.ped, p.ped_min, p.ped_max);
  return s;
}

InflowSolution SolveInflow(double theta0, double mu, double mu_z, double a_sigma, double eta, double ct_max) {
  // C_T(lambda) = c0 - c1 lambda (then clipped); F(lambda) = 2 eta lambda S - C_T = 0.
  const double c0 = 0.5 * a_sigma * (theta0 * (1.0 / 3.0 + 0.5 * mu * mu) + 0.5 * mu_z);
  const double c1 = 0.25 * a_sigma;
  const double two_eta = 2.0 * eta;
  const double mu2 = mu * mu;
  auto ct_of = [&](double l) { return Clamp(c0 - c1 * l, -ct_max, ct_max); };

  // Bracket: |C_T| <= ct_max gives F(lo) <= 0 <= F(hi).
  const double lh = std::sqrt(ct_max / two_eta);
  double lo = std::min(mu_z, 0.0) - lh - 1e-12;
  double hi = std::max(mu_z, 0.0) + lh + 1e-12;

  // Initial guess: exact solution of 2 eta lambda S0 + c1 lambda = c0 with S frozen at S0, the
  // value at the hover-like estimate lambda_h (root of 2 eta lambda |lambda| + c1 lambda = c0).
  double l;
  {
    const double lam_h = std::copysign((std::sqrt(c1 * c1 + 4.0 * two_eta * std::abs(c0)) - c1) / (2.0 * two_eta), c0);
    const double d = lam_h - mu_z;
    const double s0 = std::sqrt(mu2 + d * d);
    l = c0 / (two_eta * s0 + c1);
    if (std::abs(c0 - c1 * l) > ct_max && s0 > 0.0) l = std::copysign(ct_max, c0) / (two_eta * s0);
    l = Clamp(l, lo, hi);
  }

  InflowSolution out;
  for (int it = 1; it <= 60; ++it) {
    out.iterations = it;
    double ct = c0 - c1 * l;
    double dct = -c1;
    if (ct > ct_max) {
      ct = ct_max;
      dct = 0.0;
    } else if (ct < -ct_max) {
      ct = -ct_max;
      dct = 0.0;
    }
    const double d = l - mu_z;
    const double s = std::sqrt(mu2 + d * d);
    const double f = two_eta * l * s - ct;
    if (f == 0.0) {
      out.converged = true;
      break;
    }
    if (f < 0.0) {
      lo = l;
    } else {
      hi = l;
    }
    const double df = two_eta * (s + (s > 0.0 ? l * d / s : 0.0)) - dct;
    const double tol = 1e-15 * (1.0 + std::abs(l));
    if (df > 0.0) {
      const double step = -f / df;
      // quadratic convergence: after a step of relative size 1e-10 the error is ~1e-20
      if (std::abs(step) <= 1e-10 * std::abs(l) + tol) {  // checked before the bracket test
        l += step;
        out.converged = true;
        break;
      }
      const double ln = l + step;
      l = (ln > lo && ln < hi) ? ln : 0.5 * (lo + hi);  // Newton left the bracket: bisect
    } else {
      l = 0.5 * (lo + hi);
    }
    if (hi - lo <= tol) {
      out.converged = true;
      break;
    }
  }
  out.lambda0 = l;
  out.ct = ct_of(l);
  return out;
}

void Derivatives(double /*t*/, const State& x, const Controls& u_in, const Wind& wind, const VehicleParams& p,
                 const Environment& env, State* xdot, AuxOutputs* aux) {
  const Controls u = Saturate(u_in, p);

  // attitude (rotation from the normalised quaternion)
  const double qw = x[kQw], qx = x[kQx], qy = x[kQy], qz = x[kQz];
  const double qn2 = qw * qw + qx * qx + qy * qy + qz * qz;
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();
  if (qn2 > 0.0) {
    const double s = 1.0 / std::sqrt(qn2);
    R_WB = Eigen::Quaterniond(qw * s, qx * s, qy * s, qz * s).toRotationMatrix();
  }
  const Eigen::Matrix3d R_BW = R_WB.transpose();

  const Eigen::Vector3d v_B(x[kVelU], x[kVelV], x[kVelW]);
  const Eigen::Vector3d w_B(x[kP], x[kQ], x[kR]);
  const double a1 = x[kA1], b1 = x[kB1], omega = x[kOmega], gov_int = x[kGovInt];
  const Eigen::Vector3d g_B = R_BW * Eigen::Vector3d(0.0, 0.0, env.gravity);
  const Eigen::Vector3d v_air = v_B - R_BW * wind.v_W;
  const double rho = env.air_density;

  // guards keep the model finite for a stopped rotor (valid range: Omega well above 1 rad/s)
  const double omega_eff = std::max(omega, 1.0);
  const double tau_e = 16.0 / (p.mr_lock_fb * omega_eff);
  const double gain_scale = (omega / p.omega_nom) * (omega / p.omega_nom);

  Eigen::Vector3d F = Eigen::Vector3d::Zero();  // aerodynamic + rotor force (N), body axes
  Eigen::Vector3d M = Eigen::Vector3d::Zero();  // moment about the c.g. (N m)
  double a1dot, b1dot, omega_drive = 0.0, gov_dot = 0.0;
  RotorOut mr{0.0, 0.0, 0.0, 0.0}, tr{0.0, 0.0, 0.0, 0.0};
  double throttle = 0.0, power = 0.0;

  if (env.aerodynamics) {
    // main rotor
    const double R = p.mr_radius;
    const double v_tip = omega_eff * R;
    const double sigma = p.mr_blades * p.mr_chord / (kPi * R);
    const double inv_tip = 1.0 / v_tip;
    const double mu_x = v_air.x() * inv_tip, mu_y = v_air.y() * inv_tip, mu_z = v_air.z() * inv_tip;
    const double mu2 = mu_x * mu_x + mu_y * mu_y;
    const double mu = std::sqrt(mu2);
    mr = Rotor(u.col, mu, mu_z, R, sigma, p.mr_lift_slope, p.mr_cd0, p.mr_ct_max, p.mr_wake_efficiency, v_tip, rho);
    const double T = mr.thrust;

    // flapping with stabilizer bar
    const double a_sigma = p.mr_lift_slope * sigma;
    const double da1_dmu = 2.0 * p.mr_k_mu * (4.0 / 3.0 * u.col - mr.lambda0);
    const double da1_dmuz =
        p.mr_k_mu * 16.0 * mu_x * std::abs(mu_x) / (std::max(1.0 - 0.5 * mu2, 0.5) * (8.0 * std::abs(mu_x) + a_sigma));
    a1dot = -w_B.y() - a1 / tau_e + (p.mr_a_dlon * gain_scale * u.lon + da1_dmu * mu_x + da1_dmuz * mu_z) / tau_e;
    b1dot = -w_B.x() - b1 / tau_e + (p.mr_b_dlat * gain_scale * u.lat - da1_dmu * mu_y) / tau_e;

    // rotor forces at the hub and hub spring
    const double k_hub = p.mr_hub_stiffness + T * p.mr_hub_height;
    F += Eigen::Vector3d(-T * a1, T * b1, -T);
    M += Eigen::Vector3d(k_hub * b1, k_hub * a1, 0.0);

    // main rotor wake geometry
    const double v_i = mr.v_i;
    const double wake_down = v_i - v_air.z();
    const double inv_down = wake_down > 1e-3 ? 1.0 / wake_down : 0.0;
    const Eigen::Vector3d w_rel = w_B - wind.w_B;

    // tail rotor at r_tr, in the main rotor wake when the skewed wake reaches it
    const Eigen::Vector3d r_tr(-p.tr_arm, 0.0, -p.tr_height);
    Eigen::Vector3d v_tr = v_air + w_rel.cross(r_tr);
    const double f_tr = WakeImmersion(-p.tr_arm, 0.0, p.mr_hub_height - p.tr_height, v_air.x(), v_air.y(), inv_down, R,
                                      p.wake_edge_width);
    v_tr.z() -= p.wake_k_lambda * f_tr * v_i;
    const double v_tip_tr = p.tr_gear_ratio * omega_eff * p.tr_radius;
    const double sigma_tr = p.tr_blades * p.tr_chord / (kPi * p.tr_radius);
    const double v_inplane_tr = std::sqrt(v_tr.x() * v_tr.x() + v_tr.z() * v_tr.z());
    tr = Rotor(u.ped + p.tr_pedal_offset, v_inplane_tr / v_tip_tr, v_tr.y() / v_tip_tr, p.tr_radius, sigma_tr,
               p.tr_lift_slope, p.tr_cd0, p.tr_ct_max, p.tr_wake_efficiency, v_tip_tr, rho);

    // vertical fin at the tail rotor, partly in its wash (blown towards +y)
    const double y_vf =
        SurfaceForce(rho, p.fin_area, p.fin_lift_slope, v_inplane_tr, v_tr.y() - p.fin_tr_wash * tr.v_i);
    const Eigen::Vector3d F_tail(0.0, -tr.thrust + y_vf, 0.0);
    F += F_tail;
    M += r_tr.cross(F_tail);

    // horizontal stabilizer
    const Eigen::Vector3d r_ht(-p.ht_arm, 0.0, -p.ht_height);
    const Eigen::Vector3d v_ht = v_air + w_rel.cross(r_ht);
    const double f_ht = WakeImmersion(-p.ht_arm, 0.0, p.mr_hub_height - p.ht_height, v_air.x(), v_air.y(), inv_down, R,
                                      p.wake_edge_width);
    const double z_ht =
        SurfaceForce(rho, p.ht_area, p.ht_lift_slope, std::abs(v_ht.x()), v_ht.z() - p.wake_k_lambda * f_ht * v_i);
    const Eigen::Vector3d F_ht(0.0, 0.0, z_ht);
    F += F_ht;
    M += r_ht.cross(F_ht);

    // fuselage drag in the downwash
    const double f_fus = WakeImmersion(0.0, 0.0, p.mr_hub_height, v_air.x(), v_air.y(), inv_down, R, p.wake_edge_width);
    const Eigen::Vector3d v_f(v_air.x(), v_air.y(), v_air.z() - f_fus * v_i);
    const double V_f = v_f.norm();
    F += -0.5 * rho * V_f * Eigen::Vector3d(p.fus_area_x * v_f.x(), p.fus_area_y * v_f.y(), p.fus_area_z * v_f.z());

    // engine, governor, drive train
    const double err = p.omega_nom - omega;
    const double cmd = p.gov_ff0 + p.gov_ff_col * u.col + p.gov_kp * err + p.gov_ki * gov_int;
    throttle = Clamp(cmd, 0.0, 1.0);
    power = p.eng_p_idle + (p.eng_p_max - p.eng_p_idle) * throttle;
    const double q_e = power / omega_eff;
    gov_dot = ((cmd >= 1.0 && err > 0.0) || (cmd <= 0.0 && err < 0.0)) ? 0.0 : err;
    M.z() += -q_e + p.tr_gear_ratio * tr.torque;
    omega_drive = (q_e - mr.torque - p.tr_gear_ratio * tr.torque) / p.rotor_inertia;
  } else {
    a1dot = -w_B.y() - a1 / tau_e + p.mr_a_dlon * gain_scale * u.lon / tau_e;
    b1dot = -w_B.x() - b1 / tau_e + p.mr_b_dlat * gain_scale * u.lat / tau_e;
  }

  // rigid body
  State& d = *xdot;
  d.segment<3>(kPosN) = R_WB * v_B;
  d.segment<3>(kVelU) = F / p.mass + g_B - w_B.cross(v_B);
  const Eigen::Vector3d Jw(p.ixx * w_B.x() - p.ixz * w_B.z(), p.iyy * w_B.y(), p.izz * w_B.z() - p.ixz * w_B.x());
  const Eigen::Vector3d rhs = M - w_B.cross(Jw);
  const double det = p.ixx * p.izz - p.ixz * p.ixz;
  const double pdot = (p.izz * rhs.x() + p.ixz * rhs.z()) / det;
  const double qdot = rhs.y() / p.iyy;
  const double rdot = (p.ixz * rhs.x() + p.ixx * rhs.z()) / det;
  d[kP] = pdot;
  d[kQ] = qdot;
  d[kR] = rdot;

  // quaternion kinematics q' = 0.5 q (x) [0, w] + k (1 - |q|^2) q
  const double kn = kQuaternionNormGain * (1.0 - qn2);
  const double wx = w_B.x(), wy = w_B.y(), wz = w_B.z();
  d[kQw] = 0.5 * (-qx * wx - qy * wy - qz * wz) + kn * qw;
  d[kQx] = 0.5 * (qw * wx + qy * wz - qz * wy) + kn * qx;
  d[kQy] = 0.5 * (qw * wy + qz * wx - qx * wz) + kn * qy;
  d[kQz] = 0.5 * (qw * wz + qx * wy - qy * wx) + kn * qz;

  d[kA1] = a1dot;
  d[kB1] = b1dot;
  // the rotor turns along +z_B relative to the fuselage: its inertial speed is Omega + r
  d[kOmega] = env.aerodynamics ? omega_drive - rdot : 0.0;
  d[kGovInt] = gov_dot;

  if (aux != nullptr) {
    aux->thrust_mr = mr.thrust;
    aux->thrust_tr = tr.thrust;
    aux->torque_mr = mr.torque;
    aux->torque_tr = tr.torque;
    aux->inflow_ratio = mr.lambda0;
    aux->induced_velocity = mr.v_i;
    aux->power_engine = power;
    aux->throttle = throttle;
    aux->force_B = F + p.mass * g_B;
    aux->moment_B = M;
    aux->specific_force_B = F / p.mass;
    aux->v_air_B = v_air;
  }
}

}  // namespace helisim::dynamics
