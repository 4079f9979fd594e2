#include "sim/navigation.h"

#include <cmath>
#include <limits>
#include <string>

#include "dynamics/rotation.h"

namespace helisim::sim {

namespace {

constexpr double kGravity = 9.80665;  // m/s^2, +z in NED
constexpr double kPi = 3.14159265358979323846;
constexpr double kStateMagic = 7001.0;  // SaveState format tag (version 1)
constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

using dynamics::Skew;

// Exp of a rotation vector (body increment) as a unit quaternion.
Eigen::Quaterniond ExpQ(const Vec3& phi) {
  const double a = phi.norm();
  if (a < 1e-9) return Eigen::Quaterniond(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z()).normalized();
  const double s = std::sin(0.5 * a) / a;
  return Eigen::Quaterniond(std::cos(0.5 * a), s * phi.x(), s * phi.y(), s * phi.z());
}

Vec3 Euler(const Eigen::Quaterniond& q) { return dynamics::EulerZyx(q); }

Eigen::Quaterniond FromEuler(double roll, double pitch, double yaw) {
  return dynamics::QuatFromEulerZyx(roll, pitch, yaw);
}

double WrapPi(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

bool Finite3(const Vec3& v) { return v.allFinite(); }

// flat (de)serialization
struct Writer {
  std::vector<double>* out;
  void d(double v) { out->push_back(v); }
  void b(bool v) { out->push_back(v ? 1.0 : 0.0); }
  void v3(const Vec3& v) { out->insert(out->end(), v.data(), v.data() + 3); }
};
struct Reader {
  const std::vector<double>& in;
  size_t i = 0;
  double d() {
    if (i >= in.size()) throw NavError("NavigationFilter::RestoreState: state vector too short");
    return in[i++];
  }
  bool b() { return d() != 0.0; }
  Vec3 v3() {
    const double x = d(), y = d(), z = d();
    return {x, y, z};
  }
};

}  // namespace

const std::vector<FieldSpec<NavParams>>& NavParamSpecs() {
  using P = NavParams;
  static const std::vector<FieldSpec<P>> specs = {
      {"gyro_noise_density", &P::gyro_noise_density, "rad/s/sqrt(Hz)", 1e-7, 1.0, "ADIS16448 (RotorS / PX4 Gazebo)",
       "gyro white noise density (angle random walk)"},
      {"accel_noise_density", &P::accel_noise_density, "m/s^2/sqrt(Hz)", 1e-6, 10.0, "ADIS16448 (RotorS / PX4 Gazebo)",
       "accelerometer white noise density"},
      {"gyro_bias_random_walk", &P::gyro_bias_random_walk, "rad/s^2/sqrt(Hz)", 0.0, 1.0,
       "ADIS16448 (RotorS / PX4 Gazebo)", "gyro bias random walk"},
      {"accel_bias_random_walk", &P::accel_bias_random_walk, "m/s^3/sqrt(Hz)", 0.0, 10.0,
       "ADIS16448 (RotorS / PX4 Gazebo)", "accelerometer bias random walk"},
      {"gps_pos_sigma_ne", &P::gps_pos_sigma_ne, "m", 1e-4, 1e3, "carrier-phase DGPS class",
       "GPS horizontal position noise"},
      {"gps_pos_sigma_d", &P::gps_pos_sigma_d, "m", 1e-4, 1e3, "carrier-phase DGPS class",
       "GPS vertical position noise"},
      {"gps_vel_sigma_ne", &P::gps_vel_sigma_ne, "m/s", 1e-4, 1e2, "DGPS class", "GPS horizontal velocity noise"},
      {"gps_vel_sigma_d", &P::gps_vel_sigma_d, "m/s", 1e-4, 1e2, "DGPS class", "GPS vertical velocity noise"},
      {"gps_lever_x", &P::gps_lever_x, "m", -10.0, 10.0, "vehicle geometry",
       "GPS antenna position from the c.g., body x"},
      {"gps_lever_y", &P::gps_lever_y, "m", -10.0, 10.0, "vehicle geometry",
       "GPS antenna position from the c.g., body y"},
      {"gps_lever_z", &P::gps_lever_z, "m", -10.0, 10.0, "vehicle geometry",
       "GPS antenna position from the c.g., body z"},
      {"gps_latency", &P::gps_latency, "s", 0.0, 1.0, "receiver datasheet class (0.1-0.2 s typical)",
       "age of a GPS sample at arrival"},
      {"gps_reset_timeout", &P::gps_reset_timeout, "s", 0.1, 1e4, "design choice",
       "reset to GPS after all samples were rejected this long"},
      {"mag_heading_sigma", &P::mag_heading_sigma, "rad", 1e-4, 1.0, "design choice (iron, noise)",
       "heading noise of one magnetometer sample"},
      {"mag_norm_tolerance", &P::mag_norm_tolerance, "-", 0.0, 10.0, "design choice",
       "relative field-norm deviation that rejects a mag sample"},
      {"baro_datum_time", &P::baro_datum_time, "s", 0.0, 600.0, "design choice",
       "time over which the baro datum is averaged before fusion"},
      {"baro_sigma", &P::baro_sigma, "m", 1e-3, 1e2, "MEMS barometer class", "barometric altitude noise"},
      {"sonar_sigma", &P::sonar_sigma, "m", 1e-4, 10.0, "ultrasonic rangefinder class", "sonar range noise"},
      {"sonar_max_tilt", &P::sonar_max_tilt, "rad", 0.0, 1.4, "design choice (beam width)",
       "no sonar update beyond this tilt"},
      {"sonar_lever_x", &P::sonar_lever_x, "m", -10.0, 10.0, "vehicle geometry",
       "sonar position from the c.g., body x"},
      {"sonar_lever_y", &P::sonar_lever_y, "m", -10.0, 10.0, "vehicle geometry",
       "sonar position from the c.g., body y"},
      {"sonar_lever_z", &P::sonar_lever_z, "m", -10.0, 10.0, "vehicle geometry",
       "sonar position from the c.g., body z"},
      {"gate_gps_pos", &P::gate_gps_pos, "-", 0.1, 1e9, "chi-square 3 dof, p = 0.999", "NIS gate, GPS position"},
      {"gate_gps_vel", &P::gate_gps_vel, "-", 0.1, 1e9, "chi-square 3 dof, p = 0.999", "NIS gate, GPS velocity"},
      {"gate_mag", &P::gate_mag, "-", 0.1, 1e9, "chi-square 1 dof, p = 0.999", "NIS gate, magnetometer heading"},
      {"gate_baro", &P::gate_baro, "-", 0.1, 1e9, "chi-square 1 dof, p = 0.999", "NIS gate, barometer"},
      {"gate_sonar", &P::gate_sonar, "-", 0.1, 1e9, "chi-square 1 dof, p = 0.999", "NIS gate, sonar"},
      {"init_pos_sigma", &P::init_pos_sigma, "m", 1e-4, 1e4, "design choice", "initial position uncertainty"},
      {"init_vel_sigma", &P::init_vel_sigma, "m/s", 1e-4, 1e3, "design choice", "initial velocity uncertainty"},
      {"init_tilt_sigma", &P::init_tilt_sigma, "rad", 1e-5, 1.0, "design choice", "initial roll/pitch uncertainty"},
      {"init_yaw_sigma", &P::init_yaw_sigma, "rad", 1e-5, 3.2, "design choice", "initial heading uncertainty"},
      {"init_gyro_bias_sigma", &P::init_gyro_bias_sigma, "rad/s", 1e-7, 1.0, "ADIS16448 turn-on bias 0.5 deg/s",
       "initial gyro bias uncertainty"},
      {"init_accel_bias_sigma", &P::init_accel_bias_sigma, "m/s^2", 1e-6, 10.0, "ADIS16448 turn-on bias 0.196 m/s^2",
       "initial accelerometer bias uncertainty"},
  };
  return specs;
}

NavigationFilter::NavigationFilter(const NavParams& params, const Eigen::Vector3d& mag_field_W, double dt)
    : params_(params), mag_field_W_(mag_field_W), dt_(dt) {
  const std::string bad = ValidateFields(params_, NavParamSpecs());
  if (!bad.empty()) throw NavError("Invalid navigation parameters. " + bad);
  if (!(dt > 0.0 && dt < 1.0)) throw NavError("NavigationFilter: dt = " + std::to_string(dt) + ", need 0 < dt < 1 s");
  if (!Finite3(mag_field_W) || mag_field_W.head<2>().norm() <= 1e-6 * mag_field_W.norm() || mag_field_W.norm() == 0.0)
    throw NavError("NavigationFilter: the Earth field must be finite with a non-zero horizontal component");
  delay_ticks_ = static_cast<int>(std::lround(params_.gps_latency / dt_));
}

NavigationFilter::Mat15 NavigationFilter::InitialCovariance() const {
  Eigen::Matrix<double, 15, 1> s;
  const double p = params_.init_pos_sigma, v = params_.init_vel_sigma, t = params_.init_tilt_sigma;
  const double bg = params_.init_gyro_bias_sigma, ba = params_.init_accel_bias_sigma;
  s << p, p, p, v, v, v, t, t, params_.init_yaw_sigma, bg, bg, bg, ba, ba, ba;
  return s.cwiseAbs2().asDiagonal();
}

void NavigationFilter::Initialize(const NavEstimate& initial) {
  if (!Finite3(initial.p_W) || !Finite3(initial.v_W) || !initial.q_WB.coeffs().allFinite() || initial.q_WB.norm() < 0.5)
    throw NavError("NavigationFilter::Initialize: non-finite or degenerate initial estimate");
  Entry e;
  e.t = std::nan("");
  e.x.p_W = initial.p_W;
  e.x.v_W = initial.v_W;
  e.x.q_WB = initial.q_WB.normalized();
  e.P = InitialCovariance();
  e.has_imu = false;
  e.yaw_aligned = true;
  e.pos_aligned = true;
  buf_.clear();
  buf_.push_back(e);
  initialized_ = true;
  gps_reject_since_ = kNone;
  baro_offset_ = kNone;
  baro_sum_ = 0.0;
  baro_n_ = 0;
  baro_t0_ = 0.0;
}

void NavigationFilter::CheckInputs(const NavInputs& in) const {
  bool ok = std::isfinite(in.t) && Finite3(in.gyro_B) && Finite3(in.acc_B);
  if (in.gps_new) ok = ok && Finite3(in.gps_p_W) && Finite3(in.gps_v_W);
  if (in.mag_new) ok = ok && Finite3(in.mag_B);
  if (in.baro_new) ok = ok && std::isfinite(in.baro_alt);
  if (in.sonar_new && in.sonar_valid) ok = ok && std::isfinite(in.sonar_range);
  if (!ok) throw NavError("NavigationFilter::Update: non-finite input at t = " + std::to_string(in.t));
}

void NavigationFilter::InitializeFromSamples(const NavInputs& in) {
  baro_offset_ = kNone;
  baro_sum_ = 0.0;
  baro_n_ = 0;
  baro_t0_ = 0.0;
  Entry e;
  e.t = in.t;
  e.in = in;
  e.has_imu = true;
  const Vec3& f = in.acc_B;  // at rest f = -g R^T e3
  const double roll = std::atan2(-f.y(), -f.z());
  const double pitch = std::atan2(f.x(), std::hypot(f.y(), f.z()));
  e.x.q_WB = FromEuler(roll, pitch, 0.0);
  if (in.baro_new) {
    e.x.p_W.z() = -in.baro_alt;
    baro_offset_ = 0.0;
  }
  e.P = InitialCovariance();
  e.P(kErrAtt + 2, kErrAtt + 2) = kPi * kPi;  // heading unknown until the first mag sample
  e.yaw_aligned = false;
  e.pos_aligned = false;
  buf_.clear();
  buf_.push_back(e);
  initialized_ = true;
  gps_reject_since_ = kNone;
  Entry& cur = buf_.back();
  // baro was used for the initial height: apply only mag and sonar
  cur.in.baro_new = false;
  ApplyLocal(&cur, true);
  cur.in.baro_new = in.baro_new;
  if (in.gps_new) ApplyGps(&cur, in, true);
}

void NavigationFilter::Propagate(const Entry& prev, const NavInputs& in, Entry* next) const {
  const Vec3 gyro = prev.has_imu ? Vec3(0.5 * (prev.in.gyro_B + in.gyro_B)) : in.gyro_B;
  const Vec3 acc = prev.has_imu ? Vec3(0.5 * (prev.in.acc_B + in.acc_B)) : in.acc_B;
  const Nominal& x0 = prev.x;
  const Vec3 w = gyro - x0.b_g;
  const Vec3 a = acc - x0.b_a;
  const double dt = dt_;
  const Eigen::Quaterniond dq = ExpQ(w * dt);
  const Mat3 R_mid = (x0.q_WB * ExpQ(0.5 * dt * w)).toRotationMatrix();
  const Vec3 a_W = R_mid * a + Vec3(0.0, 0.0, kGravity);

  next->t = in.t;
  next->in = in;
  next->has_imu = true;
  next->yaw_aligned = prev.yaw_aligned;
  next->pos_aligned = prev.pos_aligned;
  Nominal& x = next->x;
  x.p_W = x0.p_W + x0.v_W * dt + 0.5 * dt * dt * a_W;
  x.v_W = x0.v_W + a_W * dt;
  x.q_WB = (x0.q_WB * dq).normalized();
  x.b_g = x0.b_g;
  x.b_a = x0.b_a;

  // error-state transition (first order, plus the dt^2 terms of the position rows), 3x3 blocks:
  //   [ I  I dt  Fpt  0     Fpa ]
  //   [ 0  I     Fvt  0     Fva ]
  //   [ 0  0     Ftt  -I dt 0   ]    P+ = F P F' + Q_d, computed block-sparse (F is mostly I and 0)
  //   [ 0  0     0    I     0   ]
  //   [ 0  0     0    0     I   ]
  const Mat3 RaX = R_mid * Skew(a);
  const Mat3 Fpt = -0.5 * dt * dt * RaX, Fpa = -0.5 * dt * dt * R_mid;
  const Mat3 Fvt = -dt * RaX, Fva = -dt * R_mid;
  const Mat3 Ftt = dq.toRotationMatrix().transpose();
  // P+ = F P F' as F (F P)': F applied to the 15 columns of P, then to the 15 columns of the
  // transpose of the result (contiguous columns; F is applied block by block, mostly I and 0)
  double fpt[3][3], fpa[3][3], fvt[3][3], fva[3][3], ftt[3][3];  // the blocks, row-major
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) {
      fpt[i][k] = Fpt(i, k);
      fpa[i][k] = Fpa(i, k);
      fvt[i][k] = Fvt(i, k);
      fva[i][k] = Fva(i, k);
      ftt[i][k] = Ftt(i, k);
    }
  const auto apply_f = [&](const double* c, double* out) {
    const double* p = c + kErrPos;
    const double* v = c + kErrVel;
    const double* th = c + kErrAtt;
    const double* bg = c + kErrGyroBias;
    const double* ba = c + kErrAccelBias;
    for (int i = 0; i < 3; ++i) {
      out[kErrPos + i] = p[i] + dt * v[i] + (fpt[i][0] * th[0] + fpt[i][1] * th[1] + fpt[i][2] * th[2]) +
                         (fpa[i][0] * ba[0] + fpa[i][1] * ba[1] + fpa[i][2] * ba[2]);
      out[kErrVel + i] = v[i] + (fvt[i][0] * th[0] + fvt[i][1] * th[1] + fvt[i][2] * th[2]) +
                         (fva[i][0] * ba[0] + fva[i][1] * ba[1] + fva[i][2] * ba[2]);
      out[kErrAtt + i] = (ftt[i][0] * th[0] + ftt[i][1] * th[1] + ftt[i][2] * th[2]) - dt * bg[i];
      out[kErrGyroBias + i] = bg[i];
      out[kErrAccelBias + i] = ba[i];
    }
  };
  const Mat15& P0 = prev.P;
  Mat15 A;  // F P
  for (int j = 0; j < kNavErrStates; ++j) apply_f(P0.col(j).data(), A.col(j).data());
  const Mat15 At = A.transpose();  // P F'
  Mat15 P;                         // F (P F')
  for (int j = 0; j < kNavErrStates; ++j) apply_f(At.col(j).data(), P.col(j).data());

  const double qa = params_.accel_noise_density * params_.accel_noise_density * dt;
  const double qg = params_.gyro_noise_density * params_.gyro_noise_density * dt;
  const double qbg = params_.gyro_bias_random_walk * params_.gyro_bias_random_walk * dt;
  const double qba = params_.accel_bias_random_walk * params_.accel_bias_random_walk * dt;
  for (int i = 0; i < 3; ++i) {
    P(kErrVel + i, kErrVel + i) += qa;
    P(kErrAtt + i, kErrAtt + i) += qg;
    P(kErrGyroBias + i, kErrGyroBias + i) += qbg;
    P(kErrAccelBias + i, kErrAccelBias + i) += qba;
  }
  next->P = 0.5 * (P + P.transpose());
}

template <int M>
bool NavigationFilter::GatedUpdate(Entry* e, const Eigen::Matrix<double, M, 1>& y,
                                   const Eigen::Matrix<double, M, 15>& H, const Eigen::Matrix<double, M, M>& R,
                                   double gate, NavSensor s, bool count) {
  NavSensorStats& st = stats_[static_cast<int>(s)];
  const Eigen::Matrix<double, 15, M> PHt = e->P * H.transpose();
  const Eigen::Matrix<double, M, M> S = H * PHt + R;
  const Eigen::Matrix<double, M, M> Sinv = S.inverse();
  const double nis = y.dot(Sinv * y);
  if (count) st.last_nis = nis;
  if (!(nis <= gate)) {
    if (count) ++st.rejected;
    return false;
  }
  const Eigen::Matrix<double, 15, M> K = PHt * Sinv;
  const Eigen::Matrix<double, 15, 1> dx = K * y;
  // P+ = P - K S K' (equal to the Joseph form for this optimal gain; symmetrized below)
  Mat15 P = e->P - K * (S * K.transpose());

  // inject the error into the nominal state, then reset the attitude error
  Nominal& x = e->x;
  x.p_W += dx.template segment<3>(kErrPos);
  x.v_W += dx.template segment<3>(kErrVel);
  const Vec3 dth = dx.template segment<3>(kErrAtt);
  x.q_WB = (x.q_WB * ExpQ(dth)).normalized();
  x.b_g += dx.template segment<3>(kErrGyroBias);
  x.b_a += dx.template segment<3>(kErrAccelBias);
  // P = G P G', G = I except the attitude block I - [dtheta / 2]x
  const Mat3 Gt = Mat3::Identity() - Skew(0.5 * dth);
  P.middleRows<3>(kErrAtt) = (Gt * P.middleRows<3>(kErrAtt)).eval();
  P.middleCols<3>(kErrAtt) = (P.middleCols<3>(kErrAtt) * Gt.transpose()).eval();
  e->P = 0.5 * (P + P.transpose());
  if (count) ++st.accepted;
  return true;
}

void NavigationFilter::ResetYaw(Entry* e, double yaw) const {
  const Vec3 eul = Euler(e->x.q_WB);
  e->x.q_WB = FromEuler(eul.x(), eul.y(), yaw);
  const int k = kErrAtt + 2;
  e->P.row(k).setZero();
  e->P.col(k).setZero();
  e->P(k, k) = params_.init_yaw_sigma * params_.init_yaw_sigma;
}

void NavigationFilter::ResetPosVel(Entry* e, const NavInputs& gps) const {
  const Mat3 R = e->x.q_WB.toRotationMatrix();
  const Vec3 r = params_.r_gps_B();
  const Vec3 w = e->has_imu ? Vec3(e->in.gyro_B - e->x.b_g) : Vec3::Zero();
  e->x.p_W = gps.gps_p_W - R * r;
  e->x.v_W = gps.gps_v_W - R * w.cross(r);
  e->P.topRows<6>().setZero();
  e->P.leftCols<6>().setZero();
  const double pn = params_.gps_pos_sigma_ne, pd = params_.gps_pos_sigma_d;
  const double vn = params_.gps_vel_sigma_ne, vd = params_.gps_vel_sigma_d;
  const Eigen::Matrix<double, 6, 1> s = (Eigen::Matrix<double, 6, 1>() << pn, pn, pd, vn, vn, vd).finished();
  e->P.topLeftCorner<6, 6>() = s.cwiseAbs2().asDiagonal();
}

void NavigationFilter::ApplyLocal(Entry* e, bool count) {
  const NavInputs& in = e->in;
  // magnetometer: heading only
  if (in.mag_new) {
    NavSensorStats& st = stats_[static_cast<int>(NavSensor::kMag)];
    const double ratio = in.mag_B.norm() / mag_field_W_.norm();
    const Vec3 eul = Euler(e->x.q_WB);
    const double cr = std::cos(eul.x()), sr = std::sin(eul.x()), cp = std::cos(eul.y()), sp = std::sin(eul.y());
    // m_L = R_y(pitch) R_x(roll) m_B
    const Vec3& m = in.mag_B;
    const double my1 = cr * m.y() - sr * m.z();
    const double mz1 = sr * m.y() + cr * m.z();
    const double mLx = cp * m.x() + sp * mz1;
    const double mLy = my1;
    const double decl = std::atan2(mag_field_W_.y(), mag_field_W_.x());
    const double psi_m = decl - std::atan2(mLy, mLx);
    if (!(std::abs(ratio - 1.0) <= params_.mag_norm_tolerance)) {
      if (count) ++st.rejected;
    } else if (!e->yaw_aligned) {
      ResetYaw(e, WrapPi(psi_m));
      e->yaw_aligned = true;
      if (count) ++st.accepted;
    } else {
      // psi_m depends on the true attitude through m_B = Exp(-dtheta) R^T m_W (levelled with the
      // estimated tilt): H = dpsi_m/dm_B [m_hat_B]x. Its yaw part is [0, sin(phi), cos(phi)]/cos(theta);
      // its tilt part is the inclination coupling (a tilt error shifts the levelled heading by about
      // tan(inclination) times itself), which the filter must know to stay consistent.
      const Vec3 mh = e->x.q_WB.toRotationMatrix().transpose() * mag_field_W_;  // predicted field
      const double hx = cp * mh.x() + sp * (sr * mh.y() + cr * mh.z());
      const double hy = cr * mh.y() - sr * mh.z();
      const Vec3 row_x(cp, sp * sr, sp * cr), row_y(0.0, cr, -sr);
      const Eigen::RowVector3d dpsi_dm = (-(hx * row_y - hy * row_x) / (hx * hx + hy * hy)).transpose();
      Eigen::Matrix<double, 1, 1> y(WrapPi(psi_m - eul.z()));
      Eigen::Matrix<double, 1, 15> H = Eigen::Matrix<double, 1, 15>::Zero();
      H.block<1, 3>(0, kErrAtt) = dpsi_dm * Skew(mh);
      Eigen::Matrix<double, 1, 1> R(params_.mag_heading_sigma * params_.mag_heading_sigma);
      GatedUpdate<1>(e, y, H, R, params_.gate_mag, NavSensor::kMag, count);
    }
  }
  // barometer: z = -p_D
  if (in.baro_new) {
    // the baro datum is arbitrary (the sensors report height above the start point): average
    // -p_D_hat - baro_alt over the first baro_datum_time seconds of samples (not fused meanwhile),
    // then fix the offset
    if (std::isnan(baro_offset_)) {
      if (count) {
        if (baro_n_ == 0) baro_t0_ = in.t;
        baro_sum_ += -e->x.p_W.z() - in.baro_alt;
        ++baro_n_;
        ++stats_[static_cast<int>(NavSensor::kBaro)].skipped;
        if (in.t - baro_t0_ >= params_.baro_datum_time - 1e-9) baro_offset_ = baro_sum_ / baro_n_;
      }
    } else {
      Eigen::Matrix<double, 1, 1> y(in.baro_alt + baro_offset_ + e->x.p_W.z());
      Eigen::Matrix<double, 1, 15> H = Eigen::Matrix<double, 1, 15>::Zero();
      H(0, kErrPos + 2) = -1.0;
      Eigen::Matrix<double, 1, 1> R(params_.baro_sigma * params_.baro_sigma);
      GatedUpdate<1>(e, y, H, R, params_.gate_baro, NavSensor::kBaro, count);
    }
  }
  // sonar: range = h / cos(tilt)
  if (in.sonar_new) {
    NavSensorStats& st = stats_[static_cast<int>(NavSensor::kSonar)];
    const Mat3 Rm = e->x.q_WB.toRotationMatrix();
    const double c = Rm(2, 2);
    if (!in.sonar_valid || !(c >= std::cos(params_.sonar_max_tilt)) || c <= 0.0) {
      if (count) ++st.skipped;
    } else {
      const Vec3 r = params_.r_sonar_B();
      const Vec3 e3 = Vec3::UnitZ();
      const Vec3 a = Rm.transpose() * e3;  // world down in body axes
      const double h = -(e->x.p_W.z() + a.dot(r));
      Eigen::Matrix<double, 1, 1> y(in.sonar_range - h / c);
      Eigen::Matrix<double, 1, 15> H = Eigen::Matrix<double, 1, 15>::Zero();
      H(0, kErrPos + 2) = -1.0 / c;
      // d h / d dtheta = -(r x a)', d c / d dtheta = (e3 x a)'
      H.block<1, 3>(0, kErrAtt) = (-r.cross(a) / c - h / (c * c) * e3.cross(a)).transpose();
      Eigen::Matrix<double, 1, 1> R(params_.sonar_sigma * params_.sonar_sigma);
      GatedUpdate<1>(e, y, H, R, params_.gate_sonar, NavSensor::kSonar, count);
    }
  }
}

void NavigationFilter::ApplyGps(Entry* e, const NavInputs& gps, bool count) {
  if (!e->pos_aligned) {
    ResetPosVel(e, gps);
    e->pos_aligned = true;
    if (count) {
      ++stats_[static_cast<int>(NavSensor::kGpsPos)].accepted;
      ++stats_[static_cast<int>(NavSensor::kGpsVel)].accepted;
    }
    return;
  }
  const Vec3 r = params_.r_gps_B();
  const Mat3 I = Mat3::Identity();
  // position
  {
    const Mat3 R = e->x.q_WB.toRotationMatrix();
    const Vec3 y = gps.gps_p_W - (e->x.p_W + R * r);
    Eigen::Matrix<double, 3, 15> H = Eigen::Matrix<double, 3, 15>::Zero();
    H.block<3, 3>(0, kErrPos) = I;
    H.block<3, 3>(0, kErrAtt) = -R * Skew(r);
    const double sn = params_.gps_pos_sigma_ne, sd = params_.gps_pos_sigma_d;
    const Mat3 Rn = Vec3(sn * sn, sn * sn, sd * sd).asDiagonal();
    const bool ok = GatedUpdate<3>(e, y, H, Rn, params_.gate_gps_pos, NavSensor::kGpsPos, count);
    const double t_meas = gps.t - delay_ticks_ * dt_;  // s, time the sample measured
    if (ok) {
      gps_reject_since_ = kNone;
    } else if (std::isnan(gps_reject_since_)) {
      gps_reject_since_ = t_meas;
    } else if (t_meas - gps_reject_since_ >= params_.gps_reset_timeout) {
      ResetPosVel(e, gps);
      ++gps_resets_;
      gps_reject_since_ = kNone;
      return;
    }
  }
  // velocity: z = v + R (w x r)
  {
    const Mat3 R = e->x.q_WB.toRotationMatrix();
    const Vec3 w = e->has_imu ? Vec3(e->in.gyro_B - e->x.b_g) : Vec3::Zero();
    const Vec3 wr = w.cross(r);
    const Vec3 y = gps.gps_v_W - (e->x.v_W + R * wr);
    Eigen::Matrix<double, 3, 15> H = Eigen::Matrix<double, 3, 15>::Zero();
    H.block<3, 3>(0, kErrVel) = I;
    H.block<3, 3>(0, kErrAtt) = -R * Skew(wr);
    H.block<3, 3>(0, kErrGyroBias) = R * Skew(r);
    const double sn = params_.gps_vel_sigma_ne, sd = params_.gps_vel_sigma_d;
    const Mat3 Rn = Vec3(sn * sn, sn * sn, sd * sd).asDiagonal();
    GatedUpdate<3>(e, y, H, Rn, params_.gate_gps_vel, NavSensor::kGpsVel, count);
  }
}

NavEstimate NavigationFilter::Update(const NavInputs& in) {
  CheckInputs(in);
  if (!initialized_) {
    InitializeFromSamples(in);
    return estimate();
  }
  const Entry& last = buf_.back();
  if (std::isfinite(last.t) && std::abs(in.t - last.t - dt_) > 0.01 * dt_)
    throw NavError("NavigationFilter::Update: t = " + std::to_string(in.t) +
                   " does not follow t = " + std::to_string(last.t) + " by dt = " + std::to_string(dt_));
  if (delay_ticks_ == 0 && buf_.size() == 1) {
    // no GPS latency: one entry, propagated in place (Propagate reads each field of prev before it
    // writes that field of next)
    Propagate(buf_.back(), in, &buf_.back());
    ApplyLocal(&buf_.back(), true);
  } else {
    // propagated straight into the new entry (a deque keeps the references to the others valid)
    buf_.emplace_back();
    Propagate(last, in, &buf_.back());
    ApplyLocal(&buf_.back(), true);
    while (static_cast<int>(buf_.size()) > delay_ticks_ + 1) buf_.pop_front();
  }

  if (in.gps_new) {
    // rewind to the tick the sample measured, update there, replay to now
    const int n = static_cast<int>(buf_.size());
    const int j = std::max(0, n - 1 - delay_ticks_);
    ApplyGps(&buf_[j], in, true);
    for (int i = j + 1; i < n; ++i) {
      // in place: Propagate reads each field it writes first (its `in` is the entry's own)
      Propagate(buf_[i - 1], buf_[i].in, &buf_[i]);
      ApplyLocal(&buf_[i], false);
    }
  }
  return estimate();
}

NavEstimate NavigationFilter::estimate() const {
  NavEstimate est;
  if (!initialized_) return est;
  const Entry& e = buf_.back();
  est.p_W = e.x.p_W;
  est.v_W = e.x.v_W;
  est.q_WB = e.x.q_WB;
  est.w_B = e.has_imu ? Vec3(e.in.gyro_B - e.x.b_g) : Vec3::Zero();
  return est;
}

Eigen::Matrix<double, 15, 15> NavigationFilter::covariance() const {
  return initialized_ ? buf_.back().P : InitialCovariance();
}
Eigen::Vector3d NavigationFilter::gyro_bias() const { return initialized_ ? buf_.back().x.b_g : Vec3::Zero(); }
Eigen::Vector3d NavigationFilter::accel_bias() const { return initialized_ ? buf_.back().x.b_a : Vec3::Zero(); }

std::vector<double> NavigationFilter::SaveState() const {
  std::vector<double> out;
  Writer w{&out};
  w.d(kStateMagic);
  w.d(dt_);
  w.d(delay_ticks_);
  w.b(initialized_);
  for (const auto& s : stats_) {
    w.d(s.accepted);
    w.d(s.rejected);
    w.d(s.skipped);
    w.d(s.last_nis);
  }
  w.d(gps_resets_);
  w.d(gps_reject_since_);
  w.d(baro_offset_);
  w.d(baro_sum_);
  w.d(baro_n_);
  w.d(baro_t0_);
  w.d(static_cast<double>(buf_.size()));
  for (const Entry& e : buf_) {
    w.d(e.t);
    w.b(e.has_imu);
    w.b(e.yaw_aligned);
    w.b(e.pos_aligned);
    w.v3(e.x.p_W);
    w.v3(e.x.v_W);
    w.d(e.x.q_WB.w());
    w.d(e.x.q_WB.x());
    w.d(e.x.q_WB.y());
    w.d(e.x.q_WB.z());
    w.v3(e.x.b_g);
    w.v3(e.x.b_a);
    out.insert(out.end(), e.P.data(), e.P.data() + 225);
    const NavInputs& in = e.in;
    w.d(in.t);
    w.v3(in.gyro_B);
    w.v3(in.acc_B);
    w.b(in.gps_new);
    w.v3(in.gps_p_W);
    w.v3(in.gps_v_W);
    w.b(in.mag_new);
    w.v3(in.mag_B);
    w.b(in.baro_new);
    w.d(in.baro_alt);
    w.b(in.sonar_new);
    w.d(in.sonar_range);
    w.b(in.sonar_valid);
  }
  return out;
}

void NavigationFilter::RestoreState(const std::vector<double>& state) {
  Reader r{state};
  if (r.d() != kStateMagic) throw NavError("NavigationFilter::RestoreState: not a navigation filter state");
  if (r.d() != dt_ || r.d() != delay_ticks_)
    throw NavError("NavigationFilter::RestoreState: the state was saved with another dt or GPS latency");
  const bool init = r.b();
  decltype(stats_) stats;
  for (auto& s : stats) {
    s.accepted = static_cast<int>(r.d());
    s.rejected = static_cast<int>(r.d());
    s.skipped = static_cast<int>(r.d());
    s.last_nis = r.d();
  }
  const int resets = static_cast<int>(r.d());
  const double since = r.d();
  const double baro_offset = r.d();
  const double baro_sum = r.d();
  const int baro_n = static_cast<int>(r.d());
  const double baro_t0 = r.d();
  const double n = r.d();
  if (!(n >= 0 && n <= delay_ticks_ + 1 && n == std::floor(n)) || (init && n < 1))
    throw NavError("NavigationFilter::RestoreState: bad buffer length");
  std::deque<Entry> buf;
  for (int k = 0; k < static_cast<int>(n); ++k) {
    Entry e;
    e.t = r.d();
    e.has_imu = r.b();
    e.yaw_aligned = r.b();
    e.pos_aligned = r.b();
    e.x.p_W = r.v3();
    e.x.v_W = r.v3();
    const double qw = r.d(), qx = r.d(), qy = r.d(), qz = r.d();
    e.x.q_WB = Eigen::Quaterniond(qw, qx, qy, qz);
    e.x.b_g = r.v3();
    e.x.b_a = r.v3();
    for (int i = 0; i < 225; ++i) e.P.data()[i] = r.d();
    NavInputs& in = e.in;
    in.t = r.d();
    in.gyro_B = r.v3();
    in.acc_B = r.v3();
    in.gps_new = r.b();
    in.gps_p_W = r.v3();
    in.gps_v_W = r.v3();
    in.mag_new = r.b();
    in.mag_B = r.v3();
    in.baro_new = r.b();
    in.baro_alt = r.d();
    in.sonar_new = r.b();
    in.sonar_range = r.d();
    in.sonar_valid = r.b();
    buf.push_back(e);
  }
  if (r.i != state.size()) throw NavError("NavigationFilter::RestoreState: state vector too long");
  initialized_ = init;
  stats_ = stats;
  gps_resets_ = resets;
  gps_reject_since_ = since;
  baro_offset_ = baro_offset;
  baro_sum_ = baro_sum;
  baro_n_ = baro_n;
  baro_t0_ = baro_t0;
  buf_ = std::move(buf);
}

}  // namespace helisim::sim
