#pragma once
// Helpers shared by tests/fdi/*_test.cpp: a seeded Gaussian generator (own Box-Muller, so results do
// not depend on the standard library's normal_distribution), known test systems and their simulation.

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "fdi/okid.h"

namespace helisim::fdi::testing {

class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : engine_(seed) {}
  double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    // Box-Muller on (0, 1] uniforms built from 53 random bits.
    const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * 0x1.0p-53;
    const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    const double rad = std::sqrt(-2.0 * std::log(u1));
    const double ang = 2.0 * M_PI * u2;
    spare_ = rad * std::sin(ang);
    has_spare_ = true;
    return rad * std::cos(ang);
  }
  Eigen::MatrixXd Matrix(Eigen::Index rows, Eigen::Index cols) {
    Eigen::MatrixXd M(rows, cols);
    for (Eigen::Index j = 0; j < cols; ++j)
      for (Eigen::Index i = 0; i < rows; ++i) M(i, j) = (*this)();
    return M;
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

struct LinearSystem {
  Eigen::MatrixXd A, B, C, D;
};

// Random stable MIMO system with n = 6 and prescribed, well separated eigenvalues
// {0.9 +- 0.2i, 0.3 +- 0.5i, 0.7, -0.5}, random similarity, random B, C, D.
inline LinearSystem RandomStableSystem(int m, int q, std::uint64_t seed) {
  Gaussian g(seed);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(6, 6);
  L.block<2, 2>(0, 0) << 0.9, 0.2, -0.2, 0.9;
  L.block<2, 2>(2, 2) << 0.3, 0.5, -0.5, 0.3;
  L(4, 4) = 0.7;
  L(5, 5) = -0.5;
  const Eigen::MatrixXd T = Eigen::MatrixXd::Identity(6, 6) + 0.3 * g.Matrix(6, 6);
  LinearSystem s;
  s.A = T * L * T.inverse();
  s.B = g.Matrix(6, m);
  s.C = g.Matrix(q, 6);
  s.D = g.Matrix(q, m);
  return s;
}

inline std::vector<std::complex<double>> SortedEigenvalues(const Eigen::MatrixXd& A) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  std::vector<std::complex<double>> ev(es.eigenvalues().data(), es.eigenvalues().data() + A.rows());
  std::sort(ev.begin(), ev.end(),
            [](auto a, auto b) { return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag(); });
  return ev;
}

// x+ = A x + B u + w, y = C x + D u + v with w ~ N(0, sw^2 I), v ~ N(0, sv^2 I), u ~ N(0, I).
inline Experiment Simulate(const LinearSystem& s, Eigen::Index N, Gaussian& g, double sw, double sv,
                           const Eigen::VectorXd& x0) {
  Experiment e;
  e.u = g.Matrix(s.B.cols(), N);
  e.y.resize(s.C.rows(), N);
  Eigen::VectorXd x = x0;
  for (Eigen::Index k = 0; k < N; ++k) {
    Eigen::VectorXd v(s.C.rows()), w(s.A.rows());
    for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = sv * g();
    for (Eigen::Index i = 0; i < w.size(); ++i) w(i) = sw * g();
    e.y.col(k) = s.C * x + s.D * e.u.col(k) + v;
    x = s.A * x + s.B * e.u.col(k) + w;
  }
  return e;
}

// Markov parameters Y_0 = D, Y_k = C A^{k-1} B.
inline std::vector<Eigen::MatrixXd> TrueMarkov(const LinearSystem& s, int count) {
  std::vector<Eigen::MatrixXd> Y{s.D};
  Eigen::MatrixXd Ak = Eigen::MatrixXd::Identity(s.A.rows(), s.A.cols());
  for (int k = 1; k <= count; ++k) {
    Y.push_back(s.C * Ak * s.B);
    Ak = Ak * s.A;
  }
  return Y;
}

inline double StackedRelativeError(const std::vector<Eigen::MatrixXd>& a, const std::vector<Eigen::MatrixXd>& b,
                                   std::size_t count) {
  double num = 0, den = 0;
  for (std::size_t k = 0; k < count; ++k) {
    num += (a[k] - b[k]).squaredNorm();
    den += b[k].squaredNorm();
  }
  return std::sqrt(num / den);
}

}  // namespace helisim::fdi::testing
