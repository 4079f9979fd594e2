#pragma once
/// \file
/// From raw experiments to a StateSpaceModel (or a per-output Bank): operating-point removal, channel
/// scaling, OKID/ERA, and the fit on the identification data.
///
/// Preprocessing (recorded in the model so that it applies to raw data):
///   offset = mean of the raw channel over all identification samples of all experiments pooled
///            (offset_window_s > 0: over the first offset_window_s seconds of every experiment instead,
///            i.e. the trim before the manoeuvre when the log starts at trim);
///   scale  = RMS of (raw - offset) over all identification samples (1 for an output that never
///            moved; an input that never moved is an error, ConstantInputError);
///   model value = (raw - offset) / scale;
///   then the output offset is corrected by delta so that the mean one-step residual over the
///   identification data is zero (independent means of inputs and outputs are not consistent with
///   the model's DC gain and would leave a constant residual, a bias in every FDI residual):
///   delta = pinv(F(1)) mean(e), F(1) = I - C (I - (A - K C))^-1 K (scaled units), the mean taken
///   after the observer's start-up transient;
///   output_max_deviation = max |raw - output_offset| over all identification samples (final offset).
/// The pooled mean is the default because it needs no assumption about how a log starts (a real
/// flight log may begin on the ground) and it makes the regression's rows zero-mean, so no separate
/// constant term is needed; a model with integrators is insensitive to the choice in its one-step
/// prediction because the observer feeds back the measured outputs.

#include <string>
#include <vector>

#include "fdi/model.h"
#include "fdi/okid.h"

namespace helisim::fdi {

/// Offsets and scales of every channel (raw -> (raw - offset) / scale).
struct ChannelScaling {
  Eigen::VectorXd input_offset, input_scale;    ///< m
  Eigen::VectorXd output_offset, output_scale;  ///< q
  Eigen::VectorXd output_max_deviation;         ///< q
};

/// Options of IdentifyModel / IdentifyBank.
struct IdentifyOptions {
  OkidOptions okid;
  double offset_window_s = 0.0;  ///< 0: offset = pooled mean; > 0: mean over the first window (s)
};

/// Computes the scaling (see the file comment). Checks the input excitation first (throws
/// ConstantInputError naming the input). dt is only used with offset_window_s > 0.
ChannelScaling ComputeScaling(const std::vector<Experiment>& raw, double dt, double offset_window_s,
                              const std::vector<std::string>& input_names);

/// (raw - offset) / scale for every experiment.
std::vector<Experiment> ApplyScaling(const std::vector<Experiment>& raw, const ChannelScaling& s);

/// Identifies one model driven by all inputs and producing all outputs, then computes its fit on the
/// identification data (ComputeFitPooled). dt in s.
/// Names give the model's inputs/outputs; sources are copied into the model.
StateSpaceModel IdentifyModel(const std::vector<Experiment>& raw, double dt,
                              const std::vector<std::string>& input_names, const std::vector<std::string>& output_names,
                              const IdentifyOptions& options, const std::vector<SourceRange>& sources = {},
                              OkidResult* details = nullptr);

/// The seed paper's bank (Figure 2): one model per output j, driven by all inputs and y_j only.
/// `details`, if given, receives one OkidResult per model.
Bank IdentifyBank(const std::vector<Experiment>& raw, double dt, const std::vector<std::string>& input_names,
                  const std::vector<std::string>& output_names, const IdentifyOptions& options,
                  const std::vector<SourceRange>& sources = {}, std::vector<OkidResult>* details = nullptr);

/// The offset correction of the file comment: shifts model.output_offset by delta so that the mean
/// one-step residual over `raw` (after the observer's start-up transient) is zero, then recomputes
/// output_max_deviation. Used by IdentifyModel and IdentifyArxModel.
void CenterOneStepResidual(StateSpaceModel& model, const std::vector<Experiment>& raw);

/// Covariance (q x q, scaled units) of the one-step error (y - y^) ./ output_scale over every
/// experiment, each run from x = 0 with its first FitWarmup(model, 1) samples excluded, pooled.
/// Throws TooFewSamplesError if fewer than 2 samples remain.
Eigen::MatrixXd InnovationCovariance(const StateSpaceModel& model, const std::vector<Experiment>& raw);

/// Fit pooled over several experiments: VAF per output over the concatenation of every experiment's
/// predictions (each experiment run separately from x = 0, warm-up excluded in each).
std::vector<OutputFit> ComputeFitPooled(const StateSpaceModel& model, const std::vector<Experiment>& raw);

}  // namespace helisim::fdi
