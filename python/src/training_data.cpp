#include "python/src/training_data.h"

#include <hdf5.h>

#include "common/errors.h"

namespace helisim::campaign {

namespace {

struct Handle {
  hid_t id = -1;
  herr_t (*close)(hid_t) = nullptr;
  Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~Handle() {
    if (id >= 0 && close) close(id);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
};

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw common::InputError(path + ": " + what + " (not a helisim training.h5?)", {path, 0, 0, ""});
}

std::vector<uint64_t> Shape(hid_t ds) {
  Handle space(H5Dget_space(ds), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.id);
  std::vector<hsize_t> dims(static_cast<size_t>(rank > 0 ? rank : 0));
  if (rank > 0) H5Sget_simple_extent_dims(space.id, dims.data(), nullptr);
  return std::vector<uint64_t>(dims.begin(), dims.end());
}

template <class T>
void Read(hid_t file, const std::string& path, const char* name, hid_t mem_type, TrainingArray<T>* out,
          bool optional = false) {
  if (H5Lexists(file, name, H5P_DEFAULT) <= 0) {
    if (optional) return;
    Fail(path, std::string("no dataset '") + name + "'");
  }
  Handle ds(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
  if (ds.id < 0) Fail(path, std::string("cannot open dataset '") + name + "'");
  out->shape = Shape(ds.id);
  size_t n = 1;
  for (uint64_t d : out->shape) n *= static_cast<size_t>(d);
  out->values.resize(n);
  if (n > 0 && H5Dread(ds.id, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out->values.data()) < 0)
    Fail(path, std::string("cannot read dataset '") + name + "'");
}

std::vector<std::string> ReadStrings(hid_t file, const std::string& path, const char* name) {
  if (H5Lexists(file, name, H5P_DEFAULT) <= 0) Fail(path, std::string("no dataset '") + name + "'");
  Handle ds(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
  const std::vector<uint64_t> shape = Shape(ds.id);
  const size_t n = shape.empty() ? 0 : static_cast<size_t>(shape[0]);
  std::vector<std::string> out;
  if (n == 0) return out;
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.id, H5T_VARIABLE);
  H5Tset_cset(type.id, H5T_CSET_UTF8);
  std::vector<char*> p(n, nullptr);
  if (H5Dread(ds.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()) < 0)
    Fail(path, std::string("cannot read the strings of '") + name + "'");
  for (char* s : p) out.emplace_back(s ? s : "");
  Handle space(H5Dget_space(ds.id), H5Sclose);
  H5Dvlen_reclaim(type.id, space.id, H5P_DEFAULT, p.data());
  return out;
}

std::string AttrString(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return "";
  Handle a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  Handle type(H5Aget_type(a.id), H5Tclose);
  const size_t size = H5Tget_size(type.id);
  std::string s(size, '\0');
  H5Aread(a.id, type.id, s.data());
  s.resize(s.find('\0') == std::string::npos ? s.size() : s.find('\0'));
  return s;
}

double AttrDouble(hid_t obj, const char* name) {
  double v = 0.0;
  if (H5Aexists(obj, name) <= 0) return v;
  Handle a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  H5Aread(a.id, H5T_NATIVE_DOUBLE, &v);
  return v;
}

}  // namespace

TrainingData ReadTrainingHdf5(const std::string& path) {
  // HDF5's own error printing off while reading (the exceptions below report), then as it was
  struct Quiet {
    H5E_auto2_t func = nullptr;
    void* data = nullptr;
    Quiet() {
      H5Eget_auto2(H5E_DEFAULT, &func, &data);
      H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    }
    ~Quiet() { H5Eset_auto2(H5E_DEFAULT, func, data); }
  } quiet;
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (file.id < 0) Fail(path, "cannot open the HDF5 file");
  TrainingData d;
  d.campaign = AttrString(file.id, "campaign");
  d.format_version = AttrDouble(file.id, "format_version");
  d.control_rate = AttrDouble(file.id, "control_rate");
  Read(file.id, path, "time", H5T_NATIVE_DOUBLE, &d.time);
  Read(file.id, path, "inputs", H5T_NATIVE_DOUBLE, &d.inputs);
  Read(file.id, path, "sensors", H5T_NATIVE_DOUBLE, &d.sensors);
  Read(file.id, path, "residuals", H5T_NATIVE_DOUBLE, &d.residuals, true);
  Read(file.id, path, "fresh", H5T_NATIVE_UINT8, &d.fresh);
  Read(file.id, path, "labels", H5T_NATIVE_UINT8, &d.labels);
  Read(file.id, path, "mask", H5T_NATIVE_UINT8, &d.mask);
  Read(file.id, path, "run", H5T_NATIVE_INT64, &d.run);
  Read(file.id, path, "seed", H5T_NATIVE_UINT64, &d.seed);
  Read(file.id, path, "detection_time_s", H5T_NATIVE_DOUBLE, &d.detection_time_s);
  d.input_names = ReadStrings(file.id, path, "input_names");
  d.input_units = ReadStrings(file.id, path, "input_units");
  d.sensor_names = ReadStrings(file.id, path, "sensor_names");
  d.sensor_units = ReadStrings(file.id, path, "sensor_units");
  d.fresh_names = ReadStrings(file.id, path, "fresh_names");
  d.residual_names = ReadStrings(file.id, path, "residual_names");
  d.method = ReadStrings(file.id, path, "method");
  d.fault_case = ReadStrings(file.id, path, "case");
  d.fault_channel = ReadStrings(file.id, path, "fault_channel");
  d.status = ReadStrings(file.id, path, "status");
  return d;
}

}  // namespace helisim::campaign
