// libhelisim_hdf5.so: the HDF5 calls of the training export (campaign/hdf5_api.h), the only code
// that links HDF5. Loaded by campaign/export.cpp on the first export.
#include <hdf5.h>

#include "campaign/hdf5_api.h"
#include "common/errors.h"

namespace helisim::campaign {
namespace {

using common::OutputError;

hid_t TypeOf(H5Type t) {
  switch (t) {
    case H5Type::kFileF64:
      return H5T_IEEE_F64LE;
    case H5Type::kFileU8:
      return H5T_STD_U8LE;
    case H5Type::kNativeF64:
      return H5T_NATIVE_DOUBLE;
    case H5Type::kNativeI64:
      return H5T_NATIVE_LLONG;
    case H5Type::kNativeU64:
      return H5T_NATIVE_ULLONG;
    case H5Type::kNativeU8:
      return H5T_NATIVE_UINT8;
  }
  return H5T_NATIVE_DOUBLE;
}

void Check(herr_t e, const std::string& what) {
  if (e < 0) throw OutputError("HDF5: " + what);
}

int64_t CreateFile(const std::string& path) {
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw OutputError(path + ": cannot create the HDF5 file");
  return f;
}

void CloseFile(int64_t f) { H5Fclose(f); }

hid_t CreateTyped(int64_t file, const std::string& name, hid_t type, const std::vector<uint64_t>& dims64, bool chunk) {
  const std::vector<hsize_t> dims(dims64.begin(), dims64.end());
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
  hid_t ds = H5Dcreate2(file, name.c_str(), type, space, H5P_DEFAULT, plist, H5P_DEFAULT);
  H5Pclose(plist);
  H5Sclose(space);
  if (ds < 0) throw OutputError("HDF5: cannot create dataset " + name);
  return ds;
}

int64_t CreateDataset(int64_t file, const std::string& name, H5Type type, const std::vector<uint64_t>& dims,
                      bool chunk) {
  return CreateTyped(file, name, TypeOf(type), dims, chunk);
}

void CloseDataset(int64_t ds) { H5Dclose(ds); }

void WriteStrings(int64_t file, const std::string& name, const std::vector<std::string>& v) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  hid_t ds = CreateTyped(file, name, type, {static_cast<uint64_t>(v.size())}, false);
  std::vector<const char*> p;
  for (const auto& s : v) p.push_back(s.c_str());
  if (!v.empty()) Check(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()), name);
  H5Dclose(ds);
  H5Tclose(type);
}

void Write1d(int64_t file, const std::string& name, H5Type type, const void* data, uint64_t n) {
  const hid_t t = TypeOf(type);
  hid_t ds = CreateTyped(file, name, t, {n}, false);
  if (n > 0) Check(H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), name);
  H5Dclose(ds);
}

void WriteSlab(int64_t ds, H5Type type, uint64_t run, const std::vector<uint64_t>& dims, const void* data) {
  hid_t space = H5Dget_space(ds);
  std::vector<hsize_t> start(dims.size(), 0), count(dims.begin(), dims.end());
  start[0] = run;
  count[0] = 1;
  H5Sselect_hyperslab(space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  hid_t mem = H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr);
  const herr_t e = H5Dwrite(ds, TypeOf(type), mem, space, H5P_DEFAULT, data);
  H5Sclose(mem);
  H5Sclose(space);
  Check(e, "write");
}

void AttrString(int64_t obj, const std::string& name, const std::string& value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, value.c_str());
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
}

void AttrDouble(int64_t obj, const std::string& name, double value) {
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_DOUBLE, &value);
  H5Aclose(a);
  H5Sclose(space);
}

const Hdf5Api kApi = {CreateFile, CloseFile, CreateDataset, CloseDataset, WriteStrings,
                      Write1d,    WriteSlab, AttrString,    AttrDouble};

}  // namespace
}  // namespace helisim::campaign

extern "C" const helisim::campaign::Hdf5Api* helisim_hdf5_api() { return &helisim::campaign::kApi; }
