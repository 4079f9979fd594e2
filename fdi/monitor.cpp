#include "fdi/monitor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/format.h"
#include "fdi/detector.h"
#include "fdi/kinematic.h"
#include "fdi/okid.h"

namespace helisim::fdi {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The numbers of messages and event details: 4 significant digits ("%.4g").
std::string Num(double v) { return common::FormatSignificant(v, 4); }

// One linear observer in predictor form on scaled deviations, predicting all of its model's outputs
// and updating with a subset `used` of them:
//   x+ = (A - K C_U) x + (B - K D_U) u~ + K y~_U,   y^~ = C x + D u~.
struct Observer {
  int period = 1;                 // samples per model step
  std::vector<int> input_index;   // per model input: index into the caller's input vector
  std::vector<int> output_index;  // per model output: index into the caller's output vector
  std::vector<int> used;          // model outputs fed back
  Eigen::MatrixXd Af, Bf, K, C, D;
  Eigen::VectorXd in_off, in_inv_scale, out_off, out_scale, out_inv_scale;
  Eigen::VectorXd x, xn, us, ys, pred_s, pred_raw, err_raw;

  void Init(const StateSpaceModel& m, const Eigen::MatrixXd& K_used, std::vector<int> used_outputs) {
    used = std::move(used_outputs);
    const Eigen::Index n = m.order, nu = static_cast<Eigen::Index>(used.size());
    Eigen::MatrixXd CU(nu, n), DU(nu, m.D.cols());
    for (Eigen::Index i = 0; i < nu; ++i) {
      CU.row(i) = m.C.row(used[i]);
      DU.row(i) = m.D.row(used[i]);
    }
    K = K_used;
    Af = m.A - K * CU;
    Bf = m.B - K * DU;
    C = m.C;
    D = m.D;
    in_off = m.input_offset;
    in_inv_scale = m.input_scale.cwiseInverse();
    out_off = m.output_offset;
    out_scale = m.output_scale;
    out_inv_scale = m.output_scale.cwiseInverse();
    x = Eigen::VectorXd::Zero(n);
    xn = x;
    us = Eigen::VectorXd::Zero(m.B.cols());
    ys = Eigen::VectorXd::Zero(nu);
    pred_s = Eigen::VectorXd::Zero(m.C.rows());
    pred_raw = out_off;
    err_raw = Eigen::VectorXd::Zero(m.C.rows());
  }

  // u, y: caller's raw vectors (indexed through input_index / output_index).
  void Step(const Eigen::VectorXd& u, const Eigen::VectorXd& y) {
    for (Eigen::Index i = 0; i < us.size(); ++i) us(i) = (u(input_index[i]) - in_off(i)) * in_inv_scale(i);
    pred_s.noalias() = C * x;
    pred_s.noalias() += D * us;
    for (Eigen::Index i = 0; i < pred_s.size(); ++i) {
      pred_raw(i) = out_scale(i) * pred_s(i) + out_off(i);
      err_raw(i) = y(output_index[i]) - pred_raw(i);
    }
    for (Eigen::Index i = 0; i < ys.size(); ++i) {
      const int o = used[i];
      ys(i) = (y(output_index[o]) - out_off(o)) * out_inv_scale(o);
    }
    xn.noalias() = Af * x;
    xn.noalias() += Bf * us;
    xn.noalias() += K * ys;
    x.swap(xn);
  }
};

int ModelPeriod(const StateSpaceModel& m, double sample_dt) {
  const double ratio = m.dt / sample_dt;
  const long n = std::lround(ratio);
  if (n < 1 || std::abs(static_cast<double>(n) * sample_dt - m.dt) > 1e-6 * m.dt)
    throw MonitorConfigError("monitor: model dt " + Num(m.dt) + " s is not a whole number of samples of " +
                             Num(sample_dt) + " s");
  return static_cast<int>(n);
}

// Gains of the generalized observers: observer j on all outputs but j.
std::vector<Eigen::MatrixXd> GeneralizedGains(const StateSpaceModel& m) {
  const Eigen::Index q = m.C.rows();
  const Eigen::MatrixXd& S = m.innovation_covariance;
  const Eigen::MatrixXd Q = m.K * S * m.K.transpose();
  const Eigen::MatrixXd KS = m.K * S;
  std::vector<Eigen::MatrixXd> gains;
  for (Eigen::Index j = 0; j < q; ++j) {
    Eigen::MatrixXd CI(q - 1, m.C.cols()), SI(q - 1, q - 1), XI(KS.rows(), q - 1);
    for (Eigen::Index a = 0, ia = 0; a < q; ++a) {
      if (a == j) continue;
      CI.row(ia) = m.C.row(a);
      XI.col(ia) = KS.col(a);
      for (Eigen::Index b = 0, ib = 0; b < q; ++b) {
        if (b == j) continue;
        SI(ia, ib) = S(a, b);
        ++ib;
      }
      ++ia;
    }
    try {
      gains.push_back(KalmanPredictorGain(m.A, CI, Q, SI, XI));
    } catch (const IdentificationError& e) {
      throw ModelError("generalized observer without output '" + m.outputs[j] + "': " + e.what());
    }
  }
  return gains;
}

void CheckInnovationCovariance(const StateSpaceModel& m) {
  const Eigen::Index q = static_cast<Eigen::Index>(m.outputs.size());
  const Eigen::MatrixXd& S = m.innovation_covariance;
  if (S.rows() != q || S.cols() != q)
    throw ModelError("model: innovation_covariance is " + std::to_string(S.rows()) + "x" + std::to_string(S.cols()) +
                     ", expected " + std::to_string(q) + "x" + std::to_string(q));
  if (!S.allFinite()) throw ModelError("model: innovation_covariance has a NaN or Inf entry");
  Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (S + S.transpose()));
  if (llt.info() != Eigen::Success) throw ModelError("model: innovation_covariance is not positive definite");
}

std::vector<Observer> MakeGeneralizedObservers(const StateSpaceModel& m) {
  ValidateModel(m);
  if (m.outputs.size() < 2) throw ModelError("generalized observers need a model with at least 2 outputs");
  if (m.innovation_covariance.size() == 0)
    throw ModelError("generalized observers need the model's innovation_covariance");
  CheckInnovationCovariance(m);
  const std::vector<Eigen::MatrixXd> gains = GeneralizedGains(m);
  const int q = static_cast<int>(m.outputs.size());
  std::vector<Observer> obs(q);
  for (int j = 0; j < q; ++j) {
    std::vector<int> used;
    for (int i = 0; i < q; ++i)
      if (i != j) used.push_back(i);
    obs[j].Init(m, gains[j], used);
    for (int i = 0; i < static_cast<int>(m.inputs.size()); ++i) obs[j].input_index.push_back(i);
    for (int i = 0; i < q; ++i) obs[j].output_index.push_back(i);
  }
  return obs;
}

struct Term {
  int observer = 0;      // which observer's error
  int model_output = 0;  // output of that observer's model
  int output = 0;        // monitor output index
  double weight = 1.0;   // m_i (raw units^-2)
};

struct Residual {
  std::string channel;
  std::vector<Term> terms;
  std::vector<int> observers;  // distinct observers of the terms
  bool chi2 = false;
  Eigen::MatrixXd S_inv;      // chi2: inverse innovation covariance of the terms (scaled units)
  Eigen::VectorXd S_diag, e;  // chi2: diagonal, scaled errors
  Eigen::VectorXd S_inv_e;    // chi2: S^-1 e (preallocated: no allocation per sample)
  Eigen::VectorXd inv_scale;  // chi2: per term 1 / output_scale
  int smoothing = 1;
  bool collapse = false;
  bool increments = false;              // collapse of the sensor's increments (CollapseSignal::kIncrement)
  int seen_updates = 0;                 // increments: updates so far, up to 2
  std::vector<double> last_y, last2_y;  // increments: per term, the previous two updates' readings
  std::vector<double> ring;
  int ring_head = 0, ring_count = 0;
  ResidualDetector det;
  bool has_threshold = false;
  double threshold = 0.0;
  int isolated = -1;
  // kinematic parity: the generator, its inputs' indices into the monitor's outputs, their values
  std::vector<KinematicParity> kin;  // empty or one
  std::vector<int> kin_index;
  std::vector<double> kin_in;
  // envelope / alarm logic
  AlarmLevel level = AlarmLevel::kNone;
  long quiet = 0;
};

// The outputs of a bank in monitor order: each model's outputs in turn.
std::vector<std::string> BankOutputs(const Bank& bank) {
  std::vector<std::string> outputs;
  for (const auto& m : bank.models)
    for (const auto& name : m.outputs) outputs.push_back(name);
  return outputs;
}

// The configured residuals, or the defaults: the global chi-square, else one per output.
std::vector<ResidualSpec> ResidualSpecs(const std::vector<std::string>& outputs, const MonitorConfig& config) {
  std::vector<ResidualSpec> specs = config.residuals;
  if (specs.empty()) {
    if (config.structure == BankStructure::kGlobal) {
      ResidualSpec global;
      global.channel = "global";
      global.outputs = outputs;
      specs.push_back(global);
    } else {
      for (const auto& name : outputs) {
        ResidualSpec one;
        one.channel = name;
        specs.push_back(one);
      }
    }
  }
  return specs;
}

}  // namespace

bool IsCollapseResidual(const std::string& channel) {
  const std::string suffix = kCollapseSuffix;
  return channel.size() > suffix.size() && channel.compare(channel.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::vector<std::string> ResidualChannels(const Bank& bank, const MonitorConfig& config) {
  std::vector<std::string> names;
  for (const auto& spec : ResidualSpecs(BankOutputs(bank), config)) names.push_back(spec.channel);
  return names;
}

std::string BankStructureName(BankStructure s) {
  switch (s) {
    case BankStructure::kDedicated:
      return "dedicated";
    case BankStructure::kGlobal:
      return "global";
    case BankStructure::kGeneralized:
      return "generalized";
  }
  return "?";
}

BankStructure ParseBankStructure(const std::string& name) {
  if (name == "dedicated") return BankStructure::kDedicated;
  if (name == "global") return BankStructure::kGlobal;
  if (name == "generalized") return BankStructure::kGeneralized;
  throw MonitorConfigError("unknown bank structure '" + name + "' (dedicated, global, generalized)");
}

std::string DetectorTypeName(DetectorType t) {
  switch (t) {
    case DetectorType::kThreshold:
      return "threshold";
    case DetectorType::kCusum:
      return "cusum";
    case DetectorType::kGlr:
      return "glr";
  }
  return "?";
}

DetectorType ParseDetectorType(const std::string& name) {
  if (name == "threshold") return DetectorType::kThreshold;
  if (name == "cusum") return DetectorType::kCusum;
  if (name == "glr") return DetectorType::kGlr;
  throw MonitorConfigError("unknown detector '" + name + "' (threshold, cusum, glr)");
}

std::string CollapseSignalName(CollapseSignal s) { return s == CollapseSignal::kIncrement ? "increment" : "error"; }

CollapseSignal ParseCollapseSignal(const std::string& name) {
  if (name == "increment") return CollapseSignal::kIncrement;
  if (name == "error") return CollapseSignal::kPredictionError;
  throw MonitorConfigError("unknown collapse signal '" + name + "' (increment, error)");
}

const char* StepStatusName(StepStatus s) {
  switch (s) {
    case StepStatus::kOk:
      return "ok";
    case StepStatus::kRejectedWrongSize:
      return "rejected_wrong_size";
    case StepStatus::kRejectedNonFiniteInput:
      return "rejected_non_finite_input";
    case StepStatus::kRejectedNonFiniteOutput:
      return "rejected_non_finite_output";
    case StepStatus::kRejectedNonFiniteEnvelope:
      return "rejected_non_finite_envelope";
  }
  return "?";
}

const char* EnvelopeLimitName(EnvelopeLimit l) {
  switch (l) {
    case EnvelopeLimit::kHorizontalSpeed:
      return "horizontal speed";
    case EnvelopeLimit::kVerticalSpeed:
      return "vertical speed";
    case EnvelopeLimit::kPitch:
      return "pitch";
    case EnvelopeLimit::kRoll:
      return "roll";
  }
  return "?";
}

const char* EnvelopeLimitUnit(EnvelopeLimit l) {
  return l == EnvelopeLimit::kHorizontalSpeed || l == EnvelopeLimit::kVerticalSpeed ? " m/s" : " rad";
}

const char* EventKindName(MonitorEventKind kind) {
  switch (kind) {
    case MonitorEventKind::kWarning:
      return "fdi_warning";
    case MonitorEventKind::kAlarm:
      return "fdi_alarm";
    case MonitorEventKind::kConfirmation:
      return "fdi_confirmation";
    case MonitorEventKind::kClear:
      return "fdi_clear";
    case MonitorEventKind::kWarningCleared:
      return "fdi_warning_cleared";
    case MonitorEventKind::kEnvelopeExit:
      return "envelope_exit";
    case MonitorEventKind::kEnvelopeEntry:
      return "envelope_entry";
  }
  return "?";
}

std::string EventChannel(const MonitorEvent& event, const FdiMonitor& monitor) {
  const auto& channels = monitor.residual_channels();
  return event.residual >= 0 && static_cast<std::size_t>(event.residual) < channels.size()
             ? channels[static_cast<std::size_t>(event.residual)]
             : std::string();
}

std::string EventDetail(const MonitorEvent& event, const FdiMonitor& monitor) {
  const MonitorConfig& config = monitor.config();
  // the violated limits, e.g. "horizontal speed 12 m/s > 10 m/s, roll 0.2 rad > 0.1745 rad"
  auto violated = [&]() {
    std::string v;
    for (int i = 0; i < kNumEnvelopeLimits; ++i) {
      const auto l = static_cast<EnvelopeLimit>(i);
      if (!event.violates(l)) continue;
      v += (v.empty() ? "" : ", ") + std::string(EnvelopeLimitName(l)) + " " + Num(event.envelope_value[i]) +
           EnvelopeLimitUnit(l) + " > " + Num(event.envelope_limit[i]) + EnvelopeLimitUnit(l);
    }
    return v;
  };
  // why the residual declares
  auto detection = [&]() {
    std::string s;
    if (config.structure == BankStructure::kGeneralized) {
      s = "every residual but " + EventChannel(event, monitor) + "'s detects";
    } else {
      s = "s~ = " + Num(event.statistic) + " > " + Num(event.threshold) + " (" +
          DetectorTypeName(config.detector.type) + ")";
    }
    const auto& outputs = monitor.output_names();
    if (config.structure == BankStructure::kGlobal && event.isolated_output >= 0 &&
        static_cast<std::size_t>(event.isolated_output) < outputs.size())
      s += "; largest normalized error: " + outputs[static_cast<std::size_t>(event.isolated_output)];
    return s;
  };
  switch (event.kind) {
    case MonitorEventKind::kAlarm:
      return detection();
    case MonitorEventKind::kWarning:
      return detection() + "; outside the envelope: " + violated();
    case MonitorEventKind::kConfirmation:
      return detection() + "; back inside the envelope";
    case MonitorEventKind::kClear:
      return "at or below the threshold for " + Num(config.clear_s) + " s";
    case MonitorEventKind::kWarningCleared:
      return "detection ended outside the envelope";
    case MonitorEventKind::kEnvelopeExit:
      return violated();
    case MonitorEventKind::kEnvelopeEntry:
      return "back inside the identification envelope";
  }
  return "";
}

double DefaultWeight(const StateSpaceModel& model, int output) {
  const Eigen::Index q = model.output_scale.size();
  if (output < 0 || output >= q) throw ModelError("DefaultWeight: output index out of range");
  const double s2 = model.output_scale(output) * model.output_scale(output);
  const Eigen::MatrixXd& S = model.innovation_covariance;
  if (S.rows() == q && S.cols() == q && std::isfinite(S(output, output)) && S(output, output) > 0.0)
    return 1.0 / (S(output, output) * s2);
  if (static_cast<Eigen::Index>(model.fit.size()) == q && std::isfinite(model.fit[output].one_step_vaf))
    return 1.0 / (std::max(1.0 - model.fit[output].one_step_vaf / 100.0, 1e-6) * s2);
  return 1.0 / s2;
}

// ---------------------------------------------------------------------------------------------------

struct FdiMonitor::Impl {
  MonitorConfig config;
  double dt = 0.0;
  long warmup_samples = 0;
  std::vector<std::string> inputs, outputs, channels;
  std::vector<Observer> observers;
  std::vector<int> prediction_observer, prediction_output;  // per monitor output
  std::vector<Residual> residuals;
  Eigen::VectorXd residual, statistic, persistent, prediction;
  std::vector<AlarmLevel> alarm;
  std::vector<int> isolated;
  std::vector<char> stepped, raw_detect;
  bool inside = true;
  long k = 0;
  StepCounters counters;
  // the event ring: capacity reserved at construction, events_[(head + i) % capacity] the i-th oldest
  std::vector<MonitorEvent> events;
  std::size_t event_head = 0, event_count = 0;

  void Build(const Bank& bank);
  // A new event at this sample (overwrites the oldest when the ring is full); the caller fills it.
  MonitorEvent& Event(MonitorEventKind kind) {
    if (event_count == events.size()) {
      event_head = (event_head + 1) % events.size();
      --event_count;
      ++counters.events_dropped;
    }
    MonitorEvent& e = events[(event_head + event_count) % events.size()];
    ++event_count;
    e = MonitorEvent{};
    e.sample = k;
    e.t = static_cast<double>(k) * dt;
    e.kind = kind;
    return e;
  }
  StepStatus Reject(StepStatus status, int index) {
    switch (status) {
      case StepStatus::kRejectedWrongSize:
        ++counters.rejected_wrong_size;
        break;
      case StepStatus::kRejectedNonFiniteInput:
        ++counters.rejected_non_finite_input;
        break;
      case StepStatus::kRejectedNonFiniteOutput:
        ++counters.rejected_non_finite_output;
        break;
      case StepStatus::kRejectedNonFiniteEnvelope:
        ++counters.rejected_non_finite_envelope;
        break;
      case StepStatus::kOk:
        break;
    }
    counters.last_rejection = status;
    counters.last_rejection_sample = k;
    counters.last_rejection_index = index;
    return status;
  }
  StepStatus Step(const Eigen::VectorXd& u, const Eigen::VectorXd& y, const EnvelopeSample& env);
  // a kinematic residual: its inputs among the outputs, the clocking observer, the generator
  void BuildKinematic(const ResidualSpec& spec, Residual* r);
};

namespace {
int IndexOf(const std::vector<std::string>& v, const std::string& s) {
  const auto it = std::find(v.begin(), v.end(), s);
  return it == v.end() ? -1 : static_cast<int>(it - v.begin());
}
}  // namespace

void FdiMonitor::Impl::BuildKinematic(const ResidualSpec& spec, Residual* r) {
  const KinematicParams& kp = spec.kinematic;
  const int n = KinematicInputCount(kp.relation);
  if (static_cast<int>(spec.outputs.size()) != n)
    throw MonitorConfigError("monitor: kinematic residual '" + r->channel + "' (" + KinematicRelationName(kp.relation) +
                             ") takes " + std::to_string(n) + " outputs, got " + std::to_string(spec.outputs.size()));
  if (!spec.weights.empty())
    throw MonitorConfigError("monitor: kinematic residual '" + r->channel + "' takes no weights");
  if (spec.collapse) throw MonitorConfigError("monitor: kinematic residual '" + r->channel + "' cannot be a collapse");
  if (config.structure != BankStructure::kDedicated)
    throw MonitorConfigError("monitor: kinematic residuals need the dedicated structure");
  for (const auto& name : spec.outputs) r->kin_index.push_back(IndexOf(outputs, name));
  const int clock = IndexOf(outputs, spec.clock);
  if (clock < 0 || prediction_observer[clock] < 0)
    throw MonitorConfigError("monitor: kinematic residual '" + r->channel + "': its clock '" + spec.clock +
                             "' is not an output of the bank");
  const int ob = prediction_observer[clock];
  r->observers = {ob};
  try {
    r->kin.emplace_back(kp, dt, observers[ob].period);
  } catch (const InputError& e) {
    throw MonitorConfigError("monitor: kinematic residual '" + r->channel + "': " + e.what());
  }
  r->kin_in.assign(r->kin_index.size(), 0.0);
  r->isolated = r->kin_index[static_cast<std::size_t>(kp.component + (kp.gyro ? 3 : 0))];
  r->smoothing = std::max(1, spec.smoothing);
  r->ring.assign(r->smoothing, 0.0);
  r->det = ResidualDetector(config.detector, 0.0, 1.0);
  channels.push_back(r->channel);
  residuals.push_back(std::move(*r));
}

void FdiMonitor::Impl::Build(const Bank& bank) {
  const DetectorParams& dp = config.detector;
  if (!(dt > 0.0) || !std::isfinite(dt)) throw MonitorConfigError("monitor: sample_dt must be > 0");
  if (dp.persistence < 1) throw MonitorConfigError("monitor: detector persistence must be >= 1");
  if (dp.glr_window < 1) throw MonitorConfigError("monitor: detector glr_window must be >= 1");
  if (!(dp.cusum_drift >= 0.0) || !std::isfinite(dp.cusum_drift))
    throw MonitorConfigError("monitor: detector cusum_drift must be >= 0");
  if (!(config.warmup_s >= 0.0) || !std::isfinite(config.warmup_s))
    throw MonitorConfigError("monitor: warmup_s must be >= 0");
  if (!(config.clear_s >= 0.0) || !std::isfinite(config.clear_s))
    throw MonitorConfigError("monitor: clear_s must be >= 0");
  if (config.event_capacity < 1) throw MonitorConfigError("monitor: event_capacity must be >= 1");
  const EnvelopeLimits& el = config.envelope;
  if (!(el.max_horizontal_speed > 0.0) || !(el.max_vertical_speed > 0.0) || !(el.max_pitch > 0.0) ||
      !(el.max_roll > 0.0))
    throw MonitorConfigError("monitor: envelope limits must be > 0");
  if (bank.models.empty()) throw MonitorConfigError("monitor: the bank has no model");
  for (const auto& m : bank.models) ValidateModel(m);
  warmup_samples = static_cast<long>(std::ceil(config.warmup_s / dt - 1e-9));

  const BankStructure st = config.structure;
  if (st != BankStructure::kDedicated && bank.models.size() != 1)
    throw MonitorConfigError("monitor: the " + BankStructureName(st) +
                             " structure needs a bank of exactly one model on all outputs, got " +
                             std::to_string(bank.models.size()));
  // inputs: union in first-seen order; outputs: each produced by exactly one model
  for (const auto& m : bank.models) {
    for (const auto& name : m.inputs)
      if (IndexOf(inputs, name) < 0) inputs.push_back(name);
    for (const auto& name : m.outputs) {
      if (IndexOf(outputs, name) >= 0)
        throw MonitorConfigError("monitor: output '" + name + "' is produced by more than one model");
      outputs.push_back(name);
    }
  }
  // residual specifications; the outputs only kinematic residuals use come after the bank's
  const std::vector<ResidualSpec> specs = ResidualSpecs(outputs, config);
  const int q_bank = static_cast<int>(outputs.size());
  for (const auto& spec : specs)
    if (spec.kinematic.relation != KinematicRelation::kNone)
      for (const auto& name : spec.outputs)
        if (IndexOf(outputs, name) < 0) outputs.push_back(name);
  const int q = static_cast<int>(outputs.size());
  auto wire = [&](Observer& o, const StateSpaceModel& m) {
    o.period = ModelPeriod(m, dt);
    o.input_index.clear();
    o.output_index.clear();
    for (const auto& name : m.inputs) o.input_index.push_back(IndexOf(inputs, name));
    for (const auto& name : m.outputs) o.output_index.push_back(IndexOf(outputs, name));
  };
  prediction_observer.assign(q, -1);  // -1: an output no model produces (kinematic residuals only)
  prediction_output.assign(q, 0);
  if (st == BankStructure::kGeneralized) {
    observers = MakeGeneralizedObservers(bank.models[0]);
    for (int j = 0; j < q_bank; ++j) {
      wire(observers[j], bank.models[0]);
      prediction_observer[j] = j;  // the virtual sensor: observer j never saw output j
      prediction_output[j] = j;
    }
  } else {
    if (st == BankStructure::kGlobal && bank.models[0].innovation_covariance.size() != 0)
      CheckInnovationCovariance(bank.models[0]);
    for (const auto& m : bank.models) {
      Observer o;
      std::vector<int> used(m.outputs.size());
      for (std::size_t i = 0; i < used.size(); ++i) used[i] = static_cast<int>(i);
      o.Init(m, m.K, used);
      wire(o, m);
      for (std::size_t i = 0; i < m.outputs.size(); ++i) {
        const int out = IndexOf(outputs, m.outputs[i]);
        prediction_observer[out] = static_cast<int>(observers.size());
        prediction_output[out] = static_cast<int>(i);
      }
      observers.push_back(std::move(o));
    }
  }
  auto model_of_observer = [&](int ob) -> const StateSpaceModel& {
    return st == BankStructure::kDedicated ? bank.models[ob] : bank.models[0];
  };

  if (st == BankStructure::kGlobal && specs.size() != 1)
    throw MonitorConfigError("monitor: the global structure has exactly one residual, got " +
                             std::to_string(specs.size()));
  for (const auto& spec : specs) {
    Residual r;
    r.channel = spec.channel;
    if (r.channel.empty()) throw MonitorConfigError("monitor: a residual has an empty channel name");
    if (IndexOf(channels, r.channel) >= 0)
      throw MonitorConfigError("monitor: residual channel '" + r.channel + "' appears twice");
    if (spec.smoothing < 1) throw MonitorConfigError("monitor: residual '" + r.channel + "': smoothing must be >= 1");
    const int ch_out = IndexOf(outputs, r.channel);
    if (spec.kinematic.relation != KinematicRelation::kNone) {
      BuildKinematic(spec, &r);
      continue;
    }
    std::vector<std::string> outs = spec.outputs;
    int observer_of_residual = -1;
    if (st == BankStructure::kGeneralized) {
      if (ch_out < 0)
        throw MonitorConfigError("monitor: generalized residual '" + r.channel + "' must be named after an output");
      observer_of_residual = ch_out;
      if (outs.empty())
        for (const auto& name : outputs)
          if (name != r.channel) outs.push_back(name);
      if (std::find(outs.begin(), outs.end(), r.channel) != outs.end())
        throw MonitorConfigError("monitor: generalized residual '" + r.channel +
                                 "' cannot weigh its own output (observer " + r.channel + " does not use it)");
    } else if (outs.empty()) {
      if (st == BankStructure::kGlobal) {
        outs = outputs;
      } else {
        if (ch_out < 0)
          throw MonitorConfigError("monitor: residual '" + r.channel +
                                   "' is not an output name, so it needs its list of outputs");
        outs = {r.channel};
      }
    }
    if (!spec.weights.empty() && spec.weights.size() != outs.size())
      throw MonitorConfigError("monitor: residual '" + r.channel + "' has " + std::to_string(spec.weights.size()) +
                               " weights for " + std::to_string(outs.size()) + " outputs");
    if (st == BankStructure::kGlobal && !spec.weights.empty())
      throw MonitorConfigError("monitor: the global (chi-square) residual takes no weights");
    double wsum = 0.0;
    for (std::size_t i = 0; i < outs.size(); ++i) {
      const int o = IndexOf(outputs, outs[i]);
      if (o < 0) throw MonitorConfigError("monitor: residual '" + r.channel + "': unknown output '" + outs[i] + "'");
      if (prediction_observer[o] < 0)
        throw MonitorConfigError("monitor: residual '" + r.channel + "': no model of the bank produces '" + outs[i] +
                                 "'");
      for (const auto& t : r.terms)
        if (t.output == o)
          throw MonitorConfigError("monitor: residual '" + r.channel + "' lists output '" + outs[i] + "' twice");
      Term t;
      t.output = o;
      t.observer = observer_of_residual >= 0 ? observer_of_residual : prediction_observer[o];
      t.model_output = st == BankStructure::kDedicated ? prediction_output[o] : o;
      t.weight = spec.weights.empty() ? DefaultWeight(model_of_observer(t.observer), t.model_output) : spec.weights[i];
      if (!(t.weight >= 0.0) || !std::isfinite(t.weight))
        throw MonitorConfigError("monitor: residual '" + r.channel + "': weights must be finite and >= 0");
      wsum += t.weight;
      r.terms.push_back(t);
      if (std::find(r.observers.begin(), r.observers.end(), t.observer) == r.observers.end())
        r.observers.push_back(t.observer);
    }
    if (!(wsum > 0.0)) throw MonitorConfigError("monitor: residual '" + r.channel + "' has only zero weights");
    if (st == BankStructure::kDedicated) {
      r.isolated = ch_out >= 0 ? ch_out : r.terms.size() == 1 ? r.terms[0].output : -1;
    } else if (st == BankStructure::kGeneralized) {
      r.isolated = ch_out;
    }
    if (st == BankStructure::kGlobal) {
      const StateSpaceModel& m = bank.models[0];
      const Eigen::Index nt = static_cast<Eigen::Index>(r.terms.size());
      Eigen::MatrixXd S(nt, nt);
      for (Eigen::Index a = 0; a < nt; ++a)
        for (Eigen::Index b = 0; b < nt; ++b) {
          if (m.innovation_covariance.size() != 0) {
            S(a, b) = m.innovation_covariance(r.terms[a].model_output, r.terms[b].model_output);
          } else {  // no covariance in the model: diagonal from the default weights (scaled units)
            const double s = m.output_scale(r.terms[a].model_output);
            S(a, b) = a == b ? 1.0 / (r.terms[a].weight * s * s) : 0.0;
          }
        }
      S = 0.5 * (S + S.transpose());
      r.chi2 = true;
      r.S_inv = S.llt().solve(Eigen::MatrixXd::Identity(nt, nt));
      r.S_diag = S.diagonal();
      r.e = Eigen::VectorXd::Zero(nt);
      r.S_inv_e = Eigen::VectorXd::Zero(nt);
      r.inv_scale.resize(nt);
      for (Eigen::Index a = 0; a < nt; ++a) r.inv_scale(a) = 1.0 / m.output_scale(r.terms[a].model_output);
    }
    r.smoothing = spec.smoothing;
    r.collapse = spec.collapse;
    if (r.collapse && st == BankStructure::kGlobal)
      throw MonitorConfigError("monitor: the global structure has no collapse residual");
    r.increments = r.collapse && spec.collapse_of == CollapseSignal::kIncrement;
    if (r.increments) {
      r.last_y.assign(r.terms.size(), 0.0);
      r.last2_y.assign(r.terms.size(), 0.0);
    }
    r.ring.assign(r.smoothing, 0.0);
    r.det = ResidualDetector(dp, 0.0, 1.0);
    channels.push_back(r.channel);
    residuals.push_back(std::move(r));
  }
  // thresholds: one per residual, matched by channel name
  if (!config.thresholds.empty()) {
    std::vector<char> seen(residuals.size(), 0);
    for (const auto& th : config.thresholds) {
      const int i = IndexOf(channels, th.channel);
      if (i < 0) throw MonitorConfigError("monitor: threshold for unknown residual channel '" + th.channel + "'");
      if (seen[i]) throw MonitorConfigError("monitor: two thresholds for channel '" + th.channel + "'");
      seen[i] = 1;
      if (th.collapse_of &&
          (!residuals[i].collapse || (*th.collapse_of == CollapseSignal::kIncrement) != residuals[i].increments))
        throw MonitorConfigError(
            "monitor: the threshold of '" + th.channel + "' was calibrated on the collapse of " +
            (*th.collapse_of == CollapseSignal::kIncrement ? "the sensor's increments" : "the prediction error") +
            ", but the residual is " +
            (!residuals[i].collapse    ? std::string("not a collapse residual")
             : residuals[i].increments ? "the collapse of the sensor's increments"
                                       : "the collapse of the prediction error") +
            ": calibrate again with this configuration");
      if (!(th.threshold > 0.0)) throw MonitorConfigError("monitor: threshold of '" + th.channel + "' must be > 0");
      if (!std::isfinite(th.mean) || !(th.stddev > 0.0) || !std::isfinite(th.stddev))
        throw MonitorConfigError("monitor: channel '" + th.channel + "' needs a finite mean and stddev > 0");
      residuals[i].has_threshold = true;
      residuals[i].threshold = th.threshold;
      residuals[i].det = ResidualDetector(dp, th.mean, th.stddev);
    }
    for (std::size_t i = 0; i < residuals.size(); ++i)
      if (!seen[i]) throw MonitorConfigError("monitor: no threshold for residual channel '" + channels[i] + "'");
  }
  const Eigen::Index nr = static_cast<Eigen::Index>(residuals.size());
  residual = Eigen::VectorXd::Constant(nr, kNaN);
  statistic = Eigen::VectorXd::Constant(nr, kNaN);
  persistent = Eigen::VectorXd::Constant(nr, kNaN);
  prediction = Eigen::VectorXd::Zero(q);
  for (int o = 0; o < q; ++o)
    prediction(o) =
        prediction_observer[o] < 0 ? kNaN : observers[prediction_observer[o]].pred_raw(prediction_output[o]);
  alarm.assign(residuals.size(), AlarmLevel::kNone);
  isolated.resize(residuals.size());
  for (std::size_t i = 0; i < residuals.size(); ++i) isolated[i] = residuals[i].isolated;
  stepped.assign(observers.size(), 0);
  raw_detect.assign(residuals.size(), 0);
  // one sample makes at most one event per residual and one envelope event
  events.assign(std::max<std::size_t>(static_cast<std::size_t>(config.event_capacity), residuals.size() + 1),
                MonitorEvent{});
}

StepStatus FdiMonitor::Impl::Step(const Eigen::VectorXd& u, const Eigen::VectorXd& y, const EnvelopeSample& env) {
  // 0. the sample is checked whole before anything moves: a rejected one leaves no trace but its count
  if (u.size() != static_cast<Eigen::Index>(inputs.size()) || y.size() != static_cast<Eigen::Index>(outputs.size()))
    return Reject(StepStatus::kRejectedWrongSize, -1);
  for (Eigen::Index i = 0; i < u.size(); ++i)
    if (!std::isfinite(u(i))) return Reject(StepStatus::kRejectedNonFiniteInput, static_cast<int>(i));
  for (Eigen::Index i = 0; i < y.size(); ++i)
    if (!std::isfinite(y(i))) return Reject(StepStatus::kRejectedNonFiniteOutput, static_cast<int>(i));
  const EnvelopeLimits& L = config.envelope;
  const double env_vals[kNumEnvelopeLimits] = {env.horizontal_speed, std::abs(env.vertical_speed), std::abs(env.pitch),
                                               std::abs(env.roll)};
  const double env_lims[kNumEnvelopeLimits] = {L.max_horizontal_speed, L.max_vertical_speed, L.max_pitch, L.max_roll};
  uint8_t violated = 0;  // bit i: EnvelopeLimit i exceeded
  if (L.enabled) {
    for (int i = 0; i < kNumEnvelopeLimits; ++i) {
      if (!std::isfinite(env_vals[i])) return Reject(StepStatus::kRejectedNonFiniteEnvelope, i);
      if (env_vals[i] > env_lims[i]) violated = static_cast<uint8_t>(violated | (1u << i));
    }
  }
  ++counters.accepted;

  // 1. observers
  for (std::size_t o = 0; o < observers.size(); ++o) {
    stepped[o] = (k % observers[o].period) == 0;
    if (stepped[o]) observers[o].Step(u, y);
  }
  for (Eigen::Index o = 0; o < prediction.size(); ++o)
    if (prediction_observer[o] >= 0) prediction(o) = observers[prediction_observer[o]].pred_raw(prediction_output[o]);
  // kinematic parities integrate at every sample
  for (Residual& r : residuals) {
    if (r.kin.empty()) continue;
    for (std::size_t j = 0; j < r.kin_index.size(); ++j) r.kin_in[j] = y(r.kin_index[j]);
    r.kin[0].Tick(r.kin_in.data());
  }

  // 2-3. residuals and detectors (at the samples where one of their observers stepped)
  const bool warm = k < warmup_samples;
  for (std::size_t i = 0; i < residuals.size(); ++i) {
    Residual& r = residuals[i];
    bool update = false;
    for (int ob : r.observers) update = update || stepped[ob];
    if (!update) continue;
    double R = 0.0;
    if (!r.kin.empty()) {
      R = r.kin[0].Update();
      if (!std::isfinite(R)) {  // windows not yet full
        residual(i) = kNaN;
        statistic(i) = kNaN;
        persistent(i) = kNaN;
        continue;
      }
    } else if (r.chi2) {
      for (std::size_t t = 0; t < r.terms.size(); ++t)
        r.e(t) = observers[r.terms[t].observer].err_raw(r.terms[t].model_output) * r.inv_scale(t);
      r.S_inv_e.noalias() = r.S_inv * r.e;
      R = r.e.dot(r.S_inv_e);
      Eigen::Index best = 0;
      (r.e.array().square() / r.S_diag.array()).maxCoeff(&best);
      if (r.level == AlarmLevel::kNone) isolated[i] = r.terms[best].output;  // frozen while declared
    } else if (r.increments) {
      for (std::size_t t = 0; t < r.terms.size(); ++t) {
        const double c = y(r.terms[t].output);
        const double d2 = c - 2.0 * r.last_y[t] + r.last2_y[t];
        R += r.terms[t].weight * d2 * d2 / 6.0;
        r.last2_y[t] = r.last_y[t];
        r.last_y[t] = c;
      }
      if (r.seen_updates < 2) {  // no second difference before the third update: nothing to average
        ++r.seen_updates;
        continue;
      }
    } else {
      for (const Term& t : r.terms) {
        const double e = observers[t.observer].err_raw(t.model_output);
        R += t.weight * e * e;
      }
    }
    if (r.smoothing > 1) {
      r.ring[r.ring_head] = R;
      r.ring_head = (r.ring_head + 1) % r.smoothing;
      r.ring_count = std::min(r.ring_count + 1, r.smoothing);
      double sum = 0.0;
      for (int j = 0; j < r.ring_count; ++j) sum += r.ring[j];
      R = sum / r.ring_count;
    }
    if (r.collapse) R = 1.0 / std::max(R, 1e-300);
    residual(i) = R;
    // a moving average over a partly filled window is not the statistic the thresholds hold for
    if (warm || (r.smoothing > 1 && r.ring_count < r.smoothing)) {
      statistic(i) = kNaN;
      persistent(i) = kNaN;
    } else {
      persistent(i) = r.det.Update(R, &statistic(i));
    }
  }

  // 4. envelope
  const bool now_inside = violated == 0;
  auto quote_envelope = [&](MonitorEvent& e) {
    e.envelope_violated = violated;
    for (int i = 0; i < kNumEnvelopeLimits; ++i) {
      e.envelope_value[i] = env_vals[i];
      e.envelope_limit[i] = env_lims[i];
    }
  };
  if (now_inside != inside) {
    if (now_inside)
      Event(MonitorEventKind::kEnvelopeEntry);
    else
      quote_envelope(Event(MonitorEventKind::kEnvelopeExit));
    inside = now_inside;
  }

  // 5. detections
  const bool generalized = config.structure == BankStructure::kGeneralized;
  for (std::size_t i = 0; i < residuals.size(); ++i) {
    const Residual& r = residuals[i];
    raw_detect[i] = !warm && r.has_threshold && persistent(i) > r.threshold;  // NaN compares false
  }
  const std::size_t nr = residuals.size();
  const std::size_t detecting = static_cast<std::size_t>(std::count(raw_detect.begin(), raw_detect.end(), 1));
  for (std::size_t i = 0; i < nr; ++i) {
    Residual& r = residuals[i];
    // generalized: channel i is the one whose residual is quiet while every other one detects (a
    // residual whose detector has not started, NaN, is not quiet)
    const bool d = generalized ? !raw_detect[i] && std::isfinite(persistent(i)) && nr > 1 && detecting == nr - 1
                               : raw_detect[i] != 0;
    auto residual_event = [&](MonitorEventKind kind) -> MonitorEvent& {
      MonitorEvent& e = Event(kind);
      e.residual = static_cast<int>(i);
      e.statistic = persistent(static_cast<Eigen::Index>(i));
      e.threshold = r.has_threshold ? r.threshold : kNaN;
      e.isolated_output = isolated[i];
      return e;
    };
    // 6. alarm logic
    switch (r.level) {
      case AlarmLevel::kNone:
        if (d) {
          r.quiet = 0;
          if (inside) {
            r.level = AlarmLevel::kAlarm;
            residual_event(MonitorEventKind::kAlarm);
          } else {
            r.level = AlarmLevel::kWarning;
            quote_envelope(residual_event(MonitorEventKind::kWarning));
          }
        }
        break;
      case AlarmLevel::kWarning:
        if (!d) {
          r.level = AlarmLevel::kNone;
          residual_event(MonitorEventKind::kWarningCleared);
        } else if (inside) {
          r.level = AlarmLevel::kAlarm;
          residual_event(MonitorEventKind::kConfirmation);
        }
        break;
      case AlarmLevel::kAlarm:
        if (d) {
          r.quiet = 0;
        } else {
          ++r.quiet;
          if (static_cast<double>(r.quiet) * dt >= config.clear_s - 1e-9 * dt) {
            r.level = AlarmLevel::kNone;
            r.quiet = 0;
            residual_event(MonitorEventKind::kClear);
            if (generalized) {
              for (auto& other : residuals) other.det.Reset();
            } else {
              r.det.Reset();
            }
          }
        }
        break;
    }
    alarm[i] = r.level;
  }
  ++k;
  return StepStatus::kOk;
}

FdiMonitor::FdiMonitor(const Bank& bank, const MonitorConfig& config, double sample_dt)
    : impl_(std::make_unique<Impl>()) {
  impl_->config = config;
  impl_->dt = sample_dt;
  impl_->Build(bank);
}
FdiMonitor::~FdiMonitor() = default;
FdiMonitor::FdiMonitor(FdiMonitor&&) noexcept = default;
FdiMonitor& FdiMonitor::operator=(FdiMonitor&&) noexcept = default;

const std::vector<std::string>& FdiMonitor::input_names() const { return impl_->inputs; }
const std::vector<std::string>& FdiMonitor::output_names() const { return impl_->outputs; }
const std::vector<std::string>& FdiMonitor::residual_channels() const { return impl_->channels; }
StepStatus FdiMonitor::Step(const Eigen::VectorXd& u, const Eigen::VectorXd& y,
                            const EnvelopeSample& envelope) noexcept {
  return impl_->Step(u, y, envelope);
}
const StepCounters& FdiMonitor::counters() const { return impl_->counters; }
const MonitorConfig& FdiMonitor::config() const { return impl_->config; }
const Eigen::VectorXd& FdiMonitor::residual() const { return impl_->residual; }
const Eigen::VectorXd& FdiMonitor::statistic() const { return impl_->statistic; }
const Eigen::VectorXd& FdiMonitor::persistent_statistic() const { return impl_->persistent; }
const std::vector<AlarmLevel>& FdiMonitor::alarm() const { return impl_->alarm; }
const std::vector<int>& FdiMonitor::isolated_output() const { return impl_->isolated; }
const Eigen::VectorXd& FdiMonitor::prediction() const { return impl_->prediction; }
bool FdiMonitor::inside_envelope() const { return impl_->inside; }
long FdiMonitor::samples() const { return impl_->k; }
std::size_t FdiMonitor::event_count() const { return impl_->event_count; }
const MonitorEvent& FdiMonitor::event(std::size_t i) const {
  if (i >= impl_->event_count) throw std::out_of_range("FdiMonitor::event: index beyond event_count()");
  return impl_->events[(impl_->event_head + i) % impl_->events.size()];
}
void FdiMonitor::ClearEvents() {
  impl_->event_head = 0;
  impl_->event_count = 0;
}
std::vector<MonitorEvent> FdiMonitor::TakeEvents() {
  std::vector<MonitorEvent> out;
  out.reserve(impl_->event_count);
  for (std::size_t i = 0; i < impl_->event_count; ++i) out.push_back(event(i));
  ClearEvents();
  return out;
}

// ---------------------------------------------------------------------------------------------------

ResidualDetector::ResidualDetector(const DetectorParams& params, double mean, double stddev) : p_(params) {
  if (p_.persistence < 1) throw MonitorConfigError("detector: persistence must be >= 1");
  if (p_.glr_window < 1) throw MonitorConfigError("detector: glr_window must be >= 1");
  if (!(p_.cusum_drift >= 0.0) || !std::isfinite(p_.cusum_drift))
    throw MonitorConfigError("detector: cusum_drift must be >= 0");
  if (!std::isfinite(mean) || !(stddev > 0.0) || !std::isfinite(stddev))
    throw MonitorConfigError("detector: needs a finite mean and a stddev > 0");
  mean_ = mean;
  inv_std_ = 1.0 / stddev;
  glr_.assign(p_.type == DetectorType::kGlr ? p_.glr_window : 0, 0.0);
  pers_.assign(p_.persistence, 0.0);
  Reset();
}

void ResidualDetector::Reset() {
  pos_ = neg_ = 0.0;
  glr_head_ = glr_count_ = 0;
  pers_head_ = pers_count_ = 0;
}

double ResidualDetector::Statistic(double R) {
  if (p_.type == DetectorType::kThreshold) return R;
  const double z = (R - mean_) * inv_std_;
  if (p_.type == DetectorType::kCusum) {
    pos_ = std::max(0.0, pos_ + z - p_.cusum_drift);
    neg_ = std::max(0.0, neg_ - z - p_.cusum_drift);
    return std::max(pos_, neg_);
  }
  const int M = p_.glr_window;
  glr_head_ = (glr_head_ + 1) % M;
  glr_[glr_head_] = z;
  glr_count_ = std::min(glr_count_ + 1, M);
  double sum = 0.0, best = 0.0;
  int idx = glr_head_;
  for (int L = 1; L <= glr_count_; ++L) {
    sum += glr_[idx];
    best = std::max(best, sum * sum / (2.0 * L));
    idx = idx == 0 ? M - 1 : idx - 1;
  }
  return best;
}

double ResidualDetector::Persistent(double s) {
  const int P = p_.persistence;
  if (P == 1) return s;
  pers_[pers_head_] = s;
  pers_head_ = (pers_head_ + 1) % P;
  pers_count_ = std::min(pers_count_ + 1, P);
  if (pers_count_ < P) return kNaN;
  double m = pers_[0];
  for (int i = 1; i < P; ++i) m = std::min(m, pers_[i]);
  return m;
}

// ---------------------------------------------------------------------------------------------------

struct GeneralizedObservers::Impl {
  StateSpaceModel model;
  std::vector<Observer> observers;
};

GeneralizedObservers::GeneralizedObservers(const StateSpaceModel& full_model) : impl_(std::make_unique<Impl>()) {
  impl_->model = full_model;
  impl_->observers = MakeGeneralizedObservers(full_model);
}
GeneralizedObservers::~GeneralizedObservers() = default;
GeneralizedObservers::GeneralizedObservers(GeneralizedObservers&&) noexcept = default;
GeneralizedObservers& GeneralizedObservers::operator=(GeneralizedObservers&&) noexcept = default;

const StateSpaceModel& GeneralizedObservers::model() const { return impl_->model; }

StepStatus GeneralizedObservers::Step(const Eigen::VectorXd& u, const Eigen::VectorXd& y) noexcept {
  const StateSpaceModel& m = impl_->model;
  if (u.size() != static_cast<Eigen::Index>(m.inputs.size()) || y.size() != static_cast<Eigen::Index>(m.outputs.size()))
    return StepStatus::kRejectedWrongSize;
  if (!u.allFinite()) return StepStatus::kRejectedNonFiniteInput;
  if (!y.allFinite()) return StepStatus::kRejectedNonFiniteOutput;
  for (auto& o : impl_->observers) o.Step(u, y);
  return StepStatus::kOk;
}

const Eigen::VectorXd& GeneralizedObservers::Prediction(int j) const {
  if (j < 0 || j >= static_cast<int>(impl_->observers.size()))
    throw std::out_of_range("GeneralizedObservers::Prediction: bad output index");
  return impl_->observers[static_cast<std::size_t>(j)].pred_raw;
}

}  // namespace helisim::fdi
