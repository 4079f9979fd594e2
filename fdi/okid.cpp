#include "fdi/okid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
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

HankelRealizer::HankelRealizer(const std::vector<Eigen::MatrixXd>& Y, const EraOptions& o,
                               const Eigen::MatrixXd& column_weight)
    : method_(o.method) {
  if (o.rows < 1 || o.cols < 1) throw OptionError("ERA: Hankel block rows and columns must be >= 1");
  if (o.method == RealizationMethod::kEraDc && (o.dc_blocks < 0 || o.dc_spacing < 1))
    throw OptionError("ERA-DC: need dc_blocks >= 0 and dc_spacing >= 1");
  if (static_cast<int>(Y.size()) < EraMarkovCount(o) + 1)
    throw IdentificationError("ERA: " + std::to_string(EraMarkovCount(o) + 1) + " Markov parameters needed, " +
                              std::to_string(Y.size()) + " given");
  q_ = Y[0].rows();
  w_ = Y[0].cols();
  D_ = Y[0];
  const bool weighted = column_weight.size() > 0;
  if (weighted && (column_weight.rows() != w_ || column_weight.cols() != w_))
    throw InputError("ERA: the column weight must be " + std::to_string(w_) + " x " + std::to_string(w_));
  const int a = o.rows, b = o.cols;
  aq_ = a * q_;
  full_ = static_cast<int>(std::min<Eigen::Index>(aq_, b * w_));
  auto hankel = [&](int shift) {
    Eigen::MatrixXd H(aq_, b * w_);
    for (int i = 0; i < a; ++i)
      for (int j = 0; j < b; ++j)
        H.block(i * q_, j * w_, q_, w_) =
            weighted ? Eigen::MatrixXd(Y[shift + i + j + 1] * column_weight) : Y[shift + i + j + 1];
    return H;
  };
  // H(0)(:, 1:w) without the weight: [Y_1; ...; Y_alpha]
  Eigen::MatrixXd first(aq_, w_);
  for (int i = 0; i < a; ++i) first.middleRows(i * q_, q_) = Y[i + 1];
  const Eigen::MatrixXd H0 = hankel(0);
  Eigen::BDCSVD<Eigen::MatrixXd> svd(H0, Eigen::ComputeThinU | Eigen::ComputeThinV);
  sv_ = svd.singularValues();
  auto count_above = [](const Eigen::VectorXd& v) {
    int r = 0;
    while (r < v.size() && v(0) > 0.0 && v(r) > 1e-14 * v(0)) ++r;
    return r;
  };
  rank_ = count_above(sv_);
  if (rank_ == 0) return;
  if (method_ == RealizationMethod::kEra) {
    const Eigen::MatrixXd U = svd.matrixU().leftCols(rank_);
    shift_ = U.transpose() * hankel(1) * svd.matrixV().leftCols(rank_);
    input_ = U.transpose() * first;
    left_ = U.topRows(q_);
    s_ = sv_.head(rank_);
    return;
  }
  // ERA-DC: block correlation Hankel U(k)_{ij} = R(k + (i+j) tau), R(k) = H(k) H(0)^T.
  const int xi = o.dc_blocks, tau = o.dc_spacing;
  std::vector<Eigen::MatrixXd> R;
  for (int k = 0; k <= 1 + 2 * xi * tau; ++k) R.push_back(hankel(k) * H0.transpose());
  auto corr = [&](int shift) {
    Eigen::MatrixXd Uk((xi + 1) * aq_, (xi + 1) * aq_);
    for (int i = 0; i <= xi; ++i)
      for (int j = 0; j <= xi; ++j) Uk.block(i * aq_, j * aq_, aq_, aq_) = R[shift + (i + j) * tau];
    return Uk;
  };
  Eigen::BDCSVD<Eigen::MatrixXd> dsvd(corr(0), Eigen::ComputeThinU | Eigen::ComputeThinV);
  rank_ = std::min(rank_, count_above(dsvd.singularValues()));
  const Eigen::MatrixXd Ur = dsvd.matrixU().leftCols(rank_);
  shift_ = Ur.transpose() * corr(1) * dsvd.matrixV().leftCols(rank_);
  left_ = Ur.topRows(aq_);
  s_ = dsvd.singularValues().head(rank_);
  input_ = first;
}

Realization HankelRealizer::Realize(int n) const {
  if (n > full_)
    throw IdentificationError("ERA: order " + std::to_string(n) + " exceeds the Hankel size " + std::to_string(full_) +
                              "; hint: increase --markov");
  if (n < 1 || n > rank_) {
    std::ostringstream os;
    if (sv_.size() == 0 || !(sv_(0) > 0.0)) {
      os << "ERA: the Hankel matrix is zero: the data carry no input-output information";
    } else {
      os << (method_ == RealizationMethod::kEraDc ? "ERA-DC" : "ERA") << ": order " << n
         << " exceeds the numerical rank of the Hankel matrix (" << rank_ << "; singular value " << n << " is "
         << (n <= sv_.size() ? sv_(n - 1) / sv_(0) : 0.0)
         << " of the largest); hint: choose a smaller --order or --order auto";
    }
    throw IdentificationError(os.str());
  }
  Realization out;
  out.hankel_singular_values = sv_;
  out.order = n;
  out.D = D_;
  const Eigen::VectorXd sq = s_.head(n).cwiseSqrt();
  const Eigen::VectorXd isq = sq.cwiseInverse();
  out.A = isq.asDiagonal() * shift_.topLeftCorner(n, n) * isq.asDiagonal();
  if (method_ == RealizationMethod::kEra) {
    out.B = isq.asDiagonal() * input_.topRows(n);
    out.C = left_.leftCols(n) * sq.asDiagonal();
    return out;
  }
  const Eigen::MatrixXd P = left_.leftCols(n) * sq.asDiagonal();  // P_xi(1:alpha q, 1:n)
  out.C = P.topRows(q_);
  out.B = P.completeOrthogonalDecomposition().solve(input_);
  return out;
}

Realization RealizeEra(const std::vector<Eigen::MatrixXd>& Y, int order, const EraOptions& o) {
  const HankelRealizer h(Y, o);
  const int full = h.full_size();
  if (order > full)
    throw IdentificationError("ERA: order " + std::to_string(order) + " exceeds the Hankel size " +
                              std::to_string(full) + "; hint: increase --markov");
  const int max_order = o.max_order > 0 ? std::min(o.max_order, full) : full - 1;
  const int n = order > 0 ? order : ChooseOrderLargestGap(h.hankel_singular_values(), max_order);
  return h.Realize(n);
}

std::vector<Eigen::MatrixXd> CombinedMarkovParameters(const ObserverMarkovParameters& obs, int count) {
  const std::vector<Eigen::MatrixXd> Y = SystemMarkovParameters(obs, count);
  const std::vector<Eigen::MatrixXd> Yo = ObserverGainMarkovParameters(obs, count);
  const Eigen::Index q = obs.D.rows(), m = obs.D.cols();
  std::vector<Eigen::MatrixXd> M;
  M.reserve(Y.size());
  for (std::size_t k = 0; k < Y.size(); ++k) {
    Eigen::MatrixXd b(q, m + q);
    b.leftCols(m) = Y[k];
    if (k == 0)
      b.rightCols(q).setZero();
    else
      b.rightCols(q) = Yo[k - 1];
    M.push_back(std::move(b));
  }
  return M;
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

namespace {

// The stabilizing predictor gains of OkidResult's fallback, (a) then (b) (those whose Riccati
// recursion converged). Throws IdentificationError if neither did.
std::vector<Eigen::MatrixXd> FallbackGains(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                                           const Eigen::MatrixXd& G, const Eigen::MatrixXd& residual_covariance) {
  // The identified innovations model x+ = A x + B u + K0 e, y = C x + D u + e, cov(e) = Re
  // (K0 = -G) has a non-minimum-phase noise part. Its stochastic part has the covariances
  // Q = K0 Re K0^T, S = K0 Re, R = Re; the stabilizing solution of the Riccati equation for them is
  // the spectral factor with the same output spectrum whose predictor A - K C is stable (for a
  // minimum-phase K0 it returns K0 itself). A small regularization makes the solution unique.
  const Eigen::Index n = A.rows(), q = C.rows();
  const Eigen::MatrixXd K0 = -G;
  Eigen::MatrixXd Re = 0.5 * (residual_covariance + residual_covariance.transpose());
  const Eigen::MatrixXd In = Eigen::MatrixXd::Identity(n, n), Iq = Eigen::MatrixXd::Identity(q, q);
  std::vector<Eigen::MatrixXd> gains;
  try {
    const double eps = kRiccatiRegularization * Re.trace() / static_cast<double>(q) + 1e-12;
    gains.push_back(KalmanPredictorGain(A, C, K0 * Re * K0.transpose() + eps * In, Re + eps * Iq, K0 * Re));
  } catch (const IdentificationError&) {
  }
  // A second candidate that does not trust G at all: the Kalman gain for process noise entering
  // like the inputs, Q = B B^T (scaled inputs have unit variance), R = Re.
  try {
    gains.push_back(KalmanPredictorGain(A, C, B * B.transpose() + 1e-6 * In, Re + 1e-6 * Iq));
  } catch (const IdentificationError&) {
    if (gains.empty()) throw;
  }
  return gains;
}

double SpectralRadius(const Eigen::MatrixXd& M) { return M.size() == 0 ? 0.0 : M.eigenvalues().cwiseAbs().maxCoeff(); }

// How the final model and the order candidates are realized from observer Markov parameters.
struct RealizationPlan {
  EraOptions era;
  GainRealization gain = GainRealization::kCombined;
  bool weight_by_innovation = false;
  int p = 0;
};

// The realizer of the plan's Hankel matrix (combined [Y, Yo] or Y alone) and, for kSeparate, the
// observer-gain Markov parameters Yo_1..Yo_p that the gain is fitted to.
struct Realizer {
  HankelRealizer hankel;
  std::vector<Eigen::MatrixXd> system_markov, gain_markov;
};

Realizer MakeRealizer(const ObserverMarkovParameters& obs, const RealizationPlan& plan) {
  const int count = EraMarkovCount(plan.era);
  std::vector<Eigen::MatrixXd> Y = SystemMarkovParameters(obs, count);
  std::vector<Eigen::MatrixXd> Yo = ObserverGainMarkovParameters(obs, count);
  if (plan.gain == GainRealization::kSeparate) {
    HankelRealizer h(Y, plan.era);
    return {std::move(h), std::move(Y), std::move(Yo)};
  }
  const Eigen::Index q = obs.D.rows(), m = obs.D.cols();
  std::vector<Eigen::MatrixXd> M = CombinedMarkovParameters(obs, count);
  Eigen::MatrixXd W;
  if (plan.weight_by_innovation) {
    // W = blockdiag(I_m, Re^1/2), the symmetric square root (eigenvalues floored at 0)
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 *
                                                       (obs.residual_covariance + obs.residual_covariance.transpose()));
    const Eigen::MatrixXd root =
        eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() * eig.eigenvectors().transpose();
    W = Eigen::MatrixXd::Identity(m + q, m + q);
    W.bottomRightCorner(q, q) = root;
  }
  HankelRealizer h(M, plan.era, W);
  return {std::move(h), std::move(Y), std::move(Yo)};
}

// One realized model of order n with its gain as realized (before any fallback).
struct Candidate {
  Eigen::MatrixXd A, B, C, D, G;
  Eigen::VectorXd hankel_singular_values;
  double radius = 0.0;  // of A + G C
};

Candidate RealizeOrder(const Realizer& r, const RealizationPlan& plan, int n, Eigen::Index m, Eigen::Index q) {
  const Realization real = r.hankel.Realize(n);
  Candidate c;
  c.A = real.A;
  c.C = real.C;
  c.hankel_singular_values = real.hankel_singular_values;
  if (plan.gain == GainRealization::kCombined) {
    c.B = real.B.leftCols(m);
    c.G = real.B.rightCols(q);
    c.D = real.D.leftCols(m);
  } else {
    c.B = real.B;
    c.D = real.D;
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(plan.p), r.gain_markov.size());
    const std::vector<Eigen::MatrixXd> Yo(r.gain_markov.begin(),
                                          r.gain_markov.begin() + static_cast<std::ptrdiff_t>(k));
    c.G = ObserverGainFromMarkov(c.A, c.C, Yo);
  }
  c.radius = SpectralRadius(c.A + c.G * c.C);
  return c;
}

// The held-out part of the data for the order scores: rows k in [N_f, N) of every experiment long
// enough to lose its last fraction (N_f = N - floor(fraction N), and more than 2 p + 1 rows kept);
// `fit` holds the experiments without their held-out rows.
struct Holdout {
  std::vector<Eigen::Index> fit_end;  // N_f per experiment (N: none held out)
  std::vector<Experiment> fit;
  long long rows = 0;
};

Holdout SplitHoldout(const std::vector<Experiment>& experiments, int p, double fraction) {
  Holdout h;
  for (const auto& ex : experiments) {
    const Eigen::Index N = ex.u.cols();
    const Eigen::Index held = static_cast<Eigen::Index>(std::floor(fraction * static_cast<double>(N)));
    const Eigen::Index nf = N - held;
    if (held < 1 || nf < 2 * static_cast<Eigen::Index>(p) + 2) {
      h.fit_end.push_back(N);
      h.fit.push_back(ex);
      continue;
    }
    h.fit_end.push_back(nf);
    h.fit.push_back({ex.u.leftCols(nf), ex.y.leftCols(nf)});
    h.rows += held;
  }
  return h;
}

// Per-output held-out var(e) / var(y) of the one-step predictor x+ = (A - K C) x + (B - K D) u + K y,
// y^ = C x + D u over the held-out rows of every experiment. The predictor starts from x = 0 early
// enough before the held-out rows (in the fit part, whose outputs it reads as any predictor does)
// that the start is forgotten: rho(A - K C)^W < 1e-8.
Eigen::VectorXd HoldoutErrorRatio(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                                  const Eigen::MatrixXd& D, const Eigen::MatrixXd& K, double radius,
                                  const std::vector<Experiment>& experiments, const Holdout& h) {
  const Eigen::Index q = C.rows(), m = B.cols(), n = A.rows();
  const Eigen::MatrixXd Af = A - K * C;
  Eigen::MatrixXd Bf(n, m + q);
  Bf.leftCols(m) = B - K * D;
  Bf.rightCols(q) = K;
  const double w = radius < 1e-12 ? static_cast<double>(n) : std::ceil(std::log(1e-8) / std::log(radius));
  Eigen::VectorXd se = Eigen::VectorXd::Zero(q), se2 = se, sy = se, sy2 = se;
  double count = 0.0;
  for (std::size_t e = 0; e < experiments.size(); ++e) {
    const Experiment& ex = experiments[e];
    const Eigen::Index N = ex.u.cols(), nf = h.fit_end[e];
    if (nf >= N) continue;
    const Eigen::Index s0 = std::max<Eigen::Index>(0, nf - static_cast<Eigen::Index>(std::min(w, 1e9)));
    const Eigen::Index len = N - s0;
    const Eigen::MatrixXd drive = Bf.leftCols(m) * ex.u.middleCols(s0, len) + K * ex.y.middleCols(s0, len);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    Eigen::MatrixXd X(n, N - nf);
    for (Eigen::Index k = 0; k < len; ++k) {
      if (s0 + k >= nf) X.col(s0 + k - nf) = x;
      x = Af * x + drive.col(k);
    }
    const Eigen::MatrixXd err = ex.y.rightCols(N - nf) - C * X - D * ex.u.rightCols(N - nf);
    se += err.rowwise().sum();
    se2 += err.rowwise().squaredNorm();
    sy += ex.y.rightCols(N - nf).rowwise().sum();
    sy2 += ex.y.rightCols(N - nf).rowwise().squaredNorm();
    count += static_cast<double>(N - nf);
  }
  Eigen::VectorXd ratio(q);
  for (Eigen::Index i = 0; i < q; ++i) {
    const double var_e = se2(i) / count - std::pow(se(i) / count, 2);
    const double var_y = sy2(i) / count - std::pow(sy(i) / count, 2);
    ratio(i) =
        var_y > 0.0 && std::isfinite(var_e) ? std::max(var_e, 0.0) / var_y : std::numeric_limits<double>::quiet_NaN();
  }
  return ratio;
}

constexpr double kExactRatio = 1e-9;  // a held-out var(e)/var(y) below this counts as exact

// Candidate orders: 1..24, then steps of about 12% up to max_order.
std::vector<int> CandidateGrid(int max_order) {
  std::vector<int> g;
  for (int n = 1; n <= std::min(max_order, 24); ++n) g.push_back(n);
  int n = 24;
  while (n < max_order) {
    n = std::min(max_order, std::max(n + 1, static_cast<int>(std::lround(1.12 * n))));
    g.push_back(n);
  }
  return g;
}

OrderSelection SelectOrder(const std::vector<Experiment>& experiments, const OkidOptions& options,
                           const RealizationPlan& plan, int max_order) {
  const OrderSelectionOptions& so = options.order_selection;
  const int p = options.markov_parameters;
  if (!(so.holdout_fraction > 0.0 && so.holdout_fraction <= 0.5))
    throw OptionError("OKID: the held-out fraction of --order auto must be in (0, 0.5]");
  if (!(so.tolerance >= 0.0) || !std::isfinite(so.tolerance))
    throw OptionError("OKID: the order tolerance must be >= 0");
  const Holdout h = SplitHoldout(experiments, p, so.holdout_fraction);
  const Eigen::Index m = experiments.front().u.rows(), q = experiments.front().y.rows();
  if (h.rows < 10 * (q + 1)) {
    std::ostringstream os;
    os << "--order auto scores the candidate orders on the last " << 100.0 * so.holdout_fraction
       << "% of every experiment, but the experiments are too short to hold any out (each needs more than " << 2 * p + 1
       << " samples before its held-out part); hint: give --order N, use longer "
       << "records, or a smaller --markov";
    throw TooFewSamplesError(os.str());
  }
  ObserverMarkovParameters obs;
  try {
    obs = EstimateObserverMarkov(h.fit, p, options.least_squares);
  } catch (const TooFewSamplesError& e) {
    throw TooFewSamplesError(std::string(e.what()) + " (--order auto fits the candidates on the first " +
                             std::to_string(static_cast<int>(std::lround(100.0 * (1.0 - so.holdout_fraction)))) +
                             "% of every experiment; give --order N to use all of it)");
  }
  const Realizer r = MakeRealizer(obs, plan);
  const int top = std::min(max_order, r.hankel.numerical_rank());
  if (top < 1) throw IdentificationError("Hankel matrix is zero: the data carry no input-output information");

  OrderSelection sel;
  sel.holdout_fraction = so.holdout_fraction;
  sel.tolerance = so.tolerance;
  sel.holdout_samples = h.rows;
  std::ostringstream rule;
  rule << "smallest order whose held-out score is within " << 100.0 * so.tolerance
       << "% of the best; score = geometric mean over the outputs of var(e)/var(y) (floored at 1e-9) of the "
          "one-step prediction error on the last "
       << 100.0 * so.holdout_fraction << "% of every experiment, the model fitted on the rest";
  sel.rule = rule.str();

  std::map<int, OrderCandidate> scored;
  auto score = [&](int n) -> const OrderCandidate& {
    auto it = scored.find(n);
    if (it != scored.end()) return it->second;
    OrderCandidate c;
    c.order = n;
    c.score = std::numeric_limits<double>::quiet_NaN();
    try {
      const Candidate cand = RealizeOrder(r, plan, n, m, q);
      std::vector<Eigen::MatrixXd> gains{-cand.G};
      if (!(cand.radius < 1.0)) gains = FallbackGains(cand.A, cand.B, cand.C, cand.G, obs.residual_covariance);
      // the better of the gains on the held-out score (the final model picks on the fit data)
      for (const Eigen::MatrixXd& K : gains) {
        const double radius = SpectralRadius(cand.A - K * cand.C);
        if (!(radius < 1.0)) continue;
        const Eigen::VectorXd ratio = HoldoutErrorRatio(cand.A, cand.B, cand.C, cand.D, K, radius, experiments, h);
        if (!ratio.allFinite()) continue;
        const double s = std::exp(ratio.cwiseMax(kExactRatio).array().log().mean());
        if (std::isnan(c.score) || s < c.score) {
          c.score = s;
          c.observer_radius = radius;
          c.holdout_vaf.resize(static_cast<std::size_t>(q));
          for (Eigen::Index i = 0; i < q; ++i) c.holdout_vaf[static_cast<std::size_t>(i)] = 100.0 * (1.0 - ratio(i));
        }
      }
      if (std::isnan(c.score)) c.observer_radius = cand.radius;
    } catch (const IdentificationError&) {
    }
    c.usable = std::isfinite(c.score);
    return scored.emplace(n, std::move(c)).first->second;
  };

  // Every order up to 24; beyond, the scan goes on while doubling the order still lowers the best
  // score by more than the tolerance.
  const std::vector<int> all = CandidateGrid(top);
  std::vector<int> grid;
  auto best_up_to = [&](int order) {
    const OrderCandidate* best = nullptr;
    for (const auto& [n, c] : scored)
      if (n <= order && c.usable && (!best || c.score < best->score)) best = &c;
    return best;
  };
  for (int n : all) {
    score(n);
    grid.push_back(n);
    if (n < 48) continue;
    const OrderCandidate* now = best_up_to(n);
    const OrderCandidate* half = best_up_to(n / 2);
    if (now && half && now->score >= (1.0 - so.tolerance) * half->score) {
      sel.scan_stopped_at = n;
      break;
    }
  }
  const OrderCandidate* best = best_up_to(top);
  if (!best)
    throw IdentificationError(
        "--order auto: no candidate order up to " + std::to_string(top) +
        " gives a stable one-step predictor on the held-out data; hint: check the inputs, or give --order N");
  double limit = std::max((1.0 + so.tolerance) * best->score, kExactRatio);
  int chosen = best->order;
  for (int n : grid) {
    const OrderCandidate& c = scored.at(n);
    if (c.usable && c.score <= limit) {
      chosen = n;
      break;
    }
  }
  // refine between the pick and the candidate below it
  const auto at = std::find(grid.begin(), grid.end(), chosen);
  const int below = at == grid.begin() ? 0 : *(at - 1);
  for (int n = below + 1; n < chosen; ++n) {
    const OrderCandidate& c = score(n);
    if (c.usable && c.score < best->score) {
      best = &c;
      limit = std::max((1.0 + so.tolerance) * best->score, kExactRatio);
    }
    if (c.usable && c.score <= limit) {
      chosen = n;
      break;
    }
  }
  sel.best_order = best->order;
  sel.best_score = best->score;
  sel.chosen_order = chosen;
  std::ostringstream why;
  why.precision(4);
  const OrderCandidate& pick = scored.at(chosen);
  if (chosen == best->order)
    why << "order " << chosen << " has the lowest held-out score (" << pick.score << ") and no smaller order is within "
        << 100.0 * so.tolerance << "% of it";
  else
    why << "order " << chosen << " is the smallest within " << 100.0 * so.tolerance << "% of the best (order "
        << best->order << ", score " << best->score << "): score " << pick.score;
  sel.reason = why.str();
  for (auto& [n, c] : scored) sel.candidates.push_back(std::move(c));
  return sel;
}

}  // namespace

OkidResult Okid(const std::vector<Experiment>& experiments, const OkidOptions& options,
                const std::vector<std::string>& input_names) {
  const int p = options.markov_parameters;
  if (p < 1) throw OptionError("OKID: --markov must be >= 1, got " + std::to_string(p));
  if (options.order < 0) throw OptionError("OKID: --order must be >= 1 or auto");
  CheckInputExcitation(experiments, input_names);
  OkidResult out;
  out.gain = options.gain;
  out.observer_markov = EstimateObserverMarkov(experiments, p, options.least_squares);
  const int q = static_cast<int>(out.observer_markov.D.rows());
  const int m = static_cast<int>(out.observer_markov.D.cols());
  RealizationPlan plan;
  plan.gain = options.gain;
  plan.weight_by_innovation = options.weight_by_innovation;
  plan.p = p;
  plan.era.method = options.realization;
  plan.era.rows = options.hankel_rows > 0 ? options.hankel_rows : p;
  plan.era.cols = options.hankel_cols > 0 ? options.hankel_cols : p;
  plan.era.dc_blocks = options.dc_blocks;
  plan.era.dc_spacing = options.dc_spacing;
  // The largest order: what the Hankel matrix holds, and for the separate gain n <= p q (G is
  // recovered from p observer-gain Markov parameters: O_p must have full column rank).
  const int width = options.gain == GainRealization::kCombined ? m + q : m;
  int max_order = static_cast<int>(
      std::min<long long>(static_cast<long long>(plan.era.rows) * q, static_cast<long long>(plan.era.cols) * width));
  if (options.gain == GainRealization::kSeparate) max_order = std::min(max_order, p * q);
  if (options.max_order > 0) max_order = std::min(max_order, options.max_order);
  plan.era.max_order = max_order;
  if (options.order > p * q) {
    throw OptionError("OKID: order " + std::to_string(options.order) + " exceeds p q = " + std::to_string(p * q) +
                      ", the most an observer from p Markov parameters can support; hint: increase --markov");
  }
  int order = options.order;
  if (order == 0) {
    out.order_selection = SelectOrder(experiments, options, plan, max_order);
    order = out.order_selection.chosen_order;
  }
  const Realizer r = MakeRealizer(out.observer_markov, plan);
  const Candidate c = RealizeOrder(r, plan, order, m, q);
  out.A = c.A;
  out.B = c.B;
  out.C = c.C;
  out.D = c.D;
  out.G = c.G;
  out.order = order;
  out.hankel_singular_values = c.hankel_singular_values;
  out.system_markov = r.system_markov;
  out.observer_gain_markov = r.gain_markov;
  out.observer_spectral_radius = c.radius;
  if (!(out.observer_spectral_radius < 1.0)) {
    // Keep whichever stabilizing gain predicts the identification data better one step ahead (the
    // criterion OKID's regression minimizes).
    const std::vector<Eigen::MatrixXd> gains =
        FallbackGains(out.A, out.B, out.C, out.G, out.observer_markov.residual_covariance);
    std::size_t pick = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < gains.size(); ++k) {
      const double e = OneStepMeanSquare(out.A, out.B, out.C, out.D, gains[k], experiments, p);
      if (e < best) {
        best = e;
        pick = k;
      }
    }
    out.G = -gains[pick];
    out.observer_from_riccati = true;
  }
  out.K = -out.G;
  return out;
}

}  // namespace helisim::fdi
