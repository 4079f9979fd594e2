#include "campaign/export.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <hdf5.h>

#include "campaign/runner.h"
#include "common/controls.h"
#include "common/csv.h"
#include "common/format.h"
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

struct H5File {
  hid_t id = -1;
  ~H5File() {
    if (id >= 0) H5Fclose(id);
  }
};

void Check(herr_t e, const std::string& what) {
  if (e < 0) throw sim::OutputError("HDF5: " + what);
}

hid_t Create(hid_t file, const char* name, hid_t type, const std::vector<hsize_t>& dims, bool chunk) {
  hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  bool positive = true;
  for (hsize_t d : dims) positive = positive && d > 0;
  if (chunk && positive) {
    std::vector<hsize_t> c = dims;
    c[0] = 1;
    H5Pset_chunk(plist, static_cast<int>(c.size()), c.data());
    H5Pset_deflate(plist, 1);
  }
  hid_t ds = H5Dcreate2(file, name, type, space, H5P_DEFAULT, plist, H5P_DEFAULT);
  H5Pclose(plist);
  H5Sclose(space);
  if (ds < 0) throw sim::OutputError(std::string("HDF5: cannot create dataset ") + name);
  return ds;
}

void WriteStrings(hid_t file, const char* name, const std::vector<std::string>& v) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  hid_t ds = Create(file, name, type, {static_cast<hsize_t>(v.size())}, false);
  std::vector<const char*> p;
  for (const auto& s : v) p.push_back(s.c_str());
  if (!v.empty()) Check(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()), name);
  H5Dclose(ds);
  H5Tclose(type);
}

template <class T>
void Write1(hid_t file, const char* name, hid_t type, const std::vector<T>& v) {
  hid_t ds = Create(file, name, type, {static_cast<hsize_t>(v.size())}, false);
  if (!v.empty()) Check(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), name);
  H5Dclose(ds);
}

/// Writes slab [run, :, :] of a 3-D (or 2-D) dataset.
void WriteSlab(hid_t ds, hid_t type, hsize_t run, const std::vector<hsize_t>& dims, const void* data) {
  hid_t space = H5Dget_space(ds);
  std::vector<hsize_t> start(dims.size(), 0), count = dims;
  start[0] = run;
  count[0] = 1;
  H5Sselect_hyperslab(space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  hid_t mem = H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr);
  const herr_t e = H5Dwrite(ds, type, mem, space, H5P_DEFAULT, data);
  H5Sclose(mem);
  H5Sclose(space);
  Check(e, "write");
}

void AttrString(hid_t obj, const char* name, const std::string& value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, value.c_str());
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
}

void AttrDouble(hid_t obj, const char* name, double value) {
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_DOUBLE, &value);
  H5Aclose(a);
  H5Sclose(space);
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
  const hsize_t R = meta.size();
  hsize_t S = 0;
  std::vector<std::string> header;
  double dt = 0.0;
  std::string text;
  std::vector<std::string> fields;
  for (const auto& m : meta) {
    if (!ReadRunCsv(RunCsv(tdir, m.run), &text)) continue;
    common::CsvReader reader(text);
    if (!reader.Next(&fields)) fields.assign(1, "");
    if (header.empty()) header = fields;
    hsize_t n = 0;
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
  const hsize_t C = sens_idx.size(), G = fresh_idx.size(), Q = res_idx.size(), U = in_idx.size();

  const std::string path = tdir + "/training.h5";
  const std::string tmp = path + ".part";
  H5File f;
  f.id = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f.id < 0) throw sim::OutputError(tmp + ": cannot create the HDF5 file");
  AttrString(f.id, "campaign", c.name);
  AttrDouble(f.id, "format_version", 1.0);
  AttrDouble(f.id, "control_rate", dt > 0 ? 1.0 / dt : 0.0);
  {
    std::vector<double> t(S);
    for (hsize_t k = 0; k < S; ++k) t[k] = static_cast<double>(k) * dt;
    Write1(f.id, "time", H5T_NATIVE_DOUBLE, t);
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
  WriteStrings(f.id, "input_names", in_names);
  WriteStrings(f.id, "input_units", std::vector<std::string>(in_names.size(), "rad"));
  WriteStrings(f.id, "sensor_names", sens_names);
  WriteStrings(f.id, "sensor_units", sens_units);
  WriteStrings(f.id, "fresh_names", fresh_names);
  WriteStrings(f.id, "residual_names", res_names);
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
    Write1(f.id, "run", H5T_NATIVE_LLONG, run);
    Write1(f.id, "seed", H5T_NATIVE_ULLONG, seed);
    Write1(f.id, "detection_time_s", H5T_NATIVE_DOUBLE, det);
    WriteStrings(f.id, "method", method);
    WriteStrings(f.id, "case", cas);
    WriteStrings(f.id, "fault_channel", ch);
    WriteStrings(f.id, "status", status);
  }
  hid_t d_in = Create(f.id, "inputs", H5T_IEEE_F64LE, {R, S, U}, true);
  hid_t d_s = Create(f.id, "sensors", H5T_IEEE_F64LE, {R, S, C}, true);
  hid_t d_f = Create(f.id, "fresh", H5T_STD_U8LE, {R, S, G}, true);
  hid_t d_l = Create(f.id, "labels", H5T_STD_U8LE, {R, S, C}, true);
  hid_t d_m = Create(f.id, "mask", H5T_STD_U8LE, {R, S}, true);
  hid_t d_r = Q > 0 ? Create(f.id, "residuals", H5T_IEEE_F64LE, {R, S, Q}, true) : -1;
  AttrString(d_s, "units", "see sensor_units");
  AttrString(d_l, "meaning", "1 where a fault is active on the channel (sensor_names order)");
  AttrString(d_m, "meaning", "1 where the sample exists; 0 after a run ended early or for a run without data");

  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> vin(S * U), vs(S * C), vr(S * Q);
  std::vector<uint8_t> vf(S * G), vl(S * C), vm(S);
  for (hsize_t r = 0; r < R; ++r) {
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
      hsize_t k = 0;
      std::vector<double> row(header.size());
      while (k < S && reader.Next(&fields)) {
        for (size_t j = 0; j < header.size(); ++j)
          row[j] = j < fields.size() ? std::strtod(fields[j].c_str(), nullptr) : 0.0;
        for (hsize_t j = 0; j < U; ++j) vin[k * U + j] = row[static_cast<size_t>(in_idx[j])];
        for (hsize_t j = 0; j < C; ++j) {
          vs[k * C + j] = row[static_cast<size_t>(sens_idx[j])];
          vl[k * C + j] = static_cast<uint8_t>(row[static_cast<size_t>(label_idx[j])] != 0.0);
        }
        for (hsize_t j = 0; j < G; ++j)
          vf[k * G + j] = static_cast<uint8_t>(row[static_cast<size_t>(fresh_idx[j])] != 0.0);
        for (hsize_t j = 0; j < Q; ++j) vr[k * Q + j] = row[static_cast<size_t>(res_idx[j])];
        vm[k] = 1;
        ++k;
      }
    }
    WriteSlab(d_in, H5T_NATIVE_DOUBLE, r, {R, S, U}, vin.data());
    WriteSlab(d_s, H5T_NATIVE_DOUBLE, r, {R, S, C}, vs.data());
    WriteSlab(d_f, H5T_NATIVE_UINT8, r, {R, S, G}, vf.data());
    WriteSlab(d_l, H5T_NATIVE_UINT8, r, {R, S, C}, vl.data());
    WriteSlab(d_m, H5T_NATIVE_UINT8, r, {R, S}, vm.data());
    if (d_r >= 0) WriteSlab(d_r, H5T_NATIVE_DOUBLE, r, {R, S, Q}, vr.data());
  }
  for (hid_t d : {d_in, d_s, d_f, d_l, d_m, d_r})
    if (d >= 0) H5Dclose(d);
  H5Fclose(f.id);
  f.id = -1;
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw sim::OutputError(path + ": cannot rename: " + ec.message());
  return path;
}

}  // namespace helisim::campaign
