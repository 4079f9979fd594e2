#include "fdi/io/model_io.h"

#include <cmath>
#include <limits>

#include <yaml-cpp/yaml.h>

#include "common/file.h"
#include "common/yaml.h"
#include "fdi/errors.h"

namespace helisim::fdi {
namespace {

// ---------- writing ----------

bool IsEmpty(const IdentificationRecord& r);
void EmitIdentification(YAML::Emitter& out, const IdentificationRecord& r);

void EmitVector(YAML::Emitter& out, const Eigen::VectorXd& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < v.size(); ++i) out << common::FormatDouble(v(i));
  out << YAML::EndSeq;
}

void EmitMatrix(YAML::Emitter& out, const Eigen::MatrixXd& M) {
  out << YAML::Block << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    out << YAML::Flow << YAML::BeginSeq;
    for (Eigen::Index j = 0; j < M.cols(); ++j) out << common::FormatDouble(M(i, j));
    out << YAML::EndSeq;
  }
  out << YAML::EndSeq;
}

void EmitNames(YAML::Emitter& out, const std::vector<std::string>& names) {
  out << YAML::Flow << YAML::BeginSeq;
  for (const auto& n : names) out << YAML::DoubleQuoted << n;
  out << YAML::EndSeq;
}

void EmitModel(YAML::Emitter& out, const StateSpaceModel& m) {
  out << YAML::BeginMap;
  out << YAML::Key << "format_version" << YAML::Value << m.format_version;
  out << YAML::Key << "dt" << YAML::Value << common::FormatDouble(m.dt);
  out << YAML::Key << "inputs" << YAML::Value;
  EmitNames(out, m.inputs);
  out << YAML::Key << "outputs" << YAML::Value;
  EmitNames(out, m.outputs);
  out << YAML::Key << "order" << YAML::Value << m.order;
  out << YAML::Key << "markov_parameters" << YAML::Value << m.markov_parameters;
  const std::pair<const char*, const Eigen::MatrixXd*> mats[] = {
      {"A", &m.A}, {"B", &m.B}, {"C", &m.C}, {"D", &m.D}, {"K", &m.K}};
  for (const auto& [name, M] : mats) {
    out << YAML::Key << name << YAML::Value;
    EmitMatrix(out, *M);
  }
  out << YAML::Key << "observer" << YAML::Value << YAML::DoubleQuoted << m.observer;
  const std::pair<const char*, const Eigen::VectorXd*> vecs[] = {{"input_offset", &m.input_offset},
                                                                 {"output_offset", &m.output_offset},
                                                                 {"input_scale", &m.input_scale},
                                                                 {"output_scale", &m.output_scale},
                                                                 {"output_max_deviation", &m.output_max_deviation},
                                                                 {"hankel_singular_values", &m.hankel_singular_values}};
  for (const auto& [name, v] : vecs) {
    out << YAML::Key << name << YAML::Value;
    EmitVector(out, *v);
  }
  out << YAML::Key << "method" << YAML::Value << m.method;
  out << YAML::Key << "innovation_covariance" << YAML::Value;
  if (m.innovation_covariance.size() == 0)
    out << YAML::Flow << YAML::BeginSeq << YAML::EndSeq;
  else
    EmitMatrix(out, m.innovation_covariance);
  out << YAML::Key << "fit" << YAML::Value << YAML::Block << YAML::BeginSeq;
  for (std::size_t i = 0; i < m.fit.size(); ++i) {
    out << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "output" << YAML::Value << YAML::DoubleQuoted
        << (i < m.outputs.size() ? m.outputs[i] : std::string());
    out << YAML::Key << "one_step_vaf" << YAML::Value << common::FormatDouble(m.fit[i].one_step_vaf);
    out << YAML::Key << "k10_vaf" << YAML::Value << common::FormatDouble(m.fit[i].k10_vaf);
    out << YAML::Key << "k50_vaf" << YAML::Value << common::FormatDouble(m.fit[i].k50_vaf);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "source" << YAML::Value << YAML::Block << YAML::BeginSeq;
  for (const auto& s : m.source) {
    out << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "file" << YAML::Value << YAML::DoubleQuoted << s.file;
    out << YAML::Key << "from" << YAML::Value << common::FormatDouble(s.from_s);
    out << YAML::Key << "to" << YAML::Value << common::FormatDouble(s.to_s);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  if (!IsEmpty(m.identification)) {
    out << YAML::Key << "identification" << YAML::Value;
    EmitIdentification(out, m.identification);
  }
  out << YAML::EndMap;
}

// ---------- the identification record: key `identification` (optional) ----------

bool IsEmpty(const IdentificationRecord& r) {
  return r.realization.empty() && r.observer_gain.empty() && r.decimation == 1 && r.rate_reason.empty() &&
         r.order_selection.candidates.empty();
}

void EmitIdentification(YAML::Emitter& out, const IdentificationRecord& r) {
  out << YAML::BeginMap;
  out << YAML::Key << "realization" << YAML::Value << YAML::DoubleQuoted << r.realization;
  out << YAML::Key << "observer_gain" << YAML::Value << YAML::DoubleQuoted << r.observer_gain;
  out << YAML::Key << "decimation" << YAML::Value << r.decimation;
  out << YAML::Key << "rate_reason" << YAML::Value << YAML::DoubleQuoted << r.rate_reason;
  const OrderSelection& s = r.order_selection;
  if (!s.candidates.empty()) {
    out << YAML::Key << "order_selection" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "rule" << YAML::Value << YAML::DoubleQuoted << s.rule;
    out << YAML::Key << "holdout_fraction" << YAML::Value << common::FormatDouble(s.holdout_fraction);
    out << YAML::Key << "tolerance" << YAML::Value << common::FormatDouble(s.tolerance);
    out << YAML::Key << "holdout_samples" << YAML::Value << s.holdout_samples;
    out << YAML::Key << "scan_stopped_at" << YAML::Value << s.scan_stopped_at;
    out << YAML::Key << "best_order" << YAML::Value << s.best_order;
    out << YAML::Key << "best_score" << YAML::Value << common::FormatDouble(s.best_score);
    out << YAML::Key << "chosen_order" << YAML::Value << s.chosen_order;
    out << YAML::Key << "reason" << YAML::Value << YAML::DoubleQuoted << s.reason;
    out << YAML::Key << "candidates" << YAML::Value << YAML::Block << YAML::BeginSeq;
    for (const OrderCandidate& c : s.candidates) {
      out << YAML::Flow << YAML::BeginMap;
      out << YAML::Key << "order" << YAML::Value << c.order;
      out << YAML::Key << "score" << YAML::Value
          << common::FormatDouble(c.usable ? c.score : std::numeric_limits<double>::quiet_NaN());
      out << YAML::Key << "observer_radius" << YAML::Value << common::FormatDouble(c.observer_radius);
      out << YAML::Key << "holdout_vaf" << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (double v : c.holdout_vaf) out << common::FormatDouble(v);
      out << YAML::EndSeq << YAML::EndMap;
    }
    out << YAML::EndSeq << YAML::EndMap;
  }
  out << YAML::EndMap;
}

void WriteText(const std::string& text, const std::string& path) {
  try {
    common::WriteFileAtomic(path, text);
  } catch (const common::OutputError& e) {
    throw ModelFileError(e.what());
  }
}

std::string ReadText(const std::string& path) {
  return common::RethrowAs<ModelFileError>([&] { return common::ReadWholeFile(path, "model file"); });
}

// ---------- reading (through common/yaml.h's strict reader) ----------

Eigen::VectorXd Vector(common::YamlMap& m, const char* key, Eigen::Index expected) {
  const std::vector<double> v = m.AnyNumbers(key, expected);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

Eigen::MatrixXd Matrix(common::YamlMap& m, const char* key, Eigen::Index rows, Eigen::Index cols,
                       bool allow_empty = false) {
  const std::vector<std::vector<double>> r = m.AnyNumberRows(key, rows, cols, allow_empty);
  Eigen::MatrixXd M(static_cast<Eigen::Index>(r.size()), r.empty() ? 0 : cols);
  for (std::size_t i = 0; i < r.size(); ++i)
    for (Eigen::Index j = 0; j < cols; ++j) M(static_cast<Eigen::Index>(i), j) = r[i][static_cast<std::size_t>(j)];
  return M;
}

int Int(common::YamlMap& m, const char* key, long min) {
  return static_cast<int>(m.RequiredInteger(key, min, std::numeric_limits<int>::max()));
}

IdentificationRecord ReadIdentification(common::YamlMap& n) {
  n.CheckKeys({"realization", "observer_gain", "decimation", "rate_reason"}, {"order_selection"});
  IdentificationRecord rec;
  rec.realization = n.RequiredString("realization");
  rec.observer_gain = n.RequiredString("observer_gain");
  if (!rec.observer_gain.empty() && rec.observer_gain != "combined" && rec.observer_gain != "combined-unweighted" &&
      rec.observer_gain != "separate")
    n.Fail("observer_gain",
           "'" + rec.observer_gain + "' is not one of combined, combined-unweighted, separate (or empty: not OKID)");
  rec.decimation = Int(n, "decimation", 1);
  rec.rate_reason = n.RequiredString("rate_reason");
  if (n.Has("order_selection")) {
    common::YamlMap o = n.Map("order_selection");
    o.CheckKeys({"rule", "holdout_fraction", "tolerance", "holdout_samples", "scan_stopped_at", "best_order",
                 "best_score", "chosen_order", "reason", "candidates"});
    OrderSelection& s = rec.order_selection;
    s.rule = o.RequiredString("rule");
    s.holdout_fraction = o.RequiredNumber("holdout_fraction", 0.0, 1.0);
    s.tolerance = o.RequiredNumber("tolerance", 0.0, std::numeric_limits<double>::max());
    s.holdout_samples = o.RequiredInteger("holdout_samples", 0, std::numeric_limits<long>::max());
    s.scan_stopped_at = Int(o, "scan_stopped_at", 0);
    s.best_order = Int(o, "best_order", 0);
    s.best_score = o.AnyNumber("best_score");
    s.chosen_order = Int(o, "chosen_order", 0);
    s.reason = o.RequiredString("reason");
    if (!o.IsList("candidates")) o.Fail("candidates", "expected a list");
    for (common::YamlMap& cm : o.MapList("candidates")) {
      cm.CheckKeys({"order", "score", "observer_radius", "holdout_vaf"});
      OrderCandidate c;
      c.order = Int(cm, "order", 1);
      c.score = cm.AnyNumber("score");  // .nan: an unusable candidate
      c.usable = std::isfinite(c.score);
      c.observer_radius = cm.AnyNumber("observer_radius");
      c.holdout_vaf = cm.AnyNumbers("holdout_vaf", -1);
      s.candidates.push_back(std::move(c));
    }
  }
  return rec;
}

StateSpaceModel Model(common::YamlMap& node) {
  node.CheckKeys({"format_version",
                  "dt",
                  "inputs",
                  "outputs",
                  "order",
                  "markov_parameters",
                  "A",
                  "B",
                  "C",
                  "D",
                  "K",
                  "observer",
                  "input_offset",
                  "output_offset",
                  "input_scale",
                  "output_scale",
                  "output_max_deviation",
                  "hankel_singular_values",
                  "fit",
                  "source"},
                 {"method", "innovation_covariance", "identification"});
  StateSpaceModel m;
  m.format_version = Int(node, "format_version", std::numeric_limits<int>::min());
  if (m.format_version != kModelFormatVersion)
    node.Fail("format_version", "version " + std::to_string(m.format_version) + " not supported (expected " +
                                    std::to_string(kModelFormatVersion) + ")");
  m.dt = node.AnyNumber("dt");
  if (!(m.dt > 0.0) || !std::isfinite(m.dt)) node.Fail("dt", "must be > 0");
  m.inputs = node.StringList("inputs", 1);
  m.outputs = node.StringList("outputs", 1);
  m.order = Int(node, "order", 1);
  m.markov_parameters = Int(node, "markov_parameters", 1);
  const Eigen::Index n = m.order;
  const Eigen::Index ni = static_cast<Eigen::Index>(m.inputs.size());
  const Eigen::Index no = static_cast<Eigen::Index>(m.outputs.size());
  m.A = Matrix(node, "A", n, n);
  m.B = Matrix(node, "B", n, ni);
  m.C = Matrix(node, "C", no, n);
  m.D = Matrix(node, "D", no, ni);
  m.K = Matrix(node, "K", n, no);
  m.observer = node.RequiredString("observer");
  if (m.observer != kObserverEquation)
    node.Fail("observer", std::string("unsupported observer convention; expected \"") + kObserverEquation + "\"");
  m.input_offset = Vector(node, "input_offset", ni);
  m.output_offset = Vector(node, "output_offset", no);
  m.input_scale = Vector(node, "input_scale", ni);
  m.output_scale = Vector(node, "output_scale", no);
  m.output_max_deviation = Vector(node, "output_max_deviation", no);
  m.hankel_singular_values = Vector(node, "hankel_singular_values", -1);
  if (node.Has("method")) {
    m.method = node.String("method", m.method);
    // kalman_error_<percent>: the Kalman baseline with its parameters off by that much
    const bool kalman_error = m.method.rfind("kalman_error_", 0) == 0 && m.method.size() > 13 &&
                              m.method.find_first_not_of("0123456789", 13) == std::string::npos;
    if (m.method != "okid" && m.method != "arx" && m.method != "kalman" && !kalman_error)
      node.Fail("method", "'" + m.method + "' is not one of okid, arx, kalman, kalman_error_<percent>");
  }
  if (node.Has("innovation_covariance")) {
    m.innovation_covariance = Matrix(node, "innovation_covariance", no, no, true);
    for (Eigen::Index i = 0; i < m.innovation_covariance.rows(); ++i)
      if (!(m.innovation_covariance(i, i) >= 0.0) || !std::isfinite(m.innovation_covariance(i, i)))
        node.Fail("innovation_covariance", "diagonal entries must be finite and >= 0");
    if (!m.innovation_covariance.allFinite()) node.Fail("innovation_covariance", "entries must be finite");
  }
  if (!node.IsList("fit")) node.Fail("fit", "expected a list");
  std::vector<common::YamlMap> fit = node.MapList("fit");
  if (!fit.empty() && static_cast<Eigen::Index>(fit.size()) != no)
    node.Fail("fit", std::to_string(fit.size()) + " entries, expected one per output (" + std::to_string(no) + ")");
  for (std::size_t i = 0; i < fit.size(); ++i) {
    common::YamlMap& f = fit[i];
    f.CheckKeys({"output", "one_step_vaf", "k10_vaf", "k50_vaf"});
    if (f.RequiredString("output") != m.outputs[i])
      f.Fail("output", "expected '" + m.outputs[i] + "' (same order as outputs)");
    OutputFit s;
    s.one_step_vaf = f.AnyNumber("one_step_vaf");
    s.k10_vaf = f.AnyNumber("k10_vaf");
    s.k50_vaf = f.AnyNumber("k50_vaf");
    m.fit.push_back(s);
  }
  if (!node.IsList("source")) node.Fail("source", "expected a list");
  for (common::YamlMap& src : node.MapList("source")) {
    src.CheckKeys({"file", "from", "to"});
    SourceRange d;
    d.file = src.RequiredString("file");
    d.from_s = src.AnyNumber("from");
    d.to_s = src.AnyNumber("to");
    m.source.push_back(d);
  }
  if (node.Has("identification")) {
    common::YamlMap id = node.Map("identification");
    m.identification = ReadIdentification(id);
  }
  try {
    ValidateModel(m);
  } catch (const ModelError& e) {
    node.FailHere(e.what());
  }
  return m;
}

StateSpaceModel ModelOf(common::YamlMap& root) {
  if (root.Has("models")) root.FailHere("this is a bank file (key 'models'), expected a single model");
  return Model(root);
}

Bank BankOf(common::YamlMap& root) {
  root.CheckKeys({"format_version", "models"});
  Bank b;
  b.format_version = Int(root, "format_version", std::numeric_limits<int>::min());
  if (b.format_version != kModelFormatVersion)
    root.Fail("format_version", "version " + std::to_string(b.format_version) + " not supported");
  if (!root.IsList("models")) root.Fail("models", "expected a non-empty list of models");
  std::vector<common::YamlMap> models = root.MapList("models");
  if (models.empty()) root.Fail("models", "expected a non-empty list of models");
  for (common::YamlMap& m : models) b.models.push_back(Model(m));
  return b;
}

}  // namespace

std::string ModelToYaml(const StateSpaceModel& model) {
  ValidateModel(model);
  YAML::Emitter out;
  EmitModel(out, model);
  return std::string(out.c_str()) + "\n";
}

std::string BankToYaml(const Bank& bank) {
  for (const auto& m : bank.models) ValidateModel(m);
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "format_version" << YAML::Value << bank.format_version;
  out << YAML::Key << "models" << YAML::Value << YAML::BeginSeq;
  for (const auto& m : bank.models) EmitModel(out, m);
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

StateSpaceModel ModelFromYaml(const std::string& text, const std::string& origin) {
  return common::RethrowAs<ModelFileError>([&] {
    common::YamlMap root = common::YamlMap::LoadDocument(text, origin);
    return ModelOf(root);
  });
}

Bank BankFromYaml(const std::string& text, const std::string& origin) {
  return common::RethrowAs<ModelFileError>([&] {
    common::YamlMap root = common::YamlMap::LoadDocument(text, origin);
    return BankOf(root);
  });
}

void WriteModelFile(const StateSpaceModel& model, const std::string& path) { WriteText(ModelToYaml(model), path); }
void WriteBankFile(const Bank& bank, const std::string& path) { WriteText(BankToYaml(bank), path); }
StateSpaceModel ReadModelFile(const std::string& path) { return ModelFromYaml(ReadText(path), path); }
Bank ReadBankFile(const std::string& path) { return BankFromYaml(ReadText(path), path); }

Bank ReadModelOrBankFile(const std::string& path) {
  const std::string text = ReadText(path);
  return common::RethrowAs<ModelFileError>([&] {
    common::YamlMap root = common::YamlMap::LoadDocument(text, path);  // parsed once, whichever kind
    if (root.Has("models")) return BankOf(root);
    Bank b;
    b.models.push_back(ModelOf(root));
    return b;
  });
}

}  // namespace helisim::fdi
