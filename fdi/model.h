#pragma once
/// \file
/// The identified linear model with its observer, as stored in a model file, and the tools that run
/// it on raw data: one-step and k-step-ahead prediction, variance accounted for, residual whiteness.
///
/// Scaling convention: the matrices act on scaled deviations
///   u~ = (u_raw - input_offset) ./ input_scale,   y~ = (y_raw - output_offset) ./ output_scale,
/// and the observer (predictor form, K = -G of the seed paper) is
///   x[k+1] = A x[k] + B u~[k] + K (y~[k] - C x[k] - D u~[k]),   y^~[k] = C x[k] + D u~[k].
/// All functions below take and return RAW values; the scaling is applied inside.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fdi/order_selection.h"

namespace helisim::fdi {

/// The observer equation as written into every model file.
inline constexpr const char* kObserverEquation = "x[k+1] = A x[k] + B u[k] + K (y[k] - C x[k] - D u[k])";

/// Current version of the model and bank file formats.
inline constexpr int kModelFormatVersion = 1;

/// Fit of one output, variance accounted for in percent: 100 (1 - var(y - y^) / var(y)).
struct OutputFit {
  double one_step_vaf = 0.0;  ///< one-step-ahead prediction (%)
  double k10_vaf = 0.0;       ///< 10-step-ahead prediction (%)
  double k50_vaf = 0.0;       ///< 50-step-ahead prediction (%)
};

/// One log (experiment) used for identification and the time range used from it.
struct SourceRange {
  std::string file;
  double from_s = 0.0;  ///< time of the first used row (s, log's column t)
  double to_s = 0.0;    ///< time of the last used row (s)
};

/// How an OKID model was identified, beyond its matrices (empty strings: not recorded, or not OKID).
struct IdentificationRecord {
  std::string realization;    ///< era | era-dc
  std::string observer_gain;  ///< combined | separate (fdi/okid.h GainRealization)
  /// The model's sample period is `decimation` rows of the log it came from; `rate_reason` says why
  /// (a channel that holds its samples, e.g. "gps_new: a fresh sample every 10 rows", or "--decimate").
  int decimation = 1;
  std::string rate_reason;
  OrderSelection order_selection;  ///< empty candidates: the order was given
};

/// An identified discrete-time model and observer (see the file comment for the convention).
/// Shapes: n = order, m = inputs.size(), q = outputs.size().
struct StateSpaceModel {
  int format_version = kModelFormatVersion;
  double dt = 0.0;                   ///< sample period (s)
  std::vector<std::string> inputs;   ///< m input names (log columns)
  std::vector<std::string> outputs;  ///< q output names (log columns)
  int order = 0;                     ///< n
  int markov_parameters = 0;         ///< p, observer Markov parameters used in the regression
  Eigen::MatrixXd A;                 ///< n x n
  Eigen::MatrixXd B;                 ///< n x m
  Eigen::MatrixXd C;                 ///< q x n
  Eigen::MatrixXd D;                 ///< q x m
  Eigen::MatrixXd K;                 ///< n x q, predictor gain (= -G of the seed paper)
  std::string observer = kObserverEquation;
  Eigen::VectorXd input_offset;            ///< m, raw units (operating point)
  Eigen::VectorXd output_offset;           ///< q, raw units
  Eigen::VectorXd input_scale;             ///< m, raw units per model unit (> 0)
  Eigen::VectorXd output_scale;            ///< q, raw units per model unit (> 0)
  Eigen::VectorXd output_max_deviation;    ///< q, max |y_raw - output_offset| over identification data
  Eigen::VectorXd hankel_singular_values;  ///< singular values of the Hankel matrix H(0), descending
  Eigen::MatrixXd innovation_covariance;   ///< q x q, scaled units: covariance of the one-step error
                                           ///< on the identification data (empty if unknown)
  std::string method = "okid";             ///< how it was obtained: okid, arx, kalman
  std::vector<OutputFit> fit;              ///< q entries, on the identification data
  std::vector<SourceRange> source;         ///< logs and time ranges used
  IdentificationRecord identification;     ///< how it was identified (OKID)
};

/// A bank of models (the seed paper's Figure 2: one observer per output, each driven by all inputs
/// and that output).
struct Bank {
  int format_version = kModelFormatVersion;
  std::vector<StateSpaceModel> models;
};

/// Checks shapes, finiteness, positive scales and dt > 0. Throws ModelError naming the field.
void ValidateModel(const StateSpaceModel& model);

/// Runs the observer over a record and returns the one-step-ahead predictions y^[k | k-1].
/// u_raw: m x N, y_raw: q x N (columns are samples). Returns q x N (raw units). x[0] = 0.
/// If `states` is given it receives the n x (N+1) observer states x[0..N].
Eigen::MatrixXd PredictOneStep(const StateSpaceModel& model, const Eigen::MatrixXd& u_raw, const Eigen::MatrixXd& y_raw,
                               Eigen::MatrixXd* states = nullptr);

/// k-step-ahead predictions y^[j | j-k] (k >= 1): the observer uses y up to j-k, then the model runs
/// open loop on the inputs u[j-k+1..j]. Returns q x N; columns j < k - 1 are NaN. k = 1 equals
/// PredictOneStep. Cost O(N k n^2).
Eigen::MatrixXd PredictKStep(const StateSpaceModel& model, const Eigen::MatrixXd& u_raw, const Eigen::MatrixXd& y_raw,
                             int k);

/// Variance accounted for per row (%): 100 (1 - var(y - y^) / var(y)) over columns
/// [first, N) where the prediction is finite. Returns q values; NaN if var(y) == 0.
Eigen::VectorXd VarianceAccountedFor(const Eigen::MatrixXd& y, const Eigen::MatrixXd& y_hat, int first = 0);

/// Number of leading samples excluded from fits: the observer starts at x = 0 and needs about p
/// steps to forget it, plus the k-step horizon. Equals markov_parameters + k.
int FitWarmup(const StateSpaceModel& model, int k);

/// One-step, 10-step and 50-step VAF of every output on a record (raw units), excluding FitWarmup.
std::vector<OutputFit> ComputeFit(const StateSpaceModel& model, const Eigen::MatrixXd& u_raw,
                                  const Eigen::MatrixXd& y_raw);

/// Residual whiteness of one sequence.
///
/// Normalized autocorrelation r_l = c_l / c_0, c_l = (1/N) sum_t e_t e_{t+l} (e de-meaned), for
/// lags l = 1..L. Reported: the fraction of |r_l| <= 1.96 / sqrt(N) (about 95% for white noise),
/// and the Ljung-Box statistic Q = N (N + 2) sum_l r_l^2 / (N - l), which for white noise is
/// chi-square with L degrees of freedom. `white` is the Ljung-Box decision at the 5% level,
/// Q <= chi2_{0.95}(L) (quantile by the Wilson-Hilferty approximation, within 0.5% for L >= 5).
/// Ljung-Box is chosen over the simple count because the count is coarse for small L (one lag out
/// of 20 outside the band is 95% inside, exactly the expectation) while Q pools all lags.
struct WhitenessResult {
  int lags = 0;                         ///< L
  int samples = 0;                      ///< N
  double bound = 0.0;                   ///< 1.96 / sqrt(N)
  std::vector<double> autocorrelation;  ///< r_1..r_L
  double fraction_inside = 0.0;         ///< fraction of lags with |r_l| <= bound
  double ljung_box_q = 0.0;             ///< Q
  double chi2_95 = 0.0;                 ///< chi-square 95% quantile with L degrees of freedom
  bool white = false;                   ///< Q <= chi2_95
};

/// Whiteness test over the finite entries of e (NaNs skipped at the start/end only; a NaN inside the
/// sequence throws std::invalid_argument). Requires N > L + 1.
WhitenessResult ResidualWhiteness(const Eigen::VectorXd& e, int max_lag);

/// Chi-square quantile (Wilson-Hilferty approximation), dof >= 1, 0 < prob < 1.
double ChiSquareQuantile(double prob, int dof);

}  // namespace helisim::fdi
