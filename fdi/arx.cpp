#include "fdi/arx.h"

#include <cmath>

#include "fdi/errors.h"
#include "fdi/okid.h"

namespace helisim::fdi {

StateSpaceModel IdentifyArxModel(const std::vector<Experiment>& raw, double dt,
                                 const std::vector<std::string>& input_names,
                                 const std::vector<std::string>& output_names, const IdentifyOptions& options,
                                 const std::vector<SourceRange>& sources) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw OptionError("ARX: dt must be > 0");
  if (raw.empty()) throw InputError("ARX: no experiment given");
  if (static_cast<Eigen::Index>(input_names.size()) != raw.front().u.rows() ||
      static_cast<Eigen::Index>(output_names.size()) != raw.front().y.rows())
    throw InputError("ARX: number of names does not match the data rows");
  const int p = options.okid.markov_parameters;
  if (p < 1) throw OptionError("ARX: --markov must be >= 1, got " + std::to_string(p));
  const ChannelScaling s = ComputeScaling(raw, dt, options.offset_window_s, input_names);
  const std::vector<Experiment> scaled = ApplyScaling(raw, s);
  const ObserverMarkovParameters obs = EstimateObserverMarkov(scaled, p, options.okid.least_squares);
  const Eigen::Index m = static_cast<Eigen::Index>(input_names.size());
  const Eigen::Index q = static_cast<Eigen::Index>(output_names.size());
  const Eigen::Index n = q * p;
  // Deadbeat observer: x_i[k] = sum_{j=i..p} (Y_j y[k-j+i-1] + U_j u[k-j+i-1]), x_i+ = x_{i+1} + Y_i y + U_i u,
  // so A - K C = block shift, K = [Y_1; ...; Y_p], B - K D = [U_1; ...; U_p], C = [I 0 ... 0].
  Eigen::MatrixXd Af = Eigen::MatrixXd::Zero(n, n), K(n, q), Bf(n, m);
  for (int i = 0; i < p; ++i) {
    const Eigen::MatrixXd& Yb = obs.Ybar[static_cast<std::size_t>(i)];  // [U_{i+1}, Y_{i+1}]
    Bf.middleRows(i * q, q) = Yb.leftCols(m);
    K.middleRows(i * q, q) = Yb.rightCols(q);
    if (i + 1 < p) Af.block(i * q, (i + 1) * q, q, q).setIdentity();
  }
  StateSpaceModel model;
  model.dt = dt;
  model.inputs = input_names;
  model.outputs = output_names;
  model.order = static_cast<int>(n);
  model.markov_parameters = p;
  model.C = Eigen::MatrixXd::Zero(q, n);
  model.C.leftCols(q).setIdentity();
  model.D = obs.D;
  model.K = K;
  model.A = Af + K * model.C;
  model.B = Bf + K * model.D;
  model.input_offset = s.input_offset;
  model.output_offset = s.output_offset;
  model.input_scale = s.input_scale;
  model.output_scale = s.output_scale;
  model.output_max_deviation = s.output_max_deviation;
  model.hankel_singular_values.resize(0);
  model.source = sources;
  model.method = "arx";
  ValidateModel(model);
  CenterOneStepResidual(model, raw);
  model.fit = ComputeFitPooled(model, raw);
  model.innovation_covariance = InnovationCovariance(model, raw);
  return model;
}

Bank IdentifyArxBank(const std::vector<Experiment>& raw, double dt, const std::vector<std::string>& input_names,
                     const std::vector<std::string>& output_names, const IdentifyOptions& options,
                     const std::vector<SourceRange>& sources) {
  if (raw.empty()) throw InputError("ARX: no experiment given");
  Bank bank;
  for (std::size_t j = 0; j < output_names.size(); ++j) {
    std::vector<Experiment> one;
    one.reserve(raw.size());
    for (const auto& ex : raw) one.push_back({ex.u, ex.y.row(static_cast<Eigen::Index>(j))});
    bank.models.push_back(IdentifyArxModel(one, dt, input_names, {output_names[j]}, options, sources));
  }
  return bank;
}

}  // namespace helisim::fdi
