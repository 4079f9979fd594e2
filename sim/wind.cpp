#include "sim/wind.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include <Eigen/LU>
#include <unsupported/Eigen/MatrixFunctions>

namespace helisim::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSqrt3 = 1.73205080756887729353;
constexpr double kMaxAltitudeFt = 1000.0;
constexpr double kStateVersion = 1.0;

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// ---- normalized 3-state group: Dryden lateral/vertical filter plus its rate filter ----
// theta = t / T (T = L/V). x1' = -x1 + n, x2' = x1 - x2 (n: unit-intensity white noise),
// y = sqrt3 x1 + (1 - sqrt3) x2 has unit variance and R(theta) = (1 - theta/2) e^-theta,
// z' = (y - z)/rho is y through the rate filter's lag 1/(1 + rho s) (rho = T_rate / T),
// and y - z = rho s/(1 + rho s) y is the (scaled) derivative the rate components use.
const Eigen::RowVector3d kOutY(kSqrt3, 1.0 - kSqrt3, 0.0);
const Eigen::RowVector3d kOutRate(kSqrt3, 1.0 - kSqrt3, -1.0);

Eigen::Matrix3d GroupA(double rho) {
  Eigen::Matrix3d a;
  a << -1.0, 0.0, 0.0, 1.0, -1.0, 0.0, kSqrt3 / rho, (1.0 - kSqrt3) / rho, -1.0 / rho;
  return a;
}

Eigen::Matrix3d GroupBBt() {
  Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
  q(0, 0) = 1.0;
  return q;
}

// stationary covariance: A P + P A' + B B' = 0 (Kronecker form, 9 unknowns)
Eigen::Matrix3d StationaryCovariance(double rho) {
  const Eigen::Matrix3d a = GroupA(rho);
  const Eigen::Matrix3d i3 = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 9, 9> k = Eigen::Matrix<double, 9, 9>::Zero();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      // vec(A P) = (I kron A) vec P, vec(P A') = (A kron I) vec P  (column-major vec)
      k.block<3, 3>(3 * c, 3 * r) += i3(c, r) * a;
      k.block<3, 3>(3 * c, 3 * r) += a(c, r) * i3;
    }
  }
  Eigen::Matrix3d bbt = GroupBBt();
  const Eigen::Matrix<double, 9, 1> rhs = -Eigen::Map<Eigen::Matrix<double, 9, 1>>(bbt.data());
  const Eigen::Matrix<double, 9, 1> vp = k.fullPivLu().solve(rhs);
  Eigen::Matrix3d p = Eigen::Map<const Eigen::Matrix3d>(vp.data());
  return 0.5 * (p + p.transpose());
}

// lower Cholesky factor of a symmetric positive semi-definite 3x3 matrix; pivots that rounding
// made (nearly) zero or negative become zero with their column.
Eigen::Matrix3d CholeskySemiDefinite(const Eigen::Matrix3d& m) {
  Eigen::Matrix3d l = Eigen::Matrix3d::Zero();
  const double scale = m.diagonal().cwiseAbs().maxCoeff();
  for (int j = 0; j < 3; ++j) {
    double d = m(j, j);
    for (int k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
    if (!(d > 1e-15 * scale)) continue;
    l(j, j) = std::sqrt(d);
    for (int i = j + 1; i < 3; ++i) {
      double v = m(i, j);
      for (int k = 0; k < j; ++k) v -= l(i, k) * l(j, k);
      l(i, j) = v / l(j, j);
    }
  }
  return l;
}

// one normalized first-order Gauss-Markov step over h = dt/T: x <- e^-h x + sqrt(1 - e^-2h) n
double GaussMarkovStep(double x, double h, double n) { return std::exp(-h) * x + std::sqrt(-std::expm1(-2.0 * h)) * n; }

bool IsFlag(double v) { return v == 0.0 || v == 1.0; }

}  // namespace

const std::vector<FieldSpec<WindParams>>& WindParamSpecs() {
  static const std::vector<FieldSpec<WindParams>> specs = {
      {"mean_speed", &WindParams::mean_speed, "m/s", 0.0, 100.0, "scenario", "mean horizontal wind speed"},
      {"mean_direction", &WindParams::mean_direction, "rad", -2.0 * kPi, 2.0 * kPi, "scenario",
       "direction the mean wind blows FROM, clockwise from north"},
      {"mean_down", &WindParams::mean_down, "m/s", -20.0, 20.0, "scenario",
       "vertical mean wind, NED down component (+ = downdraft)"},
      {"turbulence_enabled", &WindParams::turbulence_enabled, "-", 0.0, 1.0, "scenario",
       "1 = Dryden turbulence on, 0 = off"},
      {"w20", &WindParams::w20, "m/s", 0.0, 50.0, "MIL-F-8785C: light 15 kt = 7.717 m/s, moderate 30 kt, severe 45 kt",
       "wind speed at 20 ft, sets the turbulence intensity sigma_w = 0.1 W20"},
      {"v_floor", &WindParams::v_floor, "m/s", 0.1, 50.0, "helisim: hover formulation (see sim/wind.h)",
       "floor of the speed that converts the spatial spectra to time"},
      {"min_altitude", &WindParams::min_altitude, "m", 10.0 * kMetresPerFoot, kMaxAltitudeFt * kMetresPerFoot,
       "MIL-F-8785C low-altitude model valid from 10 ft", "altitude floor of the Dryden scale formulas"},
      {"rates_enabled", &WindParams::rates_enabled, "-", 0.0, 1.0, "scenario",
       "1 = turbulence angular rates p, q, r on, 0 = off"},
      {"rotor_diameter", &WindParams::rotor_diameter, "m", 0.1, 50.0,
       "reference/helicopter-model.md: main rotor radius 0.775 m",
       "b, the span in the angular-rate filters H_p, H_q, H_r"},
  };
  return specs;
}

std::string ValidateWind(const WindParams& params) {
  std::string err = ValidateFields(params, WindParamSpecs());
  if (!err.empty()) return err;
  if (!IsFlag(params.turbulence_enabled)) {
    return "turbulence_enabled = " + std::to_string(params.turbulence_enabled) +
           ". Violated constraint: turbulence_enabled is 0 or 1";
  }
  if (!IsFlag(params.rates_enabled)) {
    return "rates_enabled = " + std::to_string(params.rates_enabled) + ". Violated constraint: rates_enabled is 0 or 1";
  }
  return {};
}

const std::vector<FieldSpec<GustParams>>& GustParamSpecs() {
  static const std::vector<FieldSpec<GustParams>> specs = {
      {"start", &GustParams::start, "s", 0.0, 1e7, "scenario", "onset time of the gust"},
      {"ramp", &GustParams::ramp, "s", 1e-3, 1e4, "scenario", "ramp-up (and ramp-down) time T_r of the 1-cosine shape"},
      {"hold", &GustParams::hold, "s", 0.0, 1e7, "scenario", "time at full amplitude between the ramps"},
  };
  return specs;
}

std::string ValidateGust(const GustParams& gust) {
  std::string err = ValidateFields(gust, GustParamSpecs());
  if (!err.empty()) return err;
  if (!gust.v_W.allFinite() || gust.v_W.norm() > 100.0) {
    return "v_W = [" + std::to_string(gust.v_W.x()) + ", " + std::to_string(gust.v_W.y()) + ", " +
           std::to_string(gust.v_W.z()) + "]. Violated constraint: finite, |v_W| <= 100 m/s";
  }
  return {};
}

Eigen::Vector3d GustVelocity_W(const GustParams& gust, double t) {
  const double tau = t - gust.start;
  const double tr = gust.ramp;
  const double th = gust.hold;
  if (!(tau >= 0.0) || tau >= 2.0 * tr + th) return Eigen::Vector3d::Zero();
  double f = 1.0;
  if (tau < tr) {
    f = 0.5 * (1.0 - std::cos(kPi * tau / tr));
  } else if (tau >= tr + th) {
    f = 0.5 * (1.0 + std::cos(kPi * (tau - tr - th) / tr));
  }
  return f * gust.v_W;
}

DrydenScales LowAltitudeDryden(double altitude_m, double w20_mps, double min_altitude_m) {
  if (!(std::isfinite(altitude_m) && std::isfinite(w20_mps) && std::isfinite(min_altitude_m))) {
    throw WindError("LowAltitudeDryden: non-finite input");
  }
  const double floor_ft = std::min(min_altitude_m / kMetresPerFoot, kMaxAltitudeFt);
  const double h = std::clamp(altitude_m / kMetresPerFoot, floor_ft, kMaxAltitudeFt);
  const double g = 0.177 + 0.000823 * h;
  DrydenScales s;
  s.h_ft = h;
  s.L_w = h * kMetresPerFoot;
  s.L_u = h / std::pow(g, 1.2) * kMetresPerFoot;
  s.sigma_w = 0.1 * w20_mps;
  s.sigma_u = s.sigma_w / std::pow(g, 0.4);
  return s;
}

double DrydenSigmaP(double sigma_w, double L_w, double b) {
  return sigma_w * kPi * std::sqrt(0.1 / (b * std::cbrt(L_w * L_w))) * std::pow(kPi / (4.0 * b), 1.0 / 6.0);
}

WindModel::WindModel(const WindParams& params, std::vector<GustParams> gusts, uint64_t seed)
    : params_(params), gusts_(std::move(gusts)), rng_(seed) {
  const std::string err = ValidateWind(params_);
  if (!err.empty()) throw WindError("Invalid wind parameters. " + err);
  for (size_t i = 0; i < gusts_.size(); ++i) {
    const std::string gerr = ValidateGust(gusts_[i]);
    if (!gerr.empty()) throw WindError("Invalid gust " + std::to_string(i) + ". " + gerr);
  }
  const double s = params_.mean_speed;
  mean_W_ =
      Eigen::Vector3d(-s * std::cos(params_.mean_direction), -s * std::sin(params_.mean_direction), params_.mean_down);
}

namespace {
// x rounded to the logarithmic grid of relative spacing kDrydenGrid (x > 0)
double OnGrid(double x) {
  static const double step = std::log1p(kDrydenGrid);
  return std::exp(std::round(std::log(x) / step) * step);
}
}  // namespace

const WindModel::Discretization& WindModel::Discretize(Group3& cache, double h_exact, double rho_exact) const {
  const double h = OnGrid(h_exact), rho = OnGrid(rho_exact);
  for (const Discretization& d : cache.slot)
    if (d.key_h == h && d.key_rho == rho) return d;
  Discretization& g = cache.slot[cache.next];
  cache.next = (cache.next + 1) % Group3::kSlots;
  const Eigen::Matrix3d a = GroupA(rho);
  Eigen::Matrix3d qd;
  if (h * std::max(1.0, 1.0 / rho) <= 1.0) {
    // Van Loan: exp([[-A, BB'], [0, A']] h) = [[., Phi^-1 Qd], [0, Phi']]
    Matrix6d m = Matrix6d::Zero();
    m.topLeftCorner<3, 3>() = -a * h;
    m.topRightCorner<3, 3>() = GroupBBt() * h;
    m.bottomRightCorner<3, 3>() = a.transpose() * h;
    const Matrix6d e = m.exp();
    g.phi = e.bottomRightCorner<3, 3>().transpose();
    qd = g.phi * e.topRightCorner<3, 3>();
  } else {
    // long step: Qd = P - Phi P Phi' (no growing exponentials)
    g.phi = (a * h).exp();
    const Eigen::Matrix3d p = StationaryCovariance(rho);
    qd = p - g.phi * p * g.phi.transpose();
  }
  qd = 0.5 * (qd + qd.transpose());
  g.chol_q = CholeskySemiDefinite(qd);
  g.key_h = h;
  g.key_rho = rho;
  return g;
}

void WindModel::DrawStationary(double rho_v, double rho_w) {
  x_u_ = rng_.Normal();
  x_p_ = rng_.Normal();
  const Eigen::Matrix3d lv = CholeskySemiDefinite(StationaryCovariance(rho_v));
  const Eigen::Matrix3d lw = CholeskySemiDefinite(StationaryCovariance(rho_w));
  Eigen::Vector3d n;
  for (int i = 0; i < 3; ++i) n[i] = rng_.Normal();
  x_vr_ = lv * n;
  for (int i = 0; i < 3; ++i) n[i] = rng_.Normal();
  x_wq_ = lw * n;
  initialized_ = true;
}

void WindModel::Step(double dt, double altitude_m, double airspeed_mps, double heading_rad) {
  if (!(std::isfinite(dt) && dt > 0.0)) {
    throw WindError("WindModel::Step: dt = " + std::to_string(dt) + ". Violated constraint: dt > 0");
  }
  if (!(std::isfinite(airspeed_mps) && airspeed_mps >= 0.0)) {
    throw WindError("WindModel::Step: airspeed = " + std::to_string(airspeed_mps) +
                    ". Violated constraint: finite airspeed >= 0");
  }
  if (!(std::isfinite(altitude_m) && std::isfinite(heading_rad))) {
    throw WindError("WindModel::Step: non-finite altitude or heading");
  }
  if (params_.turbulence_enabled == 0.0) return;

  const DrydenScales sc = LowAltitudeDryden(altitude_m, params_.w20, params_.min_altitude);
  const double v = std::max(airspeed_mps, params_.v_floor);
  const double b = params_.rotor_diameter;
  const double l_v = sc.L_u;  // L_v = L_u
  // time scales (s) and rate-filter ratios rho = T_rate / T_linear (independent of V)
  const double t_u = sc.L_u / v;
  const double t_v = l_v / v;
  const double t_w = sc.L_w / v;
  const double t_p = 4.0 * b / (kPi * v);
  const double rho_r = 3.0 * b / (kPi * l_v);
  const double rho_q = 4.0 * b / (kPi * sc.L_w);

  if (!initialized_) DrawStationary(rho_r, rho_q);

  // fixed draw order: u, p, v/r group (3), w/q group (3)
  const double n_u = rng_.Normal();
  const double n_p = rng_.Normal();
  Eigen::Vector3d n_vr, n_wq;
  for (int i = 0; i < 3; ++i) n_vr[i] = rng_.Normal();
  for (int i = 0; i < 3; ++i) n_wq[i] = rng_.Normal();

  x_u_ = GaussMarkovStep(x_u_, dt / t_u, n_u);
  x_p_ = GaussMarkovStep(x_p_, dt / t_p, n_p);
  const Discretization& d_vr = Discretize(g_vr_, dt / t_v, rho_r);
  const Discretization& d_wq = Discretize(g_wq_, dt / t_w, rho_q);
  x_vr_ = d_vr.phi * x_vr_ + d_vr.chol_q * n_vr;
  x_wq_ = d_wq.phi * x_wq_ + d_wq.chol_q * n_wq;

  uvw_T_ = Eigen::Vector3d(sc.sigma_u * x_u_, sc.sigma_u * kOutY.dot(x_vr_), sc.sigma_w * kOutY.dot(x_wq_));
  if (params_.rates_enabled != 0.0) {
    // q = -(s/V)/(1 + T_q s) w = -(sigma_w pi/(4b)) (y - z);  r = +(sigma_v pi/(3b)) (y - z)
    pqr_T_ =
        Eigen::Vector3d(DrydenSigmaP(sc.sigma_w, sc.L_w, b) * x_p_, -sc.sigma_w * kPi / (4.0 * b) * kOutRate.dot(x_wq_),
                        sc.sigma_u * kPi / (3.0 * b) * kOutRate.dot(x_vr_));
  } else {
    pqr_T_.setZero();
  }
  heading_ = heading_rad;
}

dynamics::Wind WindModel::Current(double t) const {
  dynamics::Wind wind;
  const double c = std::cos(heading_), s = std::sin(heading_);
  // R_WT = Rz(heading): x_T along the heading, z_T down
  const Eigen::Vector3d turb_W(c * uvw_T_.x() - s * uvw_T_.y(), s * uvw_T_.x() + c * uvw_T_.y(), uvw_T_.z());
  wind.v_W = mean_W_ + turb_W;
  for (const auto& g : gusts_) wind.v_W += GustVelocity_W(g, t);
  wind.w_B = pqr_T_;
  return wind;
}

std::vector<double> WindModel::SaveState() const {
  std::vector<double> out;
  out.reserve(kStateSize);
  out.push_back(kStateVersion);
  out.push_back(initialized_ ? 1.0 : 0.0);
  out.push_back(x_u_);
  out.push_back(x_p_);
  for (int i = 0; i < 3; ++i) out.push_back(x_vr_[i]);
  for (int i = 0; i < 3; ++i) out.push_back(x_wq_[i]);
  for (int i = 0; i < 3; ++i) out.push_back(uvw_T_[i]);
  for (int i = 0; i < 3; ++i) out.push_back(pqr_T_[i]);
  out.push_back(heading_);
  const RngState rs = rng_.GetState();
  for (const uint64_t w : rs.s) {
    // 32-bit halves are exact in a double
    out.push_back(static_cast<double>(w >> 32));
    out.push_back(static_cast<double>(w & 0xffffffffULL));
  }
  out.push_back(rs.has_spare ? 1.0 : 0.0);
  out.push_back(rs.spare);
  return out;
}

void WindModel::RestoreState(const std::vector<double>& state) {
  if (state.size() != static_cast<size_t>(kStateSize)) {
    throw WindError("WindModel::RestoreState: size " + std::to_string(state.size()) + ", expected " +
                    std::to_string(kStateSize));
  }
  if (state[0] != kStateVersion) throw WindError("WindModel::RestoreState: unknown version tag");
  for (const double v : state) {
    if (!std::isfinite(v)) throw WindError("WindModel::RestoreState: non-finite entry");
  }
  if (!IsFlag(state[1]) || !IsFlag(state[25])) {
    throw WindError("WindModel::RestoreState: flags must be 0 or 1");
  }
  RngState rs;
  for (int i = 0; i < 4; ++i) {
    const double hi = state[17 + 2 * i], lo = state[18 + 2 * i];
    const auto ok = [](double v) { return v >= 0.0 && v < 4294967296.0 && v == std::floor(v); };
    if (!ok(hi) || !ok(lo)) throw WindError("WindModel::RestoreState: bad RNG word");
    rs.s[i] = (static_cast<uint64_t>(hi) << 32) | static_cast<uint64_t>(lo);
  }
  rs.has_spare = state[25] != 0.0;
  rs.spare = state[26];
  try {
    rng_.SetState(rs);
  } catch (const RngError& e) {
    throw WindError(std::string("WindModel::RestoreState: ") + e.what());
  }
  initialized_ = state[1] != 0.0;
  x_u_ = state[2];
  x_p_ = state[3];
  for (int i = 0; i < 3; ++i) x_vr_[i] = state[4 + i];
  for (int i = 0; i < 3; ++i) x_wq_[i] = state[7 + i];
  for (int i = 0; i < 3; ++i) uvw_T_[i] = state[10 + i];
  for (int i = 0; i < 3; ++i) pqr_T_[i] = state[13 + i];
  heading_ = state[16];
}

}  // namespace helisim::sim
