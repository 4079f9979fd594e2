// plot::SavePng: the OpenCV renderer (tools/plot.cpp) is the shared module libhelisim_plot_png.so,
// loaded here on the first plot, so that a command that draws none never loads OpenCV and the
// image codecs and GIS libraries its imgcodecs brings.
#include "common/errors.h"
#include "common/module.h"
#include "tools/plot.h"

namespace helisim::plot {

void SavePng(const Figure& figure, const std::string& path) {
  using SaveFn = bool (*)(const Figure*, const std::string*, std::string*);
  SaveFn save = nullptr;
  try {
    save = reinterpret_cast<SaveFn>(common::ModuleSymbol("plot_png", "helisim_plot_save_png"));
  } catch (const common::OutputError& e) {
    throw PlotError(std::string("plot: ") + e.what());
  }
  std::string error;
  if (!save(&figure, &path, &error)) throw PlotError(error);
}

}  // namespace helisim::plot
