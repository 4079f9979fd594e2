#include "sim/log.h"

#include <cmath>
#include <stdexcept>

#include "common/format.h"
#include "sim/errors.h"

namespace helisim::sim {

CsvLogWriter::CsvLogWriter(const std::string& path) : path_(path), part_(path + ".part") {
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
  if (!file_) {
    std::remove(path_.c_str());  // a log of an earlier run must not stand beside this one's .part
    file_ = std::fopen(part_.c_str(), "wb");
    if (!file_) throw OutputError(path_ + ": cannot open for writing");
    // no stdio buffer: Flush() hands the kernel whole rows only, so the file never ends mid-row
    std::setvbuf(file_, nullptr, _IONBF, 0);
  }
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
  if (std::rename(part_.c_str(), path_.c_str()) != 0) throw OutputError(path_ + ": cannot rename " + part_);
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
