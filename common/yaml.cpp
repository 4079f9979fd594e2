#include "common/yaml.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <system_error>

#include "common/file.h"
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

std::string SyntaxError(const std::string& origin, const YAML::Exception& e) {
  return origin + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
         ": YAML syntax error: " + e.msg;
}

// Refuses a document nested deeper than kYamlMaxDepth or holding more than kYamlMaxNodes nodes
// once its aliases are expanded (an alias is visited as many times as it is used: a few lines of
// anchors can name a billion nodes, and every reader walks the tree).
void CheckSize(const YAML::Node& root, const std::string& origin) {
  long budget = kYamlMaxNodes;
  struct Frame {
    YAML::Node node;
    int depth;
  };
  std::vector<Frame> stack{{root, 1}};
  while (!stack.empty()) {
    Frame f = std::move(stack.back());
    stack.pop_back();
    const YAML::Mark m = f.node.Mark();
    const auto at = [&](const std::string& what) {
      throw InputError(origin + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": " + what,
                       {origin, m.line + 1, m.column + 1, ""});
    };
    if (--budget < 0)
      at("the document expands to more than " + std::to_string(kYamlMaxNodes) +
         " nodes (anchors and aliases are counted each time they are used)");
    if (f.depth > kYamlMaxDepth) at("nested deeper than " + std::to_string(kYamlMaxDepth) + " levels");
    if (f.node.IsSequence()) {
      for (const auto& item : f.node) stack.push_back({item, f.depth + 1});
    } else if (f.node.IsMap()) {
      for (const auto& kv : f.node) {
        stack.push_back({kv.first, f.depth + 1});
        stack.push_back({kv.second, f.depth + 1});
      }
    }
  }
}

// The one document of `text` (a second document is an error); a null node for an empty text.
YAML::Node ParseText(const std::string& text, const std::string& origin) {
  try {
    std::vector<YAML::Node> docs = YAML::LoadAll(text);
    if (docs.size() > 1) {
      const YAML::Mark m = docs[1].Mark();
      throw InputError(
          origin + ":" + std::to_string(m.line + 1) + ":1: a second YAML document ('---'): a file holds one",
          {origin, m.line + 1, 1, ""});
    }
    if (docs.empty()) return YAML::Node();
    CheckSize(docs[0], origin);
    return docs[0];
  } catch (const YAML::Exception& e) {
    throw InputError(SyntaxError(origin, e), {origin, e.mark.line + 1, e.mark.column + 1, ""});
  }
}

YAML::Node ParseFile(const std::string& path) { return ParseText(ReadWholeFile(path, "file"), path); }

// "<n> entries, expected <m>" (the wording of every list-length error)
std::string CountText(size_t count, const char* what, long expected) {
  return std::to_string(count) + " " + what + ", expected " + std::to_string(expected);
}

}  // namespace

std::optional<double> ParseYamlNumber(std::string_view s) {
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return std::numeric_limits<double>::quiet_NaN();
  std::string_view body = s;
  bool negative = false;
  if (!body.empty() && (body[0] == '+' || body[0] == '-')) {
    negative = body[0] == '-';
    body.remove_prefix(1);
  }
  if (body == ".inf" || body == ".Inf" || body == ".INF")
    return negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  // a digit or the point first: from_chars alone would take "inf", "nan" and "infinity"
  if (body.empty() || !(std::isdigit(static_cast<unsigned char>(body[0])) || body[0] == '.')) return std::nullopt;
  double v = 0.0;
  const char* end = body.data() + body.size();
  const auto r = std::from_chars(body.data(), end, v);
  if (r.ec != std::errc() || r.ptr != end) return std::nullopt;
  return negative ? -v : v;
}

std::optional<long> ParseYamlInteger(std::string_view s) {
  std::string_view body = s;
  bool negative = false;
  if (!body.empty() && (body[0] == '+' || body[0] == '-')) {
    negative = body[0] == '-';
    body.remove_prefix(1);
  }
  int base = 10;
  if (body.size() > 2 && body[0] == '0' && (body[1] == 'x' || body[1] == 'o')) {
    base = body[1] == 'x' ? 16 : 8;
    body.remove_prefix(2);
  }
  if (body.empty() || !std::isxdigit(static_cast<unsigned char>(body[0]))) return std::nullopt;
  // read as unsigned magnitude, so that the most negative long reads too
  unsigned long magnitude = 0;
  const char* end = body.data() + body.size();
  const auto r = std::from_chars(body.data(), end, magnitude, base);
  if (r.ec != std::errc() || r.ptr != end) return std::nullopt;
  const unsigned long limit = static_cast<unsigned long>(std::numeric_limits<long>::max()) + (negative ? 1u : 0u);
  if (magnitude > limit) return std::nullopt;
  if (!negative) return static_cast<long>(magnitude);
  return magnitude == limit ? std::numeric_limits<long>::min() : -static_cast<long>(magnitude);
}

YamlMap::YamlMap(YAML::Node node, YAML::Node out, std::string file, std::string dir, std::string path,
                 const Overrides* overrides, bool includes)
    : node_(std::move(node)),
      out_(std::move(out)),
      file_(std::move(file)),
      dir_(std::move(dir)),
      path_(std::move(path)),
      overrides_(overrides),
      includes_(includes),
      read_(std::make_shared<std::set<std::string>>()) {
  // yaml-cpp keeps duplicate keys and node[key] finds the first: a second `mass:` appended to a
  // file would be ignored silently, so a duplicate is an error
  if (!node_.IsMap()) return;
  std::map<std::string, YAML::Mark> seen;
  for (const auto& kv : node_) {
    const std::string k = kv.first.Scalar();
    const auto it = seen.find(k);
    if (it != seen.end()) {
      Throw(kv.first, KeyPath(k), nullptr,
            "duplicate key (first at line " + std::to_string(it->second.line + 1) + ", column " +
                std::to_string(it->second.column + 1) + ")");
    }
    seen.emplace(k, kv.first.Mark());
  }
}

YamlMap YamlMap::LoadFile(const std::string& path, const Overrides* overrides) {
  YAML::Node root = ParseFile(path);
  if (!root.IsMap())
    throw InputError(path + ":1:1: the file must be a YAML mapping (key: value lines)", {path, 1, 1, ""});
  return YamlMap(root, YAML::Node(YAML::NodeType::Map), path, DirOf(path), "", overrides);
}

YamlMap YamlMap::LoadString(const std::string& text, const std::string& name, const Overrides* overrides) {
  YAML::Node root = ParseText(text, name);
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw InputError(name + ":1:1: the document must be a YAML mapping", {name, 1, 1, ""});
  return YamlMap(root, YAML::Node(YAML::NodeType::Map), name, ".", "", overrides);
}

YamlMap YamlMap::LoadDocument(const std::string& text, const std::string& origin) {
  YAML::Node root = ParseText(text, origin);
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw InputError(origin + ":1:1: the document must be a YAML mapping", {origin, 1, 1, ""});
  return YamlMap(root, YAML::Node(YAML::NodeType::Map), origin, ".", "", nullptr, false);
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

void YamlMap::Throw(const YAML::Node& at, const std::string& key_path, const YAML::Node* value, const std::string& text,
                    const std::string* location_key) const {
  const std::string shown = value ? " = " + Scalar(*value) : "";
  throw InputError(Where(at) + ": " + key_path + shown + ": " + text,
                   Locate(at, location_key ? *location_key : key_path));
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
          throw InputError("override " + k + " = '" + v + "': YAML syntax error: " + e.msg, {"", 0, 0, k});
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

void YamlMap::CheckKeys(const std::vector<std::string>& required, const std::vector<std::string>& optional) const {
  std::set<std::string> allowed(required.begin(), required.end());
  allowed.insert(optional.begin(), optional.end());
  if (node_.IsMap()) {
    for (const auto& kv : node_) {
      const std::string k = kv.first.Scalar();
      if (allowed.count(k)) continue;
      std::string list;
      for (const auto& list_key : required) list += (list.empty() ? "" : ", ") + list_key;
      for (const auto& list_key : optional) list += (list.empty() ? "" : ", ") + list_key;
      Throw(kv.first, KeyPath(k), nullptr,
            "unknown key" + (path_.empty() ? std::string() : " in " + path_) + " (allowed: " + list + ")");
    }
  }
  for (const auto& k : required)
    if (!Has(k)) FailMissing(k, "");
}

void YamlMap::Fail(const std::string& key, const std::string& constraint) const {
  const YAML::Node n = node_.IsMap() ? node_[key] : YAML::Node();
  const YAML::Node value = Get(key);  // Scalar() writes an absent value as null
  Throw(n, KeyPath(key), &value, constraint);
}

void YamlMap::FailHere(const std::string& what) const {
  Throw(node_, path_.empty() ? std::string("(top level)") : path_, nullptr, what, &path_);
}

void YamlMap::FailMissing(const std::string& key, const std::string& what) const {
  // named at the mapping that lacks the key; location().key is the key's own path
  const std::string key_path = KeyPath(key);
  Throw(node_, path_.empty() ? std::string("(top level)") : path_, nullptr,
        "missing required key '" + key + "'" + (what.empty() ? "" : " (" + what + ")"), &key_path);
}

double YamlMap::Number(const std::string& key, double def, double min, double max, const std::string& unit) {
  MarkRead(key);
  YAML::Node n = Get(key);
  double v = def;
  if (n.IsDefined() && n.IsNull()) Fail(key, "no value given (remove the key to take the default)");
  if (n.IsDefined() && !n.IsNull()) {
    const std::optional<double> parsed = n.IsScalar() ? ParseYamlNumber(n.Scalar()) : std::nullopt;
    if (!parsed) Fail(key, "expected a number" + (unit.empty() || unit == "-" ? "" : " (" + unit + ")"));
    v = *parsed;
  }
  // infinity only where the range is open that way (e.g. a sensor without saturation)
  if (std::isnan(v) || (std::isinf(v) && !(v == min || v == max))) Fail(key, "expected a finite number");
  if (!(v >= min && v <= max)) Fail(key, "Violated constraint: " + RangeText(min, max, key, unit));
  out_[key] = FormatDouble(v);
  return v;
}

double YamlMap::RequiredNumber(const std::string& key, double min, double max, const std::string& unit) {
  if (!Has(key)) FailMissing(key, "a number" + (unit.empty() ? "" : ", " + unit));
  return Number(key, 0.0, min, max, unit);
}

double YamlMap::AnyNumber(const std::string& key) {
  if (!Has(key)) FailMissing(key, "a number");
  MarkRead(key);
  const YAML::Node n = Get(key);
  const std::optional<double> v = n.IsScalar() ? ParseYamlNumber(n.Scalar()) : std::nullopt;
  if (!v) Fail(key, "expected a number");
  out_[key] = FormatDouble(*v);
  return *v;
}

long YamlMap::Integer(const std::string& key, long def, long min, long max) {
  MarkRead(key);
  YAML::Node n = Get(key);
  long v = def;
  if (n.IsDefined() && n.IsNull()) Fail(key, "no value given (remove the key to take the default)");
  if (n.IsDefined() && !n.IsNull()) {
    const std::optional<long> parsed = n.IsScalar() ? ParseYamlInteger(n.Scalar()) : std::nullopt;
    if (!parsed) Fail(key, "expected an integer");
    v = *parsed;
  }
  if (v < min || v > max)
    Fail(key, "Violated constraint: " + std::to_string(min) + " <= " + key + " <= " + std::to_string(max));
  out_[key] = v;
  return v;
}

long YamlMap::RequiredInteger(const std::string& key, long min, long max) {
  if (!Has(key)) FailMissing(key, "an integer");
  return Integer(key, 0, min, max);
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
  if (!Has(key)) FailMissing(key, "a string");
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

double YamlMap::Element(const YAML::Node& e, const std::string& element_path, bool any) const {
  const std::optional<double> v = e.IsScalar() ? ParseYamlNumber(e.Scalar()) : std::nullopt;
  if (!v) Throw(e, element_path, &e, "expected a number");
  if (!any && !std::isfinite(*v)) Throw(e, element_path, &e, "expected a finite number");
  return *v;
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
    for (size_t i = 0; i < n.size(); ++i) {
      const double x = Element(n[i], KeyPath(key) + "[" + std::to_string(i) + "]", false);
      if (x < min || x > max)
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

std::vector<double> YamlMap::AnyNumbers(const std::string& key, long count) {
  if (!Has(key)) FailMissing(key, "a list of numbers");
  MarkRead(key);
  const YAML::Node n = Get(key);
  if (!n.IsSequence()) Fail(key, "expected a list of numbers");
  if (count >= 0 && static_cast<long>(n.size()) != count) Fail(key, CountText(n.size(), "entries", count));
  std::vector<double> v;
  YAML::Node seq(YAML::NodeType::Sequence);
  seq.SetStyle(YAML::EmitterStyle::Flow);
  for (size_t i = 0; i < n.size(); ++i) {
    v.push_back(Element(n[i], KeyPath(key) + "[" + std::to_string(i) + "]", true));
    seq.push_back(FormatDouble(v.back()));
  }
  out_[key] = seq;
  return v;
}

std::vector<std::vector<double>> YamlMap::AnyNumberRows(const std::string& key, long rows, long cols,
                                                        bool allow_empty) {
  if (!Has(key)) FailMissing(key, "a list of rows");
  MarkRead(key);
  const YAML::Node n = Get(key);
  if (!n.IsSequence()) Fail(key, "expected a list of rows");
  std::vector<std::vector<double>> v;
  YAML::Node out(YAML::NodeType::Sequence);
  out_[key] = out;
  if (allow_empty && n.size() == 0) return v;
  if (static_cast<long>(n.size()) != rows) Fail(key, CountText(n.size(), "rows", rows));
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string row_path = KeyPath(key) + "[" + std::to_string(i) + "]";
    const YAML::Node row = n[i];
    if (!row.IsSequence()) Throw(row, row_path, &row, "expected a row (list of numbers)");
    if (static_cast<long>(row.size()) != cols) Throw(row, row_path, &row, CountText(row.size(), "entries", cols));
    v.emplace_back();
    YAML::Node row_out(YAML::NodeType::Sequence);
    row_out.SetStyle(YAML::EmitterStyle::Flow);
    for (size_t j = 0; j < row.size(); ++j) {
      v.back().push_back(Element(row[j], row_path + "[" + std::to_string(j) + "]", true));
      row_out.push_back(FormatDouble(v.back().back()));
    }
    out.push_back(row_out);
  }
  return v;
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

std::vector<std::string> YamlMap::StringOrList(const std::string& key) {
  if (!Has(key)) FailMissing(key, "a string or a list of strings");
  if (IsScalar(key)) {
    const std::string v = String(key, "");
    return {v};
  }
  if (!IsList(key)) {
    MarkRead(key);
    Fail(key, "expected a string or a list of strings");
  }
  return StringList(key, 1);
}

YamlMap YamlMap::Map(const std::string& key) {
  MarkRead(key);
  YAML::Node n = Get(key);
  YAML::Node out(YAML::NodeType::Map);
  out_[key] = out;
  if (!n.IsDefined() || n.IsNull())
    return YamlMap(YAML::Node(YAML::NodeType::Map), out, file_, dir_, KeyPath(key), overrides_, includes_);
  if (n.IsScalar() && includes_) {
    // an include: the value names a YAML file relative to this one
    const std::string inc = JoinPath(dir_, n.Scalar());
    std::ifstream probe(inc);
    if (!probe) Fail(key, "expected a mapping or the name of a YAML file; cannot open '" + inc + "'");
    YAML::Node root = ParseFile(inc);
    if (!root.IsMap())
      throw InputError(inc + ":1:1: " + KeyPath(key) + ": the included file must be a YAML mapping",
                       {inc, 1, 1, KeyPath(key)});
    return YamlMap(root, out, inc, DirOf(inc), KeyPath(key), overrides_);
  }
  if (!n.IsMap())
    Fail(key, includes_ ? "expected a mapping (key: value lines) or the name of a YAML file"
                        : "expected a mapping (key: value lines)");
  return YamlMap(n, out, file_, dir_, KeyPath(key), overrides_, includes_);
}

YamlMap YamlMap::MapOrFile(const std::string& key, const std::string& default_file) {
  if (Has(key) || default_file.empty()) return Map(key);
  MarkRead(key);
  YAML::Node out(YAML::NodeType::Map);
  out_[key] = out;
  std::ifstream probe(default_file);
  if (!probe) FailHere("'" + key + "' comes from '" + default_file + "', which cannot be opened");
  YAML::Node root = ParseFile(default_file);
  if (!root.IsMap())
    throw InputError(default_file + ":1:1: " + KeyPath(key) + ": the file must be a YAML mapping",
                     {default_file, 1, 1, KeyPath(key)});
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
    if (!e.IsMap()) Throw(e, p, nullptr, "expected a mapping (key: value lines)");
    YAML::Node eo(YAML::NodeType::Map);
    out.push_back(eo);
    list.push_back(YamlMap(e, out[i], file_, dir_, p, overrides_, includes_));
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
    if (!read_->count(k))
      Throw(kv.first, KeyPath(k), nullptr,
            "unknown key" + (path_.empty() ? "" : " in " + path_) + " (check its spelling and indentation)");
  }
}

std::string YamlMap::ResolvedText() const {
  YAML::Emitter em;
  em << out_;
  return std::string(em.c_str()) + "\n";
}

}  // namespace helisim::common
