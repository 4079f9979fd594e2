#pragma once
/// \file
/// Strict YAML reading into plain structs. A `YamlMap` is one mapping node of a file; every read
/// names the key it wants, its type, range and default, and records the value it used in the
/// resolved output tree, so that the resolved file holds every default filled in. Finish() fails
/// on any key that nobody read. Every error names `file:line:col`, the key path, the value and the
/// violated constraint.
///
/// A mapping value may be a file name instead of a mapping (an include, e.g. `vehicle:
/// vehicles/xcell60.yaml`): it is read relative to the including file, and its keys keep their key
/// path (`vehicle.mass`) while their errors name the included file.

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/errors.h"
#include "common/format.h"

namespace helisim::common {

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

  double Number(const std::string& key, double def, double min, double max, const std::string& unit = "");
  double RequiredNumber(const std::string& key, double min, double max, const std::string& unit = "");
  long Integer(const std::string& key, long def, long min, long max);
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
  /// A list of strings (at least min_count).
  std::vector<std::string> StringList(const std::string& key, size_t min_count = 1);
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
          const Overrides* overrides);
  std::string KeyPath(const std::string& key) const;
  std::string Where(const YAML::Node& node) const;
  InputLocation Locate(const YAML::Node& node, const std::string& key_path) const;
  /// The node for `key` after overrides, or an undefined node.
  YAML::Node Get(const std::string& key) const;
  void MarkRead(const std::string& key) const;

  YAML::Node node_;
  YAML::Node out_;
  std::string file_;
  std::string dir_;
  std::string path_;
  const Overrides* overrides_ = nullptr;
  std::shared_ptr<std::set<std::string>> read_;
  std::vector<YAML::Node> override_nodes_;  // keeps parsed override values alive
};

}  // namespace helisim::common
