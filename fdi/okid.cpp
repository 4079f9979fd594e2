#include "fdi/okid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/format.h"
#include "fdi/errors.h"

namespace helisim::fdi {
namespace {

constexpr double kRankOneTolerance = 1e-8;
constexpr double kRiccatiRegularization = 1e-6;

std::string InputLabel(const std::vector<std::string>& names, int i) {
  if (i < static_cast<int>(names.size())) return "'" + names[i] + "'";
  return "input " + std::to_string(i);
}

void CheckShapes(const std::vector<Experiment>& experiments) {
  if (experiments.empty()) throw InputError("OKID: no experiment given");
  const Eigen::Index m = experiments.front().u.rows();
  const Eigen::Index q = experiments.front().y.rows();
  if (m < 1 || q < 1) throw InputError("OKID: need at least one input and one output");
  for (std::size_t e = 0; e < experiments.size(); ++e) {
    const Experiment& ex = experiments[e];
    if (ex.u.rows() != m || ex.y.rows() != q || ex.u.cols() != ex.y.cols()) {
      std::ostringstream os;
      os << "OKID: experiment " << e << " has u " << ex.u.rows() << "x" << ex.u.cols() << " and y " << ex.y.rows()
         << "x" << ex.y.cols() << ", expected " << m << " and " << q << " rows with equal sample counts";
      throw InputError(os.str());
    }
  }
}

// Indices into phi' = [v_k; v_{k-1}; ...; v_{k-p}] (size d (p+1)) of the regression row
// phi = [u_k; v_{k-1}; ...; v_{k-p}]: drop y_k.
std::vector<int> KeptIndices(int m, int q, int p) {
  const int d = m + q;
  std::vector<int> idx;
  idx.reserve(m + d * p);
  for (int i = 0; i < m; ++i) idx.push_back(i);
  for (int i = d; i < d * (p + 1); ++i) idx.push_back(i);
  return idx;
}

// Full Gram of phi' over rows k = p..N-1 of one experiment, added into `gram` (d(p+1) square).
// First block row by matrix products; the rest from the shift identity
// G(i,j) = G(i-1,j-1) + v_{p-i} v_{p-j}^T - v_{N-i} v_{N-j}^T.
void AccumulateGram(const Eigen::MatrixXd& v, int p, Eigen::MatrixXd& gram) {
  const int d = static_cast<int>(v.rows());
  const Eigen::Index n = v.cols();
  const Eigen::Index len = n - p;
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(d * (p + 1), d * (p + 1));
  const auto lead = v.middleCols(p, len);
  for (int j = 0; j <= p; ++j) {
    g.block(0, d * j, d, d).noalias() = lead * v.middleCols(p - j, len).transpose();
  }
  for (int i = 1; i <= p; ++i) {
    for (int j = i; j <= p; ++j) {
      g.block(d * i, d * j, d, d) = g.block(d * (i - 1), d * (j - 1), d, d) + v.col(p - i) * v.col(p - j).transpose() -
                                    v.col(n - i) * v.col(n - j).transpose();
    }
  }
  for (int i = 0; i <= p; ++i) {
    for (int j = i + 1; j <= p; ++j) g.block(d * j, d * i, d, d) = g.block(d * i, d * j, d, d).transpose();
  }
  gram += g;
}

// Regression row phi_k (size r) followed by y_k (size q), written into out.
void FillRow(const Eigen::MatrixXd& v, int m, int q, int p, Eigen::Index k, Eigen::Ref<Eigen::VectorXd> out) {
  const int d = m + q;
  out.head(m) = v.col(k).head(m);
  for (int j = 1; j <= p; ++j) out.segment(m + d * (j - 1), d) = v.col(k - j);
  out.tail(q) = v.col(k).tail(q);
}

struct Solution {
  Eigen::MatrixXd theta;  // q x r
  int rank = 0;
  Eigen::MatrixXd residual_ss;  // q x q
};

Solution SolveNormal(const std::vector<Eigen::MatrixXd>& vs, int m, int q, int p, double tol) {
  const int d = m + q;
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(d * (p + 1), d * (p + 1));
  for (const auto& v : vs) AccumulateGram(v, p, gram);
  const std::vector<int> kept = KeptIndices(m, q, p);
  const int r = static_cast<int>(kept.size());
  Eigen::MatrixXd R(r, r), S(q, r);
  for (int a = 0; a < r; ++a) {
    for (int b = 0; b < r; ++b) R(a, b) = gram(kept[a], kept[b]);
    for (int i = 0; i < q; ++i) S(i, a) = gram(m + i, kept[a]);
  }
  const Eigen::MatrixXd Syy = gram.block(m, m, q, q);

  // Jacobi scaling, then a truncated symmetric eigendecomposition (minimum norm in scaled coordinates).
  Eigen::VectorXd s(r);
  for (int a = 0; a < r; ++a) s(a) = R(a, a) > 0.0 ? 1.0 / std::sqrt(R(a, a)) : 0.0;
  const Eigen::MatrixXd Rs = s.asDiagonal() * R * s.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Rs);
  const Eigen::VectorXd& lam = eig.eigenvalues();  // ascending
  const double lmax = lam(r - 1);
  Solution sol;
  if (!(lmax > 0.0)) throw IdentificationError("OKID: the regression matrix is zero (no data moved)");
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(r);
  for (int a = 0; a < r; ++a) {
    if (lam(a) > tol * tol * lmax) {
      inv(a) = 1.0 / lam(a);
      ++sol.rank;
    }
  }
  const Eigen::MatrixXd& W = eig.eigenvectors();
  const Eigen::MatrixXd theta_s = ((S * s.asDiagonal()) * W) * inv.asDiagonal() * W.transpose();
  sol.theta = theta_s * s.asDiagonal();
  sol.residual_ss = Syy - sol.theta * S.transpose() - S * sol.theta.transpose() + sol.theta * R * sol.theta.transpose();
  return sol;
}

Solution SolveBlockedQr(const std::vector<Eigen::MatrixXd>& vs, int m, int q, int p, double tol, int block_rows) {
  const int d = m + q;
  const int r = m + d * p;
  const int w = r + q;
  const int b = std::max(block_rows, 1);
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(0, w);
  Eigen::MatrixXd rows_t(w, b);  // block rows, transposed
  Eigen::MatrixXd stack;
  for (const auto& v : vs) {
    const Eigen::Index n = v.cols();
    for (Eigen::Index k0 = p; k0 < n; k0 += b) {
      const int nb = static_cast<int>(std::min<Eigen::Index>(b, n - k0));
      for (int j = 0; j < nb; ++j) FillRow(v, m, q, p, k0 + j, rows_t.col(j));
      stack.resize(T.rows() + nb, w);
      stack.topRows(T.rows()) = T;
      stack.bottomRows(nb) = rows_t.leftCols(nb).transpose();
      Eigen::HouseholderQR<Eigen::Ref<Eigen::MatrixXd>> qr(stack);
      const Eigen::Index keep = std::min<Eigen::Index>(stack.rows(), w);
      T = stack.topRows(keep).triangularView<Eigen::Upper>();
    }
  }
  if (T.rows() < w) {
    Eigen::MatrixXd padded = Eigen::MatrixXd::Zero(w, w);
    padded.topRows(T.rows()) = T;
    T = padded;
  }
  const Eigen::MatrixXd T11 = T.topLeftCorner(r, r);
  const Eigen::MatrixXd T12 = T.topRightCorner(r, q);
  Eigen::VectorXd s(r);
  for (int a = 0; a < r; ++a) {
    const double nrm = T11.col(a).norm();
    s(a) = nrm > 0.0 ? 1.0 / nrm : 0.0;
  }
  Eigen::BDCSVD<Eigen::MatrixXd> svd(T11 * s.asDiagonal(), Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& sv = svd.singularValues();
  Solution sol;
  if (!(sv(0) > 0.0)) throw IdentificationError("OKID: the regression matrix is zero (no data moved)");
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(r);
  for (int a = 0; a < r; ++a) {
    if (sv(a) > tol * sv(0)) {
      inv(a) = 1.0 / sv(a);
      ++sol.rank;
    }
  }
  const Eigen::MatrixXd x = svd.matrixV() * inv.asDiagonal() * (svd.matrixU().transpose() * T12);
  sol.theta = (s.asDiagonal() * x).transpose();
  const Eigen::MatrixXd res = T11 * sol.theta.transpose() - T12;  // r x q
  const Eigen::MatrixXd T22 = T.bottomRightCorner(q, q);
  sol.residual_ss = res.transpose() * res + T22.transpose() * T22;
  return sol;
}

// Mean over outputs and samples (k >= skip of each experiment) of the squared one-step prediction
// error of the predictor x+ = A x + B u + K (y - C x - D u), x_0 = 0.
double OneStepMeanSquare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                         const Eigen::MatrixXd& D, const Eigen::MatrixXd& K, const std::vector<Experiment>& experiments,
                         int skip) {
  const Eigen::MatrixXd Af = A - K * C, Bf = B - K * D;
  double sum = 0.0, count = 0.0;
  for (const auto& ex : experiments) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
    for (Eigen::Index k = 0; k < ex.u.cols(); ++k) {
      if (k >= skip) {
        sum += (ex.y.col(k) - C * x - D * ex.u.col(k)).squaredNorm();
        count += static_cast<double>(ex.y.rows());
      }
      x = Af * x + Bf * ex.u.col(k) + K * ex.y.col(k);
    }
  }
  return count > 0 && std::isfinite(sum) ? sum / count : std::numeric_limits<double>::infinity();
}

}  // namespace

void CheckInputExcitation(const std::vector<Experiment>& experiments, const std::vector<std::string>& input_names) {
  CheckShapes(experiments);
  const Eigen::Index m = experiments.front().u.rows();
  long long n = 0;
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(m);
  for (const auto& ex : experiments) {
    mean += ex.u.rowwise().sum();
    n += ex.u.cols();
  }
  if (n < 2) throw TooFewSamplesError("OKID: fewer than 2 samples");
  mean /= static_cast<double>(n);
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(m, m);
  for (const auto& ex : experiments) {
    const Eigen::MatrixXd c = ex.u.colwise() - mean;
    cov.noalias() += c * c.transpose();
  }
  cov /= static_cast<double>(n);
  Eigen::VectorXd sd = cov.diagonal().cwiseMax(0.0).cwiseSqrt();
  for (Eigen::Index i = 0; i < m; ++i) {
    const double floor = 1e-12 * std::max(std::abs(mean(i)), 1e-300);
    if (!(sd(i) > floor)) {
      throw ConstantInputError(
          "input " + InputLabel(input_names, static_cast<int>(i)) + " never moved (constant " +
              common::FormatSignificant(mean(i), 10) + " over all " + std::to_string(n) +
              " identification samples), so its effect cannot be identified; hint: remove it from "
              "--inputs or use data in which it is excited",
          i < static_cast<Eigen::Index>(input_names.size()) ? input_names[i] : "input " + std::to_string(i));
    }
  }
  if (m < 2) return;
  const Eigen::MatrixXd corr = sd.cwiseInverse().asDiagonal() * cov * sd.cwiseInverse().asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(corr);
  if (eig.eigenvalues()(0) < 1e-10) {
    const Eigen::VectorXd w = eig.eigenvectors().col(0);
    Eigen::Index worst = 0;
    w.cwiseAbs().maxCoeff(&worst);
    std::ostringstream os;
    os << "inputs are linearly dependent over the identification data: "
       << InputLabel(input_names, static_cast<int>(worst)) << " is a combination of";
    for (Eigen::Index i = 0; i < m; ++i) {
      if (i != worst && std::abs(w(i)) > 1e-3 * std::abs(w(worst)))
        os << " " << InputLabel(input_names, static_cast<int>(i));
    }
    os << "; their effects cannot be separated; hint: drop one of them from --inputs or use data in "
          "which they move independently";
    throw ConstantInputError(os.str(), worst < static_cast<Eigen::Index>(input_names.size())
                                           ? input_names[worst]
                                           : "input " + std::to_string(worst));
  }
}

ObserverMarkovParameters EstimateObserverMarkov(const std::vector<Experiment>& experiments, int p,
                                                const LeastSquaresOptions& options) {
  if (p < 1) throw OptionError("OKID: the number of Markov parameters p must be >= 1, got " + std::to_string(p));
  if (!(options.rank_tolerance > 0.0 && options.rank_tolerance < 1.0))
    throw OptionError("OKID: rank_tolerance must be in (0, 1)");
  CheckShapes(experiments);
  const int m = static_cast<int>(experiments.front().u.rows());
  const int q = static_cast<int>(experiments.front().y.rows());
  const int d = m + q;
  const int r = m + d * p;
  long long rows = 0;
  std::vector<Eigen::MatrixXd> vs;
  vs.reserve(experiments.size());
  for (std::size_t e = 0; e < experiments.size(); ++e) {
    const Experiment& ex = experiments[e];
    if (ex.u.cols() <= p) {
      std::ostringstream os;
      os << "experiment " << e << " has " << ex.u.cols() << " samples, not more than p = " << p
         << " Markov parameters; hint: use a longer record or a smaller --markov";
      throw TooFewSamplesError(os.str());
    }
    rows += ex.u.cols() - p;
    Eigen::MatrixXd v(d, ex.u.cols());
    v.topRows(m) = ex.u;
    v.bottomRows(q) = ex.y;
    vs.push_back(std::move(v));
  }
  if (rows <= r) {
    std::ostringstream os;
    os << "OKID needs more regression rows than unknowns: " << rows << " rows (samples minus p = " << p
       << " per experiment) for " << r << " unknowns per output (m + (m+q) p with m = " << m << ", q = " << q
       << "); hint: use at least " << (r + 1 + p * static_cast<long long>(experiments.size()))
       << " samples in total or a smaller --markov";
    throw TooFewSamplesError(os.str());
  }
  const Solution sol = options.method == LeastSquaresMethod::kNormalEquations
                           ? SolveNormal(vs, m, q, p, options.rank_tolerance)
                           : SolveBlockedQr(vs, m, q, p, options.rank_tolerance, options.block_rows);
  ObserverMarkovParameters out;
  out.p = p;
  out.D = sol.theta.leftCols(m);
  out.Ybar.reserve(p);
  for (int k = 1; k <= p; ++k) out.Ybar.push_back(sol.theta.middleCols(m + d * (k - 1), d));
  out.regression_size = r;
  out.regression_rank = sol.rank;
  out.rows = rows;
  out.residual_covariance = sol.residual_ss / static_cast<double>(rows);
  return out;
}

std::vector<Eigen::MatrixXd> SystemMarkovParameters(const ObserverMarkovParameters& obs, int count) {
  const int p = obs.p;
  const Eigen::Index q = obs.D.rows();
  const Eigen::Index m = obs.D.cols();
  std::vector<Eigen::MatrixXd> Y;
  Y.reserve(std::max(count, 0) + 1);
  Y.push_back(obs.D);
  for (int k = 1; k <= count; ++k) {
    Eigen::MatrixXd yk = k <= p ? Eigen::MatrixXd(obs.Ybar[k - 1].leftCols(m)) : Eigen::MatrixXd::Zero(q, m);
    // Y2_i = -Ybar_i(:, m:) ; Y_k -= Y2_i Y_{k-i}, i = 1..min(k, p)
    for (int i = 1; i <= std::min(k, p); ++i) yk.noalias() += obs.Ybar[i - 1].rightCols(q) * Y[k - i];
    Y.push_back(std::move(yk));
  }
  return Y;
}

std::vector<Eigen::MatrixXd> ObserverGainMarkovParameters(const ObserverMarkovParameters& obs, int count) {
  const int p = obs.p;
  const Eigen::Index q = obs.D.rows();
  std::vector<Eigen::MatrixXd> Yo;  // Yo[k-1] = Yo_k
  Yo.reserve(std::max(count, 0));
  for (int k = 1; k <= count; ++k) {
    Eigen::MatrixXd yk = k <= p ? Eigen::MatrixXd(-obs.Ybar[k - 1].rightCols(q)) : Eigen::MatrixXd::Zero(q, q);
    for (int i = 1; i <= std::min(k - 1, p); ++i) yk.noalias() += obs.Ybar[i - 1].rightCols(q) * Yo[k - i - 1];
    Yo.push_back(std::move(yk));
  }
  return Yo;
}

int ChooseOrderLargestGap(const Eigen::VectorXd& sv, int max_order) {
  if (sv.size() == 0 || !(sv(0) > 0.0))
    throw IdentificationError("Hankel matrix is zero: the data carry no input-output information");
  const int last = std::min<int>(max_order, static_cast<int>(sv.size()) - 1);
  if (last < 2) return 1;
  const double floor = 1e-15 * sv(0);
  auto lg = [&](int i) { return std::log10(std::max(sv(i), floor)); };  // i is 0-based
  // A Hankel matrix of numerical rank 1 (sv_2 below kRankOneTolerance sv_1) is a first-order system.
  if (lg(0) - lg(1) > -std::log10(kRankOneTolerance)) return 1;
  int best = 2;
  double best_gap = -1.0;
  for (int i = 2; i <= last; ++i) {
    const double gap = lg(i - 1) - lg(i);
    if (gap > best_gap) {
      best_gap = gap;
      best = i;
    }
  }
  return best;
}

int EraMarkovCount(const EraOptions& o) {
  int extra = o.method == RealizationMethod::kEraDc ? 2 * o.dc_blocks * o.dc_spacing : 0;
  return o.rows + o.cols + extra;
}

Realization RealizeEra(const std::vector<Eigen::MatrixXd>& Y, int order, const EraOptions& o) {
  if (o.rows < 1 || o.cols < 1) throw OptionError("ERA: Hankel block rows and columns must be >= 1");
  if (o.method == RealizationMethod::kEraDc && (o.dc_blocks < 0 || o.dc_spacing < 1))
    throw OptionError("ERA-DC: need dc_blocks >= 0 and dc_spacing >= 1");
  if (static_cast<int>(Y.size()) < EraMarkovCount(o) + 1)
    throw IdentificationError("ERA: " + std::to_string(EraMarkovCount(o) + 1) + " Markov parameters needed, " +
                              std::to_string(Y.size()) + " given");
  const Eigen::Index q = Y[0].rows();
  const Eigen::Index m = Y[0].cols();
  const int a = o.rows, b = o.cols;
  auto hankel = [&](int shift) {
    Eigen::MatrixXd H(a * q, b * m);
    for (int i = 0; i < a; ++i)
      for (int j = 0; j < b; ++j) H.block(i * q, j * m, q, m) = Y[shift + i + j + 1];
    return H;
  };
  const Eigen::MatrixXd H0 = hankel(0);
  Eigen::BDCSVD<Eigen::MatrixXd> svd(H0, Eigen::ComputeThinU | Eigen::ComputeThinV);
  Realization out;
  out.hankel_singular_values = svd.singularValues();
  const int full = static_cast<int>(std::min(a * q, b * m));
  const int max_order = o.max_order > 0 ? std::min(o.max_order, full) : full - 1;
  int n = order > 0 ? order : ChooseOrderLargestGap(out.hankel_singular_values, max_order);
  const double sv0 = out.hankel_singular_values(0);
  if (order > full)
    throw IdentificationError("ERA: order " + std::to_string(order) + " exceeds the Hankel size " +
                              std::to_string(full) + "; hint: increase --markov");
  if (!(sv0 > 0.0) || !(out.hankel_singular_values(n - 1) > 1e-14 * sv0)) {
    std::ostringstream os;
    os << "ERA: order " << n << " exceeds the numerical rank of the Hankel matrix (singular value " << n << " is "
       << (sv0 > 0 ? out.hankel_singular_values(n - 1) / sv0 : 0.0)
       << " of the largest); hint: choose a smaller --order or --order auto";
    throw IdentificationError(os.str());
  }
  out.order = n;
  out.D = Y[0];
  if (o.method == RealizationMethod::kEra) {
    const Eigen::MatrixXd U = svd.matrixU().leftCols(n);
    const Eigen::MatrixXd V = svd.matrixV().leftCols(n);
    const Eigen::VectorXd sq = out.hankel_singular_values.head(n).cwiseSqrt();
    const Eigen::VectorXd isq = sq.cwiseInverse();
    const Eigen::MatrixXd H1 = hankel(1);
    out.A = isq.asDiagonal() * (U.transpose() * H1 * V) * isq.asDiagonal();
    out.B = (sq.asDiagonal() * V.transpose()).leftCols(m);
    out.C = (U * sq.asDiagonal()).topRows(q);
    return out;
  }
  // ERA-DC: block correlation Hankel U(k)_{ij} = R(k + (i+j) tau), R(k) = H(k) H(0)^T.
  const int xi = o.dc_blocks, tau = o.dc_spacing;
  const Eigen::Index aq = a * q;
  std::vector<Eigen::MatrixXd> R;
  for (int k = 0; k <= 1 + 2 * xi * tau; ++k) R.push_back(hankel(k) * H0.transpose());
  auto corr = [&](int shift) {
    Eigen::MatrixXd Uk((xi + 1) * aq, (xi + 1) * aq);
    for (int i = 0; i <= xi; ++i)
      for (int j = 0; j <= xi; ++j) Uk.block(i * aq, j * aq, aq, aq) = R[shift + (i + j) * tau];
    return Uk;
  };
  Eigen::BDCSVD<Eigen::MatrixXd> dsvd(corr(0), Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& ds = dsvd.singularValues();
  if (!(ds(n - 1) > 1e-14 * ds(0)))
    throw IdentificationError("ERA-DC: order " + std::to_string(n) +
                              " exceeds the rank of the correlation matrix; hint: choose a smaller --order");
  const Eigen::MatrixXd U = dsvd.matrixU().leftCols(n);
  const Eigen::MatrixXd V = dsvd.matrixV().leftCols(n);
  const Eigen::VectorXd sq = ds.head(n).cwiseSqrt();
  const Eigen::VectorXd isq = sq.cwiseInverse();
  out.A = isq.asDiagonal() * (U.transpose() * corr(1) * V) * isq.asDiagonal();
  const Eigen::MatrixXd P = U * sq.asDiagonal();
  out.C = P.topRows(q);
  const Eigen::MatrixXd Q = P.topRows(aq).completeOrthogonalDecomposition().solve(H0);
  out.B = Q.leftCols(m);
  return out;
}

Eigen::MatrixXd ObserverGainFromMarkov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C,
                                       const std::vector<Eigen::MatrixXd>& Yo) {
  const Eigen::Index n = A.rows();
  const Eigen::Index q = C.rows();
  const Eigen::Index k = static_cast<Eigen::Index>(Yo.size());
  if (k < 1) throw OptionError("observer gain: no observer-gain Markov parameters given");
  Eigen::MatrixXd O(k * q, n), Z(k * q, q);
  Eigen::MatrixXd CA = C;
  for (Eigen::Index i = 0; i < k; ++i) {
    O.middleRows(i * q, q) = CA;
    Z.middleRows(i * q, q) = Yo[i];
    CA = CA * A;
  }
  Eigen::BDCSVD<Eigen::MatrixXd> svd(O, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(1e-12);
  return svd.solve(Z);
}

Eigen::MatrixXd KalmanPredictorGain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, const Eigen::MatrixXd& Q,
                                    const Eigen::MatrixXd& R) {
  return KalmanPredictorGain(A, C, Q, R, Eigen::MatrixXd::Zero(A.rows(), C.rows()));
}

Eigen::MatrixXd KalmanPredictorGain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, const Eigen::MatrixXd& Q,
                                    const Eigen::MatrixXd& R, const Eigen::MatrixXd& S) {
  const Eigen::Index q = C.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(q, q);
  auto gain = [&](const Eigen::MatrixXd& P) {
    const Eigen::MatrixXd Sy = C * P * C.transpose() + R;
    return Eigen::MatrixXd((A * P * C.transpose() + S) * Sy.llt().solve(I));
  };
  Eigen::MatrixXd P = Q;
  for (int it = 0; it < 100000; ++it) {
    const Eigen::MatrixXd Sy = C * P * C.transpose() + R;
    const Eigen::MatrixXd K = gain(P);
    Eigen::MatrixXd Pn = A * P * A.transpose() + Q - K * Sy * K.transpose();
    Pn = 0.5 * (Pn + Pn.transpose());
    const double change = (Pn - P).norm();
    P = std::move(Pn);
    if (!P.allFinite()) break;
    if (change <= 1e-13 * std::max(P.norm(), Q.norm())) return gain(P);
  }
  throw IdentificationError(
      "Kalman predictor gain: the Riccati recursion did not converge "
      "(the identified (A, C) may not be detectable)");
}

OkidResult Okid(const std::vector<Experiment>& experiments, const OkidOptions& options,
                const std::vector<std::string>& input_names) {
  const int p = options.markov_parameters;
  if (p < 1) throw OptionError("OKID: --markov must be >= 1, got " + std::to_string(p));
  if (options.order < 0) throw OptionError("OKID: --order must be >= 1 or auto");
  CheckInputExcitation(experiments, input_names);
  OkidResult out;
  out.observer_markov = EstimateObserverMarkov(experiments, p, options.least_squares);
  const int q = static_cast<int>(out.observer_markov.D.rows());
  EraOptions era;
  era.method = options.realization;
  era.rows = options.hankel_rows > 0 ? options.hankel_rows : p;
  era.cols = options.hankel_cols > 0 ? options.hankel_cols : p;
  era.dc_blocks = options.dc_blocks;
  era.dc_spacing = options.dc_spacing;
  // G is recovered from p observer-gain Markov parameters: O_p must have full column rank, n <= p q.
  era.max_order = options.max_order > 0 ? std::min(options.max_order, p * q) : p * q;
  {
    const int full = static_cast<int>(std::min<long long>(
        static_cast<long long>(era.rows) * q, static_cast<long long>(era.cols) * out.observer_markov.D.cols()));
    era.max_order = std::min(era.max_order, full - 1 > 0 ? full - 1 : 1);
  }
  if (options.order > p * q) {
    throw OptionError("OKID: order " + std::to_string(options.order) + " exceeds p q = " + std::to_string(p * q) +
                      ", the most an observer from p Markov parameters can support; hint: increase --markov");
  }
  out.system_markov = SystemMarkovParameters(out.observer_markov, EraMarkovCount(era));
  const Realization real = RealizeEra(out.system_markov, options.order, era);
  out.A = real.A;
  out.B = real.B;
  out.C = real.C;
  out.D = real.D;
  out.order = real.order;
  out.hankel_singular_values = real.hankel_singular_values;
  out.observer_gain_markov = ObserverGainMarkovParameters(out.observer_markov, p);
  out.G = ObserverGainFromMarkov(out.A, out.C, out.observer_gain_markov);
  out.observer_spectral_radius = (out.A + out.G * out.C).eigenvalues().cwiseAbs().maxCoeff();
  if (!(out.observer_spectral_radius < 1.0)) {
    // The identified innovations model x+ = A x + B u + K0 e, y = C x + D u + e, cov(e) = Re
    // (K0 = -G) has a non-minimum-phase noise part. Its stochastic part has the covariances
    // Q = K0 Re K0^T, S = K0 Re, R = Re; the stabilizing solution of the Riccati equation for them is
    // the spectral factor with the same output spectrum whose predictor A - K C is stable (for a
    // minimum-phase K0 it returns K0 itself). A small regularization makes the solution unique.
    const Eigen::Index n = out.A.rows();
    const Eigen::MatrixXd K0 = -out.G;
    Eigen::MatrixXd Re = out.observer_markov.residual_covariance;
    Re = 0.5 * (Re + Re.transpose());
    const Eigen::MatrixXd In = Eigen::MatrixXd::Identity(n, n), Iq = Eigen::MatrixXd::Identity(q, q);
    std::vector<Eigen::MatrixXd> candidates;
    try {
      const double eps = kRiccatiRegularization * Re.trace() / q + 1e-12;
      candidates.push_back(
          KalmanPredictorGain(out.A, out.C, K0 * Re * K0.transpose() + eps * In, Re + eps * Iq, K0 * Re));
    } catch (const IdentificationError&) {
    }
    // A second candidate that does not trust G at all: the Kalman gain for process noise entering
    // like the inputs, Q = B B^T (scaled inputs have unit variance), R = Re. Keep whichever predicts
    // the identification data better one step ahead (the criterion OKID's regression minimizes).
    try {
      candidates.push_back(KalmanPredictorGain(out.A, out.C, out.B * out.B.transpose() + 1e-6 * In, Re + 1e-6 * Iq));
    } catch (const IdentificationError&) {
      if (candidates.empty()) throw;
    }
    std::size_t pick = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      const double e = OneStepMeanSquare(out.A, out.B, out.C, out.D, candidates[c], experiments, p);
      if (e < best) {
        best = e;
        pick = c;
      }
    }
    out.G = -candidates[pick];
    out.observer_from_riccati = true;
  }
  out.K = -out.G;
  return out;
}

}  // namespace helisim::fdi
