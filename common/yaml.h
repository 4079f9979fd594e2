#pragma once
/// \file
/// The one strict YAML reader every file format goes through (scenario, vehicle, campaign, monitor
/// config, model and bank files, thresholds files, log maps). A `YamlMap` is one mapping node of a
/// file; every read names the key it wants, its type, range and default, and records the value it
/// used in the resolved output tree, so that the resolved file holds every default filled in.
/// Finish() fails on any key that nobody read; CheckKeys() checks a fixed key set up front. Every
/// error is an InputError whose message names `file:line:col`, the key path, the value and the
/// violated constraint ("s.yaml:2:15: control_rate = '0': Violated constraint: ..."), and whose
/// location() carries them. A format with an error type of its own reads through RethrowAs<Error>.
///
/// Numbers are parsed in one place (ParseYamlNumber, ParseYamlInteger): exactly (std::from_chars:
/// the double nearest to the text), so that a value written in shortest round-trip form reads back
/// bit-identical; `.inf`, `-.inf` and `.nan` where a read allows them.
///
/// A mapping value may be a file name instead of a mapping (an include, e.g. `vehicle:
/// vehicles/xcell60.yaml`): it is read relative to the including file, and its keys keep their key
/// path (`vehicle.mass`) while their errors name the included file. Documents of a file format
/// (LoadDocument) have no includes.

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/errors.h"
#include "common/format.h"

namespace helisim::common {

/// Resource limits of every YAML document read (LoadFile, LoadString, LoadDocument): deeper nesting,
/// or more nodes once anchors and aliases are expanded, is refused with the file and line. The
/// shipped files are at most 6 levels deep and hold at most ~15,000 nodes; a model or bank file of
/// order 100 on 12 outputs holds ~150,000.
inline constexpr int kYamlMaxDepth = 64;
inline constexpr long kYamlMaxNodes = 1'000'000;

/// The number a YAML scalar spells, read exactly (the nearest double, std::from_chars): decimal and
/// exponent forms with an optional sign ("0.1", "-2", "+1e-300", ".5"), and YAML's `.inf`, `+.inf`,
/// `-.inf`, `.nan` (also spelled `.Inf`/`.INF`, `.NaN`/`.NAN`). nullopt for anything else: a word,
/// "inf" or "nan" without the point, hex, an empty text, a value beyond the range of a double.
std::optional<double> ParseYamlNumber(std::string_view text);
/// The integer a YAML scalar spells (YAML 1.2 core schema): decimal with an optional sign, `0x` hex,
/// `0o` octal. nullopt for anything else ("2.5", "1e3", a word) or beyond the range of a long.
std::optional<long> ParseYamlInteger(std::string_view text);

/// A node as one line of flow-style YAML ("{a: 1, b: [2, 3]}"), as override values are written.
std::string FlowText(const YAML::Node& n);

/// Key-path overrides applied while reading ("vehicle.mass" -> "9.1", "faults[0].start" -> "12").
/// Values are YAML text. Campaigns fill it; a plain run leaves it empty.
struct Overrides {
  std::vector<std::pair<std::string, std::string>> values;
  mutable std::set<std::string> used;
};

class YamlMap {
 public:
  /// Loads `path` (a mapping at the top). Throws InputError if it cannot be read or parsed.
  static YamlMap LoadFile(const std::string& path, const Overrides* overrides = nullptr);
  /// Parses YAML text (for tests and for inline documents); `name` stands for the file name.
  static YamlMap LoadString(const std::string& text, const std::string& name, const Overrides* overrides = nullptr);
  /// Parses the text of a file format (model, bank, thresholds, log map): one document, a mapping at
  /// the top (empty text: an empty mapping), no includes and no overrides; `origin` names it in errors.
  static YamlMap LoadDocument(const std::string& text, const std::string& origin);

  bool Has(const std::string& key) const;
  /// Some key-path override names `key` or a key inside it (`fdi.detector.type` for `detector` of
  /// the fdi map): the value is the user's even where the file does not give it.
  bool Overridden(const std::string& key) const;
  /// The value of `key` is a YAML list.
  bool IsList(const std::string& key) const;
  /// The value of `key` is a scalar (a number or a string, e.g. a file name).
  bool IsScalar(const std::string& key) const;
  /// The keys of this mapping in file order (overrides cannot add keys).
  std::vector<std::string> Keys() const;
  /// For a format with a fixed key set, checked before anything is read: throws for the first key
  /// that is neither in `required` nor in `optional` (unknown key, naming the allowed ones), then
  /// for the first key of `required` that is absent (missing required key, at this mapping).
  void CheckKeys(const std::vector<std::string>& required, const std::vector<std::string>& optional = {}) const;

  /// A finite number in [min, max] (infinity only where min or max is that infinity).
  double Number(const std::string& key, double def, double min, double max, const std::string& unit = "");
  double RequiredNumber(const std::string& key, double min, double max, const std::string& unit = "");
  /// A required number that may be any double, `.inf`, `-.inf` and `.nan` included (the caller checks).
  double AnyNumber(const std::string& key);
  long Integer(const std::string& key, long def, long min, long max);
  long RequiredInteger(const std::string& key, long min, long max);
  bool Bool(const std::string& key, bool def);
  std::string String(const std::string& key, const std::string& def);
  std::string RequiredString(const std::string& key);
  /// A string that must be one of `choices`.
  std::string Choice(const std::string& key, const std::string& def, const std::vector<std::string>& choices);
  /// A fixed-length list of numbers.
  std::vector<double> Numbers(const std::string& key, const std::vector<double>& def, size_t count, double min,
                              double max, const std::string& unit = "");

  /// A list of numbers of any length (at least min_count).
  std::vector<double> NumberList(const std::string& key, const std::vector<double>& def, size_t min_count, double min,
                                 double max, const std::string& unit = "");
  /// A required list of `count` numbers (any length when count < 0), each any double (`.inf`,
  /// `.nan` allowed; the caller checks). Errors name the element (`key[i]`).
  std::vector<double> AnyNumbers(const std::string& key, long count);
  /// A required matrix as a list of rows, `rows` rows of `cols` numbers each, any double (as
  /// AnyNumbers); `allow_empty`: an empty list `[]` is accepted too. Errors name the row (`key[i]`)
  /// or the element (`key[i][j]`). Returns the rows.
  std::vector<std::vector<double>> AnyNumberRows(const std::string& key, long rows, long cols,
                                                 bool allow_empty = false);
  /// A list of strings (at least min_count).
  std::vector<std::string> StringList(const std::string& key, size_t min_count = 1);
  /// A required string, or a list of at least one string (`topic: a` or `topic: [a, b]`).
  std::vector<std::string> StringOrList(const std::string& key);
  /// A nested mapping (or an include). Absent: an empty mapping whose reads give defaults.
  YamlMap Map(const std::string& key);
  /// Like Map(key), but when the key is absent the mapping is read from `default_file` (a path as
  /// given, e.g. from Resolve()), keeping this key path; empty default_file: an empty mapping.
  YamlMap MapOrFile(const std::string& key, const std::string& default_file);
  /// A path relative to this map's file, as includes are resolved.
  std::string Resolve(const std::string& relative) const;
  /// A list of mappings. Absent: empty.
  std::vector<YamlMap> MapList(const std::string& key);

  /// The value of `key` as YAML text (a scalar, list or mapping, emitted in flow style), recorded as
  /// read and copied into the resolved tree. Absent: Fail. (Campaigns pass such values on as
  /// key-path overrides.)
  std::string ValueText(const std::string& key);
  /// The elements of the list `key`, each as YAML text (see ValueText); at least min_count.
  std::vector<std::string> ValueTexts(const std::string& key, size_t min_count);
  /// `file:line:col` of `key` in this mapping (of the mapping itself when absent), for errors found
  /// after reading (a campaign value the scenario rejects).
  std::string Location(const std::string& key) const;

  /// Reads every field of a table of field specs (dynamics/param_spec.h: key, member, min, max,
  /// unit) into `value` (defaults = current values of `value`).
  template <class Spec, class T>
  void Fields(const std::vector<Spec>& specs, T* value) {
    for (const auto& f : specs) value->*(f.member) = Number(f.key, value->*(f.member), f.min, f.max, f.unit);
  }

  /// Throws if the mapping has keys that were never read (typos, misplaced keys).
  void Finish() const;
  /// Throws an InputError about `key` of this map with the given constraint text.
  [[noreturn]] void Fail(const std::string& key, const std::string& constraint) const;
  /// Throws an InputError about this map as a whole.
  [[noreturn]] void FailHere(const std::string& what) const;

  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  /// The resolved output: everything read, with defaults filled in.
  YAML::Node resolved() const { return out_; }
  /// Emits the resolved tree as YAML text.
  std::string ResolvedText() const;

 private:
  YamlMap(YAML::Node node, YAML::Node out, std::string file, std::string dir, std::string path,
          const Overrides* overrides, bool includes = true);
  std::string KeyPath(const std::string& key) const;
  std::string Where(const YAML::Node& node) const;
  InputLocation Locate(const YAML::Node& node, const std::string& key_path) const;
  /// Every located error about a key is built here: "file:line:col: <key_path><value>: <text>" at the
  /// mark of `at`, where value is " = 'scalar'" (or " = a list", " = null" ...) when `value` is
  /// given; location().key is `*location_key` (key_path when null).
  [[noreturn]] void Throw(const YAML::Node& at, const std::string& key_path, const YAML::Node* value,
                          const std::string& text, const std::string* location_key = nullptr) const;
  [[noreturn]] void FailMissing(const std::string& key, const std::string& what) const;
  /// A list element (or matrix entry) `e` at `element_path` as a number; any: .inf/.nan allowed.
  double Element(const YAML::Node& e, const std::string& element_path, bool any) const;
  /// The node for `key` after overrides, or an undefined node.
  YAML::Node Get(const std::string& key) const;
  void MarkRead(const std::string& key) const;

  YAML::Node node_;
  YAML::Node out_;
  std::string file_;
  std::string dir_;
  std::string path_;
  const Overrides* overrides_ = nullptr;
  bool includes_ = true;
  std::shared_ptr<std::set<std::string>> read_;
  std::vector<YAML::Node> override_nodes_;  // keeps parsed override values alive
};

/// Runs `read` (a format's reader over YamlMap) and rethrows any InputError it throws as an `Error`
/// with the same message and location, so that each format keeps its own error type
/// (fdi::ModelFileError, logs::LogMapError, ...).
template <class Error, class F>
auto RethrowAs(F&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const Error&) {
    throw;
  } catch (const InputError& e) {
    throw Error(e.what(), e.location());
  }
}

}  // namespace helisim::common
