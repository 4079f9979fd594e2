#pragma once
// Shared by the benchmarks: a seeded standard-normal stream (Box-Muller on std::mt19937_64, one
// draw per call, no spare kept, so that every benchmark's data stay what they were) and random
// matrices from it.
#include <cmath>
#include <cstdint>
#include <random>

#include <Eigen/Dense>

namespace helisim::bench {

class Gauss {
 public:
  explicit Gauss(std::uint64_t seed) : e_(seed) {}
  double operator()() {
    const double u1 = (static_cast<double>(e_() >> 11) + 1.0) * 0x1.0p-53;
    const double u2 = static_cast<double>(e_() >> 11) * 0x1.0p-53;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  Eigen::MatrixXd Matrix(Eigen::Index r, Eigen::Index c) {
    Eigen::MatrixXd M(r, c);
    for (Eigen::Index i = 0; i < M.size(); ++i) M.data()[i] = (*this)();
    return M;
  }

 private:
  std::mt19937_64 e_;
};

}  // namespace helisim::bench
