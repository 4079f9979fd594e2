#pragma once
/// \file
/// CSV logs: a header row of column names, then numeric rows. Columns are fetched by name; every
/// error names the file, the line and the column. Used rows are checked for NaN/Inf (an empty cell
/// reads as NaN); the time column `t` is checked for uniform sampling; rows are selected by time.
///
/// Format: CSV as common/csv.h reads it (RFC 4180: a field may be quoted, with commas, doubled
/// quotes and line breaks inside; LF or CRLF line ends), with the log tables' policy: spaces around
/// unquoted fields ignored, blank lines and lines starting with '#' skipped. Cells are parsed with strtod (so "nan" and
/// "inf" are read and reported later, only if used); any other non-numeric cell is an error at once.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace helisim::logs {

/// Half-open range of data rows [begin, end) (0-based data rows, header excluded).
struct RowRange {
  Eigen::Index begin = 0;
  Eigen::Index end = 0;
  Eigen::Index size() const { return end - begin; }
};

class LogTable {
 public:
  /// A record longer than this, or a header of more columns, is refused with its line (a file that
  /// is not a CSV log, or a corrupt one), before it can take the memory of a log.
  static constexpr std::size_t kMaxRecordBytes = std::size_t{1} << 20;
  static constexpr std::size_t kMaxColumns = 10000;

  /// Reads and parses a CSV file, a chunk at a time (the memory it takes is the numbers', not the
  /// text's). Throws LogFormatError (cannot open, bad header, wrong field count, non-numeric cell,
  /// a record or header beyond the limits below: with file:line and column).
  static LogTable ReadCsv(const std::string& path);
  /// Parses CSV text; `origin` names it in error messages.
  static LogTable ParseCsv(const std::string& text, const std::string& origin);

  const std::string& origin() const { return origin_; }
  const std::vector<std::string>& names() const { return names_; }
  Eigen::Index rows() const { return rows_; }
  bool Has(const std::string& name) const;
  /// Index of a column; throws MissingColumnError listing the available columns.
  int ColumnIndex(const std::string& name) const;
  /// File line (1-based) of data row `row`.
  int LineOf(Eigen::Index row) const { return lines_.at(static_cast<std::size_t>(row)); }

  /// Rows whose time t (column "t", s) lies in [from_s, to_s] (either bound optional). Throws
  /// MissingColumnError without `t`, NonFiniteError for a NaN time, InputError for an empty selection
  /// or from > to.
  RowRange SelectTime(std::optional<double> from_s, std::optional<double> to_s) const;

  /// Checks that t is uniformly sampled over `range`: every step within rel_tol of the median step,
  /// which must be > 0. Returns the mean step (t_last - t_first) / (N - 1) (s). Throws
  /// NonUniformTimeError naming the first offending line, TooFewRowsError for fewer than 2 rows.
  double CheckUniformTime(const RowRange& range, double rel_tol = 1e-3) const;

  /// The named columns over `range` as a (names.size() x range.size()) matrix (samples as columns).
  /// Throws MissingColumnError, and NonFiniteError naming file:line and column for NaN/Inf/empty.
  Eigen::MatrixXd Columns(const std::vector<std::string>& names, const RowRange& range) const;

 private:
  class Parser;
  std::string origin_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> data_;  // data_[column][row]
  std::vector<int> lines_;                 // file line of each data row
  Eigen::Index rows_ = 0;
};

/// Splits "a,b,c" into names (common::SplitList: trimmed; empty items are an OptionError).
std::vector<std::string> SplitNames(const std::string& list);

}  // namespace helisim::logs
