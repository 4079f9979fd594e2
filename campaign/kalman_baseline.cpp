#include "campaign/kalman_baseline.h"

#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <unsupported/Eigen/MatrixFunctions>

#include "common/controls.h"
#include "dynamics/linearize.h"
#include "dynamics/trim.h"
#include "dynamics/vehicle.h"
#include "sensors/measurement_model.h"
#include "sensors/noise.h"
#include "sensors/rng.h"
#include "sensors/suite.h"
#include "sim/errors.h"
#include "sim/start.h"
#include "sim/wind.h"
#include "sim/world.h"

namespace helisim::campaign {
namespace {

using dynamics::State;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using SensorChannel = sensors::Channel;

constexpr double kPi = 3.14159265358979323846;
constexpr double kSqrt3 = 1.73205080756887729353;
constexpr int kNx = dynamics::kNumErrorStates;    // 16
constexpr int kNu = dynamics::kNumInputs;         // 4
constexpr int kNwind = dynamics::kNumWindInputs;  // dv_W (3), dw_B (3)
constexpr int kNdryden = 8;
// rank tolerance of the observable part: the slow hover modes at 100 Hz make the observability
// staircase's singular values below ~1e-8 numerical noise
constexpr double kObservabilityTol = 1e-7;

// The truth the sensors see at state x with the input u and wind in force (the specific force and
// the angular acceleration only for the accelerometers, the one group that needs them).
sensors::TruthSample TruthAt(const State& x, const dynamics::Controls& u, const dynamics::Wind& wind,
                             const dynamics::VehicleParams& veh, const dynamics::Environment& env, bool accelerations) {
  sensors::TruthSample t;
  t.p_W = x.segment<3>(dynamics::kPosN);
  t.q_WB = dynamics::AttitudeOf(x);
  const Eigen::Matrix3d R_WB = t.q_WB.normalized().toRotationMatrix();
  const Eigen::Vector3d v_B = x.segment<3>(dynamics::kVelU);
  t.v_W = R_WB * v_B;
  t.w_B = x.segment<3>(dynamics::kP);
  t.omega_rotor = x[dynamics::kOmega];
  if (accelerations) {
    State xdot;
    dynamics::AuxOutputs aux;
    dynamics::Derivatives(0.0, x, u, wind, veh, env, &xdot, &aux);
    t.dw_B = xdot.segment<3>(dynamics::kP);
    t.f_B = aux.specific_force_B;
  }
  return t;
}

// The ideal (noise-free, undelayed) value of one channel at state x with the input u and wind in
// force (sensors/measurement_model.h); the GPS channels give the antenna's current value (the
// latency is modelled outside).
struct ChannelMeasurement {
  sensors::SensorGeometry geometry;
  double baro_ref_down = 0.0;  // m, NED z of the first sample (baro zero)
  const dynamics::VehicleParams* vehicle = nullptr;
  const dynamics::Environment* environment = nullptr;
  SensorChannel channel = sensors::kGyroX;

  double operator()(const State& x, const dynamics::Controls& u, const dynamics::Wind& wind) const {
    const sensors::Group group = sensors::GroupOf(channel);
    std::array<bool, sensors::kNumGroups> groups{};
    groups[group] = true;
    const sensors::TruthSample truth = TruthAt(x, u, wind, *vehicle, *environment, group == sensors::kGroupAcc);
    return sensors::IdealReadings(geometry, truth, baro_ref_down, nullptr, groups).value[channel];
  }
};

// The operating point of a (possibly perturbed) scenario: the one sim/run.cpp starts from.
struct OperatingPoint {
  State x0 = State::Zero();  // the run's initial state: at the hover trim, in the air or on the skids
  dynamics::Controls u0;     // saturated trim controls
  dynamics::Wind wind0;      // mean wind (+ gusts at t = 0)
};

OperatingPoint TrimAt(const sim::Scenario& s, bool perturbed) {
  OperatingPoint op;
  const sim::World world(s.world);
  const sim::WindModel wind(s.wind, s.gusts, 0);  // only its value at t = 0: no draws
  const dynamics::HoverStart start = sim::HoverStartOf(s, world, wind);
  op.wind0.v_W = start.wind_W;
  dynamics::HoverPoint hover;
  try {
    hover = dynamics::HoverOperatingPoint(start, s.vehicle, s.environment);
  } catch (const dynamics::TrimError& e) {
    throw sim::SetupError(std::string("Kalman baseline: hover trim failed") +
                          (perturbed ? " for the vehicle with perturbed parameters" : "") + ": " + e.what());
  }
  op.x0 = hover.x0;
  op.u0 = dynamics::Saturate(hover.trim.u, s.vehicle);
  return op;
}

// d h / d (dx, du, dwind) at the operating point by central differences.
struct OutputJacobian {
  double h0 = 0.0;
  Eigen::RowVectorXd Cx, Du, Dw;
};

OutputJacobian LinearizeOutput(const ChannelMeasurement& h_of, const OperatingPoint& op) {
  OutputJacobian j;
  j.h0 = h_of(op.x0, op.u0, op.wind0);
  j.Cx.resize(kNx);
  j.Du.resize(kNu);
  j.Dw.resize(kNwind);
  for (int i = 0; i < kNx; ++i) {
    const double h = dynamics::ErrorStateStep(op.x0, i);
    VectorXd d = VectorXd::Zero(kNx);
    d[i] = h;
    const double yp = h_of(dynamics::ApplyError(op.x0, d), op.u0, op.wind0);
    const double ym = h_of(dynamics::ApplyError(op.x0, -d), op.u0, op.wind0);
    j.Cx[i] = (yp - ym) / (2.0 * h);
  }
  const VectorXd u0 = dynamics::ControlsToVector(op.u0);
  for (int i = 0; i < kNu; ++i) {
    const double h = 1e-6;
    VectorXd up = u0, um = u0;
    up[i] += h;
    um[i] -= h;
    j.Du[i] = (h_of(op.x0, dynamics::ControlsFromVector(up), op.wind0) -
               h_of(op.x0, dynamics::ControlsFromVector(um), op.wind0)) /
              (2.0 * h);
  }
  for (int i = 0; i < kNwind; ++i) {
    const double h = dynamics::WindStep(op.wind0, i);
    dynamics::WindVector d = dynamics::WindVector::Zero();
    d[i] = h;
    j.Dw[i] =
        (h_of(op.x0, op.u0, dynamics::WindPlus(op.wind0, d)) - h_of(op.x0, op.u0, dynamics::WindPlus(op.wind0, -d))) /
        (2.0 * h);
  }
  return j;
}

// Van Loan: Phi = e^{A h}, Qd = int_0^h e^{A s} B B' e^{A' s} ds.
void VanLoan(const MatrixXd& A, const MatrixXd& B, double h, MatrixXd* phi, MatrixXd* qd) {
  const int n = static_cast<int>(A.rows());
  MatrixXd m = MatrixXd::Zero(2 * n, 2 * n);
  m.topLeftCorner(n, n) = -A * h;
  m.topRightCorner(n, n) = B * B.transpose() * h;
  m.bottomRightCorner(n, n) = A.transpose() * h;
  const MatrixXd e = m.exp();
  *phi = e.bottomRightCorner(n, n).transpose();
  MatrixXd q = *phi * e.topRightCorner(n, n);
  *qd = 0.5 * (q + q.transpose());
}

Eigen::Matrix3d GroupA(double rho) {
  Eigen::Matrix3d a;
  a << -1.0, 0.0, 0.0, 1.0, -1.0, 0.0, kSqrt3 / rho, (1.0 - kSqrt3) / rho, -1.0 / rho;
  return a;
}

void ScaleField(double* v, Rng* rng, double e) { *v *= rng->Uniform() < 0.5 ? (1.0 - e) : (1.0 + e); }

void CheckErrorFraction(double e) {
  if (!(std::isfinite(e) && e >= 0.0 && e < 1.0)) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "Kalman baseline: error fraction = %g. Violated constraint: 0 <= error < 1", e);
    throw sim::UsageError(buf);
  }
}

// Keeps the states with a path to the output in the graph of the exact nonzeros of (A, C): the
// others never influence the output (nor the kept states), so removing them is exact.
void PruneStructurallyUnobservable(fdi::LinearGaussianSystem* sys, std::vector<std::string>* names) {
  const int n = static_cast<int>(sys->A.rows());
  std::vector<bool> keep(n, false);
  for (int j = 0; j < n; ++j) keep[j] = (sys->C.col(j).array() != 0.0).any();
  for (bool grew = true; grew;) {
    grew = false;
    for (int j = 0; j < n; ++j) {
      if (keep[j]) continue;
      for (int i = 0; i < n; ++i) {
        if (keep[i] && sys->A(i, j) != 0.0) {
          keep[j] = grew = true;
          break;
        }
      }
    }
  }
  std::vector<int> idx;
  for (int j = 0; j < n; ++j)
    if (keep[j]) idx.push_back(j);
  const int r = static_cast<int>(idx.size());
  if (r == n) return;
  MatrixXd A(r, r), B(r, sys->B.cols()), C(sys->C.rows(), r), Q(r, r);
  std::vector<std::string> kept;
  for (int a = 0; a < r; ++a) {
    B.row(a) = sys->B.row(idx[a]);
    C.col(a) = sys->C.col(idx[a]);
    for (int b = 0; b < r; ++b) {
      A(a, b) = sys->A(idx[a], idx[b]);
      Q(a, b) = sys->Q(idx[a], idx[b]);
    }
    kept.push_back((*names)[idx[a]]);
  }
  sys->A = A;
  sys->B = B;
  sys->C = C;
  sys->Q = Q;
  *names = kept;
}

}  // namespace

fdi::LinearGaussianSystem RemoveUnobservableUnitModes(const fdi::LinearGaussianSystem& system, double tol) {
  fdi::LinearGaussianSystem out = system;
  for (;;) {
    const int n = static_cast<int>(out.A.rows());
    if (n <= 1) return out;
    Eigen::EigenSolver<MatrixXd> es(out.A);
    const double c_norm = std::max(out.C.norm(), 1e-300);
    int found = -1;
    for (int i = 0; i < n; ++i) {
      const std::complex<double> lam = es.eigenvalues()[i];
      if (std::abs(lam.imag()) > 1e-12 || std::abs(lam.real() - 1.0) > 1e-6) continue;
      VectorXd v = es.eigenvectors().col(i).real();
      if (v.norm() == 0.0) continue;
      v.normalize();
      if ((out.C * v).norm() <= tol * c_norm) {
        found = i;
        break;
      }
    }
    if (found < 0) return out;
    VectorXd v = es.eigenvectors().col(found).real().normalized();
    // orthonormal basis of the complement of v: the last n - 1 columns of a Householder reflector
    const Eigen::HouseholderQR<MatrixXd> qr(v);
    const MatrixXd Qfull = qr.householderQ() * MatrixXd::Identity(n, n);
    const MatrixXd T = Qfull.rightCols(n - 1);
    out.A = T.transpose() * out.A * T;
    out.B = T.transpose() * out.B;
    out.C = out.C * T;
    const MatrixXd q = T.transpose() * out.Q * T;
    out.Q = 0.5 * (q + q.transpose());
    if (out.S.size() != 0) out.S = T.transpose() * out.S;
  }
}

DrydenStateSpace DrydenContinuousModel(const sim::WindParams& wind, double altitude_m, double airspeed_mps) {
  if (!(std::isfinite(airspeed_mps) && airspeed_mps >= 0.0)) {
    throw sim::WindError("DrydenContinuousModel: airspeed must be finite and >= 0");
  }
  const sim::DrydenScales sc = sim::LowAltitudeDryden(altitude_m, wind.w20, wind.min_altitude);
  const double v = std::max(airspeed_mps, wind.v_floor);
  const double b = wind.rotor_diameter;
  const double t_u = sc.L_u / v, t_v = sc.L_u / v, t_w = sc.L_w / v, t_p = 4.0 * b / (kPi * v);
  const double rho_r = 3.0 * b / (kPi * sc.L_u), rho_q = 4.0 * b / (kPi * sc.L_w);
  DrydenStateSpace m;
  m.A = MatrixXd::Zero(kNdryden, kNdryden);
  m.B = MatrixXd::Zero(kNdryden, 4);
  m.C = MatrixXd::Zero(6, kNdryden);
  m.A(0, 0) = -1.0 / t_u;
  m.B(0, 0) = std::sqrt(2.0 / t_u);
  m.A.block<3, 3>(1, 1) = GroupA(rho_r) / t_v;
  m.B(1, 1) = std::sqrt(1.0 / t_v);
  m.A.block<3, 3>(4, 4) = GroupA(rho_q) / t_w;
  m.B(4, 2) = std::sqrt(1.0 / t_w);
  m.A(7, 7) = -1.0 / t_p;
  m.B(7, 3) = std::sqrt(2.0 / t_p);
  const Eigen::RowVector3d out_y(kSqrt3, 1.0 - kSqrt3, 0.0);
  const Eigen::RowVector3d out_rate(kSqrt3, 1.0 - kSqrt3, -1.0);
  m.C(0, 0) = sc.sigma_u;
  m.C.block<1, 3>(1, 1) = sc.sigma_u * out_y;
  m.C.block<1, 3>(2, 4) = sc.sigma_w * out_y;
  if (wind.rates_enabled != 0.0) {
    m.C(3, 7) = sim::DrydenSigmaP(sc.sigma_w, sc.L_w, b);
    m.C.block<1, 3>(4, 4) = -sc.sigma_w * kPi / (4.0 * b) * out_rate;
    m.C.block<1, 3>(5, 1) = sc.sigma_u * kPi / (3.0 * b) * out_rate;
  }
  return m;
}

sim::Scenario PerturbedScenario(const sim::Scenario& s, double error_fraction, uint64_t error_seed) {
  CheckErrorFraction(error_fraction);
  sim::Scenario p = s;
  if (error_fraction == 0.0) return p;
  const double e = error_fraction;
  Rng rng = Rng::ForComponent(error_seed, "kalman_baseline.parameter_errors");
  for (const auto& f : dynamics::VehicleParamSpecs()) ScaleField(&(p.vehicle.*(f.member)), &rng, e);
  ScaleField(&p.wind.w20, &rng, e);
  ScaleField(&p.wind.v_floor, &rng, e);
  ScaleField(&p.wind.rotor_diameter, &rng, e);
  for (int c = 0; c < sensors::kNumChannels; ++c) {
    sensors::ChannelNoise& n = p.sensors.noise[c];
    for (double* v : {&n.noise_density, &n.noise_sigma, &n.bias_sigma, &n.bias_tau, &n.random_walk,
                      &n.turn_on_bias_sigma, &n.constant_bias, &n.scale_factor, &n.resolution}) {
      ScaleField(v, &rng, e);
    }
  }
  return p;
}

std::string KalmanBaselineMethodName(double error_fraction) {
  if (error_fraction == 0.0) return "kalman";
  char buf[48];
  std::snprintf(buf, sizeof buf, "kalman_error_%g", 100.0 * error_fraction);
  return buf;
}

fdi::LinearGaussianSystem LinearSensorSystem(const sim::Scenario& scenario, sensors::Channel channel,
                                             double error_fraction, uint64_t error_seed,
                                             std::vector<std::string>* state_names) {
  CheckErrorFraction(error_fraction);
  if (channel < 0 || channel >= sensors::kNumChannels) throw sim::UsageError("Kalman baseline: channel out of range");
  if (channel == sensors::kSonar) {
    throw sim::UsageError("Kalman baseline: the sonar channel is not modelled (its out-of-range output is not linear)");
  }
  const bool perturbed = error_fraction > 0.0;
  const sim::Scenario s = perturbed ? PerturbedScenario(scenario, error_fraction, error_seed) : scenario;
  const double dt = s.dt();
  const sensors::Group group = sensors::GroupOf(channel);
  const int n_ticks = sensors::SampleTicks(s.sensors, group, dt);
  if (n_ticks < 1) {
    throw sim::UsageError("Kalman baseline: the sensor rate must divide the control rate (whole ticks per sample)");
  }
  const double period = n_ticks * dt;

  const OperatingPoint op = TrimAt(s, perturbed);
  ChannelMeasurement measurement;
  measurement.geometry = sensors::SensorGeometryOf(s.sensors);
  measurement.baro_ref_down = op.x0[dynamics::kPosD];
  measurement.vehicle = &s.vehicle;
  measurement.environment = &s.environment;
  measurement.channel = channel;

  // plant, ZOH over one tick in (du, dwind)
  const dynamics::LinearModel lin = dynamics::Linearize(op.x0, op.u0, op.wind0, s.vehicle, s.environment);
  const MatrixXd Ew = dynamics::LinearizeWind(op.x0, op.u0, op.wind0, s.vehicle, s.environment);
  MatrixXd mz = MatrixXd::Zero(kNx + kNu + kNwind, kNx + kNu + kNwind);
  mz.topLeftCorner(kNx, kNx) = lin.A * dt;
  mz.block(0, kNx, kNx, kNu) = lin.B * dt;
  mz.block(0, kNx + kNu, kNx, kNwind) = Ew * dt;
  const MatrixXd ez = mz.exp();
  const MatrixXd Ad = ez.topLeftCorner(kNx, kNx);
  const MatrixXd Bd = ez.block(0, kNx, kNx, kNu);
  const MatrixXd Ed = ez.block(0, kNx + kNu, kNx, kNwind);

  // turbulence (altitude above the local ground, airspeed relative to the mean air mass = 0)
  const bool turb = s.wind.turbulence_enabled != 0.0;
  const int nw = turb ? kNdryden : 0;
  MatrixXd Cw = MatrixXd::Zero(kNwind, nw), Phi_w, Q_w;
  if (turb) {
    const DrydenStateSpace dry = DrydenContinuousModel(s.wind, s.initial.altitude, 0.0);
    VanLoan(dry.A, dry.B, dt, &Phi_w, &Q_w);
    const double ch = std::cos(s.initial.heading), sh = std::sin(s.initial.heading);
    Eigen::Matrix3d R_WT;
    R_WT << ch, -sh, 0.0, sh, ch, 0.0, 0.0, 0.0, 1.0;
    Cw.topRows(3) = R_WT * dry.C.topRows(3);
    Cw.bottomRows(3) = dry.C.bottomRows(3);
  }

  // GPS latency: delay line of L - 1 scalars
  const int latency = group == sensors::kGroupGps ? sensors::LatencyTicks(s.sensors.gps, dt) : 0;
  const int nd = latency >= 2 ? latency - 1 : 0;
  const int nf = kNx + nw + nd;

  const OutputJacobian oj = LinearizeOutput(measurement, op);

  // fast model xi_k = [dx_{k-1}; x_w,{k-1}; delay], y_k = H xi_k + J v_k
  MatrixXd F = MatrixXd::Zero(nf, nf), G = MatrixXd::Zero(nf, kNu), Q = MatrixXd::Zero(nf, nf);
  F.topLeftCorner(kNx, kNx) = Ad;
  G.topRows(kNx) = Bd;
  if (turb) {
    F.block(0, kNx, kNx, nw) = Ed * Cw;
    F.block(kNx, kNx, nw, nw) = Phi_w;
    Q.block(kNx, kNx, nw, nw) = Q_w;
  }
  if (nd > 0) {
    F.block(kNx + nw, 0, 1, kNx) = oj.Cx;  // d1_{k+1} = m_{k-1}
    for (int i = 1; i < nd; ++i) F(kNx + nw + i, kNx + nw + i - 1) = 1.0;
  }
  Eigen::RowVectorXd H = Eigen::RowVectorXd::Zero(nf);
  Eigen::RowVectorXd J = Eigen::RowVectorXd::Zero(kNu);
  if (latency == 0) {
    H.head(kNx) = oj.Cx * Ad;
    if (turb) H.segment(kNx, nw) = (oj.Cx * Ed + oj.Dw) * Cw;
    J = oj.Cx * Bd + oj.Du;
  } else if (latency == 1) {
    H.head(kNx) = oj.Cx;
  } else {
    H[kNx + nw + nd - 1] = 1.0;
  }

  // lift to the sensor period
  MatrixXd FN = MatrixXd::Identity(nf, nf), GN = MatrixXd::Zero(nf, kNu), QN = MatrixXd::Zero(nf, nf);
  for (int i = 0; i < n_ticks; ++i) {
    GN += FN * G;
    QN += FN * Q * FN.transpose();
    FN = F * FN;
  }

  // sensor error states at the sensor period
  const sensors::ChannelNoise& noise = s.sensors.noise[channel];
  // a Gauss-Markov bias whose correlation time exceeds the flight is, over the flight, an unknown
  // constant (prior sigma_b) plus a random walk of intensity 2 sigma_b^2 / tau: folded into the
  // random-walk state (two near-unit modes seen only through their sum are near-unobservable)
  const double D = s.duration > 0.0 ? s.duration : 1.0;
  const bool gm_slow = noise.bias_sigma > 0.0 && noise.bias_tau > D;
  const bool has_gm = noise.bias_sigma > 0.0 && !gm_slow;
  double rw_intensity =
      noise.random_walk * noise.random_walk + noise.turn_on_bias_sigma * noise.turn_on_bias_sigma / D;  // unit^2 / s
  if (gm_slow) {
    rw_intensity +=
        2.0 * noise.bias_sigma * noise.bias_sigma / noise.bias_tau + noise.bias_sigma * noise.bias_sigma / D;
  }
  const double rw_var = rw_intensity * period;
  const bool has_rw = rw_var > 0.0;
  const int nb = (has_gm ? 1 : 0) + (has_rw ? 1 : 0);
  const int n = nf + nb;
  const double sf = 1.0 + noise.scale_factor;

  fdi::LinearGaussianSystem sys;
  sys.dt = period;
  sys.A = MatrixXd::Zero(n, n);
  sys.B = MatrixXd::Zero(n, kNu);
  sys.C = MatrixXd::Zero(1, n);
  sys.D = sf * J;
  sys.Q = MatrixXd::Zero(n, n);
  sys.A.topLeftCorner(nf, nf) = FN;
  sys.B.topRows(nf) = GN;
  sys.Q.topLeftCorner(nf, nf) = 0.5 * (QN + QN.transpose());
  sys.C.leftCols(nf) = sf * H;
  int k = nf;
  if (has_gm) {
    const double phi = sensors::GaussMarkovTransition(noise, period);
    sys.A(k, k) = phi;
    sys.Q(k, k) = noise.bias_sigma * noise.bias_sigma * (1.0 - phi * phi);
    sys.C(0, k) = 1.0;
    ++k;
  }
  if (has_rw) {
    sys.A(k, k) = 1.0;
    sys.Q(k, k) = rw_var;
    sys.C(0, k) = 1.0;
  }
  // white noise plus the quantization's uniform error
  sys.R =
      MatrixXd::Constant(1, 1, sensors::WhiteNoiseVariance(noise, period) + noise.resolution * noise.resolution / 12.0);
  std::vector<std::string> names = lin.state_names;
  if (turb) {
    for (const char* w :
         {"dryden_u", "dryden_v1", "dryden_v2", "dryden_vr", "dryden_w1", "dryden_w2", "dryden_wq", "dryden_p"}) {
      names.push_back(w);
    }
  }
  for (int i = 0; i < nd; ++i) names.push_back("gps_delay_" + std::to_string(i + 1));
  if (has_gm) names.push_back("bias_gm");
  if (has_rw) names.push_back("bias_rw");
  PruneStructurallyUnobservable(&sys, &names);
  if (state_names) *state_names = names;
  sys.inputs.assign(common::kControlNames.begin(), common::kControlNames.end());
  sys.outputs = {sensors::ChannelName(channel)};
  sys.input_offset = dynamics::ControlsToVector(op.u0);
  sys.output_offset = VectorXd::Constant(1, sf * oj.h0 + noise.constant_bias);
  return sys;
}

fdi::Bank KalmanBaselineBank(const sim::Scenario& s, const std::vector<std::string>& outputs, double error_fraction,
                             uint64_t error_seed) {
  CheckErrorFraction(error_fraction);
  if (outputs.empty()) throw sim::UsageError("Kalman baseline: no output channels given");
  std::vector<SensorChannel> channels;
  for (const auto& name : outputs) {
    const auto c = sensors::ParseChannel(name);
    if (!c) {
      std::string known;
      for (int i = 0; i < sensors::kNumChannels; ++i) {
        if (i == sensors::kSonar) continue;
        known += (known.empty() ? "" : ", ") + std::string(sensors::ChannelName(static_cast<SensorChannel>(i)));
      }
      throw sim::UsageError("Kalman baseline: unknown output channel '" + name + "'; known channels: " + known);
    }
    channels.push_back(*c);
  }
  fdi::Bank bank;
  for (SensorChannel c : channels) {
    const fdi::LinearGaussianSystem sys =
        RemoveUnobservableUnitModes(LinearSensorSystem(s, c, error_fraction, error_seed));
    fdi::StateSpaceModel m = fdi::KalmanPredictorModel(sys, kObservabilityTol);
    m.method = KalmanBaselineMethodName(error_fraction);
    bank.models.push_back(std::move(m));
  }
  return bank;
}

}  // namespace helisim::campaign
