#include "fdi/io/model_io.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <system_error>

#include <yaml-cpp/yaml.h>

#include "common/strict_yaml.h"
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

IdentificationRecord ReadIdentification(const common::StrictYamlReader<ModelFileError>& r, const YAML::Node& n,
                                        const std::string& path) {
  r.CheckKeys(n, path, {"realization", "observer_gain", "decimation", "rate_reason"}, {"order_selection"});
  auto at = [&](const char* k) { return common::StrictYamlReader<ModelFileError>::Join(path, k); };
  IdentificationRecord rec;
  rec.realization = r.String(n["realization"], at("realization"));
  rec.observer_gain = r.String(n["observer_gain"], at("observer_gain"));
  rec.decimation = r.Int(n["decimation"], at("decimation"));
  if (rec.decimation < 1) r.Fail(n["decimation"], at("decimation"), "must be >= 1");
  rec.rate_reason = r.String(n["rate_reason"], at("rate_reason"));
  if (n["order_selection"]) {
    const YAML::Node o = n["order_selection"];
    const std::string op = at("order_selection");
    auto oat = [&](const char* k) { return common::StrictYamlReader<ModelFileError>::Join(op, k); };
    r.CheckKeys(o, op,
                {"rule", "holdout_fraction", "tolerance", "holdout_samples", "scan_stopped_at", "best_order",
                 "best_score", "chosen_order", "reason", "candidates"});
    OrderSelection& s = rec.order_selection;
    s.rule = r.String(o["rule"], oat("rule"));
    s.holdout_fraction = r.Double(o["holdout_fraction"], oat("holdout_fraction"));
    s.tolerance = r.Double(o["tolerance"], oat("tolerance"));
    s.holdout_samples = r.Long(o["holdout_samples"], oat("holdout_samples"));
    s.scan_stopped_at = r.Int(o["scan_stopped_at"], oat("scan_stopped_at"));
    s.best_order = r.Int(o["best_order"], oat("best_order"));
    s.best_score = r.Double(o["best_score"], oat("best_score"));
    s.chosen_order = r.Int(o["chosen_order"], oat("chosen_order"));
    s.reason = r.String(o["reason"], oat("reason"));
    const YAML::Node cs = o["candidates"];
    if (!cs.IsSequence()) r.Fail(cs, oat("candidates"), "expected a list");
    for (std::size_t i = 0; i < cs.size(); ++i) {
      const std::string cp = oat("candidates") + "[" + std::to_string(i) + "]";
      r.CheckKeys(cs[i], cp, {"order", "score", "observer_radius", "holdout_vaf"});
      OrderCandidate c;
      c.order = r.Int(cs[i]["order"], cp + ".order");
      c.score = r.Double(cs[i]["score"], cp + ".score");
      c.usable = std::isfinite(c.score);
      c.observer_radius = r.Double(cs[i]["observer_radius"], cp + ".observer_radius");
      const YAML::Node v = cs[i]["holdout_vaf"];
      if (!v.IsSequence()) r.Fail(v, cp + ".holdout_vaf", "expected a list of numbers");
      for (std::size_t k = 0; k < v.size(); ++k)
        c.holdout_vaf.push_back(r.Double(v[k], cp + ".holdout_vaf[" + std::to_string(k) + "]"));
      s.candidates.push_back(std::move(c));
    }
  }
  return rec;
}

// ---------- files ----------

void WriteText(const std::string& text, const std::string& path) { common::WriteWholeFile<ModelFileError>(text, path); }

std::string ReadText(const std::string& path) { return common::ReadWholeFile<ModelFileError>(path, "model file"); }

// ---------- reading ----------

// The shared strict reader plus the model file's vectors, matrices and models.
class Reader : public common::StrictYamlReader<ModelFileError> {
 public:
  using common::StrictYamlReader<ModelFileError>::StrictYamlReader;

  Eigen::VectorXd Vector(const YAML::Node& n, const std::string& path, Eigen::Index expected) const {
    if (!n.IsSequence()) Fail(n, path, "expected a list of numbers");
    if (expected >= 0 && static_cast<Eigen::Index>(n.size()) != expected)
      Fail(n, path, std::to_string(n.size()) + " entries, expected " + std::to_string(expected));
    Eigen::VectorXd v(static_cast<Eigen::Index>(n.size()));
    for (std::size_t i = 0; i < n.size(); ++i)
      v(static_cast<Eigen::Index>(i)) = Double(n[i], path + "[" + std::to_string(i) + "]");
    return v;
  }

  Eigen::MatrixXd Matrix(const YAML::Node& n, const std::string& path, Eigen::Index rows, Eigen::Index cols) const {
    if (!n.IsSequence()) Fail(n, path, "expected a list of rows");
    if (static_cast<Eigen::Index>(n.size()) != rows)
      Fail(n, path, std::to_string(n.size()) + " rows, expected " + std::to_string(rows));
    Eigen::MatrixXd M(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i) {
      const std::string rp = path + "[" + std::to_string(i) + "]";
      const YAML::Node row = n[static_cast<std::size_t>(i)];
      if (!row.IsSequence()) Fail(row, rp, "expected a row (list of numbers)");
      if (static_cast<Eigen::Index>(row.size()) != cols)
        Fail(row, rp, std::to_string(row.size()) + " entries, expected " + std::to_string(cols));
      for (Eigen::Index j = 0; j < cols; ++j)
        M(i, j) = Double(row[static_cast<std::size_t>(j)], rp + "[" + std::to_string(j) + "]");
    }
    return M;
  }

  StateSpaceModel Model(const YAML::Node& node, const std::string& path) const {
    CheckKeys(node, path,
              {"format_version",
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
    auto at = [&](const char* k) { return Join(path, k); };
    m.format_version = Int(node["format_version"], at("format_version"));
    if (m.format_version != kModelFormatVersion)
      Fail(node["format_version"], at("format_version"),
           "version " + std::to_string(m.format_version) + " not supported (expected " +
               std::to_string(kModelFormatVersion) + ")");
    m.dt = Double(node["dt"], at("dt"));
    if (!(m.dt > 0.0) || !std::isfinite(m.dt)) Fail(node["dt"], at("dt"), "must be > 0");
    m.inputs = Names(node["inputs"], at("inputs"));
    m.outputs = Names(node["outputs"], at("outputs"));
    if (m.inputs.empty()) Fail(node["inputs"], at("inputs"), "needs at least one input");
    if (m.outputs.empty()) Fail(node["outputs"], at("outputs"), "needs at least one output");
    m.order = Int(node["order"], at("order"));
    if (m.order < 1) Fail(node["order"], at("order"), "must be >= 1");
    m.markov_parameters = Int(node["markov_parameters"], at("markov_parameters"));
    if (m.markov_parameters < 1) Fail(node["markov_parameters"], at("markov_parameters"), "must be >= 1");
    const Eigen::Index n = m.order;
    const Eigen::Index ni = static_cast<Eigen::Index>(m.inputs.size());
    const Eigen::Index no = static_cast<Eigen::Index>(m.outputs.size());
    m.A = Matrix(node["A"], at("A"), n, n);
    m.B = Matrix(node["B"], at("B"), n, ni);
    m.C = Matrix(node["C"], at("C"), no, n);
    m.D = Matrix(node["D"], at("D"), no, ni);
    m.K = Matrix(node["K"], at("K"), n, no);
    m.observer = String(node["observer"], at("observer"));
    if (m.observer != kObserverEquation)
      Fail(node["observer"], at("observer"),
           std::string("unsupported observer convention; expected \"") + kObserverEquation + "\"");
    m.input_offset = Vector(node["input_offset"], at("input_offset"), ni);
    m.output_offset = Vector(node["output_offset"], at("output_offset"), no);
    m.input_scale = Vector(node["input_scale"], at("input_scale"), ni);
    m.output_scale = Vector(node["output_scale"], at("output_scale"), no);
    m.output_max_deviation = Vector(node["output_max_deviation"], at("output_max_deviation"), no);
    m.hankel_singular_values = Vector(node["hankel_singular_values"], at("hankel_singular_values"), -1);
    if (node["method"]) {
      m.method = String(node["method"], at("method"));
      // kalman_error_<percent>: the Kalman baseline with its parameters off by that much
      const bool kalman_error = m.method.rfind("kalman_error_", 0) == 0 && m.method.size() > 13 &&
                                m.method.find_first_not_of("0123456789", 13) == std::string::npos;
      if (m.method != "okid" && m.method != "arx" && m.method != "kalman" && !kalman_error)
        Fail(node["method"], at("method"),
             "'" + m.method + "' is not one of okid, arx, kalman, kalman_error_<percent>");
    }
    if (node["innovation_covariance"]) {
      const YAML::Node ic = node["innovation_covariance"];
      if (!ic.IsSequence()) Fail(ic, at("innovation_covariance"), "expected a list of rows");
      if (ic.size() != 0) {
        m.innovation_covariance = Matrix(ic, at("innovation_covariance"), no, no);
        for (Eigen::Index i = 0; i < no; ++i)
          if (!(m.innovation_covariance(i, i) >= 0.0) || !std::isfinite(m.innovation_covariance(i, i)))
            Fail(ic, at("innovation_covariance"), "diagonal entries must be finite and >= 0");
        if (!m.innovation_covariance.allFinite()) Fail(ic, at("innovation_covariance"), "entries must be finite");
      }
    }
    const YAML::Node fit = node["fit"];
    if (!fit.IsSequence()) Fail(fit, at("fit"), "expected a list");
    if (fit.size() != 0 && static_cast<Eigen::Index>(fit.size()) != no)
      Fail(fit, at("fit"),
           std::to_string(fit.size()) + " entries, expected one per output (" + std::to_string(no) + ")");
    for (std::size_t i = 0; i < fit.size(); ++i) {
      const std::string fp = at("fit") + "[" + std::to_string(i) + "]";
      CheckKeys(fit[i], fp, {"output", "one_step_vaf", "k10_vaf", "k50_vaf"});
      if (String(fit[i]["output"], fp + ".output") != m.outputs[i])
        Fail(fit[i]["output"], fp + ".output", "expected '" + m.outputs[i] + "' (same order as outputs)");
      m.fit.push_back({Double(fit[i]["one_step_vaf"], fp + ".one_step_vaf"), Double(fit[i]["k10_vaf"], fp + ".k10_vaf"),
                       Double(fit[i]["k50_vaf"], fp + ".k50_vaf")});
    }
    const YAML::Node src = node["source"];
    if (!src.IsSequence()) Fail(src, at("source"), "expected a list");
    for (std::size_t i = 0; i < src.size(); ++i) {
      const std::string sp = at("source") + "[" + std::to_string(i) + "]";
      CheckKeys(src[i], sp, {"file", "from", "to"});
      m.source.push_back({String(src[i]["file"], sp + ".file"), Double(src[i]["from"], sp + ".from"),
                          Double(src[i]["to"], sp + ".to")});
    }
    if (node["identification"])
      m.identification = ReadIdentification(*this, node["identification"], at("identification"));
    try {
      ValidateModel(m);
    } catch (const ModelError& e) {
      Fail(node, path, e.what());
    }
    return m;
  }
};

YAML::Node Parse(const std::string& text, const std::string& origin) {
  return common::ParseStrictYaml<ModelFileError>(text, origin);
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
  const YAML::Node root = Parse(text, origin);
  Reader r(origin);
  if (root.IsMap() && root["models"]) r.Fail(root, "", "this is a bank file (key 'models'), expected a single model");
  return r.Model(root, "");
}

Bank BankFromYaml(const std::string& text, const std::string& origin) {
  const YAML::Node root = Parse(text, origin);
  Reader r(origin);
  r.CheckKeys(root, "", {"format_version", "models"});
  Bank b;
  b.format_version = r.Int(root["format_version"], "format_version");
  if (b.format_version != kModelFormatVersion)
    r.Fail(root["format_version"], "format_version", "version " + std::to_string(b.format_version) + " not supported");
  const YAML::Node models = root["models"];
  if (!models.IsSequence() || models.size() == 0) r.Fail(models, "models", "expected a non-empty list of models");
  for (std::size_t i = 0; i < models.size(); ++i)
    b.models.push_back(r.Model(models[i], "models[" + std::to_string(i) + "]"));
  return b;
}

void WriteModelFile(const StateSpaceModel& model, const std::string& path) { WriteText(ModelToYaml(model), path); }
void WriteBankFile(const Bank& bank, const std::string& path) { WriteText(BankToYaml(bank), path); }
StateSpaceModel ReadModelFile(const std::string& path) { return ModelFromYaml(ReadText(path), path); }
Bank ReadBankFile(const std::string& path) { return BankFromYaml(ReadText(path), path); }

Bank ReadModelOrBankFile(const std::string& path) {
  const std::string text = ReadText(path);
  const YAML::Node root = Parse(text, path);
  if (root.IsMap() && root["models"]) return BankFromYaml(text, path);
  Bank b;
  b.models.push_back(ModelFromYaml(text, path));
  return b;
}

}  // namespace helisim::fdi
