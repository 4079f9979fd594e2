#include "sim/wind.h"

#include <cmath>
#include <complex>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

namespace helisim::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

WindParams Turbulent(double w20 = W20Of(TurbulenceIntensity::kModerate)) {
  WindParams p;
  p.turbulence_enabled = 1.0;
  p.w20 = w20;
  return p;
}

struct Record {
  std::vector<double> u, v, w, p, q, r;
};

Record Simulate(const WindParams& params, uint64_t seed, int n, double dt, double altitude_m, double airspeed,
                double heading = 0.0) {
  WindModel model(params, {}, seed);
  Record rec;
  for (auto* x : {&rec.u, &rec.v, &rec.w, &rec.p, &rec.q, &rec.r}) x->reserve(n);
  for (int k = 0; k < n; ++k) {
    model.Step(dt, altitude_m, airspeed, heading);
    const Eigen::Vector3d uvw = model.TurbulenceVelocity_T();
    const Eigen::Vector3d pqr = model.TurbulenceRates_T();
    rec.u.push_back(uvw.x());
    rec.v.push_back(uvw.y());
    rec.w.push_back(uvw.z());
    rec.p.push_back(pqr.x());
    rec.q.push_back(pqr.y());
    rec.r.push_back(pqr.z());
  }
  return rec;
}

double MeanSquare(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v * v;
  return s / static_cast<double>(x.size());
}

double Covariance(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s / static_cast<double>(a.size());
}

/// Normalized autocorrelation at a lag of `lag` samples (zero-mean process).
double AutoCorr(const std::vector<double>& x, int lag) {
  double s = 0;
  const size_t n = x.size() - static_cast<size_t>(lag);
  for (size_t i = 0; i < n; ++i) s += x[i] * x[i + lag];
  return s / static_cast<double>(n) / MeanSquare(x);
}

/// integral_0^inf f(omega) d omega by Simpson's rule on omega = omega0 tan(theta).
double IntegrateHalfLine(const std::function<double(double)>& f, double omega0) {
  const int n = 200000;
  const double h = (kPi / 2) / n;
  double s = 0;
  for (int i = 0; i < n; ++i) {  // the end point theta = pi/2 contributes 0 (decaying f)
    const double th = i * h;
    const double c = std::cos(th);
    const double g = f(omega0 * std::tan(th)) * omega0 / (c * c);
    s += g * ((i == 0) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0));
  }
  return s * h / 3.0;
}

// |H(j omega)|^2 of the reference's shaping filters, written independently of sim/wind.cpp
double H2vw(double om, double sigma, double L, double V) {
  const std::complex<double> s(0.0, om);
  const std::complex<double> h =
      sigma * std::sqrt(L / (kPi * V)) * (1.0 + std::sqrt(3.0) * L / V * s) / ((1.0 + L / V * s) * (1.0 + L / V * s));
  return std::norm(h);
}

// ---------------------------------------------------------------------------------------------

TEST(Dryden, IntensityPresetsAndScales) {
  EXPECT_NEAR(W20Of(TurbulenceIntensity::kLight), 7.716667, 1e-5);
  EXPECT_NEAR(W20Of(TurbulenceIntensity::kModerate), 15.433333, 1e-5);
  EXPECT_NEAR(W20Of(TurbulenceIntensity::kSevere), 23.15, 1e-5);

  // 1000 ft: 0.177 + 0.000823 * 1000 = 1, so L_u = L_w = 1000 ft and sigma_u = sigma_w
  const DrydenScales top = LowAltitudeDryden(304.8, 10.0, 3.048);
  EXPECT_NEAR(top.h_ft, 1000.0, 1e-9);
  EXPECT_NEAR(top.L_u, 304.8, 1e-9);
  EXPECT_NEAR(top.L_w, 304.8, 1e-9);
  EXPECT_NEAR(top.sigma_w, 1.0, 1e-12);
  EXPECT_NEAR(top.sigma_u, 1.0, 1e-12);
  // above 1000 ft: clamped
  EXPECT_NEAR(LowAltitudeDryden(2000.0, 10.0, 3.048).L_u, 304.8, 1e-9);

  // 100 ft: g = 0.2593, g^1.2 = 0.1979534, g^0.4 = 0.5828020 (evaluated separately)
  const DrydenScales h100 = LowAltitudeDryden(30.48, 10.0, 3.048);
  EXPECT_NEAR(h100.L_w, 30.48, 1e-9);
  EXPECT_NEAR(h100.L_u, 153.97561, 1e-4);
  EXPECT_NEAR(h100.sigma_u, 1.7158487, 1e-6);

  // on the ground and below the floor: the statistics of the 10 ft floor
  const DrydenScales g0 = LowAltitudeDryden(0.0, 10.0, 3.048);
  const DrydenScales neg = LowAltitudeDryden(-5.0, 10.0, 3.048);
  EXPECT_NEAR(g0.h_ft, 10.0, 1e-9);
  EXPECT_EQ(g0.L_u, neg.L_u);
  EXPECT_NEAR(g0.L_w, 3.048, 1e-9);
  // a higher user floor is honoured
  EXPECT_NEAR(LowAltitudeDryden(1.0, 10.0, 15.24).h_ft, 50.0, 1e-9);
}

TEST(Dryden, SigmaPIsTheIntegralOfHp) {
  const double sw = 1.5, Lw = 20.0, b = 1.55;
  for (double V : {3.0, 20.0}) {
    const double k2 = sw * sw * (0.8 / V) * std::cbrt(kPi / (4 * b)) / std::cbrt(Lw * Lw);
    const double tp = 4 * b / (kPi * V);
    const double var = IntegrateHalfLine([&](double om) { return k2 / (1 + tp * tp * om * om); }, 1 / tp);
    EXPECT_NEAR(DrydenSigmaP(sw, Lw, b), std::sqrt(var), 1e-6 * std::sqrt(var));
  }
}

// Long record at 10 ft, V = 20 m/s: L_u = L_v = 23.05 m (T = 1.15 s), L_w = 3.05 m (T = 0.15 s).
// Standard error of the RMS about 0.8 % for u, v, less for w; of the autocorrelations < 0.012.
class DrydenRecord : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { rec_ = new Record(Simulate(Turbulent(), 12345, kN, kDt, kAlt, kV)); }
  static void TearDownTestSuite() {
    delete rec_;
    rec_ = nullptr;
  }
  static constexpr int kN = 500000;
  static constexpr double kDt = 0.02, kAlt = 3.048, kV = 20.0;
  static Record* rec_;
};
Record* DrydenRecord::rec_ = nullptr;

TEST_F(DrydenRecord, StandardDeviationPerAxis) {
  const DrydenScales sc = LowAltitudeDryden(kAlt, Turbulent().w20, 3.048);
  EXPECT_NEAR(std::sqrt(MeanSquare(rec_->u)) / sc.sigma_u, 1.0, 0.05);
  EXPECT_NEAR(std::sqrt(MeanSquare(rec_->v)) / sc.sigma_u, 1.0, 0.05);
  EXPECT_NEAR(std::sqrt(MeanSquare(rec_->w)) / sc.sigma_w, 1.0, 0.03);
  // the MIL-spec ratio at 10 ft: sigma_u / sigma_w = 1 / 0.18523^0.4 = 1.963
  EXPECT_NEAR(sc.sigma_u / sc.sigma_w, 1.963, 0.002);
}

TEST_F(DrydenRecord, AutocorrelationMatchesShapingFilters) {
  const DrydenScales sc = LowAltitudeDryden(kAlt, Turbulent().w20, 3.048);
  const double tu = sc.L_u / kV, tw = sc.L_w / kV;
  for (double m : {0.25, 0.5, 1.0, 2.0}) {
    const int lag_u = static_cast<int>(std::lround(m * tu / kDt));
    const double tau_u = lag_u * kDt;
    EXPECT_NEAR(AutoCorr(rec_->u, lag_u), std::exp(-kV * tau_u / sc.L_u), 0.05) << "u, " << m;
    // Dryden lateral form (1 - V tau/(2L)) exp(-V tau/L): e.g. 0.18 at tau = L/V, not e^-1
    const double lat_u = (1 - kV * tau_u / (2 * sc.L_u)) * std::exp(-kV * tau_u / sc.L_u);
    EXPECT_NEAR(AutoCorr(rec_->v, lag_u), lat_u, 0.05) << "v, " << m;
  }
  for (double m : {0.5, 1.0, 2.0, 3.0}) {
    const int lag = static_cast<int>(std::lround(m * tw / kDt));
    const double tau = lag * kDt;
    const double lat = (1 - kV * tau / (2 * sc.L_w)) * std::exp(-kV * tau / sc.L_w);
    EXPECT_NEAR(AutoCorr(rec_->w, lag), lat, 0.02) << "w, " << m;
  }
  // independence of the linear components
  const double su = std::sqrt(MeanSquare(rec_->u)), sv = std::sqrt(MeanSquare(rec_->v)),
               sw = std::sqrt(MeanSquare(rec_->w));
  EXPECT_LT(std::abs(Covariance(rec_->u, rec_->v)) / (su * sv), 0.05);
  EXPECT_LT(std::abs(Covariance(rec_->u, rec_->w)) / (su * sw), 0.05);
  EXPECT_LT(std::abs(Covariance(rec_->v, rec_->w)) / (sv * sw), 0.05);
}

TEST_F(DrydenRecord, AngularRatesMatchTheirSpectra) {
  const WindParams prm = Turbulent();
  const DrydenScales sc = LowAltitudeDryden(kAlt, prm.w20, 3.048);
  const double b = prm.rotor_diameter;
  const double tq = 4 * b / (kPi * kV), tr = 3 * b / (kPi * kV);
  const double om0 = kV / sc.L_w;
  const auto h2q = [&](double om) {
    return (om / kV) * (om / kV) / (1 + tq * tq * om * om) * H2vw(om, sc.sigma_w, sc.L_w, kV);
  };
  const auto h2r = [&](double om) {
    return (om / kV) * (om / kV) / (1 + tr * tr * om * om) * H2vw(om, sc.sigma_u, sc.L_u, kV);
  };
  const double var_q = IntegrateHalfLine(h2q, om0);
  const double var_r = IntegrateHalfLine(h2r, om0);
  const double sp = DrydenSigmaP(sc.sigma_w, sc.L_w, b);
  EXPECT_NEAR(std::sqrt(MeanSquare(rec_->p)) / sp, 1.0, 0.03);
  EXPECT_NEAR(std::sqrt(MeanSquare(rec_->q)) / std::sqrt(var_q), 1.0, 0.03);
  EXPECT_NEAR(std::sqrt(MeanSquare(rec_->r)) / std::sqrt(var_r), 1.0, 0.03);
  // p: first order with T_p = 4b/(pi V)
  const int lag_p = static_cast<int>(std::lround(tq / kDt));
  EXPECT_NEAR(AutoCorr(rec_->p, lag_p), std::exp(-lag_p * kDt / tq), 0.02);
  // cross-covariances (sign convention q = -dw/dx, r = +dv/dx):
  // E[q w] = -(1/V) int om^2 T_q/(1 + om^2 T_q^2) |H_w|^2, E[r v] likewise with +, T_r, H_v
  const double qw = -IntegrateHalfLine(
      [&](double om) { return om * om * tq / (1 + om * om * tq * tq) * H2vw(om, sc.sigma_w, sc.L_w, kV) / kV; }, om0);
  const double rv = IntegrateHalfLine(
      [&](double om) { return om * om * tr / (1 + om * om * tr * tr) * H2vw(om, sc.sigma_u, sc.L_u, kV) / kV; }, om0);
  ASSERT_LT(qw, 0.0);
  ASSERT_GT(rv, 0.0);
  EXPECT_NEAR(Covariance(rec_->q, rec_->w) / qw, 1.0, 0.1);
  EXPECT_NEAR(Covariance(rec_->r, rec_->v) / rv, 1.0, 0.1);
  // p is independent of w
  EXPECT_LT(std::abs(Covariance(rec_->p, rec_->w)) / (sp * sc.sigma_w), 0.03);
}

TEST(Dryden, VarianceAndCorrelationIndependentOfTimeStep) {
  // dt = 0.25 s is longer than T_w = 0.15 s: the exact discretization must still give the
  // process's variance and its autocorrelation at one step
  const double dt = 0.25, alt = 3.048, V = 20.0;
  const Record rec = Simulate(Turbulent(), 777, 120000, dt, alt, V);
  const DrydenScales sc = LowAltitudeDryden(alt, Turbulent().w20, 3.048);
  EXPECT_NEAR(std::sqrt(MeanSquare(rec.u)) / sc.sigma_u, 1.0, 0.05);
  EXPECT_NEAR(std::sqrt(MeanSquare(rec.v)) / sc.sigma_u, 1.0, 0.05);
  EXPECT_NEAR(std::sqrt(MeanSquare(rec.w)) / sc.sigma_w, 1.0, 0.03);
  EXPECT_NEAR(AutoCorr(rec.u, 1), std::exp(-V * dt / sc.L_u), 0.02);
  const double x = V * dt / sc.L_w;
  EXPECT_NEAR(AutoCorr(rec.w, 1), (1 - x / 2) * std::exp(-x), 0.02);
  EXPECT_NEAR(AutoCorr(rec.w, 2), (1 - x) * std::exp(-2 * x), 0.02);
}

TEST(Dryden, HighAltitudeStiffRateFilter) {
  // 1000 ft, V = 50: rho_q = 4b/(pi L_w) = 0.0065, a stiff rate filter inside the w group
  const double dt = 0.01, alt = 304.8, V = 50.0;
  WindParams prm = Turbulent();
  const Record rec = Simulate(prm, 99, 200000, dt, alt, V);
  const DrydenScales sc = LowAltitudeDryden(alt, prm.w20, 3.048);
  const double b = prm.rotor_diameter, tq = 4 * b / (kPi * V);
  const double var_q = IntegrateHalfLine(
      [&](double om) { return (om / V) * (om / V) / (1 + tq * tq * om * om) * H2vw(om, sc.sigma_w, sc.L_w, V); },
      1 / tq);
  EXPECT_NEAR(std::sqrt(MeanSquare(rec.q)) / std::sqrt(var_q), 1.0, 0.05);
  EXPECT_NEAR(std::sqrt(MeanSquare(rec.p)) / DrydenSigmaP(sc.sigma_w, sc.L_w, b), 1.0, 0.05);
}

TEST(Dryden, HoverUsesTheAirspeedFloor) {
  WindParams prm = Turbulent();
  prm.v_floor = 5.0;
  // any airspeed below the floor gives the very same turbulence
  const Record a = Simulate(prm, 5, 2000, 0.02, 3.048, 0.0);
  const Record b = Simulate(prm, 5, 2000, 0.02, 3.048, 3.0);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.w, b.w);
  EXPECT_EQ(a.q, b.q);
  // and the correlation time is L / v_floor, the variance unchanged
  const double dt = 0.1;
  const Record h = Simulate(prm, 6, 200000, dt, 3.048, 0.0);
  const DrydenScales sc = LowAltitudeDryden(3.048, prm.w20, 3.048);
  const int lag = static_cast<int>(std::lround(sc.L_u / 5.0 / dt));
  EXPECT_NEAR(AutoCorr(h.u, lag), std::exp(-5.0 * lag * dt / sc.L_u), 0.05);
  EXPECT_NEAR(std::sqrt(MeanSquare(h.u)) / sc.sigma_u, 1.0, 0.07);
  EXPECT_NEAR(std::sqrt(MeanSquare(h.w)) / sc.sigma_w, 1.0, 0.03);
}

TEST(Gust, OneMinusCosineShapeIsExact) {
  GustParams g;
  g.start = 2.0;
  g.ramp = 1.5;
  g.hold = 1.0;
  g.v_W = Eigen::Vector3d(1.0, -2.0, 0.5);
  const auto f = [&](double t) { return GustVelocity_W(g, t).dot(g.v_W) / g.v_W.squaredNorm(); };
  EXPECT_EQ(f(1.999), 0.0);
  EXPECT_EQ(f(2.0), 0.0);
  EXPECT_NEAR(f(2.5), 0.25, 1e-12);  // (1 - cos(pi/3))/2
  EXPECT_NEAR(f(2.75), 0.5, 1e-12);  // (1 - cos(pi/2))/2
  EXPECT_NEAR(f(3.0), 0.75, 1e-12);  // (1 - cos(2pi/3))/2
  EXPECT_NEAR(f(3.5), 1.0, 1e-12);
  EXPECT_NEAR(f(4.0), 1.0, 1e-12);
  EXPECT_NEAR(f(4.5), 1.0, 1e-12);  // start of the ramp-down
  EXPECT_NEAR(f(5.25), 0.5, 1e-12);
  EXPECT_NEAR(f(5.5), 0.25, 1e-12);
  EXPECT_NEAR(f(5.999999), 0.0, 1e-10);
  EXPECT_EQ(f(6.0), 0.0);
  EXPECT_EQ(f(100.0), 0.0);
  // direction: the gust is along v_W, component by component
  const Eigen::Vector3d v = GustVelocity_W(g, 2.75);
  EXPECT_NEAR((v - 0.5 * g.v_W).norm(), 0.0, 1e-12);

  // through the model: added to the mean wind, overlapping gusts add
  WindParams prm;
  prm.mean_speed = 4.0;
  prm.mean_direction = kPi / 2;  // from the east: the air moves west
  GustParams g2 = g;
  g2.start = 3.0;
  g2.hold = 0.0;
  g2.v_W = Eigen::Vector3d(0.0, 0.0, 1.0);
  WindModel model(prm, {g, g2}, 1);
  model.Step(0.01, 10.0, 0.0, 0.3);  // turbulence off: no effect
  const Eigen::Vector3d mean(0.0, -4.0, 0.0);
  EXPECT_NEAR((model.MeanWind_W() - mean).norm(), 0.0, 1e-12);
  EXPECT_NEAR((model.Current(1.0).v_W - mean).norm(), 0.0, 1e-12);
  const Eigen::Vector3d at375 = mean + 1.0 * g.v_W + 0.5 * g2.v_W;  // g2 at tau = 0.75
  EXPECT_NEAR((model.Current(3.75).v_W - at375).norm(), 0.0, 1e-12);
  EXPECT_EQ(model.Current(3.75).w_B, Eigen::Vector3d::Zero());
}

TEST(Wind, MeanWindDirectionIsFrom) {
  WindParams prm;
  prm.mean_speed = 5.0;
  prm.mean_down = -0.5;
  prm.mean_direction = 0.0;  // from the north: air moves south
  EXPECT_NEAR((WindModel(prm, {}, 0).Current(0).v_W - Eigen::Vector3d(-5, 0, -0.5)).norm(), 0, 1e-12);
  prm.mean_direction = kPi;  // from the south
  EXPECT_NEAR((WindModel(prm, {}, 0).Current(0).v_W - Eigen::Vector3d(5, 0, -0.5)).norm(), 0, 1e-12);
}

TEST(Wind, DisabledTurbulenceIsZero) {
  WindParams prm = Turbulent();
  prm.turbulence_enabled = 0.0;
  prm.mean_speed = 3.0;
  WindModel model(prm, {}, 42);
  for (int k = 0; k < 1000; ++k) {
    model.Step(0.01, 20.0, 10.0, 1.0);
    ASSERT_EQ(model.TurbulenceVelocity_T(), Eigen::Vector3d::Zero());
    ASSERT_EQ(model.TurbulenceRates_T(), Eigen::Vector3d::Zero());
    ASSERT_EQ(model.Current(k * 0.01).v_W, model.MeanWind_W());
    ASSERT_EQ(model.Current(k * 0.01).w_B, Eigen::Vector3d::Zero());
  }
  // rates off: p, q, r zero, u, v, w unchanged
  WindParams no_rates = Turbulent();
  no_rates.rates_enabled = 0.0;
  const Record a = Simulate(Turbulent(), 8, 500, 0.01, 10.0, 10.0);
  const Record b = Simulate(no_rates, 8, 500, 0.01, 10.0, 10.0);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.v, b.v);
  EXPECT_EQ(a.w, b.w);
  EXPECT_GT(MeanSquare(a.q), 0.0);
  EXPECT_EQ(MeanSquare(b.p) + MeanSquare(b.q) + MeanSquare(b.r), 0.0);
}

TEST(Wind, DeterministicBySeedAndCheckpointable) {
  const Record a = Simulate(Turbulent(), 31, 3000, 0.01, 15.0, 12.0);
  const Record b = Simulate(Turbulent(), 31, 3000, 0.01, 15.0, 12.0);
  const Record c = Simulate(Turbulent(), 32, 3000, 0.01, 15.0, 12.0);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.v, b.v);
  EXPECT_EQ(a.r, b.r);
  EXPECT_NE(a.u, c.u);

  // save in the middle of a run with a varying airspeed and altitude, restore into a fresh model
  WindModel m1(Turbulent(), {}, 77);
  const auto drive = [](WindModel& m, int k) { m.Step(0.01, 5.0 + 0.01 * k, 3.0 + 0.002 * k, 0.001 * k); };
  for (int k = 0; k < 500; ++k) drive(m1, k);
  const std::vector<double> st = m1.SaveState();
  ASSERT_EQ(st.size(), static_cast<size_t>(WindModel::kStateSize));
  WindModel m2(Turbulent(), {}, 1);
  m2.RestoreState(st);
  EXPECT_EQ(m2.Current(5.0).v_W, m1.Current(5.0).v_W);
  for (int k = 500; k < 1500; ++k) {
    drive(m1, k);
    drive(m2, k);
    ASSERT_EQ(m1.Current(k * 0.01).v_W, m2.Current(k * 0.01).v_W);
    ASSERT_EQ(m1.Current(k * 0.01).w_B, m2.Current(k * 0.01).w_B);
  }
  std::vector<double> bad = st;
  bad.pop_back();
  EXPECT_THROW(m2.RestoreState(bad), WindError);
  bad = st;
  bad[17] = 0.5;  // not an integer RNG half-word
  EXPECT_THROW(m2.RestoreState(bad), WindError);
}

TEST(Wind, HeadingRotatesTheTurbulenceIntoWorld) {
  WindParams prm = Turbulent();
  prm.mean_speed = 2.0;
  WindModel model(prm, {}, 3);
  model.Step(0.01, 10.0, 10.0, kPi / 2);  // x_T = east
  const Eigen::Vector3d t = model.TurbulenceVelocity_T();
  const Eigen::Vector3d expect = model.MeanWind_W() + Eigen::Vector3d(-t.y(), t.x(), t.z());
  EXPECT_NEAR((model.Current(0.01).v_W - expect).norm(), 0.0, 1e-12);
  EXPECT_GT(t.norm(), 0.0);
}

TEST(Wind, RejectsInvalidInput) {
  WindParams prm = Turbulent();
  prm.v_floor = 0.0;
  EXPECT_THROW(WindModel(prm, {}, 0), WindError);
  prm = Turbulent();
  prm.turbulence_enabled = 0.5;
  EXPECT_THROW(WindModel(prm, {}, 0), WindError);
  EXPECT_NE(ValidateWind(prm).find("turbulence_enabled"), std::string::npos);
  prm = Turbulent();
  prm.min_altitude = 1.0;  // below 10 ft
  EXPECT_NE(ValidateWind(prm).find("min_altitude"), std::string::npos);
  GustParams g;
  g.ramp = 0.0;
  EXPECT_THROW(WindModel(Turbulent(), {g}, 0), WindError);
  g.ramp = 1.0;
  g.v_W.x() = std::nan("");
  EXPECT_THROW(WindModel(Turbulent(), {g}, 0), WindError);
  WindModel m(Turbulent(), {}, 0);
  EXPECT_THROW(m.Step(0.0, 10, 10, 0), WindError);
  EXPECT_THROW(m.Step(0.01, 10, -1, 0), WindError);
  EXPECT_THROW(m.Step(0.01, std::nan(""), 10, 0), WindError);
  EXPECT_TRUE(ValidateWind(WindParams{}).empty());
  for (const auto& f : WindParamSpecs()) {
    const double v = WindParams{}.*(f.member);
    EXPECT_TRUE(v >= f.min && v <= f.max) << f.key;
  }
}

}  // namespace
}  // namespace helisim::sim
