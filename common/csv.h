#pragma once
/// \file
/// CSV as RFC 4180 writes it, read and written in one place for every CSV the project reads or
/// writes (log.csv, events.csv, runs.csv, the campaign journal, imported and training logs).
///
/// Writing: a field is quoted when it holds a comma, a double quote, a line break, or a leading or
/// trailing space; a double quote inside is doubled. Numbers go through common/format.h.
/// Reading: fields separated by commas; a quoted field may hold commas, doubled quotes and line
/// breaks; a record ends at an unquoted line break (LF or CRLF). Unquoted fields are returned as
/// they are, unless the reader is asked to trim them (CsvOptions: the policy of the log tables).

#include <string>
#include <string_view>
#include <vector>

namespace helisim::common {

/// `s` as one CSV field (quoted where needed).
std::string CsvField(const std::string& s);
/// Appends CsvField(s).
void AppendCsvField(std::string* out, const std::string& s);

/// The fields of one record given as one line (no line break inside a quoted field; a trailing
/// '\r' or '\n' is dropped).
std::vector<std::string> SplitCsvLine(std::string_view line);

/// How lenient a CsvReader is (all off: RFC 4180 as written).
struct CsvOptions {
  /// Spaces and tabs around an unquoted field are dropped, and a quote after leading spaces still
  /// opens a quoted field (whose content is kept as it is).
  bool trim = false;
  /// Lines that are blank (spaces and tabs only) or whose first non-blank character is '#' are
  /// skipped, quotes in them included.
  bool skip_blank_and_comments = false;
};

/// Reads records one at a time from CSV text, tracking the line each record starts on.
class CsvReader {
 public:
  /// `first_line`: the line number of the text's first line (a chunk of a larger file).
  explicit CsvReader(std::string_view text, CsvOptions options = {}, int first_line = 1)
      : text_(text), options_(options), next_line_(first_line) {}
  /// The next record's fields; false at the end of the text. A quoted field left open at the end
  /// of the text ends there (unterminated() tells).
  bool Next(std::vector<std::string>* fields);
  /// 1-based line of the start of the record Next() returned last.
  int line() const { return record_line_; }
  /// The raw text of the record Next() returned last, without its line break.
  std::string_view raw() const { return raw_; }
  /// The last record ended inside an open quote.
  bool unterminated() const { return unterminated_; }
  /// Offset in the text of the start of the record Next() returned last.
  size_t record_start() const { return record_start_; }
  /// The line the reader goes on from (after the last record or skipped line).
  int next_line() const { return next_line_; }

 private:
  void SkipBlankAndComments();

  std::string_view text_;
  CsvOptions options_;
  size_t pos_ = 0;
  int next_line_ = 1;
  int record_line_ = 0;
  size_t record_start_ = 0;
  std::string_view raw_;
  bool unterminated_ = false;
};

/// Splits "a,b,c" (an option value) into trimmed items; empty items are kept as "" (the caller
/// decides whether they are an error).
std::vector<std::string> SplitList(const std::string& list);

}  // namespace helisim::common
