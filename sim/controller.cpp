#include "sim/controller.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include "dynamics/trim.h"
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

ControllerDesign DesignController(const ControllerParams& params, const dynamics::TrimResult& trim,
                                  const dynamics::LinearModel& linear, const dynamics::VehicleParams& vehicle,
                                  double dt) {
  (void)vehicle;
  ControllerDesign d;
  d.u_trim = trim.u;
  // flapping estimates start at their trim (error 0)
  if (!(dt > 0)) throw SetupError("controller design: dt must be > 0");
  if (linear.A.rows() != 16 || linear.B.cols() != 4)
    throw SetupError("controller design: expected a 16-state, 4-input linearization");
  // trim attitude with its heading removed
  const Eigen::Quaterniond q_trim = dynamics::AttitudeOf(trim.x).normalized();
  const Eigen::Vector3d fwd = q_trim * Eigen::Vector3d::UnitX();
  const double trim_yaw = std::atan2(fwd.y(), fwd.x());
  d.q_trim0 = (YawQuat(-trim_yaw) * q_trim).normalized();
  {
    const Eigen::Matrix3d R = d.q_trim0.toRotationMatrix();
    d.tilt_trim = Eigen::Vector2d(std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)));
  }
  d.flap_trim = Eigen::Vector2d(trim.x[dynamics::kA1], trim.x[dynamics::kB1]);
  d.v_H = YawQuat(-trim_yaw) * dynamics::AttitudeOf(trim.x).normalized() * trim.x.segment<3>(dynamics::kVelU);

  // 1-2: keep flapping (indices 12, 13) in the design, truncate rotor speed and governor (14, 15).
  constexpr int n = 14;
  const Eigen::MatrixXd Ar = linear.A.topLeftCorner(n, n);
  const Eigen::MatrixXd Br = linear.B.topRows(n);

  // 3-4: discretize, append integrators of position (3) and yaw error (attitude error z component)
  Eigen::MatrixXd Ad, Bd;
  DiscretizeZoh(Ar, Br, dt, &Ad, &Bd);
  d.flap_A = Ad.middleRows(kE_a1, 2);
  d.flap_B = Bd.middleRows(kE_a1, 2);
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
  d.K = (R + Ba.transpose() * P * Ba).ldlt().solve(Ba.transpose() * P * Aa);  // 4 x 18

  // 5: check on the FULL model with the controller as it runs: 16 plant states, 4 integrators and
  // the 2 flapping estimates (predicted from the measured states and the commanded inputs).
  Eigen::MatrixXd Afd, Bfd;
  DiscretizeZoh(linear.A, linear.B, dt, &Afd, &Bfd);
  constexpr int N = 16 + 4 + 2;
  const int iz = 16, ih = 20;
  Eigen::MatrixXd Kx = Eigen::MatrixXd::Zero(4, N);  // u = Kx * [x; z; xh]
  Kx.leftCols(12) = -d.K.leftCols(12);
  Kx.middleCols(ih, 2) = -d.K.middleCols(kE_a1, 2);
  Kx.middleCols(iz, 4) = -d.K.rightCols(4);
  Eigen::MatrixXd Acl = Eigen::MatrixXd::Zero(N, N);
  Acl.topLeftCorner(16, 16) = Afd;
  Acl.topRows(16) += Bfd * Kx;
  Acl.block(iz, kE_pos, 3, 3) = dt * Eigen::Matrix3d::Identity();
  Acl(iz + 3, kE_att + 2) = dt;
  Acl.block(iz, iz, 4, 4) += Eigen::Matrix4d::Identity();
  Acl.block(ih, 0, 2, 12) = d.flap_A.leftCols(12);
  Acl.block(ih, ih, 2, 2) = d.flap_A.middleCols(kE_a1, 2);
  Acl.middleRows(ih, 2) += d.flap_B * Kx;
  d.spectral_radius = Acl.eigenvalues().cwiseAbs().maxCoeff();
  d.min_damping = 1.0;
  const Eigen::VectorXcd ev = Acl.eigenvalues();
  for (int i = 0; i < ev.size(); ++i) {
    const std::complex<double> sc = std::log(ev[i]) / dt;
    if (std::abs(sc.imag()) > 1e-9 && std::abs(sc) > 1e-9)
      d.min_damping = std::min(d.min_damping, -sc.real() / std::abs(sc));
  }
  if (!(d.spectral_radius < 1.0)) {
    char at[96];
    std::snprintf(at, sizeof at, " at (%.3g, %.3g, %.3g) m/s", d.v_H.x(), d.v_H.y(), d.v_H.z());
    throw SetupError("controller design: closed loop unstable on the full linearization (spectral radius " +
                     std::to_string(d.spectral_radius) + ")" + at + "; revise controller weights");
  }

  // The accelerated trim: the controls, roll and pitch and flapping that give a body acceleration
  // a_B with the rates and flapping steady, from the linearization: rows u', v', w', p', q', r',
  // a1', b1' of A dx + B du = [a_B; 0].
  {
    const int rows[8] = {kE_vel, kE_vel + 1, kE_vel + 2, kE_rate, kE_rate + 1, kE_rate + 2, kE_a1, kE_a1 + 1};
    const int cols[4] = {kE_att, kE_att + 1, kE_a1, kE_a1 + 1};
    Eigen::Matrix<double, 8, 8> M;
    for (int r = 0; r < 8; ++r) {
      for (int c = 0; c < 4; ++c) M(r, c) = linear.B(rows[r], c);
      for (int c = 0; c < 4; ++c) M(r, 4 + c) = linear.A(rows[r], cols[c]);
    }
    const Eigen::FullPivLU<Eigen::Matrix<double, 8, 8>> lu(M);
    if (lu.rank() == 8) {
      Eigen::Matrix<double, 8, 3> rhs = Eigen::Matrix<double, 8, 3>::Zero();
      rhs.topRows<3>().setIdentity();
      d.ff = lu.solve(rhs);
    }
  }
  return d;
}

// --- the grid -----------------------------------------------------------------------------------

namespace {

// Index i and weight f of v between nodes[i] and nodes[i + 1] (clamped to the grid).
void Bracket(const std::vector<double>& nodes, double v, int* i, double* f) {
  const int n = static_cast<int>(nodes.size());
  if (n == 1 || v <= nodes.front()) {
    *i = 0;
    *f = 0.0;
    return;
  }
  if (v >= nodes.back()) {
    *i = n - 2;
    *f = 1.0;
    return;
  }
  int k = 0;
  while (k + 2 < n && nodes[k + 1] <= v) ++k;
  *i = k;
  *f = (v - nodes[k]) / (nodes[k + 1] - nodes[k]);
}

}  // namespace

void GainGrid::Corners(const Eigen::Vector3d& v_H, std::vector<std::array<int, 3>>* idx, std::vector<double>* w) const {
  idx->clear();
  w->clear();
  const std::vector<double>* axes[3] = {&forward, &lateral, &down};
  int i[3];
  double f[3];
  for (int a = 0; a < 3; ++a) Bracket(*axes[a], v_H[a], &i[a], &f[a]);
  for (int c = 0; c < 8; ++c) {
    double wc = 1.0;
    std::array<int, 3> n{};
    for (int a = 0; a < 3; ++a) {
      const bool hi = (c >> a) & 1;
      wc *= hi ? f[a] : 1.0 - f[a];
      n[a] = i[a] + (hi ? 1 : 0);
    }
    if (wc > 0.0) {
      idx->push_back(n);
      w->push_back(wc);
    }
  }
}

int GainGrid::HoverIndex(int axis) const {
  const std::vector<double>& v = axis == 0 ? forward : axis == 1 ? lateral : down;
  for (size_t k = 0; k < v.size(); ++k)
    if (v[k] == 0.0) return static_cast<int>(k);
  throw SetupError("controller design: the gain grid has no hover node (0 on every axis)");
}

GainSchedule::GainSchedule(const ControllerParams& params, const dynamics::VehicleParams& vehicle,
                           const dynamics::Environment& env, double dt, double altitude, GainGrid grid)
    : params_(params), vehicle_(vehicle), env_(env), dt_(dt), altitude_(altitude), grid_(std::move(grid)) {
  Require({Eigen::Vector3d::Zero()});
}

GainSchedule::GainSchedule(ControllerDesign hover) : dt_(0.0), altitude_(0.0) {
  nodes_[{grid_.HoverIndex(0), grid_.HoverIndex(1), grid_.HoverIndex(2)}] =
      std::make_shared<const ControllerDesign>(std::move(hover));
}

std::shared_ptr<const ControllerDesign> GainSchedule::Design(const ControllerParams& params,
                                                             const dynamics::VehicleParams& vehicle,
                                                             const dynamics::Environment& env, double dt,
                                                             double altitude, const Eigen::Vector3d& v_H) {
  // process-wide cache: a campaign's runs (and the tests) design each point once
  std::string key;
  char buf[40];
  auto add = [&](double v) {
    std::snprintf(buf, sizeof buf, "%a,", v);
    key += buf;
  };
  for (const auto& f : ControllerParamSpecs()) add(params.*(f.member));
  for (const auto& f : dynamics::VehicleParamSpecs()) add(vehicle.*(f.member));
  add(env.gravity);
  add(env.air_density);
  add(env.aerodynamics ? 1.0 : 0.0);
  add(dt);
  add(altitude);
  for (int a = 0; a < 3; ++a) add(v_H[a]);
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const ControllerDesign>> cache;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(key);
    if (it != cache.end()) return it->second;
  }
  dynamics::TrimRequest req;
  req.altitude = altitude;
  req.speed = v_H.x();
  req.lateral_speed = v_H.y();
  if (v_H.z() != 0.0) req.climb_rate = -v_H.z();
  dynamics::TrimResult trim;
  try {
    trim = dynamics::Trim(req, vehicle, env);
  } catch (const dynamics::TrimError& e) {
    throw SetupError(std::string("trim for controller design failed: ") + e.what());
  }
  const dynamics::LinearModel lin = dynamics::Linearize(trim.x, trim.u, dynamics::Wind{}, vehicle, env);
  auto d = std::make_shared<ControllerDesign>(DesignController(params, trim, lin, vehicle, dt));
  d->v_H = v_H;
  const std::lock_guard<std::mutex> lock(mutex);
  return cache.emplace(key, std::move(d)).first->second;
}

void GainSchedule::Require(const std::vector<Eigen::Vector3d>& v_H) {
  std::vector<std::array<int, 3>> idx;
  std::vector<double> w;
  for (const Eigen::Vector3d& v : v_H) {
    grid_.Corners(v, &idx, &w);
    for (const auto& n : idx) {
      if (nodes_.count(n)) continue;
      nodes_[n] = Design(params_, vehicle_, env_, dt_, altitude_, grid_.NodeVelocity(n));
    }
  }
}

void GainSchedule::RequireAll() {
  std::vector<Eigen::Vector3d> all;
  for (double u : grid_.forward)
    for (double v : grid_.lateral)
      for (double d : grid_.down) all.emplace_back(u, v, d);
  Require(all);
}

const ControllerDesign* GainSchedule::At(const std::array<int, 3>& n) const {
  const auto it = nodes_.find(n);
  return it == nodes_.end() ? nullptr : it->second.get();
}

std::vector<const ControllerDesign*> GainSchedule::designs() const {
  std::vector<const ControllerDesign*> out;
  for (const auto& [n, d] : nodes_) out.push_back(d.get());
  return out;
}

// --- the controller -----------------------------------------------------------------------------

FlightController::FlightController(const ControllerParams& params, const TrackingLimits& limits,
                                   std::shared_ptr<const GainSchedule> schedule, const dynamics::VehicleParams& vehicle,
                                   double dt)
    : params_(params), limits_(limits), schedule_(std::move(schedule)), params_vehicle_(vehicle), dt_(dt) {
  const GainGrid& g = schedule_->grid();
  hover_ = schedule_->At({g.HoverIndex(0), g.HoverIndex(1), g.HoverIndex(2)});
  if (!hover_) throw SetupError("controller: the gain schedule has no hover design");
  blend_ = *hover_;
}

double FlightController::closed_loop_spectral_radius() const {
  double r = 0.0;
  for (const ControllerDesign* d : schedule_->designs()) r = std::max(r, d->spectral_radius);
  return r;
}

double FlightController::closed_loop_min_damping() const {
  double z = 1.0;
  for (const ControllerDesign* d : schedule_->designs()) z = std::min(z, d->min_damping);
  return z;
}

const ControllerDesign& FlightController::Scheduled(const ReferenceSample& ref) {
  if (ref.v_W.x() == 0.0 && ref.v_W.y() == 0.0 && ref.v_W.z() == 0.0) return *hover_;
  const double c = std::cos(ref.heading), sn = std::sin(ref.heading);
  const Eigen::Vector3d v_H(c * ref.v_W.x() + sn * ref.v_W.y(), -sn * ref.v_W.x() + c * ref.v_W.y(), ref.v_W.z());
  schedule_->grid().Corners(v_H, &idx_, &w_);
  double wsum = 0.0;
  const ControllerDesign* only = nullptr;
  int count = 0;
  for (size_t i = 0; i < idx_.size(); ++i) {
    const ControllerDesign* d = schedule_->At(idx_[i]);
    if (!d) {
      w_[i] = 0.0;  // not designed (the start-up planned no reference there): left out
      continue;
    }
    wsum += w_[i];
    only = d;
    ++count;
  }
  if (count == 0) return *hover_;
  if (count == 1) return *only;
  ControllerDesign& b = blend_;
  b.K.setZero();
  b.flap_A.setZero();
  b.flap_B.setZero();
  b.ff.setZero();
  b.tilt_trim.setZero();
  b.flap_trim.setZero();
  Eigen::Vector4d u = Eigen::Vector4d::Zero();
  for (size_t i = 0; i < idx_.size(); ++i) {
    if (w_[i] == 0.0) continue;
    const ControllerDesign& d = *schedule_->At(idx_[i]);
    const double wi = w_[i] / wsum;
    b.K += wi * d.K;
    b.flap_A += wi * d.flap_A;
    b.flap_B += wi * d.flap_B;
    b.ff += wi * d.ff;
    b.tilt_trim += wi * d.tilt_trim;
    b.flap_trim += wi * d.flap_trim;
    u += wi * Eigen::Vector4d(d.u_trim.col, d.u_trim.lat, d.u_trim.lon, d.u_trim.ped);
  }
  b.u_trim.col = u[0];
  b.u_trim.lat = u[1];
  b.u_trim.lon = u[2];
  b.u_trim.ped = u[3];
  b.q_trim0 = Eigen::Quaterniond(Eigen::AngleAxisd(b.tilt_trim[1], Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(b.tilt_trim[0], Eigen::Vector3d::UnitX()));
  return b;
}

Eigen::Matrix<double, 18, 1> FlightController::ErrorVector(const NavEstimate& nav, const ReferenceSample& ref,
                                                           const ControllerDesign& d,
                                                           const Eigen::Matrix<double, 8, 1>& xff) const {
  const Eigen::Quaterniond q_h = YawQuat(ref.heading);
  const Eigen::Matrix3d R_hw = q_h.toRotationMatrix().transpose();  // world -> heading frame
  const Eigen::Quaterniond q = nav.q_WB.normalized();
  Eigen::Quaterniond q_ref = q_h * d.q_trim0;
  if (xff[4] != 0.0 || xff[5] != 0.0) {
    const Eigen::Vector3d th(xff[4], xff[5], 0.0);
    q_ref = (q_ref * Eigen::Quaterniond(Eigen::AngleAxisd(th.norm(), th.normalized()))).normalized();
  }
  Eigen::Quaterniond dq = q_ref.conjugate() * q;
  if (dq.w() < 0) dq.coeffs() *= -1.0;

  Eigen::Matrix<double, 18, 1> e;
  e.segment<3>(kE_pos) = R_hw * (nav.p_W - ref.p_W);
  e.segment<3>(kE_vel) = q.conjugate() * (nav.v_W - ref.v_W);
  for (int i = 0; i < 3; ++i) {
    e[kE_pos + i] = std::clamp(e[kE_pos + i], -limits_.max_pos_error, limits_.max_pos_error);
    e[kE_vel + i] = std::clamp(e[kE_vel + i], -limits_.max_vel_error, limits_.max_vel_error);
  }
  e.segment<3>(kE_att) = 2.0 * dq.vec();
  e.segment<3>(kE_rate) = nav.w_B;
  if (ref.yaw_rate != 0.0) e.segment<3>(kE_rate) -= q.conjugate() * Eigen::Vector3d(0.0, 0.0, ref.yaw_rate);
  e.segment<2>(kE_a1) = flap_;
  e.tail<4>() = z_;
  return e;
}

void FlightController::Initialize(const NavEstimate& nav, const ReferenceSample& ref, const dynamics::Controls& u_hold,
                                  const Eigen::Vector2d& flap_error) {
  // the integrators take the value that makes the first output equal to u_hold: the plant's own
  // trim (in the mean wind), so that the run starts without a kick
  const ControllerDesign& d = Scheduled(ref);
  flap_ = flap_error;
  z_.setZero();
  last_heading_ = ref.heading;
  started_ = true;
  const Eigen::Matrix<double, 18, 1> e = ErrorVector(nav, ref, d, Eigen::Matrix<double, 8, 1>::Zero());
  const Eigen::Vector4d need(u_hold.col - d.u_trim.col, u_hold.lat - d.u_trim.lat, u_hold.lon - d.u_trim.lon,
                             u_hold.ped - d.u_trim.ped);
  const Eigen::Matrix4d Kz = d.K.rightCols<4>();
  // need = -K_x e_x - K_z z
  z_ = Kz.fullPivLu().solve(-need - d.K.leftCols<14>() * e.head<14>());
  for (int i = 0; i < 3; ++i) z_[i] = std::clamp(z_[i], -params_.max_int_pos, params_.max_int_pos);
  z_[3] = std::clamp(z_[3], -params_.max_int_yaw, params_.max_int_yaw);
}

dynamics::Controls FlightController::Update(const NavEstimate& nav, const ReferenceSample& ref) {
  if (!started_) {
    last_heading_ = ref.heading;
    started_ = true;
  }
  if (ref.heading != last_heading_) {
    // the position integrators live in the heading frame: turn them with it
    const double dh = ref.heading - last_heading_;
    const double c = std::cos(dh), sn = std::sin(dh);
    const double x = z_[0], y = z_[1];
    z_[0] = c * x + sn * y;
    z_[1] = -sn * x + c * y;
    last_heading_ = ref.heading;
  }
  const ControllerDesign& d = Scheduled(ref);

  // acceleration feed-forward, in the trim's body axes, its tilt limited
  Eigen::Matrix<double, 8, 1> xff = Eigen::Matrix<double, 8, 1>::Zero();
  const bool ff = ref.a_W.x() != 0.0 || ref.a_W.y() != 0.0 || ref.a_W.z() != 0.0;
  if (ff) {
    const double c = std::cos(ref.heading), sn = std::sin(ref.heading);
    const Eigen::Vector3d a_H(c * ref.a_W.x() + sn * ref.a_W.y(), -sn * ref.a_W.x() + c * ref.a_W.y(), ref.a_W.z());
    xff = d.ff * (d.q_trim0.conjugate() * a_H);
    const Eigen::Vector2d tilt = d.tilt_trim + xff.segment<2>(4);
    if (tilt.norm() > limits_.max_command_tilt) {
      // scale the feed-forward so that trim + feed-forward reaches the limit
      double lo = 0.0, hi = 1.0;
      for (int i = 0; i < 30; ++i) {
        const double mid = 0.5 * (lo + hi);
        ((d.tilt_trim + mid * xff.segment<2>(4)).norm() > limits_.max_command_tilt ? hi : lo) = mid;
      }
      xff *= lo;
    }
  }

  const Eigen::Matrix<double, 18, 1> e = ErrorVector(nav, ref, d, xff);
  const Eigen::Vector4d du = -d.K * e;

  dynamics::Controls u;
  u.col = d.u_trim.col + du[0];
  u.lat = d.u_trim.lat + du[1];
  u.lon = d.u_trim.lon + du[2];
  u.ped = d.u_trim.ped + du[3];
  if (ff) {
    u.col += xff[0];
    u.lat += xff[1];
    u.lon += xff[2];
    u.ped += xff[3];
  }

  // flapping prediction for the next tick, with the input as the rotor will see it (saturated)
  const dynamics::Controls us = dynamics::Saturate(u, params_vehicle_);
  const Eigen::Vector4d du_applied(us.col - d.u_trim.col, us.lat - d.u_trim.lat, us.lon - d.u_trim.lon,
                                   us.ped - d.u_trim.ped);
  if (ff) {
    // the model's deviation from trim is the error plus the feed-forward's attitude and flapping
    Eigen::Matrix<double, 14, 1> dx = e.head<14>();
    dx[kE_att] += xff[4];
    dx[kE_att + 1] += xff[5];
    dx[kE_a1] += xff[6];
    dx[kE_a1 + 1] += xff[7];
    flap_ = d.flap_A * dx + d.flap_B * du_applied - xff.tail<2>();
  } else {
    flap_ = d.flap_A * e.head<14>() + d.flap_B * du_applied;
  }

  // integrators, clamped, and frozen while a control saturates (anti-windup)
  const bool saturated = us.col != u.col || us.lat != u.lat || us.lon != u.lon || us.ped != u.ped;
  if (!saturated) {
    const Eigen::Vector3d ep = e.segment<3>(kE_pos);
    for (int i = 0; i < 3; ++i) z_[i] = std::clamp(z_[i] + dt_ * ep[i], -params_.max_int_pos, params_.max_int_pos);
    z_[3] = std::clamp(z_[3] + dt_ * WrapPi(e[kE_att + 2]), -params_.max_int_yaw, params_.max_int_yaw);
  }
  return u;
}

// --- the hover-only controller ------------------------------------------------------------------

HoverController::HoverController(const ControllerParams& params, const dynamics::TrimResult& trim,
                                 const dynamics::LinearModel& linear, const dynamics::VehicleParams& vehicle, double dt)
    : flight_(params, TrackingLimits{},
              std::make_shared<const GainSchedule>(DesignController(params, trim, linear, vehicle, dt)), vehicle, dt) {}

ReferenceSample HoverController::At(double t, const Setpoint& sp) {
  ReferenceSample r;
  r.p_W = sp.p_W + sp.v_W * (t - sp.t0);
  r.v_W = sp.v_W;
  r.heading = sp.heading;
  return r;
}

void HoverController::Initialize(double t, const NavEstimate& nav, const Setpoint& sp, const dynamics::Controls& u_hold,
                                 const Eigen::Vector2d& flap_error) {
  flight_.Initialize(nav, At(t, sp), u_hold, flap_error);
}

dynamics::Controls HoverController::Update(double t, const NavEstimate& nav, const Setpoint& sp) {
  return flight_.Update(nav, At(t, sp));
}

}  // namespace helisim::sim
