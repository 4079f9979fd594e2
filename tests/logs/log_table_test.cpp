// CSV log reader: columns by name, located errors, NaN/Inf on used rows, uniform time, row selection.

#include "logs/log_table.h"

#include <gtest/gtest.h>

#include "logs/errors.h"

namespace helisim::logs {
namespace {

template <class E>
void ExpectThrowWith(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected: " << needle;
  } catch (const E& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

const char* kLog =
    "t, a ,b,c\r\n"
    "# a comment\n"
    "0.00,1,2,nan\n"
    "0.01,2,4,\n"
    "\n"
    "0.02,3,6,inf\n"
    "0.03,4,8,1\n";

TEST(LogTable, ReadsColumnsByName) {
  const LogTable t = LogTable::ParseCsv(kLog, "x.csv");
  EXPECT_EQ(t.rows(), 4);
  EXPECT_EQ(t.names(), (std::vector<std::string>{"t", "a", "b", "c"}));
  EXPECT_EQ(t.LineOf(0), 3);
  EXPECT_EQ(t.LineOf(2), 6);
  const RowRange all = t.SelectTime(std::nullopt, std::nullopt);
  EXPECT_EQ(all.size(), 4);
  EXPECT_NEAR(t.CheckUniformTime(all), 0.01, 1e-15);
  const Eigen::MatrixXd ba = t.Columns({"b", "a"}, all);
  EXPECT_EQ(ba.rows(), 2);
  EXPECT_EQ(ba(0, 3), 8.0);
  EXPECT_EQ(ba(1, 0), 1.0);
  const RowRange mid = t.SelectTime(0.005, 0.025);
  EXPECT_EQ(mid.begin, 1);
  EXPECT_EQ(mid.end, 3);
  EXPECT_EQ(SplitNames("a, b,c"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_THROW(SplitNames("a,,b"), OptionError);
}

TEST(LogTable, ErrorsNameFileLineAndColumn) {
  const LogTable t = LogTable::ParseCsv(kLog, "x.csv");
  const RowRange all = t.SelectTime(std::nullopt, std::nullopt);
  ExpectThrowWith<MissingColumnError>([&] { t.Columns({"gyro_x"}, all); },
                                      "x.csv: no column 'gyro_x'; available columns: t, a, b, c");
  ExpectThrowWith<NonFiniteError>([&] { t.Columns({"c"}, all); }, "x.csv:3: column 4 ('c') is NaN or empty");
  ExpectThrowWith<NonFiniteError>([&] { t.Columns({"c"}, {1, 2}); }, "x.csv:4: column 4 ('c') is NaN or empty");
  ExpectThrowWith<NonFiniteError>([&] { t.Columns({"c"}, {2, 3}); }, "x.csv:6: column 4 ('c') is infinite");
  EXPECT_NO_THROW(t.Columns({"c"}, {3, 4}));  // only used rows are checked
  ExpectThrowWith<LogFormatError>([] { LogTable::ParseCsv("t,a\n0,1\n0.1,abc\n", "y.csv"); },
                                  "y.csv:3: column 2 ('a'): 'abc' is not a number");
  ExpectThrowWith<LogFormatError>([] { LogTable::ParseCsv("t,a\n0,1,2\n", "y.csv"); },
                                  "y.csv:2: 3 fields, the header has 2");
  ExpectThrowWith<LogFormatError>([] { LogTable::ParseCsv("t,a,a\n", "y.csv"); }, "appears twice");
  ExpectThrowWith<LogFormatError>([] { LogTable::ParseCsv("", "y.csv"); }, "no header");
  ExpectThrowWith<LogFormatError>([] { LogTable::ReadCsv("/nonexistent.csv"); }, "cannot open");
  ExpectThrowWith<NonUniformTimeError>(
      [] {
        const LogTable g = LogTable::ParseCsv("t,a\n0,1\n0.01,1\n0.02,1\n0.04,1\n0.05,1\n", "g.csv");
        g.CheckUniformTime(g.SelectTime(std::nullopt, std::nullopt));
      },
      "g.csv:5: time column 't' is not uniform");
  ExpectThrowWith<InputError>([&] { t.SelectTime(5.0, 6.0); }, "no rows with t in");
  ExpectThrowWith<MissingColumnError>(
      [] { LogTable::ParseCsv("time,a\n0,1\n", "n.csv").SelectTime(std::nullopt, std::nullopt); }, "no column 't'");
  // all errors are InputErrors (exit code 2 in tools/)
  EXPECT_THROW(t.Columns({"zz"}, all), InputError);
}

}  // namespace
}  // namespace helisim::logs
