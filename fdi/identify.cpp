#include "fdi/identify.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fdi/errors.h"

namespace helisim::fdi {

ChannelScaling ComputeScaling(const std::vector<Experiment>& raw, double dt, double offset_window_s,
                              const std::vector<std::string>& input_names) {
  CheckInputExcitation(raw, input_names);
  const Eigen::Index m = raw.front().u.rows();
  const Eigen::Index q = raw.front().y.rows();
  ChannelScaling s;
  // offsets
  Eigen::VectorXd su = Eigen::VectorXd::Zero(m), sy = Eigen::VectorXd::Zero(q);
  double count = 0.0;
  for (const auto& ex : raw) {
    Eigen::Index n = ex.u.cols();
    if (offset_window_s > 0.0) {
      if (!(dt > 0.0)) throw OptionError("offset window needs dt > 0");
      n = std::min<Eigen::Index>(n, std::max<Eigen::Index>(1, std::llround(offset_window_s / dt)));
    }
    su += ex.u.leftCols(n).rowwise().sum();
    sy += ex.y.leftCols(n).rowwise().sum();
    count += static_cast<double>(n);
  }
  s.input_offset = su / count;
  s.output_offset = sy / count;
  // scales and max deviation over all samples
  Eigen::VectorXd ssu = Eigen::VectorXd::Zero(m), ssy = Eigen::VectorXd::Zero(q);
  s.output_max_deviation = Eigen::VectorXd::Zero(q);
  double total = 0.0;
  for (const auto& ex : raw) {
    const Eigen::MatrixXd du = ex.u.colwise() - s.input_offset;
    const Eigen::MatrixXd dy = ex.y.colwise() - s.output_offset;
    ssu += du.rowwise().squaredNorm();
    ssy += dy.rowwise().squaredNorm();
    s.output_max_deviation = s.output_max_deviation.cwiseMax(dy.cwiseAbs().rowwise().maxCoeff());
    total += static_cast<double>(ex.u.cols());
  }
  s.input_scale = (ssu / total).cwiseSqrt();
  s.output_scale = (ssy / total).cwiseSqrt();
  for (Eigen::Index i = 0; i < q; ++i)
    if (!(s.output_scale(i) > 0.0)) s.output_scale(i) = 1.0;
  for (Eigen::Index i = 0; i < m; ++i) {
    if (!(s.input_scale(i) > 0.0)) {
      const std::string name =
          i < static_cast<Eigen::Index>(input_names.size()) ? input_names[i] : "input " + std::to_string(i);
      throw ConstantInputError("input '" + name + "' never moved", name);
    }
  }
  return s;
}

std::vector<Experiment> ApplyScaling(const std::vector<Experiment>& raw, const ChannelScaling& s) {
  std::vector<Experiment> out;
  out.reserve(raw.size());
  for (const auto& ex : raw) {
    Experiment e;
    e.u = s.input_scale.cwiseInverse().asDiagonal() * (ex.u.colwise() - s.input_offset);
    e.y = s.output_scale.cwiseInverse().asDiagonal() * (ex.y.colwise() - s.output_offset);
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<OutputFit> ComputeFitPooled(const StateSpaceModel& model, const std::vector<Experiment>& raw) {
  const Eigen::Index q = static_cast<Eigen::Index>(model.outputs.size());
  const int horizons[3] = {1, 10, 50};
  Eigen::MatrixXd num = Eigen::MatrixXd::Zero(q, 3);
  // VAF = 1 - var(e)/var(y): accumulate sums of e, e^2, y, y^2 and counts per horizon.
  Eigen::MatrixXd se = num, se2 = num, sy = num, sy2 = num, cnt = num;
  for (const auto& ex : raw) {
    for (int h = 0; h < 3; ++h) {
      const int k = horizons[h];
      const Eigen::MatrixXd yh = PredictKStep(model, ex.u, ex.y, k);
      const int first = FitWarmup(model, k);
      for (Eigen::Index j = first; j < ex.y.cols(); ++j) {
        for (Eigen::Index i = 0; i < q; ++i) {
          const double e = ex.y(i, j) - yh(i, j);
          if (!std::isfinite(e)) continue;
          se(i, h) += e;
          se2(i, h) += e * e;
          sy(i, h) += ex.y(i, j);
          sy2(i, h) += ex.y(i, j) * ex.y(i, j);
          cnt(i, h) += 1.0;
        }
      }
    }
  }
  std::vector<OutputFit> fit(q);
  for (Eigen::Index i = 0; i < q; ++i) {
    double v[3];
    for (int h = 0; h < 3; ++h) {
      const double n = cnt(i, h);
      const double ve = se2(i, h) / n - std::pow(se(i, h) / n, 2);
      const double vy = sy2(i, h) / n - std::pow(sy(i, h) / n, 2);
      v[h] = (n > 1 && vy > 0.0) ? 100.0 * (1.0 - ve / vy) : std::numeric_limits<double>::quiet_NaN();
    }
    fit[i] = {v[0], v[1], v[2]};
  }
  return fit;
}

void CenterOneStepResidual(StateSpaceModel& model, const std::vector<Experiment>& raw) {
  ValidateModel(model);
  // The pooled means of inputs and outputs are not exactly related by the model's DC gain, which
  // leaves a constant one-step residual. Shift the output offset by delta so that the mean one-step
  // residual over the identification data is zero: a change delta of the (scaled) output offset
  // changes the residual by -F(1) delta, F(1) = I - C (I - (A - K C))^-1 K. F(1) is the steady-state
  // slope, so the mean is taken after the observer's start-up transient (until rho(A - K C)^k < 1e-8,
  // at most half of each record; a deadbeat observer, rho = 0, settles in n steps).
  {
    const Eigen::Index q = model.C.rows(), n = model.A.rows();
    const double rho = (model.A - model.K * model.C).eigenvalues().cwiseAbs().maxCoeff();
    const double settle = rho < 1e-12 ? static_cast<double>(n)
                          : rho < 1.0 ? std::ceil(std::log(1e-8) / std::log(rho))
                                      : 1e9;
    Eigen::VectorXd mean_e = Eigen::VectorXd::Zero(q);
    double count = 0.0;
    for (const auto& ex : raw) {
      const Eigen::MatrixXd e = ex.y - PredictOneStep(model, ex.u, ex.y);
      const Eigen::Index first = std::min<Eigen::Index>(
          std::max<Eigen::Index>(FitWarmup(model, 1), static_cast<Eigen::Index>(std::min(settle, 1e9))), e.cols() / 2);
      mean_e += e.rightCols(e.cols() - first).rowwise().sum();
      count += static_cast<double>(e.cols() - first);
    }
    if (count > 0) {
      mean_e = model.output_scale.cwiseInverse().asDiagonal() * (mean_e / count);
      const Eigen::MatrixXd F1 =
          Eigen::MatrixXd::Identity(q, q) -
          model.C * (Eigen::MatrixXd::Identity(n, n) - (model.A - model.K * model.C)).lu().solve(model.K);
      const Eigen::VectorXd delta = F1.completeOrthogonalDecomposition().solve(mean_e);
      if (delta.allFinite()) model.output_offset += model.output_scale.cwiseProduct(delta);
    }
  }
  model.output_max_deviation.setZero();
  for (const auto& ex : raw)
    model.output_max_deviation =
        model.output_max_deviation.cwiseMax((ex.y.colwise() - model.output_offset).cwiseAbs().rowwise().maxCoeff());
}

Eigen::MatrixXd InnovationCovariance(const StateSpaceModel& model, const std::vector<Experiment>& raw) {
  const Eigen::Index q = static_cast<Eigen::Index>(model.outputs.size());
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(q);
  Eigen::MatrixXd sum2 = Eigen::MatrixXd::Zero(q, q);
  double count = 0.0;
  const Eigen::Index first = FitWarmup(model, 1);
  for (const auto& ex : raw) {
    if (ex.y.cols() <= first) continue;
    const Eigen::MatrixXd e = model.output_scale.cwiseInverse().asDiagonal() *
                              (ex.y - PredictOneStep(model, ex.u, ex.y)).rightCols(ex.y.cols() - first);
    sum += e.rowwise().sum();
    sum2.noalias() += e * e.transpose();
    count += static_cast<double>(e.cols());
  }
  if (count < 2) throw TooFewSamplesError("innovation covariance: too few samples after the warm-up");
  const Eigen::VectorXd mean = sum / count;
  Eigen::MatrixXd S = sum2 / count - mean * mean.transpose();
  return 0.5 * (S + S.transpose());
}

StateSpaceModel IdentifyModel(const std::vector<Experiment>& raw, double dt,
                              const std::vector<std::string>& input_names, const std::vector<std::string>& output_names,
                              const IdentifyOptions& options, const std::vector<SourceRange>& sources,
                              OkidResult* details) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw OptionError("identify: dt must be > 0");
  if (raw.empty()) throw InputError("identify: no experiment given");
  if (static_cast<Eigen::Index>(input_names.size()) != raw.front().u.rows() ||
      static_cast<Eigen::Index>(output_names.size()) != raw.front().y.rows())
    throw InputError("identify: number of names does not match the data rows");
  const ChannelScaling s = ComputeScaling(raw, dt, options.offset_window_s, input_names);
  const std::vector<Experiment> scaled = ApplyScaling(raw, s);
  OkidResult r = Okid(scaled, options.okid, input_names);
  StateSpaceModel model;
  model.dt = dt;
  model.inputs = input_names;
  model.outputs = output_names;
  model.order = r.order;
  model.markov_parameters = options.okid.markov_parameters;
  model.A = r.A;
  model.B = r.B;
  model.C = r.C;
  model.D = r.D;
  model.K = r.K;
  model.input_offset = s.input_offset;
  model.output_offset = s.output_offset;
  model.input_scale = s.input_scale;
  model.output_scale = s.output_scale;
  model.output_max_deviation = s.output_max_deviation;
  model.hankel_singular_values = r.hankel_singular_values;
  model.source = sources;
  ValidateModel(model);
  CenterOneStepResidual(model, raw);
  model.fit = ComputeFitPooled(model, raw);
  model.innovation_covariance = InnovationCovariance(model, raw);
  model.method = "okid";
  model.identification.realization = options.okid.realization == RealizationMethod::kEraDc ? "era-dc" : "era";
  model.identification.observer_gain = options.okid.gain == GainRealization::kSeparate ? "separate"
                                       : options.okid.weight_by_innovation             ? "combined"
                                                                                       : "combined-unweighted";
  model.identification.order_selection = r.order_selection;
  if (details) *details = std::move(r);
  return model;
}

Bank IdentifyBank(const std::vector<Experiment>& raw, double dt, const std::vector<std::string>& input_names,
                  const std::vector<std::string>& output_names, const IdentifyOptions& options,
                  const std::vector<SourceRange>& sources, std::vector<OkidResult>* details) {
  if (raw.empty()) throw InputError("identify: no experiment given");
  Bank bank;
  if (details) details->clear();
  for (std::size_t j = 0; j < output_names.size(); ++j) {
    std::vector<Experiment> one;
    one.reserve(raw.size());
    for (const auto& ex : raw) one.push_back({ex.u, ex.y.row(static_cast<Eigen::Index>(j))});
    OkidResult r;
    bank.models.push_back(
        IdentifyModel(one, dt, input_names, {output_names[j]}, options, sources, details ? &r : nullptr));
    if (details) details->push_back(std::move(r));
  }
  return bank;
}

}  // namespace helisim::fdi
