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

LogTable LogTable::ReadCsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LogFormatError(path + ": cannot open the log file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ParseCsv(ss.str(), path);
}

LogTable LogTable::ParseCsv(const std::string& text, const std::string& origin) {
  LogTable t;
  t.origin_ = origin;
  common::CsvReader reader(text, {/*trim=*/true, /*skip_blank_and_comments=*/true});
  std::vector<std::string> fields;
  bool have_header = false;
  while (reader.Next(&fields)) {
    const int line_no = reader.line();
    if (reader.unterminated()) throw LogFormatError(Where(origin, line_no) + ": a quoted field is not closed");
    if (!have_header) {
      for (std::size_t c = 0; c < fields.size(); ++c) {
        if (fields[c].empty())
          throw LogFormatError(Where(origin, line_no) + ": header column " + std::to_string(c + 1) + " has no name");
        for (std::size_t b = 0; b < c; ++b)
          if (fields[b] == fields[c])
            throw LogFormatError(Where(origin, line_no) + ": column name '" + fields[c] + "' appears twice (columns " +
                                 std::to_string(b + 1) + " and " + std::to_string(c + 1) + ")");
      }
      t.names_ = fields;
      t.data_.assign(fields.size(), {});
      have_header = true;
      continue;
    }
    if (fields.size() != t.names_.size()) {
      throw LogFormatError(Where(origin, line_no) + ": " + std::to_string(fields.size()) + " fields, the header has " +
                           std::to_string(t.names_.size()));
    }
    for (std::size_t c = 0; c < fields.size(); ++c) {
      double v = std::nan("");
      if (!fields[c].empty()) {
        const char* s = fields[c].c_str();
        char* end = nullptr;
        errno = 0;
        v = std::strtod(s, &end);
        if (end == s || *end != '\0') {
          throw LogFormatError(Where(origin, line_no) + ": column " + std::to_string(c + 1) + " ('" + t.names_[c] +
                               "'): '" + fields[c] + "' is not a number");
        }
      }
      t.data_[c].push_back(v);
    }
    t.lines_.push_back(line_no);
  }
  if (!have_header) throw LogFormatError(origin + ": empty log (no header row)");
  t.rows_ = static_cast<Eigen::Index>(t.lines_.size());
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
