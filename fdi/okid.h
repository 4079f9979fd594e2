#pragma once
/// \file
/// Observer/Kalman filter identification (OKID) with ERA and ERA-DC realization (seed paper section 3,
/// Juang 1994; recursions as in shared/reference/okid.md, which corrects the paper's index typos).
///
/// Conventions. Data are stored with samples as columns: u is m x N, y is q x N, v_k = [u_k; y_k].
/// The observer of the regression is x^[k+1] = A_bar x^[k] + B_bar v[k], A_bar = A + G C,
/// B_bar = [B + G D, -G]; the predictor gain stored in models is K = -G:
///   x[k+1] = A x[k] + B u[k] + K (y[k] - C x[k] - D u[k]).
///
/// Least squares (paper eqs. 3.8-3.11). For every experiment e and every k = p..N_e-1 the regression
/// row is phi_k = [u_k; v_{k-1}; ...; v_{k-p}] (size r = m + (m+q) p) with target y_k, and
///   y_k = Y_bar phi_k + eps_k,  Y_bar = [D, Y_bar_1, ..., Y_bar_p],  Y_bar_k = C A_bar^{k-1} B_bar.
/// Each experiment contributes its own rows (no row straddles two experiments).
///
/// Solver choice (LeastSquaresMethod):
/// - kNormalEquations (default): accumulate Phi Phi^T (r x r) and Y Phi^T (q x r) per experiment, then
///   solve with a symmetric eigendecomposition of the Jacobi-scaled Gram matrix, truncated at a
///   relative tolerance (the minimum-norm solution in scaled coordinates). The Gram matrix has block
///   Toeplitz structure up to end corrections: block (i+1, j+1) = block (i, j) + v_{p-1-i} v_{p-1-j}^T
///   - v_{N-1-i} v_{N-1-j}^T, so only the first block row is accumulated over the record
///   (O(N (m+q)^2 (p+1)) flops as p+1 matrix products) and the rest follows exactly in O(p^2 (m+q)^2).
///   Memory is O(r^2), independent of N beyond the data. Forming the Gram squares the condition number:
///   with channels scaled to unit variance (Preprocess) the retained part of the regression is well
///   conditioned in practice, and the directions it cannot resolve (the normal output-row deficiency of
///   noise-free data, q p > n) are truncated. Checked on the noise-free test system (n = 6, m = 3,
///   q = 2, p = 10): system Markov parameters within 1e-8 relative with either solver, and the two
///   solvers agree to 1e-8 on noisy data (tests/fdi/okid_test.cpp).
/// - kBlockedQr: a triangular factor of [Phi^T Y^T] updated block by block (Householder QR of the
///   stacked [R; new rows]), then an SVD of the small triangle with a relative tolerance. Does not
///   square the condition number, but costs about 2 N r^2 flops against N (m+q)^2 (p+1) and cannot use
///   the Toeplitz structure: measured 1.1 s against 62 ms (18x) at the benchmark size (60k samples,
///   m = 4, q = 12, p = 20, r = 324). Kept for ill-conditioned data and as a cross-check.
///
/// Rank deficiency in the output rows is normal (noise-free data with q p > n) and handled by the
/// truncated solve. Deficiency in the input rows (an input that never moved, or two inputs that are
/// proportional) is the user's error: CheckInputExcitation throws ConstantInputError naming the input.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fdi/order_selection.h"

namespace helisim::fdi {

/// One experiment (one log), never joined to another end to end. Columns are samples.
struct Experiment {
  Eigen::MatrixXd u;  ///< m x N inputs
  Eigen::MatrixXd y;  ///< q x N outputs
};

enum class LeastSquaresMethod { kNormalEquations, kBlockedQr };
enum class RealizationMethod { kEra, kEraDc };

/// How the observer (predictor) gain is realized.
/// - kCombined (default): the system and observer-gain Markov parameters together, M_k = [Y_k, Yo_k]
///   (q x (m+q)), are realized by ONE Hankel matrix; B is the first m columns of the realized input
///   matrix and G the last q (K = -G). The state then holds the modes the innovations drive (the
///   disturbances a closed loop reacts to) as well as those the inputs drive.
/// - kSeparate: the seed paper's eqs. 3.16-3.23: (A, B, C) from the system Markov parameters alone,
///   then G = pinv(O) [Yo_1; ...; Yo_p]. Kept for comparison: on closed-loop data of an open-loop
///   unstable plant the modes that only the disturbances excite are missing from (A, C), and the fitted
///   G cannot reproduce the observer-gain Markov parameters.
enum class GainRealization { kCombined, kSeparate };

/// Options of the observer Markov parameter regression.
struct LeastSquaresOptions {
  LeastSquaresMethod method = LeastSquaresMethod::kNormalEquations;
  /// Relative tolerance on the singular values of the (column-scaled) regression matrix: directions
  /// with sigma < tolerance * sigma_max are truncated. For the normal equations the eigenvalues of the
  /// Gram matrix are compared with tolerance^2.
  double rank_tolerance = 1e-7;
  int block_rows = 1024;  ///< rows per block (kBlockedQr only)
};

/// Observer Markov parameters and regression diagnostics.
struct ObserverMarkovParameters {
  int p = 0;
  Eigen::MatrixXd D;                    ///< q x m, Y_bar_0
  std::vector<Eigen::MatrixXd> Ybar;    ///< Ybar[k-1] = Y_bar_k, q x (m+q), k = 1..p
  int regression_size = 0;              ///< r = m + (m+q) p
  int regression_rank = 0;              ///< numerical rank retained by the solve
  long long rows = 0;                   ///< regression rows (sum over experiments of N_e - p)
  Eigen::MatrixXd residual_covariance;  ///< q x q, (1/rows) sum eps eps^T of the regression
};

/// Throws ConstantInputError if an input row of the data never moved (std == 0 over all experiments)
/// or if the inputs are numerically collinear (smallest eigenvalue of their correlation matrix below
/// 1e-10); the message names the input. `input_names` may be empty (then "input <index>").
void CheckInputExcitation(const std::vector<Experiment>& experiments, const std::vector<std::string>& input_names);

/// Observer Markov parameters by least squares (eqs. 3.8-3.11) over all experiments.
/// Throws TooFewSamplesError if the rows do not outnumber the unknowns r, OptionError if p < 1,
/// InputError on inconsistent shapes.
ObserverMarkovParameters EstimateObserverMarkov(const std::vector<Experiment>& experiments, int p,
                                                const LeastSquaresOptions& options = {});

/// System Markov parameters Y_0..Y_count (Y_0 = D, Y_k = C A^{k-1} B), each q x m:
///   Y_k = Y1_k - sum_{i=1..k} Y2_i Y_{k-i}   (k <= p),   Y_k = -sum_{i=1..p} Y2_i Y_{k-i}   (k > p),
/// with Y_bar_k = [Y1_k, -Y2_k]. Returns count + 1 matrices.
std::vector<Eigen::MatrixXd> SystemMarkovParameters(const ObserverMarkovParameters& obs, int count);

/// Observer-gain Markov parameters Yo_1..Yo_count (Yo_k = C A^{k-1} G), each q x q:
///   Yo_1 = Y2_1,  Yo_k = Y2_k - sum_{i=1..k-1} Y2_i Yo_{k-i}  (k <= p),  -sum_{i=1..p} Y2_i Yo_{k-i} (k > p).
/// Returns count matrices (index 0 holds Yo_1).
std::vector<Eigen::MatrixXd> ObserverGainMarkovParameters(const ObserverMarkovParameters& obs, int count);

/// Realization (A, B, C, D) and the Hankel singular values.
struct Realization {
  Eigen::MatrixXd A, B, C, D;
  Eigen::VectorXd hankel_singular_values;  ///< of H(0), descending
  int order = 0;
};

/// Order at the largest gap of log10 singular values among orders 2..max_order:
/// argmax_i (log sv_i - log sv_{i+1}), i = 2..min(max_order, size - 1) (values floored at 1e-15 sv_1).
/// The gap after sv_1 is not a candidate: it measures how much the stiffest input-output channel
/// dominates the Hankel matrix, not where the dynamics end. Order 1 is returned only when the Hankel
/// matrix is numerically rank 1 (sv_2 < 1e-8 sv_1) or max_order < 2. Used by RealizeEra with
/// order <= 0; Okid() chooses its order by held-out prediction error instead (SelectOrder).
/// Throws IdentificationError if sv is empty or sv_1 == 0.
int ChooseOrderLargestGap(const Eigen::VectorXd& singular_values, int max_order);

/// ERA / ERA-DC from Markov parameters Y[0..] (Y[0] the direct term, Y[k] = C A^{k-1} B, each q x w).
/// Uses the block Hankel matrices H(k)_{ij} = Y_{k+i+j+1}, i < rows, j < cols (needs Y.size() >=
/// rows + cols + 1).
/// ERA: H(0) = U S V^T truncated to n, A = S^-1/2 U^T H(1) V S^-1/2, B = (S^1/2 V^T)(:, 1:w),
///      C = (U S^1/2)(1:q, :). The realization is balanced (equal observability and controllability
///      Gramians of the finite Hankel).
/// ERA-DC (data correlation, Juang & Cooper 1988): R(k) = H(k) H(0)^T = P A^k Psi (alpha q square);
///      U(k) = block Hankel of R with (xi+1) x (xi+1) blocks U(k)_{ij} = R(k + (i+j) tau);
///      U(0) = Ur Sr Vr^T truncated to n, A = Sr^-1/2 Ur^T U(1) Vr Sr^-1/2, P_xi = Ur Sr^1/2,
///      C = P_xi(1:q, :), B = (pinv(P_xi(1:alpha q, :)) H(0))(:, 1:w).
///      With xi = 0 ERA-DC equals ERA up to a similarity transformation (A_dc = S^-1/2 A_era S^1/2),
///      so it only filters noise for xi >= 1, at the price of an SVD of size (xi+1) alpha q.
/// order <= 0 chooses the order by ChooseOrderLargestGap(sv(H(0)), max_order); max_order <= 0 means
/// min(rows q, cols w) - 1. The reported singular values are those of H(0) for both methods.
/// Throws IdentificationError if the order exceeds the Hankel rank or Y is too short.
struct EraOptions {
  RealizationMethod method = RealizationMethod::kEra;
  int rows = 0;        ///< alpha, block rows of H (required > 0)
  int cols = 0;        ///< beta, block columns of H (required > 0)
  int dc_blocks = 1;   ///< xi = zeta, ERA-DC only
  int dc_spacing = 1;  ///< tau, ERA-DC only
  int max_order = 0;   ///< bound for the automatic order (see above)
};

/// Number of system Markov parameters beyond Y_0 that RealizeEra needs: alpha + beta (+ 2 xi tau for
/// ERA-DC).
int EraMarkovCount(const EraOptions& options);

Realization RealizeEra(const std::vector<Eigen::MatrixXd>& Y, int order, const EraOptions& options);

/// The decomposition behind RealizeEra, computed once, from which the realization of every order is
/// read off: ERA's realizations are nested (order n keeps the leading n singular directions), so
/// Realize(n) costs O(n^2 (q + w)) after the SVD (plus a pseudo-inverse for ERA-DC).
///
/// `column_weight` (w x w, empty = identity) multiplies every block column of the Hankel matrices
/// before the SVD: it decides which directions are kept, not the units of the result. The input
/// matrix is always returned for the unweighted Markov parameters: B = S^-1/2 U^T H(0)(:, 1:w) (ERA;
/// for w = identity this is (S^1/2 V^T)(:, 1:w)), B = pinv(P_xi(1:alpha q, :)) H(0)(:, 1:w) (ERA-DC).
class HankelRealizer {
 public:
  HankelRealizer(const std::vector<Eigen::MatrixXd>& Y, const EraOptions& options,
                 const Eigen::MatrixXd& column_weight = Eigen::MatrixXd());
  /// Singular values of the (weighted) H(0), descending.
  const Eigen::VectorXd& hankel_singular_values() const { return sv_; }
  /// min(alpha q, beta w).
  int full_size() const { return full_; }
  /// Largest order with a singular value (of H(0), or of U(0) for ERA-DC) above 1e-14 of the first.
  int numerical_rank() const { return rank_; }
  /// The realization of order n (1 <= n <= numerical_rank()); D = Y[0]. Throws IdentificationError
  /// naming the order otherwise.
  Realization Realize(int n) const;

 private:
  RealizationMethod method_;
  Eigen::Index q_ = 0, w_ = 0, aq_ = 0;
  int full_ = 0, rank_ = 0;
  Eigen::VectorXd sv_;     // of the weighted H(0)
  Eigen::VectorXd s_;      // the values the truncation uses (sv_ for ERA, those of U(0) for ERA-DC)
  Eigen::MatrixXd shift_;  // U^T H(1) V (ERA) or Ur^T U(1) Vr (ERA-DC), leading block used
  Eigen::MatrixXd input_;  // U^T H(0)(:, 1:w) (ERA) or H(0)(:, 1:w) (ERA-DC), unweighted
  Eigen::MatrixXd left_;   // U (ERA, first q rows kept) or Ur (ERA-DC, first alpha q rows kept)
  Eigen::MatrixXd D_;
};

/// The combined sequence of kCombined: M_0 = [D, 0], M_k = [Y_k, Yo_k] (q x (m+q)), k = 1..count,
/// from SystemMarkovParameters and ObserverGainMarkovParameters. Its realization has input matrix
/// [B, G] (G = -K). Returns count + 1 matrices.
std::vector<Eigen::MatrixXd> CombinedMarkovParameters(const ObserverMarkovParameters& obs, int count);

/// Observer gain G = pinv(O) [Yo_1; ...; Yo_k], O = [C; C A; ...; C A^{k-1}], k = Yo.size(), in the
/// coordinates of (A, C). Returns G (n x q); the predictor gain is K = -G.
Eigen::MatrixXd ObserverGainFromMarkov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C,
                                       const std::vector<Eigen::MatrixXd>& Yo);

/// Steady-state Kalman predictor gain K = A P C^T (C P C^T + R)^-1 of (A, C) with process noise
/// covariance Q (n x n) and measurement noise covariance R (q x q), P from the discrete algebraic
/// Riccati equation P = A P A^T + Q - K (C P C^T + R) K^T (solved by iterating the Riccati
/// recursion). Throws IdentificationError if it does not converge.
Eigen::MatrixXd KalmanPredictorGain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, const Eigen::MatrixXd& Q,
                                    const Eigen::MatrixXd& R);

/// The same with correlated process and measurement noise, S = E[w v^T] (n x q):
/// K = (A P C^T + S) (C P C^T + R)^-1, P = A P A^T + Q - K (C P C^T + R) K^T.
Eigen::MatrixXd KalmanPredictorGain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, const Eigen::MatrixXd& Q,
                                    const Eigen::MatrixXd& R, const Eigen::MatrixXd& S);

/// Options of the automatic order (OkidOptions::order <= 0).
///
/// The rule: the last `holdout_fraction` of every experiment is held out; the observer Markov
/// parameters are fitted on the rest; every candidate order n is realized from them (the same
/// realization and gain method as the final model) and scored by the one-step prediction error of its
/// own predictor x+ = (A - K C) x + (B - K D) u + K y, y^ = C x + D u on the held-out samples (started
/// from x = 0 early enough in the fit part that the start is forgotten, rho(A - K C)^W < 1e-8):
/// score(n) = geometric mean over the outputs i of var(e_i) / var(y_i), each ratio floored at 1e-9
/// (counted as exact). A candidate whose predictor is unstable even after the fallback of OkidResult
/// (the better fallback gain on the held-out score) is unusable. The chosen order is the smallest whose
/// score is within `tolerance` (relative) of the best: score(n) <= (1 + tolerance) min score. The final
/// model is then identified on all the data at that order.
/// Candidates: every order 1..24, then steps of about 12% up to the largest order the Hankel matrix
/// supports; from order 48 on the scan stops once doubling the order no longer lowers the best score
/// by more than the tolerance (best(n) >= (1 - tolerance) best(n/2)). After the pick, the orders between
/// it and the next smaller candidate are scored too and the smallest within the tolerance is taken.
struct OrderSelectionOptions {
  double holdout_fraction = 0.25;  ///< in (0, 0.5]
  double tolerance = 0.02;         ///< relative, >= 0
};

/// Options of the whole OKID chain.
struct OkidOptions {
  int markov_parameters = 20;  ///< p
  int order = 0;               ///< n; <= 0: chosen by held-out prediction error (OrderSelectionOptions)
  int max_order = 0;           ///< upper bound for the automatic order; <= 0: what the Hankel matrix supports
  int hankel_rows = 0;         ///< alpha (block rows); <= 0: p
  int hankel_cols = 0;         ///< beta (block columns); <= 0: p
  RealizationMethod realization = RealizationMethod::kEra;
  GainRealization gain = GainRealization::kCombined;
  /// kCombined only: weight the observer-gain columns of the Hankel matrix by Re^1/2 (Re the regression's
  /// residual covariance), so that the SVD ranks states by the output energy they carry when driven by
  /// unit-variance inputs and by innovations of their true size. false: [Y_k, Yo_k] as they are.
  bool weight_by_innovation = true;
  int dc_blocks = 1;   ///< ERA-DC xi = zeta
  int dc_spacing = 1;  ///< tau, ERA-DC only
  LeastSquaresOptions least_squares;
  OrderSelectionOptions order_selection;
};

/// Result of Okid(): the model in the data's (already scaled) coordinates.
struct OkidResult {
  Eigen::MatrixXd A, B, C, D;
  Eigen::MatrixXd G;  ///< n x q observer gain of the paper (x^+ = A x^ + B u - G (y - y^))
  Eigen::MatrixXd K;  ///< n x q predictor gain, K = -G
  Eigen::VectorXd hankel_singular_values;
  int order = 0;
  GainRealization gain = GainRealization::kCombined;
  ObserverMarkovParameters observer_markov;
  std::vector<Eigen::MatrixXd> system_markov;         ///< Y_0..Y_{EraMarkovCount}
  std::vector<Eigen::MatrixXd> observer_gain_markov;  ///< Yo_1..Yo_{EraMarkovCount} (kSeparate uses the first p)
  /// Spectral radius of A + G C as realized (kCombined) or from pinv(O) [Yo] (kSeparate). On (nearly)
  /// noise-free data the observer Markov parameters are not unique (q p > n) and the minimum-norm
  /// solution need not correspond to an observer of order n, so this G can give an unstable observer
  /// (it also happens on noisy closed-loop data when the realization lacks the disturbance modes).
  /// Then (and only then) `observer_from_riccati` is set and G is replaced by the better, in one-step
  /// mean square error on the identification data, of two stabilizing Kalman gains of the identified
  /// (A, C), Re = regression residual covariance:
  /// (a) the spectral factor of the identified noise model: Riccati with Q = K0 Re K0^T, S = K0 Re,
  ///     R = Re (K0 = -G as realized), which keeps the noise spectrum and makes A - K C stable;
  /// (b) process noise entering like the inputs: Q = B B^T + 1e-6 I, R = Re + 1e-6 I.
  double observer_spectral_radius = 0.0;
  bool observer_from_riccati = false;
  /// The automatic order's record (empty candidates if the order was given).
  OrderSelection order_selection;
};

/// The whole chain on data already preprocessed (offset removed, scaled): regression, recursions,
/// ERA/ERA-DC with the combined or separate gain, the observer gain fallback described at
/// OkidResult, and with order <= 0 the automatic order (OrderSelectionOptions).
/// `input_names` is only used in error messages.
OkidResult Okid(const std::vector<Experiment>& experiments, const OkidOptions& options,
                const std::vector<std::string>& input_names = {});

}  // namespace helisim::fdi
