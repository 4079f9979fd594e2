#include "common/csv.h"

namespace helisim::common {

std::string CsvField(const std::string& s) {
  std::string out;
  AppendCsvField(&out, s);
  return out;
}

void AppendCsvField(std::string* out, const std::string& s) {
  const bool quote =
      s.find_first_of(",\"\n\r") != std::string::npos || (!s.empty() && (s.front() == ' ' || s.back() == ' '));
  if (!quote) {
    *out += s;
    return;
  }
  *out += '"';
  for (char ch : s) {
    if (ch == '"') *out += '"';
    *out += ch;
  }
  *out += '"';
}

std::vector<std::string> SplitCsvLine(std::string_view line) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  std::vector<std::string> fields;
  CsvReader reader(line);
  if (!reader.Next(&fields)) fields.assign(1, "");
  return fields;
}

void CsvReader::SkipBlankAndComments() {
  while (pos_ < text_.size()) {
    size_t i = pos_;
    while (i < text_.size() && (text_[i] == ' ' || text_[i] == '\t')) ++i;
    const bool blank = i == text_.size() || text_[i] == '\n' || text_[i] == '\r';
    if (!blank && text_[i] != '#') return;
    const size_t eol = text_.find('\n', i);
    pos_ = eol == std::string_view::npos ? text_.size() : eol + 1;
    ++next_line_;
  }
}

bool CsvReader::Next(std::vector<std::string>* fields) {
  fields->clear();
  unterminated_ = false;
  if (options_.skip_blank_and_comments) SkipBlankAndComments();
  if (pos_ >= text_.size()) return false;
  record_line_ = next_line_;
  const size_t start = record_start_ = pos_;
  std::string cur;
  bool quoted = false;      // inside a quoted field
  bool was_quoted = false;  // the current field started with a quote
  size_t kept = 0;          // trim: characters of cur that stay (the quoted part, or up to the last non-blank)
  auto is_blank = [](char c) { return c == ' ' || c == '\t'; };
  auto end_field = [&] {
    if (options_.trim) cur.resize(kept);
    fields->push_back(std::move(cur));
    cur.clear();
    was_quoted = false;
    kept = 0;
  };
  size_t end = text_.size();
  while (pos_ < text_.size()) {
    const char ch = text_[pos_];
    if (quoted) {
      if (ch == '"') {
        if (pos_ + 1 < text_.size() && text_[pos_ + 1] == '"') {
          cur += '"';
          pos_ += 2;
          continue;
        }
        quoted = false;
        kept = cur.size();
        ++pos_;
        continue;
      }
      if (ch == '\n') ++next_line_;
      cur += ch;
      ++pos_;
      continue;
    }
    if (ch == '"' && cur.empty() && !was_quoted) {
      quoted = was_quoted = true;
      ++pos_;
      continue;
    }
    if (ch == ',') {
      end_field();
      ++pos_;
      continue;
    }
    if (ch == '\n' || ch == '\r') {
      end = pos_;
      if (ch == '\r' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '\n') ++pos_;
      ++pos_;
      ++next_line_;
      break;
    }
    if (options_.trim && is_blank(ch) && cur.empty() && !was_quoted) {
      ++pos_;  // a leading blank
      continue;
    }
    cur += ch;
    if (options_.trim && !is_blank(ch)) kept = cur.size();
    ++pos_;
  }
  unterminated_ = quoted;
  if (unterminated_) kept = cur.size();
  end_field();
  raw_ = text_.substr(start, end - start);
  return true;
}

std::vector<std::string> SplitList(const std::string& list) {
  std::vector<std::string> out;
  size_t start = 0;
  for (;;) {
    const size_t comma = list.find(',', start);
    std::string item = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    size_t a = 0, b = item.size();
    while (a < b && (item[a] == ' ' || item[a] == '\t')) ++a;
    while (b > a && (item[b - 1] == ' ' || item[b - 1] == '\t' || item[b - 1] == '\r')) --b;
    out.push_back(item.substr(a, b - a));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace helisim::common
