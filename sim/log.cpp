#include "sim/log.h"

#include <cmath>
#include <stdexcept>

#include "common/format.h"
#include "sim/errors.h"

namespace helisim::sim {

const std::vector<LogColumn>& LogColumns() {
  static const std::vector<LogColumn> cols = {
      {"t", "s", "time of the tick"},
      {"u_col", "rad", "collective pitch in force at t (applied over the interval ending at t), saturated"},
      {"u_lat", "rad", "lateral cyclic in force at t, saturated (+ rolls right)"},
      {"u_lon", "rad", "longitudinal cyclic in force at t, saturated (+ pitches nose up)"},
      {"u_ped", "rad", "tail rotor pitch command in force at t, saturated"},
      {"pos_x", "m", "true c.g. position, north (world NED)"},
      {"pos_y", "m", "true c.g. position, east (world NED)"},
      {"pos_z", "m", "true c.g. position, down (world NED; altitude = -pos_z)"},
      {"vel_x", "m/s", "true velocity over ground, north (world NED)"},
      {"vel_y", "m/s", "true velocity over ground, east (world NED)"},
      {"vel_z", "m/s", "true velocity over ground, down (world NED)"},
      {"roll", "rad", "true roll angle (ZYX Euler angles of body FRD in NED)"},
      {"pitch", "rad", "true pitch angle (+ nose up)"},
      {"yaw", "rad", "true yaw (heading) angle, (-pi, pi], 0 = north, + clockwise seen from above"},
      {"p", "rad/s", "true body roll rate (FRD)"},
      {"q", "rad/s", "true body pitch rate (FRD)"},
      {"r", "rad/s", "true body yaw rate (FRD)"},
      {"a1", "rad", "longitudinal tip-path-plane flapping (+ disc tilted aft)"},
      {"b1", "rad", "lateral tip-path-plane flapping (+ disc tilted right)"},
      {"omega_rotor", "rad/s", "main rotor speed"},
      {"wind_x", "m/s", "air-mass velocity at the vehicle, north (world NED), held over the interval ending at t"},
      {"wind_y", "m/s", "air-mass velocity at the vehicle, east (world NED)"},
      {"wind_z", "m/s", "air-mass velocity at the vehicle, down (world NED)"},
  };
  return cols;
}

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
