#pragma once
/// \file
/// Number and string formatting shared by every file format, so that one value is spelled one way
/// in every file. Shortest round-trip forms read back bit-identical (std::to_chars).

#include <string>

namespace helisim::common {

/// Shortest decimal text that reads back to the same double; YAML's `.nan`, `.inf`, `-.inf` for
/// the non-finite values (model, bank, thresholds, resolved scenario files, messages).
std::string FormatDouble(double v);

/// Appends the shortest round-trip text of `v` to `out`; `nan`, `inf`, `-inf` for the non-finite
/// values (CSV logs, runs.csv, training CSVs).
void AppendShortest(std::string* out, double v);
/// The same, as a string.
std::string FormatShortest(double v);

/// JSON number: the shortest round-trip text, `null` for a non-finite value.
std::string FormatJsonNumber(double v);

/// printf "%.*f": `digits` after the point (tables); `nonfinite` for NaN and Inf (nullptr: printf's
/// own "nan", "-nan", "inf", "-inf", as an ostream in std::fixed writes them).
std::string FormatFixed(double v, int digits, const char* nonfinite = "-");

/// printf "%.*g": `digits` significant digits (human messages; an ostream with precision(digits)
/// writes the same).
std::string FormatSignificant(double v, int digits);

/// A JSON string literal of `s`, quotes included.
std::string JsonString(const std::string& s);

}  // namespace helisim::common
