#include "logs/log_table.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "common/csv.h"
#include "common/format.h"
#include "logs/errors.h"

namespace helisim::logs {
namespace {

std::string Where(const std::string& origin, int line) { return origin + ":" + std::to_string(line); }

}  // namespace

std::vector<std::string> SplitNames(const std::string& list) {
  std::vector<std::string> out = common::SplitList(list);
  for (const auto& s : out)
    if (s.empty()) throw OptionError("empty name in the list '" + list + "'");
  return out;
}

// Parses records as they come, chunk by chunk: a file is never held whole in memory, only its
// numbers (8 bytes per cell) and a chunk of text.
class LogTable::Parser {
 public:
  Parser(LogTable* t, const std::string& origin) : t_(t), origin_(origin) { t_->origin_ = origin; }

  // Parses the complete records of `text` (whose first line is line `first_line`); returns the
  // offset where an incomplete record starts (a quoted field still open at the end of the text,
  // unless `last`), text.size() when all were complete. *next_line: the line of the first byte not
  // consumed (the incomplete record's, or the one after the last record).
  size_t Feed(std::string_view text, int first_line, bool last, int* next_line) {
    common::CsvReader reader(text, {/*trim=*/true, /*skip_blank_and_comments=*/true}, first_line);
    while (reader.Next(&fields_)) {
      const int line_no = reader.line();
      if (reader.unterminated()) {
        if (!last) {
          *next_line = line_no;
          return reader.record_start();
        }
        throw LogFormatError(Where(origin_, line_no) + ": a quoted field is not closed");
      }
      if (reader.raw().size() > kMaxRecordBytes) TooLong(line_no);
      Record(line_no);
    }
    *next_line = reader.next_line();
    return text.size();
  }

  void TooLong(int line_no) const {
    throw LogFormatError(Where(origin_, line_no) + ": a record longer than " + std::to_string(kMaxRecordBytes >> 20) +
                         " MiB (is this a CSV log?)");
  }

  void Finish() {
    if (!have_header_) throw LogFormatError(origin_ + ": empty log (no header row)");
    t_->rows_ = static_cast<Eigen::Index>(t_->lines_.size());
  }

 private:
  void Record(int line_no) {
    if (!have_header_) {
      if (fields_.size() > kMaxColumns)
        throw LogFormatError(Where(origin_, line_no) + ": " + std::to_string(fields_.size()) +
                             " columns in the header; at most " + std::to_string(kMaxColumns) + " are read");
      std::vector<std::string> sorted = fields_;
      std::sort(sorted.begin(), sorted.end());
      for (std::size_t c = 0; c < fields_.size(); ++c) {
        if (fields_[c].empty())
          throw LogFormatError(Where(origin_, line_no) + ": header column " + std::to_string(c + 1) + " has no name");
      }
      if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
        for (std::size_t c = 0; c < fields_.size(); ++c)
          for (std::size_t b = 0; b < c; ++b)
            if (fields_[b] == fields_[c])
              throw LogFormatError(Where(origin_, line_no) + ": column name '" + fields_[c] +
                                   "' appears twice (columns " + std::to_string(b + 1) + " and " +
                                   std::to_string(c + 1) + ")");
      }
      t_->names_ = fields_;
      t_->data_.assign(fields_.size(), {});
      have_header_ = true;
      return;
    }
    if (fields_.size() != t_->names_.size()) {
      throw LogFormatError(Where(origin_, line_no) + ": " + std::to_string(fields_.size()) +
                           " fields, the header has " + std::to_string(t_->names_.size()));
    }
    for (std::size_t c = 0; c < fields_.size(); ++c) {
      double v = std::nan("");
      if (!fields_[c].empty()) {
        const char* s = fields_[c].c_str();
        char* end = nullptr;
        errno = 0;
        v = std::strtod(s, &end);
        if (end == s || *end != '\0') {
          throw LogFormatError(Where(origin_, line_no) + ": column " + std::to_string(c + 1) + " ('" + t_->names_[c] +
                               "'): '" + fields_[c] + "' is not a number");
        }
      }
      t_->data_[c].push_back(v);
    }
    t_->lines_.push_back(line_no);
  }

  LogTable* t_;
  std::string origin_;
  std::vector<std::string> fields_;
  bool have_header_ = false;
};

LogTable LogTable::ReadCsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LogFormatError(path + ": cannot open the log file");
  LogTable t;
  Parser parser(&t, path);
  constexpr std::size_t kChunk = 1 << 22;
  std::string buf;
  int line = 1;
  for (;;) {
    const std::size_t had = buf.size();
    buf.resize(had + kChunk);
    in.read(buf.data() + had, static_cast<std::streamsize>(kChunk));
    buf.resize(had + static_cast<std::size_t>(in.gcount()));
    if (in.bad()) throw LogFormatError(path + ": read error");
    const bool last = in.eof();
    // complete lines only (the rest waits for the next chunk); a record whose quoted field spans
    // the cut is handed back by Feed
    const std::size_t nl = last ? buf.size() : buf.rfind('\n');
    if (nl == std::string::npos) {
      if (buf.size() > kMaxRecordBytes) parser.TooLong(line);
      continue;
    }
    const std::size_t cut = last ? buf.size() : nl + 1;
    int next_line = -1;
    const std::size_t used = parser.Feed(std::string_view(buf).substr(0, cut), line, last, &next_line);
    if (last) break;
    if (cut - used > kMaxRecordBytes) parser.TooLong(next_line);
    line = next_line;
    buf.erase(0, used);
  }
  parser.Finish();
  return t;
}

LogTable LogTable::ParseCsv(const std::string& text, const std::string& origin) {
  LogTable t;
  Parser parser(&t, origin);
  int next_line = -1;
  parser.Feed(text, 1, /*last=*/true, &next_line);
  parser.Finish();
  return t;
}

bool LogTable::Has(const std::string& name) const {
  for (const auto& n : names_)
    if (n == name) return true;
  return false;
}

int LogTable::ColumnIndex(const std::string& name) const {
  for (std::size_t c = 0; c < names_.size(); ++c)
    if (names_[c] == name) return static_cast<int>(c);
  std::string list;
  for (std::size_t c = 0; c < names_.size(); ++c) list += (c ? ", " : "") + names_[c];
  throw MissingColumnError(origin_ + ": no column '" + name + "'; available columns: " + list);
}

RowRange LogTable::SelectTime(std::optional<double> from_s, std::optional<double> to_s) const {
  const int ct = ColumnIndex("t");
  if (from_s && to_s && *from_s > *to_s)
    throw OptionError(origin_ + ": --from " + std::to_string(*from_s) + " is after --to " + std::to_string(*to_s));
  const auto& t = data_[ct];
  RowRange r{rows_, rows_};
  Eigen::Index first = -1, last = -1;
  for (Eigen::Index i = 0; i < rows_; ++i) {
    const double v = t[static_cast<std::size_t>(i)];
    if (!std::isfinite(v))
      throw NonFiniteError(Where(origin_, LineOf(i)) + ": column " + std::to_string(ct + 1) + " ('t') is not finite");
    const bool in = (!from_s || v >= *from_s) && (!to_s || v <= *to_s);
    if (in) {
      if (first < 0) first = i;
      if (last >= 0 && last != i - 1)
        throw NonUniformTimeError(Where(origin_, LineOf(i)) +
                                  ": time is not increasing (the selected range is not contiguous)");
      last = i;
    }
  }
  if (first < 0) {
    std::ostringstream os;
    os << origin_ << ": no rows with t in [" << (from_s ? std::to_string(*from_s) : "-inf") << ", "
       << (to_s ? std::to_string(*to_s) : "inf") << "]";
    if (rows_ > 0) os << "; the log spans t = " << t.front() << " .. " << t.back() << " s";
    throw InputError(os.str());
  }
  r.begin = first;
  r.end = last + 1;
  return r;
}

double LogTable::CheckUniformTime(const RowRange& range, double rel_tol) const {
  const int ct = ColumnIndex("t");
  const auto& t = data_[ct];
  if (range.size() < 2)
    throw TooFewRowsError(origin_ + ": " + std::to_string(range.size()) + " selected rows; need at least 2");
  // reference step: the median step (robust to the gap being reported)
  std::vector<double> steps;
  steps.reserve(static_cast<std::size_t>(range.size() - 1));
  for (Eigen::Index i = range.begin + 1; i < range.end; ++i)
    steps.push_back(t[static_cast<std::size_t>(i)] - t[static_cast<std::size_t>(i - 1)]);
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const double dt = steps[steps.size() / 2];
  if (!(dt > 0.0))
    throw NonUniformTimeError(Where(origin_, LineOf(range.begin)) + ": time column 't' does not increase");
  for (Eigen::Index i = range.begin + 1; i < range.end; ++i) {
    const double step = t[static_cast<std::size_t>(i)] - t[static_cast<std::size_t>(i - 1)];
    if (!std::isfinite(step) || std::abs(step - dt) > rel_tol * dt) {
      auto num = [](double v) { return common::FormatSignificant(v, 9); };
      throw NonUniformTimeError(Where(origin_, LineOf(i)) + ": time column 't' is not uniform: step " + num(step) +
                                " s from t = " + num(t[static_cast<std::size_t>(i - 1)]) + " s, median step " +
                                num(dt) + " s (tolerance " + num(rel_tol * 100) +
                                "%); hint: resample the log to a uniform rate or select a gap-free range with "
                                "--from/--to");
    }
  }
  // the mean step is more precise than any single step of rounded time stamps
  return (t[static_cast<std::size_t>(range.end - 1)] - t[static_cast<std::size_t>(range.begin)]) /
         static_cast<double>(range.size() - 1);
}

Eigen::MatrixXd LogTable::Columns(const std::vector<std::string>& names, const RowRange& range) const {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(names.size()), range.size());
  for (std::size_t k = 0; k < names.size(); ++k) {
    const int c = ColumnIndex(names[k]);
    const auto& col = data_[static_cast<std::size_t>(c)];
    for (Eigen::Index i = range.begin; i < range.end; ++i) {
      const double v = col[static_cast<std::size_t>(i)];
      if (!std::isfinite(v)) {
        throw NonFiniteError(Where(origin_, LineOf(i)) + ": column " + std::to_string(c + 1) + " ('" + names[k] +
                             "') is " + (std::isnan(v) ? "NaN or empty" : "infinite") +
                             " in a used row; hint: clean the log or select a range without it (--from/--to)");
      }
      out(static_cast<Eigen::Index>(k), i - range.begin) = v;
    }
  }
  return out;
}

}  // namespace helisim::logs
