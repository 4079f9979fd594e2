// The one CSV reader and writer (common/csv.h): quoting, the reader's records and line numbers, the
// lenient options of the log tables, and the option-list splitter.
#include "common/csv.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace helisim::common {
namespace {

using Fields = std::vector<std::string>;

std::vector<Fields> ReadAll(const std::string& text, CsvOptions options = {}, std::vector<int>* lines = nullptr) {
  CsvReader reader(text, options);
  std::vector<Fields> records;
  Fields f;
  while (reader.Next(&f)) {
    records.push_back(f);
    if (lines) lines->push_back(reader.line());
  }
  return records;
}

TEST(Csv, FieldsAreQuotedOnlyWhereNeeded) {
  EXPECT_EQ(CsvField("gyro_x"), "gyro_x");
  EXPECT_EQ(CsvField(""), "");
  EXPECT_EQ(CsvField("1.5e-07"), "1.5e-07");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(CsvField("cr\r"), "\"cr\r\"");
  EXPECT_EQ(CsvField(" leading"), "\" leading\"");
  EXPECT_EQ(CsvField("trailing "), "\"trailing \"");
  EXPECT_EQ(CsvField("in side"), "in side");  // an inner space needs no quotes
  std::string out = "x,";
  AppendCsvField(&out, "a\"b");
  EXPECT_EQ(out, "x,\"a\"\"b\"");
}

TEST(Csv, RoundTripOfAwkwardFields) {
  const Fields fields = {"plain", "a,b",    "\"quoted\"", "two\nlines", "crlf\r\ninside",
                         " lead", "trail ", "",           "\"",         ","};
  std::string text;
  for (int record = 0; record < 2; ++record) {
    for (size_t i = 0; i < fields.size(); ++i) {
      if (i) text += ',';
      AppendCsvField(&text, fields[i]);
    }
    text += record == 0 ? "\r\n" : "\n";
  }
  std::vector<int> lines;
  const auto records = ReadAll(text, {}, &lines);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0], fields);
  EXPECT_EQ(records[1], fields);
  // the second record starts after the two line breaks inside the first one's quoted fields
  EXPECT_EQ(lines, (std::vector<int>{1, 4}));
  EXPECT_EQ(SplitCsvLine(CsvField("x,y") + "," + CsvField("\"z\"") + "\r\n"), (Fields{"x,y", "\"z\""}));
}

TEST(Csv, CrlfEmptyFieldsAndRaw) {
  CsvReader reader("a,b\r\n,,\r\nlast,\n");
  Fields f;
  ASSERT_TRUE(reader.Next(&f));
  EXPECT_EQ(f, (Fields{"a", "b"}));  // no '\r' left in the last field
  EXPECT_EQ(reader.raw(), "a,b");
  ASSERT_TRUE(reader.Next(&f));
  EXPECT_EQ(f, (Fields{"", "", ""}));
  EXPECT_EQ(reader.line(), 2);
  ASSERT_TRUE(reader.Next(&f));
  EXPECT_EQ(f, (Fields{"last", ""}));
  EXPECT_FALSE(reader.Next(&f));
  EXPECT_EQ(SplitCsvLine(""), (Fields{""}));
  EXPECT_EQ(SplitCsvLine("a,b\n"), (Fields{"a", "b"}));
  // a text without a final line break still ends its last record
  EXPECT_EQ(ReadAll("x,y"), (std::vector<Fields>{{"x", "y"}}));
}

TEST(Csv, UnterminatedQuoteRunsToTheEnd) {
  CsvReader reader("a,\"open,field\nnext line\n");
  Fields f;
  ASSERT_TRUE(reader.Next(&f));
  EXPECT_TRUE(reader.unterminated());
  EXPECT_EQ(f, (Fields{"a", "open,field\nnext line\n"}));
  EXPECT_FALSE(reader.Next(&f));
  CsvReader closed("\"ok\"\n");
  ASSERT_TRUE(closed.Next(&f));
  EXPECT_FALSE(closed.unterminated());
}

TEST(Csv, LeadingSpacesAreDataUnlessTrimmed) {
  // RFC 4180: spaces belong to the field, and a quote after them is an ordinary character
  EXPECT_EQ(SplitCsvLine(" a , \"b\" ,c"), (Fields{" a ", " \"b\" ", "c"}));
  // the log tables' policy: spaces around unquoted fields dropped; a quote after spaces opens a field
  const CsvOptions trim{true, false};
  EXPECT_EQ(ReadAll(" a , \"b, c\" ,\t d\t\n", trim), (std::vector<Fields>{{"a", "b, c", "d"}}));
  EXPECT_EQ(ReadAll("\" kept \",x y\n", trim), (std::vector<Fields>{{" kept ", "x y"}}));
  EXPECT_EQ(ReadAll("  ,\n", trim), (std::vector<Fields>{{"", ""}}));
}

TEST(Csv, BlankAndCommentLinesSkippedOnRequest) {
  const std::string text = "# a comment with a \"quote\n\n   \nt,x\n  # indented comment\r\n1,2\n";
  std::vector<int> lines;
  const auto records = ReadAll(text, {true, true}, &lines);
  EXPECT_EQ(records, (std::vector<Fields>{{"t", "x"}, {"1", "2"}}));
  EXPECT_EQ(lines, (std::vector<int>{4, 6}));
  // without the option a comment is a record like any other
  EXPECT_EQ(ReadAll("# c\n1\n").size(), 2u);
}

TEST(Csv, SplitListTrimsAndKeepsEmptyItems) {
  EXPECT_EQ(SplitList("a, b ,c"), (Fields{"a", "b", "c"}));
  EXPECT_EQ(SplitList("\tgyro_x\t,acc_y\r"), (Fields{"gyro_x", "acc_y"}));
  EXPECT_EQ(SplitList("a,,b"), (Fields{"a", "", "b"}));
  EXPECT_EQ(SplitList(""), (Fields{""}));
  EXPECT_EQ(SplitList("one"), (Fields{"one"}));
  EXPECT_EQ(SplitList("x,"), (Fields{"x", ""}));
}

}  // namespace
}  // namespace helisim::common
