#pragma once
/// \file
/// The strict YAML reading shared by the file formats of fdi/io (model and bank files, thresholds
/// files): every error is an `Error` (an InputError) whose message names the origin, the line and
/// column and the key path; unknown and missing keys are errors; numbers are parsed exactly
/// (from_chars), with YAML's .inf/.nan spellings.

#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace helisim::common {

template <class Error>
class StrictYamlReader {
 public:
  explicit StrictYamlReader(std::string origin) : origin_(std::move(origin)) {}

  /// Throws Error "origin:line:col: 'path': msg" (the position when the node has one).
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& path, const std::string& msg) const {
    std::ostringstream os;
    os << origin_;
    if (node.IsDefined() && node.Mark().line >= 0) os << ":" << node.Mark().line + 1 << ":" << node.Mark().column + 1;
    os << ": " << (path.empty() ? "" : "'" + path + "': ") << msg;
    throw Error(os.str());
  }

  /// `map` is a mapping with every key of `keys`, and no key outside `keys` and `optional`.
  void CheckKeys(const YAML::Node& map, const std::string& path, const std::vector<std::string>& keys,
                 const std::vector<std::string>& optional = {}) const {
    if (!map.IsMap()) Fail(map, path, "expected a mapping");
    std::set<std::string> allowed(keys.begin(), keys.end());
    allowed.insert(optional.begin(), optional.end());
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      if (!allowed.count(k)) Fail(kv.first, Join(path, k), "unknown key");
    }
    for (const auto& k : keys)
      if (!map[k]) Fail(map, Join(path, k), "missing required key");
  }

  static std::string Join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

  double Double(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) Fail(n, path, "expected a number");
    const std::string s = n.Scalar();
    if (s == ".nan" || s == ".NaN" || s == ".NAN") return std::nan("");
    if (s == ".inf" || s == ".Inf" || s == "+.inf") return HUGE_VAL;
    if (s == "-.inf" || s == "-.Inf") return -HUGE_VAL;
    double v = 0.0;
    const char* b = s.data();
    const char* e = s.data() + s.size();
    if (!s.empty() && *b == '+') ++b;
    const auto res = std::from_chars(b, e, v);
    if (res.ec != std::errc() || res.ptr != e) Fail(n, path, "'" + s + "' is not a number");
    return v;
  }

  /// A number that must satisfy ok(v), else "must be <what>".
  template <class F>
  double Checked(const YAML::Node& n, const std::string& path, F ok, const char* what) const {
    const double v = Double(n, path);
    if (!ok(v)) Fail(n, path, std::string("must be ") + what);
    return v;
  }

  template <class T>
  T Integer(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) Fail(n, path, "expected an integer");
    const std::string s = n.Scalar();
    T v = 0;
    const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    if (res.ec != std::errc() || res.ptr != s.data() + s.size()) Fail(n, path, "'" + s + "' is not an integer");
    return v;
  }
  int Int(const YAML::Node& n, const std::string& path) const { return Integer<int>(n, path); }
  long Long(const YAML::Node& n, const std::string& path) const { return Integer<long>(n, path); }

  std::string String(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) Fail(n, path, "expected a string");
    return n.Scalar();
  }

  std::vector<std::string> Names(const YAML::Node& n, const std::string& path) const {
    if (!n.IsSequence()) Fail(n, path, "expected a list of names");
    std::vector<std::string> out;
    for (std::size_t i = 0; i < n.size(); ++i) out.push_back(String(n[i], path + "[" + std::to_string(i) + "]"));
    return out;
  }

 private:
  std::string origin_;
};

/// Parses YAML text; a syntax error is an Error "origin:line:col: YAML syntax error: ...".
template <class Error>
YAML::Node ParseStrictYaml(const std::string& text, const std::string& origin) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(origin + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                ": YAML syntax error: " + e.msg);
  }
}

/// The whole file; Error "path: cannot open the <what>" if it cannot be read.
template <class Error>
std::string ReadWholeFile(const std::string& path, const std::string& what) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot open the " + what);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// Writes the file; Error "path: cannot open for writing" / "path: write failed".
template <class Error>
void WriteWholeFile(const std::string& text, const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot open for writing");
  f << text;
  if (!f) throw Error(path + ": write failed");
}

}  // namespace helisim::common
