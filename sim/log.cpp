#include "sim/log.h"

#include <cmath>
#include <stdexcept>

#include "common/format.h"
#include "sim/errors.h"

namespace helisim::sim {

CsvLogWriter::CsvLogWriter(const std::string& path) : path_(path) {
  // the file is created by Begin(), when the run has been set up: a run that fails before it
  // starts leaves no empty log behind
  buffer_.reserve(1 << 17);
}

CsvLogWriter::~CsvLogWriter() {
  if (file_) {
    try {
      Flush();
    } catch (...) {
    }
    std::fclose(file_);
  }
}

void CsvLogWriter::Flush() {
  if (buffer_.empty()) return;
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size())
    throw OutputError(path_ + ": write failed (disk full?)");
  buffer_.clear();
}

void CsvLogWriter::Begin(const std::vector<LogColumn>& columns) {
  if (!file_) file_ = std::fopen(path_.c_str(), "wb");
  if (!file_) throw OutputError(path_ + ": cannot open for writing");
  for (size_t i = 0; i < columns.size(); ++i) {
    if (i) buffer_ += ',';
    buffer_ += columns[i].name;
  }
  buffer_ += '\n';
}

void CsvLogWriter::Row(const std::vector<double>& values) {
  if (!file_) throw OutputError(path_ + ": row written before Begin()");
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) buffer_ += ',';
    common::AppendShortest(&buffer_, values[i]);
  }
  buffer_ += '\n';
  if (buffer_.size() > (1 << 16)) Flush();
}

void CsvLogWriter::End() {
  if (!file_) return;
  Flush();
  const bool ok = std::fflush(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || !closed) throw OutputError(path_ + ": write failed (disk full?)");
}

void MemoryLog::Begin(const std::vector<LogColumn>& columns) {
  columns_ = columns;
  data_.assign(columns.size(), {});
}

void MemoryLog::Row(const std::vector<double>& values) {
  for (size_t i = 0; i < values.size() && i < data_.size(); ++i) data_[i].push_back(values[i]);
}

bool MemoryLog::Has(const std::string& name) const {
  for (const auto& c : columns_)
    if (c.name == name) return true;
  return false;
}

const std::vector<double>& MemoryLog::Column(const std::string& name) const {
  for (size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i].name == name) return data_[i];
  throw std::out_of_range("log has no column '" + name + "'");
}

}  // namespace helisim::sim
