#pragma once
/// \file
/// The record of an automatic order choice (OKID's `--order auto`, fdi/okid.h SelectOrder): every
/// candidate order tried with its score on held-out data, and why the order was picked. Produced by
/// Okid(), copied into the model (fdi/model.h) and written into the model file (fdi/io/model_io.h).

#include <string>
#include <vector>

namespace helisim::fdi {

/// One candidate order of the automatic choice.
struct OrderCandidate {
  int order = 0;
  /// Geometric mean over the outputs of var(e_i) / var(y_i) on the held-out data (e the one-step
  /// prediction error), each ratio floored at 1e-9; lower is better; NaN if the candidate is unusable.
  double score = 0.0;
  std::vector<double> holdout_vaf;  ///< per output: 100 (1 - var(e_i) / var(y_i)) on the held-out data (%)
  double observer_radius = 0.0;     ///< spectral radius of the candidate's predictor A - K C
  bool usable = true;               ///< false: no stable predictor (or a rank failure); never chosen
};

/// How the order was chosen. Empty `candidates`: the order was given (or the model is not OKID's).
struct OrderSelection {
  std::string rule;               ///< the rule in words
  double holdout_fraction = 0.0;  ///< the last fraction of every experiment held out for the scores
  double tolerance = 0.0;         ///< relative tolerance on the score
  int scan_stopped_at = 0;        ///< the scan of candidates stopped after this order (0: it went to the end)
  long long holdout_samples = 0;  ///< held-out samples scored (all experiments)
  int best_order = 0;             ///< lowest score among the candidates
  double best_score = 0.0;
  int chosen_order = 0;                    ///< smallest order with score <= (1 + tolerance) best_score
  std::string reason;                      ///< why chosen_order, in words
  std::vector<OrderCandidate> candidates;  ///< ascending order
};

}  // namespace helisim::fdi
