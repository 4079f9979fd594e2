#include "campaign/export.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "campaign/hdf5_api.h"
#include "campaign/runner.h"
#include "common/controls.h"
#include "common/csv.h"
#include "common/format.h"
#include "common/module.h"
#include "sensors/measurement.h"
#include "sim/errors.h"
#include "sim/log_schema.h"

namespace fs = std::filesystem;

namespace helisim::campaign {
namespace {

std::vector<std::string> SensorNames() {
  std::vector<std::string> v;
  for (int i = 0; i < sensors::kNumChannels; ++i) v.push_back(sensors::ChannelName(static_cast<sensors::Channel>(i)));
  return v;
}

std::vector<std::string> SensorUnits() {
  std::vector<std::string> v;
  for (int i = 0; i < sensors::kNumChannels; ++i) v.push_back(sensors::ChannelUnit(static_cast<sensors::Channel>(i)));
  return v;
}

}  // namespace

std::vector<std::string> TrainingColumns(const std::vector<sim::LogColumn>& log_columns, bool residuals) {
  std::vector<std::string> cols = {sim::logcol::kTime};
  for (const char* u : common::kControlNames) cols.push_back(u);
  for (const auto& s : SensorNames()) cols.push_back(s);
  for (const auto& c : log_columns)
    if (c.name.size() > 4 && c.name.compare(c.name.size() - 4, 4, "_new") == 0) cols.push_back(c.name);
  for (const auto& s : SensorNames()) cols.push_back("label_" + s);
  if (residuals)
    for (const auto& c : log_columns)
      if (c.name.rfind("res_", 0) == 0) cols.push_back(c.name);
  return cols;
}

TrainingCsvWriter::TrainingCsvWriter(const std::string& path, bool residuals) : path_(path), residuals_(residuals) {}

TrainingCsvWriter::~TrainingCsvWriter() {
  if (file_) {
    std::fclose(file_);
    std::remove((path_ + ".part").c_str());
  }
}

void TrainingCsvWriter::Begin(const std::vector<sim::LogColumn>& columns) {
  file_ = std::fopen((path_ + ".part").c_str(), "wb");
  if (!file_) throw sim::OutputError(path_ + ".part: cannot write");
  std::map<std::string, int> index;
  for (size_t i = 0; i < columns.size(); ++i) index[columns[i].name] = static_cast<int>(i);
  const std::vector<std::string> out = TrainingColumns(columns, residuals_);
  std::string header;
  for (const auto& name : out) {
    if (!header.empty()) header += ',';
    common::AppendCsvField(&header, name);
    // labels come from fault_<channel> (present only for faulty channels; 0 elsewhere)
    const auto label = name.rfind("label_", 0) == 0 ? sensors::ParseChannel(name.substr(6)) : std::nullopt;
    const std::string src = label ? sim::logcol::Fault(*label) : name;
    const auto it = index.find(src);
    source_.push_back(it == index.end() ? -1 : it->second);
  }
  header += "\n";
  std::fwrite(header.data(), 1, header.size(), file_);
}

void TrainingCsvWriter::Row(const std::vector<double>& values) {
  for (size_t i = 0; i < source_.size(); ++i) {
    if (i) buffer_ += ',';
    if (source_[i] < 0)
      buffer_ += '0';
    else
      common::AppendShortest(&buffer_, values[static_cast<size_t>(source_[i])]);
  }
  buffer_ += '\n';
  if (buffer_.size() > (1 << 16)) {
    if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size())
      throw sim::OutputError(path_ + ": write failed");
    buffer_.clear();
  }
}

void TrainingCsvWriter::End() {
  if (!file_) return;
  if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size())
    throw sim::OutputError(path_ + ": write failed");
  buffer_.clear();
  if (std::fflush(file_) != 0) throw sim::OutputError(path_ + ": write failed");
}

void TrainingCsvWriter::Commit() {
  if (!file_) return;
  End();
  std::fclose(file_);
  file_ = nullptr;
  std::error_code ec;
  fs::rename(path_ + ".part", path_, ec);
  if (ec) throw sim::OutputError(path_ + ": cannot rename: " + ec.message());
}

void TrainingCsvWriter::Discard() {
  if (!file_) return;
  std::fclose(file_);
  file_ = nullptr;
  std::remove((path_ + ".part").c_str());
}

namespace {

// the HDF5 calls go through the lazily loaded module (campaign/hdf5_api.h)
struct H5File {
  int64_t id = -1;
  ~H5File() {
    if (id >= 0) Hdf5().close_file(id);
  }
};

template <class T>
void Write1(int64_t file, const char* name, H5Type type, const std::vector<T>& v) {
  Hdf5().write_1d(file, name, type, v.data(), v.size());
}

// The text of a run's training CSV, read whole (records through common::CsvReader); false if the
// run has no file.
bool ReadRunCsv(const std::string& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  *text = ss.str();
  return true;
}

std::string RunCsv(const std::string& dir, long run) {
  char name[64];
  std::snprintf(name, sizeof(name), "/runs/run_%06ld.csv", run);
  return dir + name;
}

}  // namespace

std::string BuildTrainingHdf5(const Campaign& c, const std::string& out_dir, const std::string& tdir) {
  // runs.csv (metadata) and the first pass over the run files: samples and columns
  std::vector<RunRecord> meta;
  {
    std::ifstream in(out_dir + "/runs.csv");
    if (!in) throw sim::OutputError(out_dir + "/runs.csv: cannot open");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line))
      if (!line.empty()) meta.push_back(ParseRunRow(c, line));
  }
  const uint64_t R = meta.size();
  uint64_t S = 0;
  std::vector<std::string> header;
  double dt = 0.0;
  std::string text;
  std::vector<std::string> fields;
  for (const auto& m : meta) {
    if (!ReadRunCsv(RunCsv(tdir, m.run), &text)) continue;
    common::CsvReader reader(text);
    if (!reader.Next(&fields)) fields.assign(1, "");
    if (header.empty()) header = fields;
    uint64_t n = 0;
    while (reader.Next(&fields)) {
      if (n == 1 && dt == 0.0) dt = std::stod(fields[0]);
      ++n;
    }
    S = std::max(S, n);
  }
  std::vector<int> in_idx, sens_idx, fresh_idx, label_idx, res_idx;
  std::vector<std::string> fresh_names, res_names;
  for (size_t i = 0; i < header.size(); ++i) {
    const std::string& h = header[i];
    if (common::ControlIndex(h))
      in_idx.push_back(static_cast<int>(i));
    else if (h.rfind("label_", 0) == 0)
      label_idx.push_back(static_cast<int>(i));
    else if (h.rfind("res_", 0) == 0) {
      res_idx.push_back(static_cast<int>(i));
      res_names.push_back(h.substr(4));
    } else if (h.size() > 4 && h.compare(h.size() - 4, 4, "_new") == 0) {
      fresh_idx.push_back(static_cast<int>(i));
      fresh_names.push_back(h);
    } else if (h != "t") {
      sens_idx.push_back(static_cast<int>(i));
    }
  }
  const uint64_t C = sens_idx.size(), G = fresh_idx.size(), Q = res_idx.size(), U = in_idx.size();

  const std::string path = tdir + "/training.h5";
  const std::string tmp = path + ".part";
  H5File f;
  const Hdf5Api& h5 = Hdf5();
  f.id = h5.create_file(tmp);
  h5.attr_string(f.id, "campaign", c.name);
  h5.attr_double(f.id, "format_version", 1.0);
  h5.attr_double(f.id, "control_rate", dt > 0 ? 1.0 / dt : 0.0);
  {
    std::vector<double> t(S);
    for (uint64_t k = 0; k < S; ++k) t[k] = static_cast<double>(k) * dt;
    Write1(f.id, "time", H5Type::kNativeF64, t);
  }
  std::vector<std::string> in_names, sens_names, sens_units;
  for (int i : in_idx) in_names.push_back(header[static_cast<size_t>(i)]);
  const auto all_names = SensorNames();
  const auto all_units = SensorUnits();
  for (int i : sens_idx) {
    sens_names.push_back(header[static_cast<size_t>(i)]);
    std::string unit = "-";
    for (size_t k = 0; k < all_names.size(); ++k)
      if (all_names[k] == sens_names.back()) unit = all_units[k];
    sens_units.push_back(unit);
  }
  h5.write_strings(f.id, "input_names", in_names);
  h5.write_strings(f.id, "input_units", std::vector<std::string>(in_names.size(), "rad"));
  h5.write_strings(f.id, "sensor_names", sens_names);
  h5.write_strings(f.id, "sensor_units", sens_units);
  h5.write_strings(f.id, "fresh_names", fresh_names);
  h5.write_strings(f.id, "residual_names", res_names);
  {
    std::vector<long long> run;
    std::vector<unsigned long long> seed;
    std::vector<double> det;
    std::vector<std::string> method, cas, ch, status;
    for (const auto& m : meta) {
      run.push_back(m.run);
      seed.push_back(m.seed);
      det.push_back(m.detection_time_s);
      method.push_back(m.method);
      cas.push_back(m.fault_case);
      ch.push_back(m.fault_channel);
      status.push_back(m.status);
    }
    Write1(f.id, "run", H5Type::kNativeI64, run);
    Write1(f.id, "seed", H5Type::kNativeU64, seed);
    Write1(f.id, "detection_time_s", H5Type::kNativeF64, det);
    h5.write_strings(f.id, "method", method);
    h5.write_strings(f.id, "case", cas);
    h5.write_strings(f.id, "fault_channel", ch);
    h5.write_strings(f.id, "status", status);
  }
  const int64_t d_in = h5.create_dataset(f.id, "inputs", H5Type::kFileF64, {R, S, U}, true);
  const int64_t d_s = h5.create_dataset(f.id, "sensors", H5Type::kFileF64, {R, S, C}, true);
  const int64_t d_f = h5.create_dataset(f.id, "fresh", H5Type::kFileU8, {R, S, G}, true);
  const int64_t d_l = h5.create_dataset(f.id, "labels", H5Type::kFileU8, {R, S, C}, true);
  const int64_t d_m = h5.create_dataset(f.id, "mask", H5Type::kFileU8, {R, S}, true);
  const int64_t d_r = Q > 0 ? h5.create_dataset(f.id, "residuals", H5Type::kFileF64, {R, S, Q}, true) : -1;
  h5.attr_string(d_s, "units", "see sensor_units");
  h5.attr_string(d_l, "meaning", "1 where a fault is active on the channel (sensor_names order)");
  h5.attr_string(d_m, "meaning", "1 where the sample exists; 0 after a run ended early or for a run without data");

  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> vin(S * U), vs(S * C), vr(S * Q);
  std::vector<uint8_t> vf(S * G), vl(S * C), vm(S);
  for (uint64_t r = 0; r < R; ++r) {
    std::fill(vin.begin(), vin.end(), nan);
    std::fill(vs.begin(), vs.end(), nan);
    std::fill(vr.begin(), vr.end(), nan);
    std::fill(vf.begin(), vf.end(), 0);
    std::fill(vl.begin(), vl.end(), 0);
    std::fill(vm.begin(), vm.end(), 0);
    if (ReadRunCsv(RunCsv(tdir, meta[r].run), &text)) {
      common::CsvReader reader(text);
      if (!reader.Next(&fields)) fields.assign(1, "");
      if (fields != header)
        throw sim::OutputError(RunCsv(tdir, meta[r].run) + ": its columns differ from the other runs'");
      uint64_t k = 0;
      std::vector<double> row(header.size());
      while (k < S && reader.Next(&fields)) {
        for (size_t j = 0; j < header.size(); ++j)
          row[j] = j < fields.size() ? std::strtod(fields[j].c_str(), nullptr) : 0.0;
        for (uint64_t j = 0; j < U; ++j) vin[k * U + j] = row[static_cast<size_t>(in_idx[j])];
        for (uint64_t j = 0; j < C; ++j) {
          vs[k * C + j] = row[static_cast<size_t>(sens_idx[j])];
          vl[k * C + j] = static_cast<uint8_t>(row[static_cast<size_t>(label_idx[j])] != 0.0);
        }
        for (uint64_t j = 0; j < G; ++j)
          vf[k * G + j] = static_cast<uint8_t>(row[static_cast<size_t>(fresh_idx[j])] != 0.0);
        for (uint64_t j = 0; j < Q; ++j) vr[k * Q + j] = row[static_cast<size_t>(res_idx[j])];
        vm[k] = 1;
        ++k;
      }
    }
    h5.write_slab(d_in, H5Type::kNativeF64, r, {R, S, U}, vin.data());
    h5.write_slab(d_s, H5Type::kNativeF64, r, {R, S, C}, vs.data());
    h5.write_slab(d_f, H5Type::kNativeU8, r, {R, S, G}, vf.data());
    h5.write_slab(d_l, H5Type::kNativeU8, r, {R, S, C}, vl.data());
    h5.write_slab(d_m, H5Type::kNativeU8, r, {R, S}, vm.data());
    if (d_r >= 0) h5.write_slab(d_r, H5Type::kNativeF64, r, {R, S, Q}, vr.data());
  }
  for (int64_t d : {d_in, d_s, d_f, d_l, d_m, d_r})
    if (d >= 0) h5.close_dataset(d);
  h5.close_file(f.id);
  f.id = -1;
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw sim::OutputError(path + ": cannot rename: " + ec.message());
  return path;
}

const Hdf5Api& Hdf5() {
  using ApiFn = const Hdf5Api* (*)();
  static const Hdf5Api* api = reinterpret_cast<ApiFn>(common::ModuleSymbol("hdf5", "helisim_hdf5_api"))();
  return *api;
}

}  // namespace helisim::campaign
