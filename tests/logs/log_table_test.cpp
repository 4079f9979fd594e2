// CSV log reader: columns by name, located errors, NaN/Inf on used rows, uniform time, row selection.

#include "logs/log_table.h"

#include <cstdio>
#include <fstream>
#include <string>

#include <unistd.h>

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

// The file is read a chunk (4 MiB) at a time: a log of several chunks, with comments, blank lines and
// a quoted field holding a line break placed across the chunk boundaries, reads exactly as the same
// text parsed whole, with the same line numbers, and an error past the first chunk names its line.
TEST(LogTable, ReadInChunksEqualsParsedWhole) {
  std::string text = "t,a,b\n";
  int line = 1;
  for (int i = 0; i < 700000; ++i) {
    if (i % 100000 == 7) {
      text += "# comment with a \" quote\n\n";
      line += 2;
    }
    if (i % 65536 == 3) {
      text += std::to_string(i * 0.01) + ",\"\n" + std::to_string(i) + "\"," + std::to_string(-i) + "\n";
      line += 2;
      continue;
    }
    text += std::to_string(i * 0.01) + "," + std::to_string(i) + "," + std::to_string(-i) + "\n";
    ++line;
  }
  ASSERT_GT(text.size(), 3u * (1u << 22));
  const std::string path = ::testing::TempDir() + "/helisim_chunks_" + std::to_string(::getpid()) + ".csv";
  {
    std::ofstream f(path, std::ios::binary);
    f << text;
  }
  const LogTable whole = LogTable::ParseCsv(text, path);
  const LogTable read = LogTable::ReadCsv(path);
  ASSERT_EQ(read.rows(), whole.rows());
  EXPECT_EQ(read.rows(), 700000);
  const RowRange all{0, read.rows()};
  EXPECT_TRUE((read.Columns({"t", "a", "b"}, all).array() == whole.Columns({"t", "a", "b"}, all).array()).all());
  for (Eigen::Index r : {Eigen::Index{0}, Eigen::Index{3}, Eigen::Index{65539}, Eigen::Index{400000}, read.rows() - 1})
    EXPECT_EQ(read.LineOf(r), whole.LineOf(r)) << r;
  EXPECT_EQ(read.LineOf(read.rows() - 1), line);
  // a bad cell far past the first chunk
  {
    std::ofstream f(path, std::ios::binary);
    f << text << "1,x,2\n";
  }
  ExpectThrowWith<LogFormatError>([&] { LogTable::ReadCsv(path); },
                                  ":" + std::to_string(line + 1) + ": column 2 ('a'): 'x' is not a number");
  std::remove(path.c_str());
}

// A record of 10 MB or a header of 100,000 columns is refused with its line, before it is kept.
TEST(LogTable, HugeRecordsAndHeadersRefused) {
  const std::string path = ::testing::TempDir() + "/helisim_huge_" + std::to_string(::getpid()) + ".csv";
  {
    std::ofstream f(path, std::ios::binary);
    f << "t,a\n0,1\n1," << std::string(10 << 20, '7') << "\n";
  }
  ExpectThrowWith<LogFormatError>([&] { LogTable::ReadCsv(path); }, ":3: a record longer than 1 MiB");
  {
    std::ofstream f(path, std::ios::binary);
    f << "t,a\n0,1\n1,\"" << std::string(10 << 20, '7') << "\n";  // and a quote never closed
  }
  ExpectThrowWith<LogFormatError>([&] { LogTable::ReadCsv(path); }, ":3: a record longer than 1 MiB");
  {
    std::ofstream f(path, std::ios::binary);
    for (int c = 0; c < 100000; ++c) f << (c ? ",c" : "c") << c;
    f << "\n";
  }
  ExpectThrowWith<LogFormatError>([&] { LogTable::ReadCsv(path); },
                                  ":1: 100000 columns in the header; at most 10000 are read");
  std::remove(path.c_str());
}

}  // namespace
}  // namespace helisim::logs
