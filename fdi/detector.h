#pragma once
/// \file
/// The change detector of one residual (used by FdiMonitor; public so that it can be tested and reused):
/// a statistic s_k of R_k and the persistent statistic s~_k = min(s_{k-P+1}, ..., s_k).
///   threshold: s_k = R_k;
///   CUSUM (two-sided Page) on z = (R - mean) / stddev:
///     S+ = max(0, S+ + z - k), S- = max(0, S- - z - k), s = max(S+, S-);
///   GLR for a shift of unknown size within the last M samples (sigma = 1 after standardization):
///     s_k = max_{L = 1..min(M, samples)} (sum_{i=k-L+1..k} z_i)^2 / (2 L).
/// s~ is NaN until P statistics have been seen since the start or the last Reset().

#include <limits>
#include <vector>

#include "fdi/monitor.h"

namespace helisim::fdi {

class ResidualDetector {
 public:
  ResidualDetector() = default;
  /// stddev > 0 (only CUSUM and GLR use mean and stddev). Throws MonitorConfigError on bad params.
  ResidualDetector(const DetectorParams& params, double mean, double stddev);

  /// s_k of one residual sample.
  double Statistic(double R);
  /// s~_k after Statistic(): the running min over the last P statistics (NaN while fewer than P).
  double Persistent(double s);
  /// Both in one call: returns s~_k, stores s_k in *statistic if given.
  double Update(double R, double* statistic = nullptr) {
    const double s = Statistic(R);
    if (statistic) *statistic = s;
    return Persistent(s);
  }
  /// Restart from zero (CUSUM sums, GLR window, persistence window).
  void Reset();
  const DetectorParams& params() const { return p_; }

 private:
  DetectorParams p_;
  double mean_ = 0.0, inv_std_ = 1.0;
  double pos_ = 0.0, neg_ = 0.0;
  std::vector<double> glr_;  // last M standardized values (ring)
  int glr_head_ = 0, glr_count_ = 0;
  std::vector<double> pers_;  // last P statistics (ring)
  int pers_head_ = 0, pers_count_ = 0;
};

}  // namespace helisim::fdi
