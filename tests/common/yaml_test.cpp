// The one strict YAML reader (common/yaml.h): exact numbers, and every error path named with
// file:line:col, the key path, the value and the violated constraint, with location() filled.
#include "common/yaml.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace helisim::common {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Runs `read` and returns the InputError it must throw.
template <class F>
InputError ErrorOf(F read) {
  try {
    read();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error";
  return InputError("");
}

void ExpectLocation(const InputError& e, const std::string& file, int line, int column, const std::string& key) {
  EXPECT_EQ(e.location().file, file) << e.what();
  EXPECT_EQ(e.location().line, line) << e.what();
  EXPECT_EQ(e.location().column, column) << e.what();
  EXPECT_EQ(e.location().key, key) << e.what();
}

TEST(YamlNumbers, ParsedExactly) {
  EXPECT_TRUE(SameBits(*ParseYamlNumber("0.1"), 0.1));
  EXPECT_TRUE(SameBits(*ParseYamlNumber("1e-300"), 1e-300));
  EXPECT_TRUE(SameBits(*ParseYamlNumber("5e-324"), 5e-324));  // the smallest subnormal
  EXPECT_TRUE(SameBits(*ParseYamlNumber("0.30000000000000004"), 0.1 + 0.2));
  EXPECT_TRUE(SameBits(*ParseYamlNumber("-0"), -0.0));
  EXPECT_EQ(*ParseYamlNumber("-2"), -2.0);
  EXPECT_EQ(*ParseYamlNumber("+1.5"), 1.5);
  EXPECT_EQ(*ParseYamlNumber(".5"), 0.5);
  EXPECT_EQ(*ParseYamlNumber("5."), 5.0);
  EXPECT_EQ(*ParseYamlNumber("1E3"), 1000.0);
  for (const char* s : {".inf", "+.inf", ".Inf", ".INF"}) EXPECT_EQ(*ParseYamlNumber(s), kInf) << s;
  for (const char* s : {"-.inf", "-.Inf", "-.INF"}) EXPECT_EQ(*ParseYamlNumber(s), -kInf) << s;
  for (const char* s : {".nan", ".NaN", ".NAN"}) EXPECT_TRUE(std::isnan(*ParseYamlNumber(s))) << s;
  // what a strict file format must refuse
  for (const char* s : {"", "inf", "nan", "infinity", "-nan", "0x10", "1e400", "1e-400", " 1", "1 ", "1,5", "--1",
                        "+-1", "abc", "1.5x", ".", "-.nan", "true"})
    EXPECT_FALSE(ParseYamlNumber(s).has_value()) << "'" << s << "'";
}

TEST(YamlNumbers, IntegersOfTheCoreSchema) {
  EXPECT_EQ(*ParseYamlInteger("42"), 42);
  EXPECT_EQ(*ParseYamlInteger("-7"), -7);
  EXPECT_EQ(*ParseYamlInteger("+3"), 3);
  EXPECT_EQ(*ParseYamlInteger("010"), 10);  // decimal, not C's octal
  EXPECT_EQ(*ParseYamlInteger("0x1F"), 31);
  EXPECT_EQ(*ParseYamlInteger("0o17"), 15);
  EXPECT_EQ(*ParseYamlInteger("9223372036854775807"), std::numeric_limits<long>::max());
  EXPECT_EQ(*ParseYamlInteger("-9223372036854775808"), std::numeric_limits<long>::min());
  for (const char* s : {"", "2.5", "1e3", "x", "0x", "0o8", "9223372036854775808", "-9223372036854775809", " 1", "--1"})
    EXPECT_FALSE(ParseYamlInteger(s).has_value()) << "'" << s << "'";
}

TEST(YamlMap, ExactNumbersAndNonFiniteWhereAllowed) {
  YamlMap m = YamlMap::LoadString("a: 0.1\nb: 1e-300\nc: .inf\nd: -.inf\ne: .nan\nf: 7\n", "t.yaml");
  EXPECT_TRUE(SameBits(m.Number("a", 0, 0, 1), 0.1));
  EXPECT_TRUE(SameBits(m.RequiredNumber("b", 0, 1), 1e-300));
  EXPECT_EQ(m.Number("c", 0, 0, kInf), kInf);  // infinity where the range is open that way
  EXPECT_EQ(m.AnyNumber("d"), -kInf);
  EXPECT_TRUE(std::isnan(m.AnyNumber("e")));
  EXPECT_EQ(m.Integer("f", 0, 0, 10), 7);
  m.Finish();
  // the resolved tree holds the values in shortest round-trip form
  EXPECT_NE(m.ResolvedText().find("a: 0.1\nb: 1e-300\nc: .inf\n"), std::string::npos) << m.ResolvedText();

  const InputError inf = ErrorOf([] { YamlMap::LoadString("c: .inf\n", "t.yaml").Number("c", 0, 0, 10); });
  EXPECT_STREQ(inf.what(), "t.yaml:1:4: c = '.inf': expected a finite number");
  const InputError nan = ErrorOf([] { YamlMap::LoadString("e: .nan\n", "t.yaml").Number("e", 0, -kInf, kInf); });
  EXPECT_STREQ(nan.what(), "t.yaml:1:4: e = '.nan': expected a finite number");
}

TEST(YamlMap, UnknownKey) {
  YamlMap m = YamlMap::LoadString("a: 1\nb: 2\n", "t.yaml");
  m.Number("a", 0, 0, 10);
  const InputError e = ErrorOf([&] { m.Finish(); });
  EXPECT_STREQ(e.what(), "t.yaml:2:1: b: unknown key (check its spelling and indentation)");
  ExpectLocation(e, "t.yaml", 2, 1, "b");
  // up front, for a format with a fixed key set: the allowed keys are named
  const YamlMap n = YamlMap::LoadString("m:\n  x: 1\n  colour: red\n", "t.yaml");
  YamlMap inner = YamlMap::LoadString("m:\n  x: 1\n  colour: red\n", "t.yaml").Map("m");
  const InputError u = ErrorOf([&] { inner.CheckKeys({"x"}, {"y"}); });
  EXPECT_STREQ(u.what(), "t.yaml:3:3: m.colour: unknown key in m (allowed: x, y)");
  ExpectLocation(u, "t.yaml", 3, 3, "m.colour");
  EXPECT_EQ(n.Keys(), (std::vector<std::string>{"m"}));
}

TEST(YamlMap, MissingKey) {
  const InputError top = ErrorOf([] { YamlMap::LoadString("a: 1\n", "t.yaml").RequiredNumber("x", 0, 1, "s"); });
  EXPECT_STREQ(top.what(), "t.yaml:1:1: (top level): missing required key 'x' (a number, s)");
  ExpectLocation(top, "t.yaml", 1, 1, "x");
  // named at the mapping that lacks it, with the full key path in location()
  const InputError nested = ErrorOf([] { YamlMap::LoadString("m:\n  a: 1\n", "t.yaml").Map("m").RequiredString("b"); });
  EXPECT_STREQ(nested.what(), "t.yaml:2:3: m: missing required key 'b' (a string)");
  ExpectLocation(nested, "t.yaml", 2, 3, "m.b");
  const InputError listed = ErrorOf(
      [] { YamlMap::LoadDocument("items:\n  - {a: 1}\n  - {b: 2}\n", "d.yaml").MapList("items")[1].CheckKeys({"a"}); });
  EXPECT_STREQ(listed.what(), "d.yaml:3:6: items[1].b: unknown key in items[1] (allowed: a)");
  const InputError absent = ErrorOf([] {
    YamlMap::LoadDocument("items:\n  - {b: 2}\n", "d.yaml").MapList("items")[0].CheckKeys({"b", "a"});
  });
  EXPECT_STREQ(absent.what(), "d.yaml:2:5: items[0]: missing required key 'a'");
  ExpectLocation(absent, "d.yaml", 2, 5, "items[0].a");
}

TEST(YamlMap, WrongType) {
  auto message = [](const std::string& text, auto read) {
    return std::string(ErrorOf([&] {
                         YamlMap m = YamlMap::LoadString(text, "t.yaml");
                         read(m);
                       }).what());
  };
  EXPECT_EQ(message("a: [1, 2]\n", [](YamlMap& m) { m.Number("a", 0, 0, 1, "m"); }),
            "t.yaml:1:4: a = a list: expected a number (m)");
  EXPECT_EQ(message("a: abc\n", [](YamlMap& m) { m.Number("a", 0, 0, 1); }),
            "t.yaml:1:4: a = 'abc': expected a number");
  EXPECT_EQ(message("n: 2.5\n", [](YamlMap& m) { m.Integer("n", 0, 0, 9); }),
            "t.yaml:1:4: n = '2.5': expected an integer");
  EXPECT_EQ(message("f: maybe\n", [](YamlMap& m) { m.Bool("f", false); }),
            "t.yaml:1:4: f = 'maybe': expected true or false");
  EXPECT_EQ(message("s: {x: 1}\n", [](YamlMap& m) { m.String("s", ""); }),
            "t.yaml:1:4: s = a mapping: expected a string");
  EXPECT_EQ(message("s: ~\n", [](YamlMap& m) { m.String("s", "d"); }),
            "t.yaml:1:4: s = null: no value given (remove the key to take the default)");
  EXPECT_EQ(message("c: blue\n",
                    [](YamlMap& m) {
                      m.Choice("c", "red", {"red", "green"});
                    }),
            "t.yaml:1:4: c = 'blue': expected one of: red, green");
  const InputError e = ErrorOf([] { YamlMap::LoadString("x: 1\nv: [1, x]\n", "t.yaml").AnyNumbers("v", -1); });
  EXPECT_STREQ(e.what(), "t.yaml:2:8: v[1] = 'x': expected a number");
  ExpectLocation(e, "t.yaml", 2, 8, "v[1]");
}

TEST(YamlMap, OutOfRange) {
  const InputError e = ErrorOf([] { YamlMap::LoadString("a: 5\n", "t.yaml").Number("a", 0, 0, 1, "m/s"); });
  EXPECT_STREQ(e.what(), "t.yaml:1:4: a = '5': Violated constraint: 0 <= a <= 1 m/s");
  ExpectLocation(e, "t.yaml", 1, 4, "a");
  const InputError i = ErrorOf([] { YamlMap::LoadString("n: -3\n", "t.yaml").RequiredInteger("n", 1, 9); });
  EXPECT_STREQ(i.what(), "t.yaml:1:4: n = '-3': Violated constraint: 1 <= n <= 9");
  const InputError l = ErrorOf([] { YamlMap::LoadString("v: [0, 2]\n", "t.yaml").Numbers("v", {}, 2, 0, 1); });
  EXPECT_STREQ(l.what(), "t.yaml:1:4: v = a list: element 2 violates 0 <= v[i] <= 1");
  const InputError c = ErrorOf([] { YamlMap::LoadString("v: [0, 2, 3]\n", "t.yaml").AnyNumbers("v", 2); });
  EXPECT_STREQ(c.what(), "t.yaml:1:4: v = a list: 3 entries, expected 2");
}

TEST(YamlMap, MatricesAsListsOfRows) {
  YamlMap m = YamlMap::LoadDocument("M: [[1, 2], [3, .nan]]\nE: []\n", "t.yaml");
  const auto rows = m.AnyNumberRows("M", 2, 2);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1][0], 3.0);
  EXPECT_TRUE(std::isnan(rows[1][1]));
  EXPECT_TRUE(m.AnyNumberRows("E", 3, 3, true).empty());
  const InputError short_row =
      ErrorOf([] { YamlMap::LoadDocument("M: [[1, 2], [3]]\n", "t.yaml").AnyNumberRows("M", 2, 2); });
  EXPECT_STREQ(short_row.what(), "t.yaml:1:13: M[1] = a list: 1 entries, expected 2");
  ExpectLocation(short_row, "t.yaml", 1, 13, "M[1]");
  const InputError rows_count = ErrorOf([] { YamlMap::LoadDocument("M: [[1]]\n", "t.yaml").AnyNumberRows("M", 2, 1); });
  EXPECT_STREQ(rows_count.what(), "t.yaml:1:4: M = a list: 1 rows, expected 2");
  const InputError entry = ErrorOf([] { YamlMap::LoadDocument("M: [[1, y]]\n", "t.yaml").AnyNumberRows("M", 1, 2); });
  EXPECT_STREQ(entry.what(), "t.yaml:1:9: M[0][1] = 'y': expected a number");
  const InputError empty = ErrorOf([] { YamlMap::LoadDocument("M: []\n", "t.yaml").AnyNumberRows("M", 1, 1); });
  EXPECT_STREQ(empty.what(), "t.yaml:1:4: M = a list: 0 rows, expected 1");
}

TEST(YamlMap, StringOrList) {
  YamlMap m = YamlMap::LoadDocument("a: one\nb: [x, y]\nc: {k: v}\nd: []\n", "t.yaml");
  EXPECT_EQ(m.StringOrList("a"), (std::vector<std::string>{"one"}));
  EXPECT_EQ(m.StringOrList("b"), (std::vector<std::string>{"x", "y"}));
  EXPECT_STREQ(ErrorOf([&] { m.StringOrList("c"); }).what(),
               "t.yaml:3:4: c = a mapping: expected a string or a list of strings");
  EXPECT_STREQ(ErrorOf([&] { m.StringOrList("d"); }).what(),
               "t.yaml:4:4: d = a list: expected a list of at least 1 names");
}

TEST(YamlMap, DuplicateKey) {
  const InputError e = ErrorOf([] { YamlMap::LoadString("a: 1\nb: 2\na: 3\n", "t.yaml"); });
  EXPECT_STREQ(e.what(), "t.yaml:3:1: a: duplicate key (first at line 1, column 1)");
  ExpectLocation(e, "t.yaml", 3, 1, "a");
  const InputError nested = ErrorOf([] { YamlMap::LoadDocument("m: {x: 1, x: 2}\n", "t.yaml").Map("m"); });
  EXPECT_STREQ(nested.what(), "t.yaml:1:11: m.x: duplicate key (first at line 1, column 5)");
}

TEST(YamlMap, SyntaxErrorsAndDocumentShape) {
  const InputError e = ErrorOf([] { YamlMap::LoadDocument("a: [1, 2\nb: 3\n", "t.yaml"); });
  EXPECT_EQ(std::string(e.what()).rfind("t.yaml:", 0), 0u) << e.what();
  EXPECT_NE(std::string(e.what()).find(": YAML syntax error: "), std::string::npos) << e.what();
  EXPECT_EQ(e.location().file, "t.yaml");
  EXPECT_GE(e.location().line, 1);
  EXPECT_GE(e.location().column, 1);
  EXPECT_STREQ(ErrorOf([] { YamlMap::LoadDocument("- 1\n- 2\n", "d.yaml"); }).what(),
               "d.yaml:1:1: the document must be a YAML mapping");
  EXPECT_STREQ(ErrorOf([] { YamlMap::LoadDocument("a: 1\n---\nb: 2\n", "d.yaml"); }).what(),
               "d.yaml:3:1: a second YAML document ('---'): a file holds one");
  EXPECT_TRUE(YamlMap::LoadDocument("", "d.yaml").Keys().empty());  // an empty text: an empty mapping
  const InputError file = ErrorOf([] { YamlMap::LoadFile("/nonexistent/helisim/x.yaml"); });
  EXPECT_STREQ(file.what(), "/nonexistent/helisim/x.yaml: cannot open the file");
  EXPECT_EQ(file.location().file, "/nonexistent/helisim/x.yaml");
}

TEST(YamlMap, DocumentsHaveNoIncludes) {
  // in a scenario a scalar where a mapping goes names a file; in a file format it is an error
  const InputError e = ErrorOf([] { YamlMap::LoadDocument("detector: cusum.yaml\n", "thr.yaml").Map("detector"); });
  EXPECT_STREQ(e.what(), "thr.yaml:1:11: detector = 'cusum.yaml': expected a mapping (key: value lines)");
  const InputError inc =
      ErrorOf([] { YamlMap::LoadString("vehicle: /nonexistent/v.yaml\n", "s.yaml").Map("vehicle"); });
  EXPECT_NE(std::string(inc.what()).find("cannot open '/nonexistent/v.yaml'"), std::string::npos) << inc.what();
}

struct FormatError : InputError {
  using InputError::InputError;
};

TEST(YamlMap, RethrowAsKeepsMessageAndLocation) {
  try {
    RethrowAs<FormatError>([] { return YamlMap::LoadDocument("k: x\n", "f.yaml").AnyNumber("k"); });
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_STREQ(e.what(), "f.yaml:1:4: k = 'x': expected a number");
    ExpectLocation(e, "f.yaml", 1, 4, "k");
  }
  EXPECT_EQ(RethrowAs<FormatError>([] { return YamlMap::LoadDocument("k: 2\n", "f.yaml").AnyNumber("k"); }), 2.0);
}

// Anchors and aliases that expand beyond kYamlMaxNodes ("billion laughs": nine lines naming 10^9
// nodes) are refused with the file and line, by every loader, without walking them all.
TEST(YamlLimits, AliasExpansionRefused) {
  std::string text = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int j = 0; j < 10; ++j) text += (j ? ", *a" : "*a") + std::to_string(i - 1);
    text += "]\n";
  }
  for (int loader = 0; loader < 2; ++loader) {
    const InputError e = ErrorOf([&] {
      if (loader == 0)
        YamlMap::LoadString(text, "bomb.yaml");
      else
        YamlMap::LoadDocument(text, "bomb.yaml");
    });
    EXPECT_NE(std::string(e.what()).find("more than 1000000 nodes (anchors and aliases"), std::string::npos)
        << e.what();
    EXPECT_EQ(e.location().file, "bomb.yaml");
    EXPECT_GE(e.location().line, 1);
  }
  // a few aliases within the limit read as before
  YamlMap ok = YamlMap::LoadString("base: &b {x: 1}\nuse: *b\n", "ok.yaml");
  EXPECT_EQ(ok.Map("use").Number("x", 0, 0, 10), 1.0);
}

TEST(YamlLimits, NestingDepthRefused) {
  auto nested = [](int depth) {
    std::string t = "a: ";
    for (int i = 0; i < depth; ++i) t += "[";
    t += "1";
    for (int i = 0; i < depth; ++i) t += "]";
    return t + "\n";
  };
  // the mapping at the top, the key and the value: depth 62 lists fit in 64 levels, 63 do not
  EXPECT_NO_THROW(YamlMap::LoadString(nested(kYamlMaxDepth - 2), "deep.yaml"));
  const InputError e = ErrorOf([&] { YamlMap::LoadString(nested(kYamlMaxDepth - 1), "deep.yaml"); });
  EXPECT_NE(std::string(e.what()).find("nested deeper than 64 levels"), std::string::npos) << e.what();
  ExpectLocation(e, "deep.yaml", 1, 3 + kYamlMaxDepth, "");  // at the scalar 1
  // far deeper than yaml-cpp's own parser guard: still an InputError with the line, not a crash
  const InputError g = ErrorOf([&] { YamlMap::LoadString(nested(100000), "deeper.yaml"); });
  EXPECT_EQ(g.location().file, "deeper.yaml") << g.what();
  EXPECT_EQ(g.location().line, 1) << g.what();
}

}  // namespace
}  // namespace helisim::common
