#pragma once
// The HDF5 calls of the training export (campaign/export.cpp), as a table of functions that the
// shared module libhelisim_hdf5.so (campaign/hdf5_module.cpp, linked to HDF5) provides. The module
// is loaded on the first export only, so that a campaign without export, and every other command,
// starts without HDF5 and the network and crypto libraries it brings. Handles are HDF5's hid_t;
// every function throws common::OutputError on failure.

#include <cstdint>
#include <string>
#include <vector>

namespace helisim::campaign {

enum class H5Type : int {
  kFileF64,    ///< IEEE 754 double, little-endian (a dataset's type in the file)
  kFileU8,     ///< unsigned 8-bit (a dataset's type in the file)
  kNativeF64,  ///< memory: double
  kNativeI64,  ///< memory: long long
  kNativeU64,  ///< memory: unsigned long long
  kNativeU8,   ///< memory: uint8_t
};

struct Hdf5Api {
  int64_t (*create_file)(const std::string& path);
  void (*close_file)(int64_t file);
  /// A dataset of `dims`; chunked by one slice along dims[0] with deflate 1 when `chunk`.
  int64_t (*create_dataset)(int64_t file, const std::string& name, H5Type type, const std::vector<uint64_t>& dims,
                            bool chunk);
  void (*close_dataset)(int64_t dataset);
  void (*write_strings)(int64_t file, const std::string& name, const std::vector<std::string>& values);
  /// A 1-D dataset of n values of `type` (also the file type).
  void (*write_1d)(int64_t file, const std::string& name, H5Type type, const void* data, uint64_t n);
  /// Slab [run, :, :] of a 3-D (or 2-D) dataset.
  void (*write_slab)(int64_t dataset, H5Type type, uint64_t run, const std::vector<uint64_t>& dims, const void* data);
  void (*attr_string)(int64_t object, const std::string& name, const std::string& value);
  void (*attr_double)(int64_t object, const std::string& name, double value);
};

/// The table, loading the module on first use. Throws common::OutputError if it is missing.
const Hdf5Api& Hdf5();

}  // namespace helisim::campaign
