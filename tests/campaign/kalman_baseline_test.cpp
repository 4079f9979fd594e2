// The Kalman baseline's linear model: it reproduces the nonlinear simulator's open-loop response,
// its observable part drops what a channel cannot see, the Dryden part has the spec's variances,
// on a fault-free closed-loop flight the tuned predictor's innovations match their predicted
// variance and are no larger than those of the 20%-off filter, and it is built at the point the
// run starts from, also on the ground.
#include "campaign/kalman_baseline.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include "dynamics/linearize.h"
#include "dynamics/trim.h"
#include "dynamics/vehicle.h"
#include "fdi/kalman.h"
#include "fdi/model.h"
#include "sensors/suite.h"
#include "sim/errors.h"
#include "sim/log.h"
#include "sim/wind.h"
#include "tests/sim/sim_test_util.h"

using namespace helisim;
using namespace helisim::sim;
using namespace helisim::campaign;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

const std::vector<std::string> kPaperChannels = {"gyro_x", "gyro_y", "gyro_z", "acc_x", "acc_y", "acc_z",
                                                 "mag_x",  "mag_y",  "mag_z",  "gps_x", "gps_y", "gps_z"};

sensors::Channel Ch(const std::string& name) { return *sensors::ParseChannel(name); }

int TicksPerSample(const sim::Scenario& s, sensors::Channel c) {
  return static_cast<int>(std::lround(1.0 / (sensors::GroupRate(s.sensors, sensors::GroupOf(c)) * s.dt())));
}

// RK4 over one control tick with u and wind held (1 ms substeps).
dynamics::State StepRk4(const dynamics::State& x0, const dynamics::Controls& u, const dynamics::Wind& w,
                        const sim::Scenario& s, double dt) {
  const int sub = 10;
  const double h = dt / sub;
  dynamics::State x = x0, k1, k2, k3, k4;
  for (int i = 0; i < sub; ++i) {
    dynamics::Derivatives(0, x, u, w, s.vehicle, s.environment, &k1);
    dynamics::Derivatives(0, x + 0.5 * h * k1, u, w, s.vehicle, s.environment, &k2);
    dynamics::Derivatives(0, x + 0.5 * h * k2, u, w, s.vehicle, s.environment, &k3);
    dynamics::Derivatives(0, x + h * k3, u, w, s.vehicle, s.environment, &k4);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    x.segment<4>(dynamics::kQw).normalize();
  }
  return x;
}

// Innovation statistics of a model on every N-th row of a log, after a warm-up.
struct InnovationStats {
  double mean_square = 0.0, variance = 0.0, predicted = 0.0;
  int samples = 0;
};

InnovationStats Innovations(const fdi::StateSpaceModel& m, const sim::MemoryLog& log, int every, double warmup_s) {
  const auto& t = log.Column("t");
  std::vector<size_t> rows;
  for (size_t k = 0; k < t.size(); k += every) rows.push_back(k);
  const int n = static_cast<int>(rows.size());
  MatrixXd u(4, n), y(1, n);
  const char* in[] = {"u_col", "u_lat", "u_lon", "u_ped"};
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < 4; ++i) u(i, j) = log.Column(in[i])[rows[j]];
    y(0, j) = log.Column(m.outputs[0])[rows[j]];
  }
  const MatrixXd yhat = fdi::PredictOneStep(m, u, y);
  double s1 = 0.0, s2 = 0.0;
  int cnt = 0;
  for (int j = 0; j < n; ++j) {
    if (t[rows[j]] < warmup_s) continue;
    const double e = y(0, j) - yhat(0, j);
    s1 += e;
    s2 += e * e;
    ++cnt;
  }
  InnovationStats r;
  r.mean_square = s2 / cnt;
  r.variance = r.mean_square - (s1 / cnt) * (s1 / cnt);
  r.samples = cnt;
  r.predicted = m.innovation_covariance(0, 0) * m.output_scale[0] * m.output_scale[0];
  return r;
}

}  // namespace

TEST(KalmanBaseline, DrydenModelHasTheSpecVariances) {
  sim::WindParams w;
  w.turbulence_enabled = 1;
  w.w20 = sim::W20Of(sim::TurbulenceIntensity::kModerate);
  const double alt = 20.0;
  const DrydenStateSpace d = DrydenContinuousModel(w, alt, 0.0);
  // stationary covariance: A P + P A' + B B' = 0 (Kronecker form)
  const int n = static_cast<int>(d.A.rows());
  const MatrixXd I = MatrixXd::Identity(n, n);
  MatrixXd K = MatrixXd::Zero(n * n, n * n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) K.block(c * n, r * n, n, n) += I(c, r) * d.A + d.A(c, r) * I;
  MatrixXd bbt = d.B * d.B.transpose();
  const VectorXd vp = K.fullPivLu().solve(-Eigen::Map<VectorXd>(bbt.data(), n * n));
  const MatrixXd P = Eigen::Map<const MatrixXd>(vp.data(), n, n);
  const MatrixXd cov = d.C * P * d.C.transpose();
  const sim::DrydenScales sc = sim::LowAltitudeDryden(alt, w.w20, w.min_altitude);
  EXPECT_NEAR(cov(0, 0), sc.sigma_u * sc.sigma_u, 1e-9 * cov(0, 0));
  EXPECT_NEAR(cov(1, 1), sc.sigma_u * sc.sigma_u, 1e-9 * cov(1, 1));
  EXPECT_NEAR(cov(2, 2), sc.sigma_w * sc.sigma_w, 1e-9 * cov(2, 2));
  const double sp = sim::DrydenSigmaP(sc.sigma_w, sc.L_w, w.rotor_diameter);
  EXPECT_NEAR(cov(3, 3), sp * sp, 1e-9 * cov(3, 3));
  EXPECT_NEAR(cov(0, 1), 0.0, 1e-12);  // u, v, w mutually independent
  EXPECT_NEAR(cov(1, 2), 0.0, 1e-12);
  // the airspeed floor: hover and 5 m/s give the same model
  const DrydenStateSpace d5 = DrydenContinuousModel(w, alt, 5.0);
  EXPECT_LT((d5.A - d.A).norm(), 1e-12 * d.A.norm());
  const DrydenStateSpace d10 = DrydenContinuousModel(w, alt, 10.0);
  EXPECT_NEAR(d10.A(0, 0), 2.0 * d.A(0, 0), 1e-12);  // time scales L / V
}

TEST(KalmanBaseline, OpenLoopStepResponseMatchesTheNonlinearSimulator) {
  const sim::Scenario s = test_util::DefaultScenario(60.0);
  const double dt = s.dt();
  // trim as the run does (flat ground at 0, mean wind, initial heading and altitude)
  sim::WindModel wm(s.wind, s.gusts, 1);
  dynamics::Wind wind;
  wind.v_W = wm.MeanWind_W();
  dynamics::TrimRequest req;
  req.heading = s.initial.heading;
  req.altitude = s.initial.altitude;
  req.wind_W = wind.v_W;
  const dynamics::TrimResult trim = dynamics::Trim(req, s.vehicle, s.environment);
  dynamics::State x = trim.x;
  x[dynamics::kPosN] = s.initial.north;
  x[dynamics::kPosE] = s.initial.east;
  x[dynamics::kPosD] = -s.initial.altitude;
  const dynamics::Controls u0 = dynamics::Saturate(trim.u, s.vehicle);
  dynamics::Controls du;
  du.col = 0.001;
  du.lat = 0.0003;
  du.lon = -0.0003;
  du.ped = 0.001;

  // nonlinear, open loop, ideal sensors; row k: y_k with the input in force at t_k
  sensors::SensorParams sp = s.sensors;
  sp.noise = sensors::IdealChannelNoise();
  sensors::SensorSuite suite(sp, dt, 1);
  const int k_step = 19;  // applied over [t_19, t_20): first in force in row 20, a multiple of 2 and 10
  const int rows = 121;   // 1 s after the step
  std::vector<std::vector<double>> y(sensors::kNumChannels, std::vector<double>(rows));
  std::vector<dynamics::Controls> v(rows);
  dynamics::Controls u_prev = u0;
  for (int k = 0; k < rows; ++k) {
    dynamics::State xdot;
    dynamics::AuxOutputs aux;
    dynamics::Derivatives(0, x, u_prev, wind, s.vehicle, s.environment, &xdot, &aux);
    sensors::TruthSample tr;
    tr.tick = k;
    tr.t = k * dt;
    tr.p_W = x.segment<3>(dynamics::kPosN);
    tr.q_WB = dynamics::AttitudeOf(x).normalized();
    tr.v_W = tr.q_WB * Eigen::Vector3d(x.segment<3>(dynamics::kVelU));
    tr.w_B = x.segment<3>(dynamics::kP);
    tr.dw_B = xdot.segment<3>(dynamics::kP);
    tr.f_B = aux.specific_force_B;
    tr.omega_rotor = x[dynamics::kOmega];
    const sensors::Readings rd = suite.Sample(tr, nullptr);
    for (int c = 0; c < sensors::kNumChannels; ++c) y[c][k] = rd.value[c];
    v[k] = u_prev;
    dynamics::Controls u = u0;
    if (k >= k_step) {
      u.col += du.col;
      u.lat += du.lat;
      u.lon += du.lon;
      u.ped += du.ped;
    }
    x = StepRk4(x, u, wind, s, dt);
    u_prev = u;
  }

  for (const std::string name : {"gyro_x", "gyro_y", "gyro_z", "acc_x", "acc_y", "acc_z", "mag_x", "mag_y", "mag_z",
                                 "gps_x", "gps_y", "gps_z", "gps_vx", "rpm", "baro_alt"}) {
    SCOPED_TRACE(name);
    const sensors::Channel c = Ch(name);
    const fdi::LinearGaussianSystem sys = LinearSensorSystem(s, c, 0.0, 0);
    const int N = TicksPerSample(s, c);
    EXPECT_NEAR(sys.dt, N * dt, 1e-12);
    EXPECT_NEAR(sys.output_offset[0], y[c][0], 1e-6 * (1.0 + std::abs(y[c][0])));
    VectorXd xi = VectorXd::Zero(sys.A.rows());
    double max_resp = 0.0, max_err = 0.0;
    for (int k = 0; k < rows; k += N) {
      VectorXd dv(4);
      dv << v[k].col - u0.col, v[k].lat - u0.lat, v[k].lon - u0.lon, v[k].ped - u0.ped;
      const double y_lin = sys.output_offset[0] + (sys.C * xi + sys.D * dv)(0);
      xi = sys.A * xi + sys.B * dv;
      max_resp = std::max(max_resp, std::abs(y[c][k] - y[c][0]));
      max_err = std::max(max_err, std::abs(y_lin - y[c][k]));
    }
    std::printf("  %-8s response %.4g  linear-model error %.3g (%.2f%%)\n", name.c_str(), max_resp, max_err,
                100.0 * max_err / max_resp);
    EXPECT_GT(max_resp, 1e-4) << "the step must move the channel";
    EXPECT_LT(max_err, 0.05 * max_resp);
  }
}

// The baseline linearizes where sim::Run starts: the same trim controls and the GPS antenna where
// the run's first noise-free reading has it, in the air and resting on the skids (a start on a 5 %
// slope, 0.1 m above it: on the ground; the baseline used to place it 0.1 m up in the air).
TEST(KalmanBaseline, StartsWhereTheRunStartsAlsoOnTheGround) {
  for (const char* altitude : {"20", "0.1"}) {
    SCOPED_TRACE(std::string("initial altitude ") + altitude);
    sim::Scenario s = test_util::DefaultScenario(
        0.05, {{"initial", std::string("{north: 40, east: -3, altitude: ") + altitude + ", heading_deg: 30}"},
               {"world", "{terrain: slope, slope: {normal_W: [-0.05, 0, -1], point_W: [0, 0, 0]}}"}});
    s.sensors.noise = sensors::IdealChannelNoise();
    sim::MemoryLog log;
    const sim::RunResult r = test_util::FlyScenario(s, &log);
    ASSERT_EQ(r.status, sim::RunStatus::kCompleted) << r.status_reason;
    const bool on_ground = std::string(altitude) == "0.1";
    EXPECT_EQ(log.Column("pos_z")[0] > -2.0 - s.vehicle.skid_height, on_ground);  // ground at z = -2 there
    for (const std::string name : {"gps_x", "gps_y", "gps_z", "baro_alt", "gyro_x"}) {
      SCOPED_TRACE(name);
      const fdi::LinearGaussianSystem sys = LinearSensorSystem(s, Ch(name), 0.0, 0);
      EXPECT_EQ(sys.input_offset, dynamics::ControlsToVector(dynamics::Saturate(r.trim.u, s.vehicle)));
      EXPECT_NEAR(sys.output_offset[0], log.Column(name)[0], 1e-9);
    }
  }
  // with the default sensors a bank builds for an on-ground start
  const sim::Scenario ground = test_util::DefaultScenario(60.0, {{"initial", "{altitude: 0}"}});
  const fdi::Bank bank = KalmanBaselineBank(ground, {"gyro_x", "acc_z", "gps_z"}, 0.0, 0);
  EXPECT_EQ(bank.models.size(), 3u);
}

TEST(KalmanBaseline, ObservablePartDropsWhatTheChannelCannotSee) {
  const sim::Scenario s = test_util::DefaultScenario(60.0);
  auto has = [](const std::vector<std::string>& v, const std::string& n) {
    return std::find(v.begin(), v.end(), n) != v.end();
  };
  for (const std::string name : kPaperChannels) {
    SCOPED_TRACE(name);
    std::vector<std::string> names;
    const fdi::LinearGaussianSystem sys = LinearSensorSystem(s, Ch(name), 0.0, 0, &names);
    const int n = static_cast<int>(sys.A.rows());
    ASSERT_EQ(static_cast<int>(names.size()), n);
    const fdi::ObservableSubsystem o = fdi::ObservablePart(sys.A, sys.B, sys.C, sys.D);
    std::printf("  %-7s states kept %d, observable %d\n", name.c_str(), n, o.dimension());
    const bool gps = name.rfind("gps", 0) == 0;
    // position: nothing in the dynamics depends on it; each GPS channel sees its own axis only
    const char* pos[] = {"pos_n", "pos_e", "pos_d"};
    for (int i = 0; i < 3; ++i) EXPECT_EQ(has(names, pos[i]), gps && name == kPaperChannels[9 + i]) << pos[i];
    // the GPS latency line only for the GPS, the turbulence and the rotor states everywhere
    EXPECT_EQ(has(names, "gps_delay_9"), gps);
    EXPECT_TRUE(has(names, "dryden_u") && has(names, "omega") && has(names, "vel_w"));
    // a bias state for the inertial and GPS channels (turn-on and drift), none for the magnetometer
    EXPECT_EQ(has(names, "bias_rw") || has(names, "bias_gm"), name.rfind("mag", 0) != 0);
    // the magnetometer sees the heading
    if (name.rfind("mag", 0) == 0) EXPECT_TRUE(has(names, "dtheta_z"));
    EXPECT_LE(o.dimension(), n);
    EXPECT_GE(o.dimension(), 10);
  }
}

TEST(KalmanBaseline, TunedInnovationsMatchPredictionAndBeatTheTwentyPercentOffFilter) {
  const sim::Scenario s = test_util::DefaultScenario(60.0);
  sim::MemoryLog log;
  const sim::RunResult r = test_util::FlyScenario(s, &log);
  ASSERT_EQ(r.status, sim::RunStatus::kCompleted) << r.status_reason;
  std::printf("  channel  order  tuned ms     tuned var    predicted    ratio   20%%-off ms   ratio off/tuned\n");
  for (const std::string& name : kPaperChannels) {
    SCOPED_TRACE(name);
    fdi::Bank tuned, off;
    try {
      tuned = KalmanBaselineBank(s, {name}, 0.0, 0);
      off = KalmanBaselineBank(s, {name}, 0.2, 1);
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << ": " << e.what();
      continue;
    }
    const fdi::StateSpaceModel& mt = tuned.models[0];
    const fdi::StateSpaceModel& mo = off.models[0];
    EXPECT_EQ(mt.method, "kalman");
    EXPECT_EQ(mo.method, "kalman_error_20");
    EXPECT_EQ(mt.outputs[0], name);
    const int every = TicksPerSample(s, Ch(name));
    EXPECT_NEAR(mt.dt, every * s.dt(), 1e-12);
    const InnovationStats st = Innovations(mt, log, every, 10.0);
    const InnovationStats so = Innovations(mo, log, every, 10.0);
    std::printf("  %-7s  %3d   %.4e  %.4e  %.4e  %5.2f   %.4e   %.2f\n", name.c_str(), mt.order, st.mean_square,
                st.variance, st.predicted, st.mean_square / st.predicted, so.mean_square,
                so.mean_square / st.mean_square);
    EXPECT_GT(st.mean_square, 0.5 * st.predicted);
    EXPECT_LT(st.mean_square, 2.0 * st.predicted);
    // "no larger", up to the sampling error of a mean square of N Gaussian innovations: its
    // relative standard error is sqrt(2 / N); three of them (measured: acc_y 0.97, acc_z 1.00,
    // gps_y 0.99 off/tuned, the other channels 1.01 to 45)
    EXPECT_LE(st.mean_square, so.mean_square * (1.0 + 3.0 * std::sqrt(2.0 / st.samples)));
  }
}

TEST(KalmanBaseline, ErrorSignsAreDeterministicAndEveryParameterIsOffByTheFraction) {
  const sim::Scenario s = test_util::DefaultScenario(60.0);
  const sim::Scenario a = PerturbedScenario(s, 0.2, 7);
  const sim::Scenario b = PerturbedScenario(s, 0.2, 7);
  const sim::Scenario c = PerturbedScenario(s, 0.2, 8);
  int plus = 0, minus = 0, differ = 0;
  for (const auto& f : dynamics::VehicleParamSpecs()) {
    const double v0 = s.vehicle.*(f.member), va = a.vehicle.*(f.member);
    EXPECT_EQ(va, b.vehicle.*(f.member)) << f.key;
    if (v0 == 0.0) {
      EXPECT_EQ(va, 0.0) << f.key;
      continue;
    }
    const double ratio = va / v0;
    EXPECT_TRUE(std::abs(ratio - 0.8) < 1e-12 || std::abs(ratio - 1.2) < 1e-12) << f.key << " ratio " << ratio;
    (ratio > 1.0 ? plus : minus)++;
    if (va != c.vehicle.*(f.member)) ++differ;
  }
  EXPECT_GT(plus, 5);
  EXPECT_GT(minus, 5);
  EXPECT_GT(differ, 5) << "another seed draws other signs";
  for (int ch = 0; ch < sensors::kNumChannels; ++ch) {
    const double n0 = s.sensors.noise[ch].noise_density, na = a.sensors.noise[ch].noise_density;
    if (n0 != 0.0) EXPECT_NEAR(std::abs(na / n0 - 1.0), 0.2, 1e-12);
  }
  EXPECT_NEAR(std::abs(a.wind.w20 / s.wind.w20 - 1.0), 0.2, 1e-12);
  // not perturbed: the operating point and the sensor geometry
  EXPECT_EQ(a.initial.altitude, s.initial.altitude);
  EXPECT_EQ(a.wind.mean_speed, s.wind.mean_speed);
  EXPECT_EQ(a.sensors.gps.pos_z, s.sensors.gps.pos_z);
  // the same model twice, a different one with the error
  const fdi::LinearGaussianSystem s1 = LinearSensorSystem(s, sensors::kGyroY, 0.2, 7);
  const fdi::LinearGaussianSystem s2 = LinearSensorSystem(s, sensors::kGyroY, 0.2, 7);
  const fdi::LinearGaussianSystem s0 = LinearSensorSystem(s, sensors::kGyroY, 0.0, 7);
  EXPECT_EQ(s1.A, s2.A);
  EXPECT_EQ(s1.input_offset, s2.input_offset);
  EXPECT_GT((s1.input_offset - s0.input_offset).norm(), 1e-4) << "the trim is redone on the wrong vehicle";
  EXPECT_EQ(PerturbedScenario(s, 0.0, 7).vehicle.mass, s.vehicle.mass);
  EXPECT_EQ(KalmanBaselineMethodName(0.2), "kalman_error_20");
  EXPECT_EQ(KalmanBaselineMethodName(0.0), "kalman");
}

TEST(KalmanBaseline, BadRequestsAreUsageErrors) {
  const sim::Scenario s = test_util::DefaultScenario(60.0);
  EXPECT_THROW(KalmanBaselineBank(s, {"gyro_x", "gyro_w"}, 0.0, 0), sim::UsageError);
  EXPECT_THROW(KalmanBaselineBank(s, {}, 0.0, 0), sim::UsageError);
  EXPECT_THROW(LinearSensorSystem(s, sensors::kSonar, 0.0, 0), sim::UsageError);
  EXPECT_THROW(LinearSensorSystem(s, sensors::kGyroX, -0.1, 0), sim::UsageError);
  EXPECT_THROW(LinearSensorSystem(s, sensors::kGyroX, 1.0, 0), sim::UsageError);
  // a vehicle that cannot hover: trim failure is a SetupError naming the trim
  sim::Scenario heavy = s;
  heavy.vehicle.mass = 60.0;
  try {
    LinearSensorSystem(heavy, sensors::kGyroX, 0.0, 0);
    ADD_FAILURE() << "expected sim::SetupError";
  } catch (const sim::SetupError& e) {
    EXPECT_NE(std::string(e.what()).find("trim"), std::string::npos) << e.what();
  }
}
