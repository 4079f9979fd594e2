#include "common/format.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace helisim::common {

std::string FormatDouble(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return FormatShortest(v);
}

void AppendShortest(std::string* out, double v) {
  if (std::isfinite(v)) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof(buf), v);
    out->append(buf, r.ptr);
  } else {
    *out += std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  }
}

std::string FormatShortest(double v) {
  std::string s;
  AppendShortest(&s, v);
  return s;
}

std::string FormatJsonNumber(double v) { return std::isfinite(v) ? FormatShortest(v) : "null"; }

std::string FormatFixed(double v, int digits, const char* nonfinite) {
  if (!std::isfinite(v) && nonfinite) return nonfinite;
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string FormatSignificant(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
  return buf;
}

std::string JsonString(const std::string& s) {
  std::string o = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"':
        o += "\\\"";
        break;
      case '\\':
        o += "\\\\";
        break;
      case '\n':
        o += "\\n";
        break;
      case '\t':
        o += "\\t";
        break;
      case '\r':
        o += "\\r";
        break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          o += buf;
        } else {
          o += static_cast<char>(c);
        }
    }
  }
  return o + "\"";
}

}  // namespace helisim::common
