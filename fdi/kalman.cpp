#include "fdi/kalman.h"

#include <algorithm>
#include <cmath>

#include "fdi/errors.h"
#include "fdi/okid.h"

namespace helisim::fdi {

ObservableSubsystem ObservablePart(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                                   const Eigen::MatrixXd& D, double tol) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || B.rows() != n || C.cols() != n || D.rows() != C.rows() || D.cols() != B.cols())
    throw ModelError("ObservablePart: inconsistent shapes of A, B, C, D");
  if (!(tol > 0.0)) throw OptionError("ObservablePart: tol must be > 0");
  // Controllability staircase of the dual pair (A', C'): its controllable subspace is the observable
  // subspace of (A, C), range(O').
  const double scale = std::max(A.operatorNorm(), C.operatorNorm());
  const double thresh = tol * (scale > 0.0 ? scale : 1.0);
  Eigen::MatrixXd Z = Eigen::MatrixXd::Identity(n, n);  // columns: basis of the remaining subspace
  Eigen::MatrixXd F = A.transpose();                    // dual state matrix in the remaining coordinates
  Eigen::MatrixXd G = C.transpose();                    // what drives the remaining subspace
  Eigen::MatrixXd T(n, 0);
  while (Z.cols() > 0 && G.cols() > 0) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(G, Eigen::ComputeFullU);
    const Eigen::VectorXd& s = svd.singularValues();
    Eigen::Index r = 0;
    while (r < s.size() && s(r) > thresh) ++r;
    if (r == 0) break;
    const Eigen::MatrixXd& U = svd.matrixU();
    const Eigen::MatrixXd Zu = Z * U;
    const Eigen::MatrixXd Fu = U.transpose() * F * U;
    T.conservativeResize(n, T.cols() + r);
    T.rightCols(r) = Zu.leftCols(r);
    const Eigen::Index rest = Z.cols() - r;
    G = Fu.bottomLeftCorner(rest, r);
    F = Fu.bottomRightCorner(rest, rest);
    Z = Zu.rightCols(rest);
  }
  ObservableSubsystem o;
  o.T = T;
  o.A = T.transpose() * A * T;
  o.B = T.transpose() * B;
  o.C = C * T;
  o.D = D;
  return o;
}

namespace {

void CheckSystem(const LinearGaussianSystem& s) {
  const Eigen::Index n = s.A.rows(), m = s.B.cols(), q = s.C.rows();
  auto bad = [](const std::string& what) { throw ModelError("Kalman baseline: " + what); };
  if (!(s.dt > 0.0) || !std::isfinite(s.dt)) bad("dt must be > 0");
  if (n < 1 || s.A.cols() != n || s.B.rows() != n || s.C.cols() != n || s.D.rows() != q || s.D.cols() != m)
    bad("inconsistent shapes of A, B, C, D");
  if (s.Q.rows() != n || s.Q.cols() != n) bad("Q must be n x n");
  if (s.R.rows() != q || s.R.cols() != q) bad("R must be q x q");
  if (s.S.size() != 0 && (s.S.rows() != n || s.S.cols() != q)) bad("S must be n x q or empty");
  if (static_cast<Eigen::Index>(s.inputs.size()) != m || static_cast<Eigen::Index>(s.outputs.size()) != q)
    bad("one name per input and per output needed");
  if (s.input_offset.size() != m || s.output_offset.size() != q) bad("offsets must have m and q entries");
  if (!s.A.allFinite() || !s.B.allFinite() || !s.C.allFinite() || !s.D.allFinite() || !s.Q.allFinite() ||
      !s.R.allFinite() || !s.S.allFinite())
    bad("non-finite matrix entry");
  if (Eigen::LLT<Eigen::MatrixXd>(0.5 * (s.R + s.R.transpose())).info() != Eigen::Success)
    bad("R must be positive definite");
}

}  // namespace

StateSpaceModel KalmanPredictorModel(const LinearGaussianSystem& system, double tol) {
  CheckSystem(system);
  const Eigen::Index n = system.A.rows(), q = system.C.rows();
  const ObservableSubsystem o = ObservablePart(system.A, system.B, system.C, system.D, tol);
  const Eigen::Index r = o.dimension();
  if (r == 0)
    throw IdentificationError("Kalman baseline: no state is observable from " +
                              (system.outputs.empty() ? std::string("the outputs") : system.outputs.front()));
  const Eigen::MatrixXd S = system.S.size() == 0 ? Eigen::MatrixXd::Zero(n, q) : system.S;
  const Eigen::MatrixXd Qo = o.T.transpose() * system.Q * o.T;
  const Eigen::MatrixXd So = o.T.transpose() * S;
  const Eigen::MatrixXd Qs = 0.5 * (Qo + Qo.transpose());
  const Eigen::MatrixXd Rs = 0.5 * (system.R + system.R.transpose());
  // Steady-state Riccati solution by the structured doubling algorithm (quadratic convergence; the
  // plain recursion needs ~1e5 steps when an output sees modes with |eig| near 1). The cross term
  // is removed first: A~ = A - S R^-1 C, Q~ = Q - S R^-1 S', then the filter DARE
  //   P = A~ P A~' + Q~ - A~ P C' (C P C' + R)^-1 C P A~'
  // is the control DARE of (A~', C'), solved by A0 = A~', G0 = C' R^-1 C, H0 = Q~:
  //   W = I + G H, A+ = A W^-1 A, G+ = G + A W^-1 G A', H+ = H + A' H W^-1 A,  H -> P.
  const Eigen::MatrixXd Iq = Eigen::MatrixXd::Identity(q, q);
  const Eigen::MatrixXd Iro = Eigen::MatrixXd::Identity(r, r);
  const Eigen::MatrixXd Rinv = Rs.llt().solve(Iq);
  const Eigen::MatrixXd At = o.A - So * Rinv * o.C;
  Eigen::MatrixXd Ak = At.transpose();
  Eigen::MatrixXd Gk = o.C.transpose() * Rinv * o.C;
  Eigen::MatrixXd Hk = Qs - So * Rinv * So.transpose();
  Hk = 0.5 * (Hk + Hk.transpose());
  Gk = 0.5 * (Gk + Gk.transpose());
  bool converged = false;
  for (int it = 0; it < 200; ++it) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> W(Iro + Gk * Hk);
    const Eigen::MatrixXd WA = W.solve(Ak);
    const Eigen::MatrixXd WG = W.solve(Gk);
    Eigen::MatrixXd Hn = Hk + Ak.transpose() * Hk * WA;
    Eigen::MatrixXd Gn = Gk + Ak * WG * Ak.transpose();
    Eigen::MatrixXd An = Ak * WA;
    Hn = 0.5 * (Hn + Hn.transpose());
    Gn = 0.5 * (Gn + Gn.transpose());
    const double change = (Hn - Hk).norm();
    Hk = std::move(Hn);
    Gk = std::move(Gn);
    Ak = std::move(An);
    if (!Hk.allFinite()) break;
    if (change <= 1e-13 * std::max(Hk.norm(), 1e-300)) {
      converged = true;
      break;
    }
  }
  Eigen::MatrixXd P = Hk;
  Eigen::MatrixXd K;
  if (!converged)
    throw IdentificationError("Kalman baseline: the doubling iteration for the Riccati equation did not converge");
  const Eigen::MatrixXd Sy = o.C * P * o.C.transpose() + Rs;
  K = (o.A * P * o.C.transpose() + So) * Sy.llt().solve(Iq);
  const double rho = (o.A - K * o.C).eigenvalues().cwiseAbs().maxCoeff();
  if (!(rho < 1.0))
    throw IdentificationError("Kalman baseline: no stabilizing Riccati solution (spectral radius of A - K C " +
                              std::to_string(rho) + "); the system is not detectable from these outputs");
  StateSpaceModel m;
  m.dt = system.dt;
  m.inputs = system.inputs;
  m.outputs = system.outputs;
  m.order = static_cast<int>(r);
  m.markov_parameters = static_cast<int>(r);  // no regression; used as the fit warm-up
  m.A = o.A;
  m.B = o.B;
  m.C = o.C;
  m.D = o.D;
  m.K = K;
  m.input_offset = system.input_offset;
  m.output_offset = system.output_offset;
  m.input_scale = Eigen::VectorXd::Ones(system.B.cols());
  m.output_scale = Eigen::VectorXd::Ones(q);
  m.output_max_deviation = Eigen::VectorXd::Zero(q);
  m.hankel_singular_values.resize(0);
  m.innovation_covariance = 0.5 * (Sy + Sy.transpose());
  m.method = "kalman";
  ValidateModel(m);
  return m;
}

Bank KalmanBank(const LinearGaussianSystem& system, double tol) {
  CheckSystem(system);
  const Eigen::Index n = system.A.rows(), q = system.C.rows();
  const Eigen::MatrixXd S = system.S.size() == 0 ? Eigen::MatrixXd::Zero(n, q) : system.S;
  Bank bank;
  for (Eigen::Index j = 0; j < q; ++j) {
    LinearGaussianSystem one = system;
    one.C = system.C.row(j);
    one.D = system.D.row(j);
    one.R = system.R.block(j, j, 1, 1);
    one.S = S.col(j);
    one.outputs = {system.outputs[j]};
    one.output_offset = system.output_offset.segment(j, 1);
    bank.models.push_back(KalmanPredictorModel(one, tol));
  }
  return bank;
}

}  // namespace helisim::fdi
