#pragma once
/// \file
/// Reading training.h5 back (the format campaign/export.h writes and documents): every dataset and
/// root attribute into memory, for programs (the Python module's helisim.load_training).

#include <cstdint>
#include <string>
#include <vector>

namespace helisim::campaign {

/// A numeric dataset: its shape and its values in C (row-major) order.
template <class T>
struct TrainingArray {
  std::vector<uint64_t> shape;
  std::vector<T> values;
};

struct TrainingData {
  std::string campaign;                        ///< root attribute `campaign`
  double format_version = 0;                   ///< root attribute
  double control_rate = 0;                     ///< Hz, root attribute
  TrainingArray<double> time;                  ///< [S] s
  TrainingArray<double> inputs, sensors;       ///< [R, S, 4], [R, S, C]
  TrainingArray<double> residuals;             ///< [R, S, Q] (shape empty when absent)
  TrainingArray<uint8_t> fresh, labels, mask;  ///< [R, S, G], [R, S, C], [R, S]
  TrainingArray<int64_t> run;                  ///< [R]
  TrainingArray<uint64_t> seed;                ///< [R]
  TrainingArray<double> detection_time_s;      ///< [R] s (-1 none)
  std::vector<std::string> input_names, input_units, sensor_names, sensor_units, fresh_names, residual_names;
  std::vector<std::string> method, fault_case, fault_channel, status;  ///< [R] each
};

/// Reads the file. Throws common::InputError naming the file (and the dataset) when it cannot be
/// opened or lacks a dataset of the format.
TrainingData ReadTrainingHdf5(const std::string& path);

}  // namespace helisim::campaign
