#include "fdi/model.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "fdi/errors.h"

namespace helisim::fdi {
namespace {

void CheckShape(const char* name, const Eigen::MatrixXd& M, Eigen::Index rows, Eigen::Index cols) {
  if (M.rows() != rows || M.cols() != cols) {
    std::ostringstream os;
    os << "model: " << name << " is " << M.rows() << "x" << M.cols() << ", expected " << rows << "x" << cols;
    throw ModelError(os.str());
  }
  if (!M.allFinite()) throw ModelError(std::string("model: ") + name + " has a NaN or Inf entry");
}

void CheckVector(const char* name, const Eigen::VectorXd& v, Eigen::Index size, bool positive) {
  if (v.size() != size) {
    std::ostringstream os;
    os << "model: " << name << " has " << v.size() << " entries, expected " << size;
    throw ModelError(os.str());
  }
  if (!v.allFinite()) throw ModelError(std::string("model: ") + name + " has a NaN or Inf entry");
  if (positive && !(v.array() > 0.0).all()) throw ModelError(std::string("model: ") + name + " must be > 0 everywhere");
}

struct Scaled {
  Eigen::MatrixXd u, y;
};

Scaled ToModel(const StateSpaceModel& m, const Eigen::MatrixXd& u_raw, const Eigen::MatrixXd& y_raw) {
  if (u_raw.rows() != static_cast<Eigen::Index>(m.inputs.size()) ||
      y_raw.rows() != static_cast<Eigen::Index>(m.outputs.size()) || u_raw.cols() != y_raw.cols()) {
    std::ostringstream os;
    os << "prediction: data have " << u_raw.rows() << " inputs, " << y_raw.rows() << " outputs (" << u_raw.cols()
       << " and " << y_raw.cols() << " samples); the model has " << m.inputs.size() << " inputs and "
       << m.outputs.size() << " outputs";
    throw InputError(os.str());
  }
  Scaled s;
  s.u = m.input_scale.cwiseInverse().asDiagonal() * (u_raw.colwise() - m.input_offset);
  s.y = m.output_scale.cwiseInverse().asDiagonal() * (y_raw.colwise() - m.output_offset);
  return s;
}

// Inverse standard normal CDF (Acklam's rational approximation, relative error < 1.2e-9).
double NormalQuantile(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double lo = 0.02425;
  if (p < lo) {
    const double q = std::sqrt(-2 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  if (p > 1 - lo) return -NormalQuantile(1 - p);
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
}

}  // namespace

void ValidateModel(const StateSpaceModel& model) {
  const Eigen::Index n = model.order;
  const Eigen::Index m = static_cast<Eigen::Index>(model.inputs.size());
  const Eigen::Index q = static_cast<Eigen::Index>(model.outputs.size());
  if (model.format_version != kModelFormatVersion)
    throw ModelError("model: format_version " + std::to_string(model.format_version) + " is not supported (expected " +
                     std::to_string(kModelFormatVersion) + ")");
  if (!(model.dt > 0.0) || !std::isfinite(model.dt)) throw ModelError("model: dt must be > 0");
  if (n < 1) throw ModelError("model: order must be >= 1");
  if (m < 1 || q < 1) throw ModelError("model: needs at least one input and one output");
  if (model.markov_parameters < 1) throw ModelError("model: markov_parameters must be >= 1");
  CheckShape("A", model.A, n, n);
  CheckShape("B", model.B, n, m);
  CheckShape("C", model.C, q, n);
  CheckShape("D", model.D, q, m);
  CheckShape("K", model.K, n, q);
  CheckVector("input_offset", model.input_offset, m, false);
  CheckVector("input_scale", model.input_scale, m, true);
  CheckVector("output_offset", model.output_offset, q, false);
  CheckVector("output_scale", model.output_scale, q, true);
  CheckVector("output_max_deviation", model.output_max_deviation, q, false);
  if (!model.fit.empty() && static_cast<Eigen::Index>(model.fit.size()) != q)
    throw ModelError("model: fit has " + std::to_string(model.fit.size()) + " entries, expected " + std::to_string(q));
}

Eigen::MatrixXd PredictOneStep(const StateSpaceModel& model, const Eigen::MatrixXd& u_raw, const Eigen::MatrixXd& y_raw,
                               Eigen::MatrixXd* states) {
  const Scaled s = ToModel(model, u_raw, y_raw);
  const Eigen::Index N = s.u.cols();
  const Eigen::Index n = model.order;
  // precompute the affine parts: x+ = (A - K C) x + (B - K D) u + K y
  const Eigen::MatrixXd Af = model.A - model.K * model.C;
  const Eigen::MatrixXd drive = (model.B - model.K * model.D) * s.u + model.K * s.y;  // n x N
  Eigen::MatrixXd X(n, N + 1);
  X.col(0).setZero();
  for (Eigen::Index k = 0; k < N; ++k) X.col(k + 1).noalias() = Af * X.col(k) + drive.col(k);
  Eigen::MatrixXd yhat = model.C * X.leftCols(N) + model.D * s.u;
  yhat = (model.output_scale.asDiagonal() * yhat).colwise() + model.output_offset;
  if (states) *states = std::move(X);
  return yhat;
}

Eigen::MatrixXd PredictKStep(const StateSpaceModel& model, const Eigen::MatrixXd& u_raw, const Eigen::MatrixXd& y_raw,
                             int k) {
  if (k < 1) throw std::invalid_argument("PredictKStep: k must be >= 1");
  Eigen::MatrixXd X;
  const Eigen::MatrixXd one = PredictOneStep(model, u_raw, y_raw, &X);
  if (k == 1) return one;
  const Eigen::Index N = u_raw.cols();
  const Eigen::Index q = y_raw.rows();
  Eigen::MatrixXd out = Eigen::MatrixXd::Constant(q, N, std::numeric_limits<double>::quiet_NaN());
  const Eigen::Index L = N - k + 1;
  if (L <= 0) return out;
  const Eigen::MatrixXd us = model.input_scale.cwiseInverse().asDiagonal() * (u_raw.colwise() - model.input_offset);
  // column s of Z starts at x^[s] (uses y up to s-1) and runs open loop to x^[s + k - 1].
  Eigen::MatrixXd Z = X.leftCols(L);
  for (int i = 1; i < k; ++i) Z = model.A * Z + model.B * us.middleCols(i - 1, L);
  Eigen::MatrixXd yh = model.C * Z + model.D * us.middleCols(k - 1, L);
  out.rightCols(L) = (model.output_scale.asDiagonal() * yh).colwise() + model.output_offset;
  return out;
}

Eigen::VectorXd VarianceAccountedFor(const Eigen::MatrixXd& y, const Eigen::MatrixXd& y_hat, int first) {
  if (y.rows() != y_hat.rows() || y.cols() != y_hat.cols())
    throw std::invalid_argument("VarianceAccountedFor: shapes differ");
  Eigen::VectorXd vaf(y.rows());
  for (Eigen::Index i = 0; i < y.rows(); ++i) {
    double se = 0, se2 = 0, sy = 0, sy2 = 0, n = 0;
    for (Eigen::Index j = std::max(first, 0); j < y.cols(); ++j) {
      const double e = y(i, j) - y_hat(i, j);
      if (!std::isfinite(e)) continue;
      se += e;
      se2 += e * e;
      sy += y(i, j);
      sy2 += y(i, j) * y(i, j);
      n += 1;
    }
    const double ve = se2 / n - (se / n) * (se / n);
    const double vy = sy2 / n - (sy / n) * (sy / n);
    vaf(i) = (n > 1 && vy > 0.0) ? 100.0 * (1.0 - ve / vy) : std::numeric_limits<double>::quiet_NaN();
  }
  return vaf;
}

int FitWarmup(const StateSpaceModel& model, int k) { return model.markov_parameters + k; }

std::vector<OutputFit> ComputeFit(const StateSpaceModel& model, const Eigen::MatrixXd& u_raw,
                                  const Eigen::MatrixXd& y_raw) {
  const Eigen::VectorXd v1 = VarianceAccountedFor(y_raw, PredictKStep(model, u_raw, y_raw, 1), FitWarmup(model, 1));
  const Eigen::VectorXd v10 = VarianceAccountedFor(y_raw, PredictKStep(model, u_raw, y_raw, 10), FitWarmup(model, 10));
  const Eigen::VectorXd v50 = VarianceAccountedFor(y_raw, PredictKStep(model, u_raw, y_raw, 50), FitWarmup(model, 50));
  std::vector<OutputFit> fit(y_raw.rows());
  for (Eigen::Index i = 0; i < y_raw.rows(); ++i) fit[i] = {v1(i), v10(i), v50(i)};
  return fit;
}

double ChiSquareQuantile(double prob, int dof) {
  if (dof < 1 || !(prob > 0.0 && prob < 1.0)) throw std::invalid_argument("ChiSquareQuantile: bad arguments");
  const double k = dof;
  const double z = NormalQuantile(prob);
  const double h = 2.0 / (9.0 * k);
  const double t = 1.0 - h + z * std::sqrt(h);
  return k * t * t * t;
}

WhitenessResult ResidualWhiteness(const Eigen::VectorXd& e, int max_lag) {
  if (max_lag < 1) throw std::invalid_argument("ResidualWhiteness: max_lag must be >= 1");
  Eigen::Index a = 0, b = e.size();
  while (a < b && !std::isfinite(e(a))) ++a;
  while (b > a && !std::isfinite(e(b - 1))) --b;
  const Eigen::Index N = b - a;
  if (N <= max_lag + 1)
    throw std::invalid_argument("ResidualWhiteness: " + std::to_string(N) + " samples for " + std::to_string(max_lag) +
                                " lags");
  Eigen::VectorXd x = e.segment(a, N);
  if (!x.allFinite()) throw std::invalid_argument("ResidualWhiteness: NaN inside the sequence");
  x.array() -= x.mean();
  WhitenessResult r;
  r.lags = max_lag;
  r.samples = static_cast<int>(N);
  r.bound = 1.96 / std::sqrt(static_cast<double>(N));
  const double c0 = x.squaredNorm();
  int inside = 0;
  double q = 0.0;
  for (int l = 1; l <= max_lag; ++l) {
    const double cl = x.head(N - l).dot(x.tail(N - l));
    const double rl = c0 > 0.0 ? cl / c0 : 0.0;
    r.autocorrelation.push_back(rl);
    if (std::abs(rl) <= r.bound) ++inside;
    q += rl * rl / static_cast<double>(N - l);
  }
  r.ljung_box_q = static_cast<double>(N) * (static_cast<double>(N) + 2.0) * q;
  r.fraction_inside = static_cast<double>(inside) / max_lag;
  r.chi2_95 = ChiSquareQuantile(0.95, max_lag);
  r.white = r.ljung_box_q <= r.chi2_95;
  return r;
}

}  // namespace helisim::fdi
