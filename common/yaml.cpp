#include "common/yaml.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "common/format.h"

namespace helisim::common {

namespace {

std::string DirOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

std::string JoinPath(const std::string& dir, const std::string& rel) {
  if (!rel.empty() && rel[0] == '/') return rel;
  if (dir.empty() || dir == ".") return rel;
  return dir + "/" + rel;
}

std::string Scalar(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "null";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "?";
}

std::string RangeText(double min, double max, const std::string& key, const std::string& unit) {
  std::string u = unit.empty() || unit == "-" ? "" : " " + unit;
  const bool has_min = min > -std::numeric_limits<double>::infinity();
  const bool has_max = max < std::numeric_limits<double>::infinity();
  if (has_min && has_max) return FormatDouble(min) + " <= " + key + " <= " + FormatDouble(max) + u;
  if (has_min) return key + " >= " + FormatDouble(min) + u;
  if (has_max) return key + " <= " + FormatDouble(max) + u;
  return key + " finite";
}

YAML::Node ParseFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    std::vector<YAML::Node> docs = YAML::LoadAll(ss.str());
    if (docs.size() > 1) {
      const YAML::Mark m = docs[1].Mark();
      throw InputError(path + ":" + std::to_string(m.line + 1) +
                       ":1: a second YAML document ('---'): a file holds one");
    }
    return docs.empty() ? YAML::Node() : docs[0];
  } catch (const YAML::Exception& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": YAML syntax error: " + e.msg);
  }
}

}  // namespace

YamlMap::YamlMap(YAML::Node node, YAML::Node out, std::string file, std::string dir, std::string path,
                 const Overrides* overrides)
    : node_(std::move(node)),
      out_(std::move(out)),
      file_(std::move(file)),
      dir_(std::move(dir)),
      path_(std::move(path)),
      overrides_(overrides),
      read_(std::make_shared<std::set<std::string>>()) {
  // yaml-cpp keeps duplicate keys and node[key] finds the first: a second `mass:` appended to a
  // file would be ignored silently, so a duplicate is an error
  if (!node_.IsMap()) return;
  std::map<std::string, YAML::Mark> seen;
  for (const auto& kv : node_) {
    const std::string k = kv.first.Scalar();
    const auto it = seen.find(k);
    if (it != seen.end()) {
      throw InputError(Where(kv.first) + ": " + KeyPath(k) + ": duplicate key (first at line " +
                       std::to_string(it->second.line + 1) + ", column " + std::to_string(it->second.column + 1) + ")");
    }
    seen.emplace(k, kv.first.Mark());
  }
}

YamlMap YamlMap::LoadFile(const std::string& path, const Overrides* overrides) {
  YAML::Node root = ParseFile(path);
  if (!root.IsMap()) throw InputError(path + ":1:1: the file must be a YAML mapping (key: value lines)");
  return YamlMap(root, YAML::Node(YAML::NodeType::Map), path, DirOf(path), "", overrides);
}

YamlMap YamlMap::LoadString(const std::string& text, const std::string& name, const Overrides* overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(name + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": YAML syntax error: " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw InputError(name + ":1:1: the document must be a YAML mapping");
  return YamlMap(root, YAML::Node(YAML::NodeType::Map), name, ".", "", overrides);
}

std::string YamlMap::KeyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

std::string YamlMap::Where(const YAML::Node& node) const {
  YAML::Mark m = node.IsDefined() ? node.Mark() : node_.Mark();
  if (m.line < 0) m = node_.Mark();
  if (m.line < 0) return file_;
  return file_ + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

InputLocation YamlMap::Locate(const YAML::Node& node, const std::string& key_path) const {
  YAML::Mark m = node.IsDefined() ? node.Mark() : node_.Mark();
  if (m.line < 0) m = node_.Mark();
  if (m.line < 0) return {file_, 0, 0, key_path};
  return {file_, m.line + 1, m.column + 1, key_path};
}

YAML::Node YamlMap::Get(const std::string& key) const {
  if (overrides_) {
    const std::string kp = KeyPath(key);
    for (const auto& [k, v] : overrides_->values) {
      if (k == kp) {
        overrides_->used.insert(k);
        try {
          return YAML::Load(v);
        } catch (const YAML::Exception& e) {
          throw InputError("override " + k + " = '" + v + "': YAML syntax error: " + e.msg);
        }
      }
    }
  }
  if (node_.IsMap()) {
    YAML::Node n = node_[key];
    if (n.IsDefined()) return n;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

void YamlMap::MarkRead(const std::string& key) const { read_->insert(key); }

bool YamlMap::Has(const std::string& key) const {
  YAML::Node n = Get(key);
  return n.IsDefined() && !n.IsNull();
}

bool YamlMap::Overridden(const std::string& key) const {
  if (!overrides_) return false;
  const std::string kp = KeyPath(key);
  for (const auto& kv : overrides_->values) {
    const std::string& k = kv.first;
    if (k == kp ||
        (k.size() > kp.size() && k.compare(0, kp.size(), kp) == 0 && (k[kp.size()] == '.' || k[kp.size()] == '[')))
      return true;
  }
  return false;
}

bool YamlMap::IsList(const std::string& key) const { return Get(key).IsSequence(); }
bool YamlMap::IsScalar(const std::string& key) const { return Get(key).IsScalar(); }
std::vector<std::string> YamlMap::Keys() const {
  std::vector<std::string> keys;
  if (node_.IsMap())
    for (const auto& kv : node_) keys.push_back(kv.first.as<std::string>());
  return keys;
}

void YamlMap::Fail(const std::string& key, const std::string& constraint) const {
  YAML::Node n = node_.IsMap() ? node_[key] : YAML::Node();
  throw InputError(Where(n) + ": " + KeyPath(key) + " = " + Scalar(Get(key)) + ": " + constraint,
                   Locate(n, KeyPath(key)));
}

void YamlMap::FailHere(const std::string& what) const {
  throw InputError(Where(node_) + ": " + (path_.empty() ? std::string("(top level)") : path_) + ": " + what,
                   Locate(node_, path_));
}

double YamlMap::Number(const std::string& key, double def, double min, double max, const std::string& unit) {
  MarkRead(key);
  YAML::Node n = Get(key);
  double v = def;
  if (n.IsDefined() && n.IsNull()) Fail(key, "no value given (remove the key to take the default)");
  if (n.IsDefined() && !n.IsNull()) {
    if (!n.IsScalar()) Fail(key, "expected a number" + (unit.empty() || unit == "-" ? "" : " (" + unit + ")"));
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      Fail(key, "expected a number" + (unit.empty() || unit == "-" ? "" : " (" + unit + ")"));
    }
  }
  // infinity only where the range is open that way (e.g. a sensor without saturation)
  if (std::isnan(v) || (std::isinf(v) && !(v == min || v == max))) Fail(key, "expected a finite number");
  if (!(v >= min && v <= max)) Fail(key, "Violated constraint: " + RangeText(min, max, key, unit));
  out_[key] = FormatDouble(v);
  return v;
}

double YamlMap::RequiredNumber(const std::string& key, double min, double max, const std::string& unit) {
  if (!Has(key)) FailHere("missing required key '" + key + "' (a number" + (unit.empty() ? "" : ", " + unit) + ")");
  return Number(key, 0.0, min, max, unit);
}

long YamlMap::Integer(const std::string& key, long def, long min, long max) {
  MarkRead(key);
  YAML::Node n = Get(key);
  long v = def;
  if (n.IsDefined() && n.IsNull()) Fail(key, "no value given (remove the key to take the default)");
  if (n.IsDefined() && !n.IsNull()) {
    if (!n.IsScalar()) Fail(key, "expected an integer");
    try {
      v = n.as<long>();
    } catch (const YAML::Exception&) {
      Fail(key, "expected an integer");
    }
  }
  if (v < min || v > max)
    Fail(key, "Violated constraint: " + std::to_string(min) + " <= " + key + " <= " + std::to_string(max));
  out_[key] = v;
  return v;
}

bool YamlMap::Bool(const std::string& key, bool def) {
  MarkRead(key);
  YAML::Node n = Get(key);
  bool v = def;
  if (n.IsDefined() && n.IsNull()) Fail(key, "no value given (remove the key to take the default)");
  if (n.IsDefined() && !n.IsNull()) {
    if (!n.IsScalar()) Fail(key, "expected true or false");
    try {
      v = n.as<bool>();
    } catch (const YAML::Exception&) {
      Fail(key, "expected true or false");
    }
  }
  out_[key] = v;
  return v;
}

std::string YamlMap::String(const std::string& key, const std::string& def) {
  MarkRead(key);
  YAML::Node n = Get(key);
  std::string v = def;
  if (n.IsDefined() && n.IsNull()) Fail(key, "no value given (remove the key to take the default)");
  if (n.IsDefined() && !n.IsNull()) {
    if (!n.IsScalar()) Fail(key, "expected a string");
    v = n.Scalar();
  }
  out_[key] = v;
  return v;
}

std::string YamlMap::RequiredString(const std::string& key) {
  if (!Has(key)) FailHere("missing required key '" + key + "' (a string)");
  return String(key, "");
}

std::string YamlMap::Choice(const std::string& key, const std::string& def, const std::vector<std::string>& choices) {
  const std::string v = String(key, def);
  for (const auto& c : choices)
    if (v == c) return v;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  Fail(key, "expected one of: " + list);
}

std::vector<double> YamlMap::Numbers(const std::string& key, const std::vector<double>& def, size_t count, double min,
                                     double max, const std::string& unit) {
  MarkRead(key);
  YAML::Node n = Get(key);
  std::vector<double> v = def;
  if (n.IsDefined() && !n.IsNull()) {
    if (!n.IsSequence() || n.size() != count)
      Fail(key, "expected a list of " + std::to_string(count) + " numbers" + (unit.empty() ? "" : " (" + unit + ")"));
    v.clear();
    for (const auto& e : n) {
      double x = 0;
      try {
        x = e.as<double>();
      } catch (const YAML::Exception&) {
        Fail(key, "expected a list of " + std::to_string(count) + " numbers");
      }
      if (!std::isfinite(x) || x < min || x > max)
        Fail(key, "element " + FormatDouble(x) + " violates " + RangeText(min, max, key + "[i]", unit));
      v.push_back(x);
    }
  }
  YAML::Node seq(YAML::NodeType::Sequence);
  seq.SetStyle(YAML::EmitterStyle::Flow);
  for (double x : v) seq.push_back(FormatDouble(x));
  out_[key] = seq;
  return v;
}

std::vector<double> YamlMap::NumberList(const std::string& key, const std::vector<double>& def, size_t min_count,
                                        double min, double max, const std::string& unit) {
  const YAML::Node n = Get(key);
  size_t count = def.size();
  if (n.IsDefined() && !n.IsNull()) {
    if (!n.IsSequence() || n.size() < min_count)
      Fail(key, "expected a list of at least " + std::to_string(min_count) + " numbers" +
                    (unit.empty() ? "" : " (" + unit + ")"));
    count = n.size();
  }
  return Numbers(key, def, count, min, max, unit);
}

std::vector<std::string> YamlMap::StringList(const std::string& key, size_t min_count) {
  MarkRead(key);
  const YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull() || !n.IsSequence() || n.size() < min_count)
    Fail(key, "expected a list of at least " + std::to_string(min_count) + " names");
  std::vector<std::string> v;
  YAML::Node out(YAML::NodeType::Sequence);
  for (const auto& item : n) {
    if (!item.IsScalar()) Fail(key, "expected a list of names (strings)");
    v.push_back(item.Scalar());
    out.push_back(item.Scalar());
  }
  out_[key] = out;
  return v;
}

YamlMap YamlMap::Map(const std::string& key) {
  MarkRead(key);
  YAML::Node n = Get(key);
  YAML::Node out(YAML::NodeType::Map);
  out_[key] = out;
  if (!n.IsDefined() || n.IsNull())
    return YamlMap(YAML::Node(YAML::NodeType::Map), out, file_, dir_, KeyPath(key), overrides_);
  if (n.IsScalar()) {
    // an include: the value names a YAML file relative to this one
    const std::string inc = JoinPath(dir_, n.Scalar());
    std::ifstream probe(inc);
    if (!probe) Fail(key, "expected a mapping or the name of a YAML file; cannot open '" + inc + "'");
    YAML::Node root = ParseFile(inc);
    if (!root.IsMap()) throw InputError(inc + ":1:1: " + KeyPath(key) + ": the included file must be a YAML mapping");
    return YamlMap(root, out, inc, DirOf(inc), KeyPath(key), overrides_);
  }
  if (!n.IsMap()) Fail(key, "expected a mapping (key: value lines) or the name of a YAML file");
  return YamlMap(n, out, file_, dir_, KeyPath(key), overrides_);
}

YamlMap YamlMap::MapOrFile(const std::string& key, const std::string& default_file) {
  if (Has(key) || default_file.empty()) return Map(key);
  MarkRead(key);
  YAML::Node out(YAML::NodeType::Map);
  out_[key] = out;
  std::ifstream probe(default_file);
  if (!probe) FailHere("'" + key + "' comes from '" + default_file + "', which cannot be opened");
  YAML::Node root = ParseFile(default_file);
  if (!root.IsMap()) throw InputError(default_file + ":1:1: " + KeyPath(key) + ": the file must be a YAML mapping");
  return YamlMap(root, out, default_file, DirOf(default_file), KeyPath(key), overrides_);
}

std::string YamlMap::Resolve(const std::string& relative) const { return JoinPath(dir_, relative); }

std::vector<YamlMap> YamlMap::MapList(const std::string& key) {
  MarkRead(key);
  YAML::Node n = Get(key);
  std::vector<YamlMap> list;
  YAML::Node out(YAML::NodeType::Sequence);
  out_[key] = out;
  if (!n.IsDefined() || n.IsNull()) return list;
  if (!n.IsSequence()) Fail(key, "expected a list (lines starting with '- ')");
  for (size_t i = 0; i < n.size(); ++i) {
    YAML::Node e = n[i];
    const std::string p = KeyPath(key) + "[" + std::to_string(i) + "]";
    if (!e.IsMap()) throw InputError(Where(e) + ": " + p + ": expected a mapping (key: value lines)");
    YAML::Node eo(YAML::NodeType::Map);
    out.push_back(eo);
    list.push_back(YamlMap(e, out[i], file_, dir_, p, overrides_));
  }
  return list;
}

std::string FlowText(const YAML::Node& n) {
  YAML::Emitter em;
  em.SetMapFormat(YAML::Flow);
  em.SetSeqFormat(YAML::Flow);
  em << n;
  return em.c_str();
}

std::string YamlMap::ValueText(const std::string& key) {
  MarkRead(key);
  YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) Fail(key, "expected a value");
  out_[key] = YAML::Clone(n);
  return FlowText(n);
}

std::string YamlMap::Location(const std::string& key) const { return Where(node_.IsMap() ? node_[key] : YAML::Node()); }

std::vector<std::string> YamlMap::ValueTexts(const std::string& key, size_t min_count) {
  MarkRead(key);
  YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull() || !n.IsSequence() || n.size() < min_count)
    Fail(key, "expected a list of at least " + std::to_string(min_count) + " values");
  std::vector<std::string> out;
  for (const auto& e : n) {
    if (!e.IsDefined() || e.IsNull()) Fail(key, "a list element has no value");
    out.push_back(FlowText(e));
  }
  YAML::Node seq = YAML::Clone(n);
  seq.SetStyle(YAML::EmitterStyle::Flow);
  out_[key] = seq;
  return out;
}

void YamlMap::Finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string k = kv.first.Scalar();
    if (!read_->count(k)) {
      throw InputError(Where(kv.first) + ": " + KeyPath(k) + ": unknown key" + (path_.empty() ? "" : " in " + path_) +
                       " (check its spelling and indentation)");
    }
  }
}

std::string YamlMap::ResolvedText() const {
  YAML::Emitter em;
  em << out_;
  return std::string(em.c_str()) + "\n";
}

}  // namespace helisim::common
