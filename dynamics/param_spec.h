#pragma once
/// \file
/// Declarative description of a scalar parameter field: its key in the YAML files, unit, valid range,
/// source and meaning. Each parameter struct exposes a table of these so that loaders, validators,
/// resolved-file writers and campaign key paths all work from one list instead of hand-written code.
///
/// Pure data: no I/O here (dynamics/ does none).

#include <string>
#include <vector>

namespace helisim {

/// One scalar field of a parameter struct T.
template <class T>
struct FieldSpec {
  const char* key;     ///< YAML key (snake_case), also the last element of the key path
  double T::*member;   ///< the field it fills
  const char* unit;    ///< SI unit as written in files and docs ("kg", "rad/s", "-")
  double min;          ///< inclusive lower bound
  double max;          ///< inclusive upper bound
  const char* source;  ///< where the default value comes from
  const char* doc;     ///< one line of meaning
};

/// Checks every field of `value` against its range. Returns an empty string when all are valid,
/// otherwise "key = v. Violated constraint: min <= key <= max" for the first bad one.
template <class T>
std::string ValidateFields(const T& value, const std::vector<FieldSpec<T>>& specs) {
  for (const auto& f : specs) {
    const double v = value.*(f.member);
    if (!(v >= f.min && v <= f.max)) {
      return std::string(f.key) + " = " + std::to_string(v) + ". Violated constraint: " + std::to_string(f.min) +
             " <= " + f.key + " <= " + std::to_string(f.max);
    }
  }
  return {};
}

}  // namespace helisim
