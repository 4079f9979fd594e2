#include "sensors/rng.h"

#include <cfloat>
#include <cmath>
#include <limits>

// The portability contract of rng.h: no extended-precision intermediates. Every multiply-add on
// the floating-point path is written as an explicit std::fma (correctly rounded by IEEE 754, in
// hardware or in libm), and every other sum has no inexact product as an operand, so that the
// compiler's FMA contraction (GCC contracts across statements by default, e.g. with
// -march=native) cannot change a single bit.
static_assert(FLT_EVAL_METHOD == 0, "helisim::Rng needs FLT_EVAL_METHOD == 0 (SSE2, not x87)");
static_assert(std::numeric_limits<double>::is_iec559, "helisim::Rng needs IEEE 754 doubles");

namespace helisim {
namespace {

inline uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

constexpr uint64_t kGoldenGamma = 0x9e3779b97f4a7c15ULL;

}  // namespace

uint64_t Fnv1a64(std::string_view text) {
  uint64_t h = 14695981039346656037ULL;
  for (const char c : text) {
    h ^= static_cast<uint64_t>(static_cast<unsigned char>(c));
    h *= 1099511628211ULL;
  }
  return h;
}

uint64_t SplitMix64Mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

uint64_t DeriveSeed(uint64_t master_seed, std::string_view component_id) {
  return SplitMix64Mix(master_seed ^ SplitMix64Mix(Fnv1a64(component_id)));
}

Rng::Rng(uint64_t seed) {
  // splitmix64 generator: state += gamma, output = mix(state)
  uint64_t x = seed;
  for (auto& w : s_) {
    x += kGoldenGamma;
    w = SplitMix64Mix(x);
  }
  // four consecutive splitmix64 outputs are never all zero (mix is a bijection of distinct
  // inputs), so the xoshiro state is valid for every seed.
}

Rng Rng::ForComponent(uint64_t master_seed, std::string_view component_id) {
  return Rng(DeriveSeed(master_seed, component_id));
}

uint64_t Rng::NextU64() {
  const uint64_t result = Rotl(s_[1] * 5, 7) * 9;
  const uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = Rotl(s_[3], 45);
  return result;
}

double Rng::Uniform() {
  // 53 high bits times 2^-53: exact, in [0, 1 - 2^-53]
  return static_cast<double>(NextU64() >> 11) * 0x1.0p-53;
}

double Rng::Uniform(double a, double b) {
  if (!(std::isfinite(a) && std::isfinite(b) && a <= b)) {
    throw RngError("Rng::Uniform(a, b): need finite a <= b, got a = " + std::to_string(a) +
                   ", b = " + std::to_string(b));
  }
  const double u = Uniform();
  const double span = b - a;
  const double x = std::fma(span, u, a);
  // rounding can reach b when a < b: keep the interval half-open
  return (x < b || a == b) ? x : std::nextafter(b, a);
}

double Rng::Normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u = 0.0, v = 0.0, s = 0.0;
  do {
    const double ru = Uniform();
    const double rv = Uniform();
    u = 2.0 * ru - 1.0;  // exact: scaling by 2 and Sterbenz subtraction (contraction-proof)
    v = 2.0 * rv - 1.0;
    const double vv = v * v;
    s = std::fma(u, u, vv);
  } while (!(s > 0.0 && s < 1.0));
  const double log_s = PortableLog(s);
  const double ratio = (-2.0 * log_s) / s;
  const double f = std::sqrt(ratio);  // sqrt is correctly rounded under IEEE 754
  spare_ = v * f;
  has_spare_ = true;
  return u * f;
}

double Rng::Normal(double mean, double stddev) {
  if (!(std::isfinite(mean) && std::isfinite(stddev) && stddev >= 0.0)) {
    throw RngError("Rng::Normal(mean, stddev): need finite mean and stddev >= 0, got stddev = " +
                   std::to_string(stddev));
  }
  const double z = Normal();
  return std::fma(stddev, z, mean);
}

RngState Rng::GetState() const {
  RngState st;
  st.s = s_;
  st.has_spare = has_spare_;
  st.spare = spare_;
  return st;
}

void Rng::SetState(const RngState& state) {
  if (state.s[0] == 0 && state.s[1] == 0 && state.s[2] == 0 && state.s[3] == 0) {
    throw RngError("Rng::SetState: the xoshiro256** state must not be all zero");
  }
  s_ = state.s;
  has_spare_ = state.has_spare;
  spare_ = state.has_spare ? state.spare : 0.0;
}

double PortableLog(double x) {
  if (std::isnan(x) || x < 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return -std::numeric_limits<double>::infinity();
  if (std::isinf(x)) return x;
  // x = m 2^e with m in [sqrt(1/2), sqrt(2)); frexp and ldexp are exact
  int e = 0;
  double m = std::frexp(x, &e);  // m in [0.5, 1)
  if (m < 0.70710678118654752440) {
    m = m * 2.0;  // exact
    e -= 1;
  }
  // ln m = 2 atanh(s) = 2 (s + s^3/3 + s^5/5 + ...), s = (m - 1)/(m + 1), |s| <= 0.1716,
  // s^2 <= 0.0295: 12 terms bring the truncation below 1e-19 relative.
  const double num = m - 1.0;  // exact (Sterbenz)
  const double den = m + 1.0;
  const double s = num / den;
  const double z = s * s;
  double poly = 1.0 / 25.0;
  // Horner over 1/23, 1/21, ..., 1/3 with explicit fused multiply-adds
  static constexpr double kInvOdd[] = {1.0 / 23.0, 1.0 / 21.0, 1.0 / 19.0, 1.0 / 17.0, 1.0 / 15.0, 1.0 / 13.0,
                                       1.0 / 11.0, 1.0 / 9.0,  1.0 / 7.0,  1.0 / 5.0,  1.0 / 3.0};
  for (const double c : kInvOdd) poly = std::fma(poly, z, c);
  const double s3 = s * z;
  // ln m = 2 s + 2 s^3 (1/3 + s^2/5 + ...); the factors 2 are exact
  const double log_m = std::fma(s3, 2.0 * poly, 2.0 * s);
  // e ln2 with ln2 split in a 32-bit head (e * head exact for |e| < 2^20) and a tail
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  const double ed = static_cast<double>(e);
  const double small = std::fma(ed, kLn2Lo, log_m);
  return std::fma(ed, kLn2Hi, small);
}

}  // namespace helisim
