#pragma once
/// \file
/// ARX baseline (seed paper Table 5, ref. [16]): per output, by least squares on the same scaled data
/// as OKID,
///   y[k] = D u[k] + sum_{j=1..p} (Y_j y[k-j] + U_j u[k-j]) + e[k],
/// which is the observer Markov-parameter regression of OKID's first step without the realization.
/// It is written in the model-file form as the exact (non-minimal, order p q) deadbeat observer:
///   C = [I 0 ... 0], A - K C = block shift, K = [Y_1; ...; Y_p], B - K D = [U_1; ...; U_p],
/// so its one-step prediction equals the ARX predictor and it runs on the same residual chain.

#include <string>
#include <vector>

#include "fdi/identify.h"

namespace helisim::fdi {

/// One ARX model on all outputs; p = options.okid.markov_parameters; scaling as IdentifyModel.
StateSpaceModel IdentifyArxModel(const std::vector<Experiment>& raw, double dt,
                                 const std::vector<std::string>& input_names,
                                 const std::vector<std::string>& output_names, const IdentifyOptions& options,
                                 const std::vector<SourceRange>& sources = {});

/// One ARX model per output, driven by all inputs and that output.
Bank IdentifyArxBank(const std::vector<Experiment>& raw, double dt, const std::vector<std::string>& input_names,
                     const std::vector<std::string>& output_names, const IdentifyOptions& options,
                     const std::vector<SourceRange>& sources = {});

}  // namespace helisim::fdi
