#include "sim/controller.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include "sim/errors.h"

namespace helisim::sim {

const std::vector<FieldSpec<ControllerParams>>& ControllerParamSpecs() {
  using P = ControllerParams;
  static const std::vector<FieldSpec<P>> specs = {
      {"max_pos_error", &P::max_pos_error, "m", 1e-3, 1e3, "design choice", "LQR: acceptable position error"},
      {"max_vel_error", &P::max_vel_error, "m/s", 1e-3, 1e3, "design choice", "LQR: acceptable velocity error"},
      {"max_att_error", &P::max_att_error, "rad", 1e-4, 1.0, "design choice", "LQR: acceptable attitude error"},
      {"max_rate_error", &P::max_rate_error, "rad/s", 1e-4, 10.0, "design choice", "LQR: acceptable rate error"},
      {"max_int_pos_error", &P::max_int_pos_error, "m s", 1e-3, 1e4, "design choice",
       "LQR: integral of position error"},
      {"max_int_yaw_error", &P::max_int_yaw_error, "rad s", 1e-3, 1e3, "design choice", "LQR: integral of yaw error"},
      {"max_col_action", &P::max_col_action, "rad", 1e-4, 1.0, "design choice", "LQR: acceptable collective action"},
      {"max_cyclic_action", &P::max_cyclic_action, "rad", 1e-4, 1.0, "design choice", "LQR: acceptable cyclic action"},
      {"max_ped_action", &P::max_ped_action, "rad", 1e-4, 1.0, "design choice", "LQR: acceptable pedal action"},
      {"max_int_pos", &P::max_int_pos, "m s", 0.0, 1e4, "design choice", "anti-windup clamp, position integrators"},
      {"max_int_yaw", &P::max_int_yaw, "rad s", 0.0, 1e3, "design choice", "anti-windup clamp, yaw integrator"},
  };
  return specs;
}

void DiscretizeZoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double dt, Eigen::MatrixXd* Ad,
                   Eigen::MatrixXd* Bd) {
  const int n = static_cast<int>(A.rows()), m = static_cast<int>(B.cols());
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = A * dt;
  M.topRightCorner(n, m) = B * dt;
  const Eigen::MatrixXd E = M.exp();
  *Ad = E.topLeftCorner(n, n);
  *Bd = E.topRightCorner(n, m);
}

Eigen::MatrixXd SolveDare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                          const Eigen::MatrixXd& R) {
  // Structure-preserving doubling (Chu, Fan, Lin 2005): A_k -> 0, H_k -> P quadratically.
  const int n = static_cast<int>(A.rows());
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd Ak = A;
  Eigen::MatrixXd Gk = B * R.ldlt().solve(B.transpose());
  Eigen::MatrixXd Hk = Q;
  for (int it = 0; it < 200; ++it) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> W(I + Gk * Hk);
    const Eigen::MatrixXd WA = W.solve(Ak);  // W^-1 A
    const Eigen::MatrixXd WG = W.solve(Gk);  // W^-1 G
    const Eigen::MatrixXd Hn = Hk + Ak.transpose() * Hk * WA;
    const Eigen::MatrixXd Gn = Gk + Ak * WG * Ak.transpose();
    const Eigen::MatrixXd An = Ak * WA;
    const double change = (Hn - Hk).norm() / std::max(1.0, Hn.norm());
    Ak = An;
    Gk = 0.5 * (Gn + Gn.transpose());
    Hk = 0.5 * (Hn + Hn.transpose());
    if (!Hk.allFinite()) break;
    if (change < 1e-13) return Hk;
  }
  throw SetupError("controller design: the Riccati equation did not converge (is the model stabilizable?)");
}

namespace {

// indices into dynamics' 16-state error vector
constexpr int kE_pos = 0, kE_vel = 3, kE_att = 6, kE_rate = 9, kE_a1 = 12;

double WrapPi(double a) { return std::remainder(a, 2.0 * M_PI); }

Eigen::Quaterniond YawQuat(double psi) { return Eigen::Quaterniond(Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ())); }

}  // namespace

HoverController::HoverController(const ControllerParams& params, const dynamics::TrimResult& trim,
                                 const dynamics::LinearModel& linear, const dynamics::VehicleParams& vehicle, double dt)
    : params_(params), params_vehicle_(vehicle), dt_(dt), u_trim_(trim.u) {
  // flapping estimates start at their trim (error 0)
  if (!(dt > 0)) throw SetupError("controller design: dt must be > 0");
  if (linear.A.rows() != 16 || linear.B.cols() != 4)
    throw SetupError("controller design: expected a 16-state, 4-input linearization");
  // trim attitude with its heading removed
  const Eigen::Quaterniond q_trim = dynamics::AttitudeOf(trim.x).normalized();
  const Eigen::Vector3d fwd = q_trim * Eigen::Vector3d::UnitX();
  const double trim_yaw = std::atan2(fwd.y(), fwd.x());
  q_trim0_ = (YawQuat(-trim_yaw) * q_trim).normalized();

  // 1-2: keep flapping (indices 12, 13) in the design, truncate rotor speed and governor (14, 15).
  constexpr int n = 14;
  const Eigen::MatrixXd Ar = linear.A.topLeftCorner(n, n);
  const Eigen::MatrixXd Br = linear.B.topRows(n);

  // 3-4: discretize, append integrators of position (3) and yaw error (attitude error z component)
  Eigen::MatrixXd Ad, Bd;
  DiscretizeZoh(Ar, Br, dt, &Ad, &Bd);
  flap_A_ = Ad.middleRows(kE_a1, 2);
  flap_B_ = Bd.middleRows(kE_a1, 2);
  Eigen::MatrixXd Cz = Eigen::MatrixXd::Zero(4, n);
  Cz.block(0, kE_pos, 3, 3).setIdentity();
  Cz(3, kE_att + 2) = 1.0;
  Eigen::MatrixXd Aa = Eigen::MatrixXd::Zero(n + 4, n + 4);
  Aa.topLeftCorner(n, n) = Ad;
  Aa.bottomLeftCorner(4, n) = dt * Cz;
  Aa.bottomRightCorner(4, 4).setIdentity();
  Eigen::MatrixXd Ba = Eigen::MatrixXd::Zero(n + 4, 4);
  Ba.topRows(n) = Bd;

  Eigen::VectorXd qdiag = Eigen::VectorXd::Zero(n + 4);
  auto inv2 = [](double v) { return 1.0 / (v * v); };
  for (int i = 0; i < 3; ++i) {
    qdiag[kE_pos + i] = inv2(params.max_pos_error);
    qdiag[kE_vel + i] = inv2(params.max_vel_error);
    qdiag[kE_att + i] = inv2(params.max_att_error);
    qdiag[kE_rate + i] = inv2(params.max_rate_error);
    qdiag[n + i] = inv2(params.max_int_pos_error);
  }
  qdiag[kE_a1] = qdiag[kE_a1 + 1] = inv2(params.max_att_error);  // flapping: an attitude of the disc
  qdiag[n + 3] = inv2(params.max_int_yaw_error);
  Eigen::VectorXd rdiag(4);
  rdiag << inv2(params.max_col_action), inv2(params.max_cyclic_action), inv2(params.max_cyclic_action),
      inv2(params.max_ped_action);
  const Eigen::MatrixXd Q = qdiag.asDiagonal();
  const Eigen::MatrixXd R = rdiag.asDiagonal();
  const Eigen::MatrixXd P = SolveDare(Aa, Ba, Q, R);
  K_ = (R + Ba.transpose() * P * Ba).ldlt().solve(Ba.transpose() * P * Aa);  // 4 x 18

  // 5: check on the FULL model with the controller as it runs: 16 plant states, 4 integrators and
  // the 2 flapping estimates (predicted from the measured states and the commanded inputs).
  Eigen::MatrixXd Afd, Bfd;
  DiscretizeZoh(linear.A, linear.B, dt, &Afd, &Bfd);
  constexpr int N = 16 + 4 + 2;
  const int iz = 16, ih = 20;
  Eigen::MatrixXd Kx = Eigen::MatrixXd::Zero(4, N);  // u = Kx * [x; z; xh]
  Kx.leftCols(12) = -K_.leftCols(12);
  Kx.middleCols(ih, 2) = -K_.middleCols(kE_a1, 2);
  Kx.middleCols(iz, 4) = -K_.rightCols(4);
  Eigen::MatrixXd Acl = Eigen::MatrixXd::Zero(N, N);
  Acl.topLeftCorner(16, 16) = Afd;
  Acl.topRows(16) += Bfd * Kx;
  Acl.block(iz, kE_pos, 3, 3) = dt * Eigen::Matrix3d::Identity();
  Acl(iz + 3, kE_att + 2) = dt;
  Acl.block(iz, iz, 4, 4) += Eigen::Matrix4d::Identity();
  Acl.block(ih, 0, 2, 12) = flap_A_.leftCols(12);
  Acl.block(ih, ih, 2, 2) = flap_A_.middleCols(kE_a1, 2);
  Acl.middleRows(ih, 2) += flap_B_ * Kx;
  spectral_radius_ = Acl.eigenvalues().cwiseAbs().maxCoeff();
  min_damping_ = 1.0;
  const Eigen::VectorXcd ev = Acl.eigenvalues();
  for (int i = 0; i < ev.size(); ++i) {
    const std::complex<double> sc = std::log(ev[i]) / dt;
    if (std::abs(sc.imag()) > 1e-9 && std::abs(sc) > 1e-9)
      min_damping_ = std::min(min_damping_, -sc.real() / std::abs(sc));
  }
  if (!(spectral_radius_ < 1.0)) {
    throw SetupError("controller design: closed loop unstable on the full linearization (spectral radius " +
                     std::to_string(spectral_radius_) + "); revise controller weights");
  }
}

Eigen::Matrix<double, 18, 1> HoverController::ErrorVector(double t, const NavEstimate& nav, const Setpoint& sp) const {
  const Eigen::Quaterniond q_h = YawQuat(sp.heading);
  const Eigen::Matrix3d R_hw = q_h.toRotationMatrix().transpose();  // world -> heading frame
  const Eigen::Vector3d p_ref = sp.p_W + sp.v_W * (t - sp.t0);
  const Eigen::Quaterniond q = nav.q_WB.normalized();
  const Eigen::Quaterniond q_ref = q_h * q_trim0_;
  Eigen::Quaterniond dq = q_ref.conjugate() * q;
  if (dq.w() < 0) dq.coeffs() *= -1.0;

  Eigen::Matrix<double, 18, 1> e;
  e.segment<3>(kE_pos) = R_hw * (nav.p_W - p_ref);
  e.segment<3>(kE_vel) = q.conjugate() * (nav.v_W - sp.v_W);
  e.segment<3>(kE_att) = 2.0 * dq.vec();
  e.segment<3>(kE_rate) = nav.w_B;
  e.segment<2>(kE_a1) = flap_;
  e.tail<4>() = z_;
  return e;
}

void HoverController::Initialize(double t, const NavEstimate& nav, const Setpoint& sp, const dynamics::Controls& u_hold,
                                 const Eigen::Vector2d& flap_error) {
  // the integrators take the value that makes the first output equal to u_hold: the plant's own
  // trim (in the mean wind), so that the run starts without a kick
  flap_ = flap_error;
  z_.setZero();
  const Eigen::Matrix<double, 18, 1> e = ErrorVector(t, nav, sp);
  const Eigen::Vector4d need(u_hold.col - u_trim_.col, u_hold.lat - u_trim_.lat, u_hold.lon - u_trim_.lon,
                             u_hold.ped - u_trim_.ped);
  const Eigen::Matrix4d Kz = K_.rightCols<4>();
  // need = -K_x e_x - K_z z
  z_ = Kz.fullPivLu().solve(-need - K_.leftCols<14>() * e.head<14>());
  for (int i = 0; i < 3; ++i) z_[i] = std::clamp(z_[i], -params_.max_int_pos, params_.max_int_pos);
  z_[3] = std::clamp(z_[3], -params_.max_int_yaw, params_.max_int_yaw);
}

dynamics::Controls HoverController::Update(double t, const NavEstimate& nav, const Setpoint& sp) {
  const Eigen::Matrix<double, 18, 1> e = ErrorVector(t, nav, sp);
  const Eigen::Vector4d du = -K_ * e;

  dynamics::Controls u;
  u.col = u_trim_.col + du[0];
  u.lat = u_trim_.lat + du[1];
  u.lon = u_trim_.lon + du[2];
  u.ped = u_trim_.ped + du[3];

  // flapping prediction for the next tick, with the input as the rotor will see it (saturated)
  const dynamics::Controls us = dynamics::Saturate(u, params_vehicle_);
  const Eigen::Vector4d du_applied(us.col - u_trim_.col, us.lat - u_trim_.lat, us.lon - u_trim_.lon,
                                   us.ped - u_trim_.ped);
  flap_ = flap_A_ * e.head<14>() + flap_B_ * du_applied;

  // integrators, clamped (anti-windup)
  const Eigen::Vector3d ep = e.segment<3>(kE_pos);
  for (int i = 0; i < 3; ++i) z_[i] = std::clamp(z_[i] + dt_ * ep[i], -params_.max_int_pos, params_.max_int_pos);
  z_[3] = std::clamp(z_[3] + dt_ * WrapPi(e[kE_att + 2]), -params_.max_int_yaw, params_.max_int_yaw);
  return u;
}

}  // namespace helisim::sim
