#pragma once
/// \file
/// Kalman-filter baselines in the model-file form: the observable part of a known linear system and
/// its steady-state Kalman predictor, written as a StateSpaceModel
///   x[k+1] = A x[k] + B u[k] + K (y[k] - C x[k] - D u[k]),
/// so that a Kalman bank runs on the same residual and detector chain as an OKID bank.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fdi/model.h"

namespace helisim::fdi {

/// The observable subsystem of (A, B, C, D): orthonormal T (n x r, r = observable dimension) with
/// x_o = T' x, A_o = T' A T, B_o = T' B, C_o = C T (D unchanged); by the orthogonal staircase
/// (Kalman decomposition), rank decisions at tol * max(||A||, ||C||). The outputs of the reduced
/// system equal the full one's for every input sequence when x_o[0] = T' x[0].
struct ObservableSubsystem {
  Eigen::MatrixXd T, A, B, C, D;
  int dimension() const { return static_cast<int>(T.cols()); }
};
ObservableSubsystem ObservablePart(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                                   const Eigen::MatrixXd& D, double tol = 1e-9);

/// A known discrete system x[k+1] = A x + B u + w, y = C x + D u + v, E[w w'] = Q, E[v v'] = R,
/// E[w v'] = S (all in the units of its inputs and outputs, deviations from the operating point).
struct LinearGaussianSystem {
  double dt = 0.0;
  Eigen::MatrixXd A, B, C, D, Q, R, S;  ///< S may be empty (zero)
  std::vector<std::string> inputs, outputs;
  Eigen::VectorXd input_offset, output_offset;  ///< operating point (raw units)
};

/// The steady-state Kalman predictor of the observable part of `system` as a model file (order = the
/// observable dimension, scales 1, offsets from the system, innovation_covariance = C P C' + R,
/// hankel_singular_values empty, fit empty). Throws IdentificationError if the DARE has no
/// stabilizing solution (the system is not detectable).
StateSpaceModel KalmanPredictorModel(const LinearGaussianSystem& system, double tol = 1e-9);

/// One KalmanPredictorModel per output (each on the observable part for that output alone): the
/// Kalman baseline of the seed paper's Table 5 in bank form.
Bank KalmanBank(const LinearGaussianSystem& system, double tol = 1e-9);

}  // namespace helisim::fdi
