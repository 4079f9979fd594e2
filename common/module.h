#pragma once
/// \file
/// Optional parts of the program that pull in large libraries (the OpenCV PNG renderer, the HDF5
/// writer) are built as shared modules and loaded only when a command needs them, so that a
/// command that does not (`--version`, `check`, `run --no-plots`, a campaign without plots or
/// export) starts without loading those libraries and their dependencies.
///
/// A module `libhelisim_<name>.so` is looked for, in this order, in $HELISIM_MODULE_DIR (if set),
/// next to the running executable, in `<executable dir>/../lib/helisim` (the installed layout) and
/// in the build tree's module directory (for the test programs).

#include <string>

namespace helisim::common {

/// The address of `symbol` in module `name` (e.g. "plot_png" for libhelisim_plot_png.so), loading
/// the module on first use (it stays loaded; `global`: its symbols join the global scope, as a
/// library that loads plugins of its own may need). Throws OutputError (common/errors.h) naming
/// every place looked in when the module or the symbol is missing.
void* ModuleSymbol(const std::string& name, const char* symbol, bool global = false);

}  // namespace helisim::common
