#pragma once
/// \file
/// Offscreen line plots written as PNG (drawn with OpenCV; no OpenCV type appears here).
/// A Figure is a column of panels sharing nothing but the image; each panel has its own axes,
/// ticks ("nice" 1-2-5 steps), axis labels with units, a legend, optional log-scale y, vertical
/// markers, horizontal threshold lines, and shaded x-intervals (fault windows).

#include <stdexcept>
#include <string>
#include <vector>

namespace helisim::plot {

struct PlotError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class Style { kLine, kStep, kMarkers };

struct Series {
  std::string label;         ///< legend text; empty = not in the legend
  std::vector<double> x, y;  ///< same length; NaN y values break the line
  Style style = Style::kLine;
  int color = -1;  ///< index into the built-in palette; -1 = next in order
  bool dashed = false;
};

struct VLine {  ///< vertical marker (an onset, a detection)
  double x;
  std::string label;
  int color = -1;
};

struct HLine {  ///< horizontal line (a threshold)
  double y;
  std::string label;
  int color = -1;
  bool dashed = true;
};

struct Shade {  ///< shaded x-interval (a fault window)
  double x0, x1;
  std::string label;
};

struct Panel {
  std::string title;
  std::string xlabel;  ///< with unit, e.g. "t (s)"
  std::string ylabel;  ///< with unit, e.g. "rate (rad/s)"
  bool log_y = false;  ///< log10 axis; non-positive values are dropped
  std::vector<Series> series;
  std::vector<VLine> vlines;
  std::vector<HLine> hlines;
  std::vector<Shade> shades;
};

struct Figure {
  std::string title;
  int width = 1400;        ///< pixels
  int panel_height = 360;  ///< pixels per panel
  std::vector<Panel> panels;
};

/// Renders the figure and writes it to `path` (PNG). Throws PlotError if it cannot be written.
void SavePng(const Figure& figure, const std::string& path);

}  // namespace helisim::plot
