// The one set of number formatters (common/format.h), against the exact text each file format and
// message expects.
#include "common/format.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace helisim::common {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::numeric_limits<double>::quiet_NaN();

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(Format, FormatDoubleIsShortestRoundTripWithYamlSpellings) {
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(1e-300), "1e-300");
  EXPECT_EQ(FormatDouble(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(FormatDouble(-0.0), "-0");
  EXPECT_EQ(FormatDouble(5e-324), "5e-324");
  EXPECT_EQ(FormatDouble(123456789.0), "123456789");
  EXPECT_EQ(FormatDouble(100.0), "100");
  EXPECT_EQ(FormatDouble(2.5e-7), "2.5e-07");
  EXPECT_EQ(FormatDouble(1e21), "1e+21");
  EXPECT_EQ(FormatDouble(kNaN), ".nan");
  EXPECT_EQ(FormatDouble(-kNaN), ".nan");
  EXPECT_EQ(FormatDouble(kInf), ".inf");
  EXPECT_EQ(FormatDouble(-kInf), "-.inf");
  for (double v : {0.1, 1.0 / 3.0, M_PI, -2.5e-300, 1e300, 5e-324, 0.30000000000000004, 9007199254740993.0})
    EXPECT_TRUE(SameBits(std::strtod(FormatDouble(v).c_str(), nullptr), v)) << FormatDouble(v);
}

TEST(Format, ShortestForCsvSpellsNonFiniteLikeStrtodReadsIt) {
  std::string out = "t=";
  AppendShortest(&out, 0.01);
  AppendShortest(&out, kNaN);
  AppendShortest(&out, -kNaN);  // the sign of a NaN is not written
  AppendShortest(&out, kInf);
  AppendShortest(&out, -kInf);
  EXPECT_EQ(out, "t=0.01nannaninf-inf");
  EXPECT_EQ(FormatShortest(-1.25), "-1.25");
  EXPECT_EQ(FormatShortest(1e16), "1e+16");
}

TEST(Format, JsonNumberIsNullWhenNotFinite) {
  EXPECT_EQ(FormatJsonNumber(1.5), "1.5");
  EXPECT_EQ(FormatJsonNumber(-0.001), "-0.001");
  EXPECT_EQ(FormatJsonNumber(kNaN), "null");
  EXPECT_EQ(FormatJsonNumber(-kInf), "null");
}

TEST(Format, FixedIsPrintfWithAChosenNonFiniteText) {
  EXPECT_EQ(FormatFixed(3.14159, 2), "3.14");
  EXPECT_EQ(FormatFixed(2.5, 0), "2");       // printf rounds half to even
  EXPECT_EQ(FormatFixed(0.125, 2), "0.12");  // 0.125 is exact: half to even
  EXPECT_EQ(FormatFixed(-0.0001, 2), "-0.00");
  EXPECT_EQ(FormatFixed(1234.5678, 3), "1234.568");
  EXPECT_EQ(FormatFixed(kNaN, 3), "-");
  EXPECT_EQ(FormatFixed(kInf, 1, "n/a"), "n/a");
  EXPECT_EQ(FormatFixed(kNaN, 1, nullptr), "nan");
  EXPECT_EQ(FormatFixed(-kInf, 0, nullptr), "-inf");
}

TEST(Format, SignificantIsPrintfG) {
  EXPECT_EQ(FormatSignificant(1.0 / 3.0, 10), "0.3333333333");
  EXPECT_EQ(FormatSignificant(0.5, 10), "0.5");
  EXPECT_EQ(FormatSignificant(1e-7, 6), "1e-07");
  EXPECT_EQ(FormatSignificant(123456789.0, 6), "1.23457e+08");
  EXPECT_EQ(FormatSignificant(60.0, 10), "60");
  EXPECT_EQ(FormatSignificant(kInf, 4), "inf");
}

TEST(Format, JsonStringEscapes) {
  EXPECT_EQ(JsonString("plain"), "\"plain\"");
  EXPECT_EQ(JsonString("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(JsonString("n\nt\tr\r"), "\"n\\nt\\tr\\r\"");
  EXPECT_EQ(JsonString(std::string("\x01") + "\x1f"), "\"\\u0001\\u001f\"");
  EXPECT_EQ(JsonString("grad \xc2\xb0"), "\"grad \xc2\xb0\"");  // UTF-8 passes through
}

}  // namespace
}  // namespace helisim::common
