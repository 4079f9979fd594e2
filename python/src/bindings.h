#pragma once
/// \file
/// The parts of the _helisim extension (python/helisim/ wraps it): each Bind* adds one room's face
/// to the module. Arrays cross as NumPy arrays with samples as rows (N x channels); C++ keeps
/// samples as columns, so the bindings transpose.

#include <string>
#include <utility>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "common/yaml.h"

namespace helisim::python {

namespace py = pybind11;

void BindErrors(py::module_& m);
void BindSim(py::module_& m);
void BindFdi(py::module_& m);
void BindCampaign(py::module_& m);

/// The doubles of `v` moved into a 1-D NumPy array that owns them (no copy).
py::array_t<double> MoveToArray(std::vector<double>&& v);

/// Key-path overrides as the scenario reader takes them: (key path, YAML text) pairs.
common::Overrides ToOverrides(const std::vector<std::pair<std::string, std::string>>& pairs);

}  // namespace helisim::python
