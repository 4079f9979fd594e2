#pragma once
/// \file
/// The run log: one row per control tick. Row k holds the true state at t_k and the inputs in force
/// at t_k (the ones applied over [t_{k-1}, t_k]; row 0 holds the trim inputs in force before the
/// start), so every sample taken at t_k sits beside the input that produced it.
/// Floats are written in the shortest form that reads back bit-identical (std::to_chars).

#include <cstdio>
#include <string>
#include <vector>

namespace helisim::sim {

/// A column's declaration: its name in the header, its unit and its meaning (sim/log_schema.h
/// declares log.csv's).
struct LogColumn {
  std::string name;
  std::string unit;
  std::string doc;
};

/// Receives rows as the run produces them.
class LogSink {
 public:
  virtual ~LogSink() = default;
  virtual void Begin(const std::vector<LogColumn>& columns) = 0;
  virtual void Row(const std::vector<double>& values) = 0;
  virtual void End() {}
};

/// Writes CSV (header row of names, then rows). Throws OutputError if the file cannot be written.
/// Whole or absent: the rows go to `<path>.part`, in writes of whole rows only, and End() renames it
/// to `path`; a run stopped by a signal still ends through End(), so its log ends on a whole row, and
/// a process killed outright leaves only the `.part` file, which no command reads.
class CsvLogWriter final : public LogSink {
 public:
  explicit CsvLogWriter(const std::string& path);
  ~CsvLogWriter() override;
  void Begin(const std::vector<LogColumn>& columns) override;
  void Row(const std::vector<double>& values) override;
  void End() override;

 private:
  void Flush();
  std::string path_;
  std::string part_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
};

/// Keeps every column in memory (for plots and tests).
class MemoryLog final : public LogSink {
 public:
  void Begin(const std::vector<LogColumn>& columns) override;
  void Row(const std::vector<double>& values) override;
  /// Column by name; throws std::out_of_range for an unknown name.
  const std::vector<double>& Column(const std::string& name) const;
  bool Has(const std::string& name) const;
  size_t rows() const { return data_.empty() ? 0 : data_[0].size(); }
  const std::vector<LogColumn>& columns() const { return columns_; }

 private:
  std::vector<LogColumn> columns_;
  std::vector<std::vector<double>> data_;
};

/// Fans rows out to several sinks.
class TeeLog final : public LogSink {
 public:
  void Add(LogSink* sink) { sinks_.push_back(sink); }
  bool empty() const { return sinks_.empty(); }
  void Begin(const std::vector<LogColumn>& c) override {
    for (auto* s : sinks_) s->Begin(c);
  }
  void Row(const std::vector<double>& v) override {
    for (auto* s : sinks_) s->Row(v);
  }
  void End() override {
    for (auto* s : sinks_) s->End();
  }

 private:
  std::vector<LogSink*> sinks_;
};

}  // namespace helisim::sim
