// The _helisim extension: the typed errors of the C++ rooms as Python exceptions, the helpers the
// parts share, and the parts (sim, fdi, campaign).
#include <memory>

#include "campaign/campaign.h"
#include "common/errors.h"
#include "fdi/errors.h"
#include "python/src/bindings.h"
#include "sim/errors.h"
#include "tools/plot.h"

namespace helisim::python {

namespace {

// The exception classes, created once at import and never freed (they live as long as the module).
PyObject* g_input_error = nullptr;
PyObject* g_output_error = nullptr;
PyObject* g_usage_error = nullptr;
PyObject* g_setup_error = nullptr;
PyObject* g_identification_error = nullptr;

PyObject* NewError(py::module_& m, const char* name, PyObject* base, const char* doc) {
  const std::string qualified = std::string("helisim.") + name;
  PyObject* cls = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base, nullptr);
  if (!cls) throw py::error_already_set();
  m.add_object(name, py::handle(cls));
  return cls;
}

void RaiseInputError(const common::InputError& e) {
  const common::InputLocation& w = e.location();
  py::object cls = py::reinterpret_borrow<py::object>(g_input_error);
  py::object exc = cls(e.what());
  exc.attr("message") = py::str(e.what());
  exc.attr("file") = w.file.empty() ? py::object(py::none()) : py::object(py::str(w.file));
  exc.attr("line") = w.line > 0 ? py::object(py::int_(w.line)) : py::object(py::none());
  exc.attr("column") = w.column > 0 ? py::object(py::int_(w.column)) : py::object(py::none());
  exc.attr("key") = w.key.empty() ? py::object(py::none()) : py::object(py::str(w.key));
  PyErr_SetObject(g_input_error, exc.ptr());
}

}  // namespace

void BindErrors(py::module_& m) {
  g_input_error = NewError(m, "InputError", PyExc_ValueError,
                           "Bad input: a scenario, vehicle, sensors, faults, campaign, model, bank, thresholds or log "
                           "file, an override or an option. str(e) is the command line's message (file:line:col, "
                           "key path, value, violated constraint); e.file, e.line, e.column (1-based) and e.key "
                           "(key path or column name) carry what is known of the place, None where unknown.");
  m.attr("ScenarioError") = py::handle(g_input_error);
  g_output_error = NewError(m, "OutputError", PyExc_OSError,
                            "An output cannot be written (directory refused, disk full, rename failed).");
  g_usage_error = NewError(m, "UsageError", PyExc_ValueError,
                           "A request that cannot be honoured (an output directory that exists and is not empty).");
  g_setup_error = NewError(m, "SetupError", PyExc_RuntimeError,
                           "A part of the simulator could not be set up from valid input (trim or controller "
                           "design failed).");
  g_identification_error = NewError(m, "IdentificationError", PyExc_RuntimeError,
                                    "The identification could not produce a model from otherwise valid data.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const common::InputError& e) {
      RaiseInputError(e);
    } catch (const common::OutputError& e) {
      PyErr_SetString(g_output_error, e.what());
    } catch (const sim::UsageError& e) {
      PyErr_SetString(g_usage_error, e.what());
    } catch (const sim::SetupError& e) {
      PyErr_SetString(g_setup_error, e.what());
    } catch (const fdi::IdentificationError& e) {
      PyErr_SetString(g_identification_error, e.what());
    } catch (const plot::PlotError& e) {
      PyErr_SetString(g_output_error, e.what());
    }
  });
}

py::array_t<double> MoveToArray(std::vector<double>&& v) {
  auto* owned = new std::vector<double>(std::move(v));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>({static_cast<py::ssize_t>(owned->size())}, {static_cast<py::ssize_t>(sizeof(double))},
                             owned->data(), free_when_done);
}

common::Overrides ToOverrides(const std::vector<std::pair<std::string, std::string>>& pairs) {
  common::Overrides o;
  o.values = pairs;
  return o;
}

}  // namespace helisim::python

PYBIND11_MODULE(_helisim, m) {
  m.doc() = "helisim's C++ core (use the helisim package, which wraps it)";
  m.attr("__version__") = HELISIM_VERSION;
  helisim::python::BindErrors(m);
  helisim::python::BindSim(m);
  helisim::python::BindFdi(m);
  helisim::python::BindCampaign(m);
}
