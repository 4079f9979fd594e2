// Offscreen PNG plots with OpenCV (core, imgproc, imgcodecs; Hershey fonts). Built as the shared
// module libhelisim_plot_png.so, loaded by tools/plot_loader.cpp only when a plot is drawn.
//
// Layout of one panel (pixels): [rotated y label | y tick labels | plot area | right margin], the
// title above the plot area, x tick labels and the x label below. The left margin is the same for
// all panels so that their plot areas line up. Data are drawn into the plot area's ROI, which
// clips them. Polylines are compressed per pixel column (first, min, max, last of each run of
// consecutive points in one column), so a million points draw as a few thousand vertices and a
// one-sample spike stays visible. Non-finite x or y (and, on a log axis, y <= 0) break a line.

#include "tools/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/format.h"

namespace helisim::plot {
namespace {

// ---- style ----------------------------------------------------------------------------------

// Okabe-Ito colour-blind-safe palette (BGR): blue, vermillion, bluish green, reddish purple,
// orange, sky blue, black, grey.
const cv::Scalar kPalette[] = {
    {178, 114, 0}, {0, 94, 213},   {115, 158, 0}, {167, 121, 204},
    {0, 159, 230}, {233, 180, 86}, {0, 0, 0},     {120, 120, 120},
};
constexpr int kPaletteSize = static_cast<int>(sizeof(kPalette) / sizeof(kPalette[0]));

const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kFrame(70, 70, 70);
const cv::Scalar kText(30, 30, 30);
const cv::Scalar kGridMajor(222, 222, 222);
const cv::Scalar kGridMinor(240, 240, 240);
const cv::Scalar kMarkerGrey(70, 70, 70);
const cv::Scalar kShade(0, 159, 230);  // orange, blended
constexpr double kShadeAlpha = 0.18;

struct Font {
  int face;
  double scale;
  int thickness;
};
const Font kTickFont{cv::FONT_HERSHEY_SIMPLEX, 0.48, 1};
const Font kSupFont{cv::FONT_HERSHEY_SIMPLEX, 0.36, 1};
const Font kLabelFont{cv::FONT_HERSHEY_SIMPLEX, 0.55, 1};
const Font kLegendFont{cv::FONT_HERSHEY_SIMPLEX, 0.48, 1};
const Font kSmallFont{cv::FONT_HERSHEY_SIMPLEX, 0.42, 1};
const Font kTitleFont{cv::FONT_HERSHEY_DUPLEX, 0.62, 1};
const Font kFigTitleFont{cv::FONT_HERSHEY_DUPLEX, 0.85, 1};

constexpr int kShift = 4;  // fixed-point bits of sub-pixel drawing
constexpr double kSub = 1 << kShift;
constexpr int kLineThickness = 2;
constexpr int kTickLen = 5;
constexpr int kFigTitleBand = 46;
constexpr int kRightMargin = 24;
constexpr int kBottomMargin = 56;

cv::Scalar Colour(int index, int* next) {
  if (index < -1) throw PlotError("plot: colour index " + std::to_string(index) + " < -1");
  if (index == -1) index = (*next)++;
  return kPalette[index % kPaletteSize];
}

cv::Size TextSize(const std::string& s, const Font& f, int* baseline = nullptr) {
  int b = 0;
  const cv::Size sz = cv::getTextSize(s, f.face, f.scale, f.thickness, &b);
  if (baseline) *baseline = b;
  return sz;
}

void PutText(cv::Mat& img, const std::string& s, cv::Point org, const Font& f, const cv::Scalar& c) {
  cv::putText(img, s, org, f.face, f.scale, c, f.thickness, cv::LINE_AA);
}

// text drawn on a translucent white box (labels over data)
void PutTextBoxed(cv::Mat& img, const std::string& s, cv::Point org, const Font& f, const cv::Scalar& c) {
  int base = 0;
  const cv::Size sz = TextSize(s, f, &base);
  cv::Rect box(org.x - 3, org.y - sz.height - 3, sz.width + 6, sz.height + base + 5);
  box &= cv::Rect(0, 0, img.cols, img.rows);
  if (box.area() > 0) {
    cv::Mat roi = img(box);
    cv::Mat white(roi.size(), roi.type(), kWhite);
    cv::addWeighted(roi, 0.25, white, 0.75, 0.0, roi);
  }
  PutText(img, s, org, f, c);
}

// ---- ticks ----------------------------------------------------------------------------------

struct Tick {
  double v;          // axis coordinate (log10 of the value on a log axis)
  std::string text;  // label ("" = unlabelled)
  std::string sup;   // superscript (log axes: the exponent)
};

struct Axis {
  double lo = 0, hi = 1;  // axis coordinates
  bool log = false;
  std::vector<Tick> major;
  std::vector<double> minor;
};

double NiceStep(double raw) {
  const double e = std::floor(std::log10(raw));
  const double p = std::pow(10.0, e);
  const double f = raw / p;
  const double nf = f <= 1.0 ? 1.0 : f <= 2.0 ? 2.0 : f <= 5.0 ? 5.0 : 10.0;
  return nf * p;
}

double NextNiceStep(double step) {
  const double e = std::floor(std::log10(step) + 1e-9);
  const double f = step / std::pow(10.0, e);
  const double nf = f < 1.5 ? 2.0 : f < 3.5 ? 5.0 : 10.0;
  return nf * std::pow(10.0, e);
}

std::string FormatValue(double v, double step, double magnitude) {
  if (std::abs(v) < step * 1e-6) v = 0.0;
  char buf[64];
  if (magnitude >= 1e5 || magnitude < 1e-3) {
    // scientific, with as many digits as the step needs
    const int e_mag = static_cast<int>(std::floor(std::log10(magnitude)));
    const int e_step = static_cast<int>(std::floor(std::log10(step) + 1e-9));
    const int digits = std::clamp(e_mag - e_step, 0, 8);
    std::snprintf(buf, sizeof(buf), "%.*e", digits, v);
    if (v == 0.0) return "0";
    // compact the exponent: 1.5e+06 -> 1.5e6, 2e-05 -> 2e-5
    std::string s(buf);
    const size_t pos = s.find('e');
    std::string mant = s.substr(0, pos), ex = s.substr(pos + 1);
    const bool neg = ex[0] == '-';
    ex = ex.substr(1);
    while (ex.size() > 1 && ex[0] == '0') ex.erase(0, 1);
    return mant + "e" + (neg ? "-" : "") + ex;
  }
  const int decimals = std::clamp(-static_cast<int>(std::floor(std::log10(step) + 1e-9)), 0, 10);
  std::string s = common::FormatFixed(v, decimals, nullptr);
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);  // "-0.0"
  return s;
}

std::vector<Tick> LinearTicks(double lo, double hi, double step) {
  std::vector<Tick> t;
  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  const double first = std::ceil(lo / step - 1e-9);
  for (double k = first;; k += 1.0) {
    const double v = k * step;
    if (v > hi + step * 1e-9) break;
    t.push_back({v, FormatValue(v, step, magnitude), ""});
    if (t.size() > 200) break;
  }
  return t;
}

// linear axis over [lo, hi] with about `target` ticks; `min_spacing_px(step)` > 0 asks for a
// wider step when the labels would collide on an axis of `length_px`.
template <class Fits>
Axis MakeLinearAxis(double lo, double hi, int target, Fits fits) {
  Axis a;
  a.lo = lo;
  a.hi = hi;
  double step = NiceStep((hi - lo) / std::max(target, 1));
  a.major = LinearTicks(lo, hi, step);
  for (int i = 0; i < 20 && !fits(a.major, step); ++i) {
    step = NextNiceStep(step);
    a.major = LinearTicks(lo, hi, step);
  }
  return a;
}

Axis MakeLogAxis(double lo_dec, double hi_dec, int length_px) {
  Axis a;
  a.log = true;
  a.lo = lo_dec;
  a.hi = hi_dec;
  const int decades = static_cast<int>(std::lround(hi_dec - lo_dec));
  const int every = std::max(1, static_cast<int>(std::ceil(24.0 * decades / std::max(length_px, 1))));
  for (int k = static_cast<int>(lo_dec); k <= static_cast<int>(hi_dec); ++k) {
    const bool labelled = ((k - static_cast<int>(lo_dec)) % every) == 0;
    a.major.push_back({static_cast<double>(k), labelled ? "10" : "", labelled ? std::to_string(k) : ""});
    if (decades <= 6 && k < static_cast<int>(hi_dec)) {
      for (int m = 2; m <= 9; ++m) a.minor.push_back(k + std::log10(static_cast<double>(m)));
    }
  }
  return a;
}

// width of a tick label, superscript included
int TickLabelWidth(const Tick& t) {
  int w = TextSize(t.text, kTickFont).width;
  if (!t.sup.empty()) w += 1 + TextSize(t.sup, kSupFont).width;
  return w;
}

// draws a tick label with its top-left or right/centre anchoring done by the caller: `org` is
// the baseline-left of the main text
void DrawTickLabel(cv::Mat& img, const Tick& t, cv::Point org) {
  PutText(img, t.text, org, kTickFont, kText);
  if (!t.sup.empty()) {
    const int w = TextSize(t.text, kTickFont).width;
    PutText(img, t.sup, cv::Point(org.x + w + 1, org.y - 7), kSupFont, kText);
  }
}

// ---- data ranges ----------------------------------------------------------------------------

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  bool Empty() const { return !(lo <= hi); }
};

bool UsablePoint(double x, double y, bool log_y) { return std::isfinite(x) && std::isfinite(y) && (!log_y || y > 0.0); }

void Validate(const Figure& fig) {
  if (fig.width < 200 || fig.width > 20000) {
    throw PlotError("plot: figure width " + std::to_string(fig.width) + " outside [200, 20000]");
  }
  if (fig.panel_height < 120 || fig.panel_height > 10000) {
    throw PlotError("plot: panel_height " + std::to_string(fig.panel_height) + " outside [120, 10000]");
  }
  if (fig.panels.empty()) throw PlotError("plot: figure has no panels");
  if (fig.panels.size() > 64) throw PlotError("plot: more than 64 panels");
  for (const auto& p : fig.panels) {
    for (const auto& s : p.series) {
      if (s.x.size() != s.y.size()) {
        throw PlotError("plot: series '" + s.label + "' has " + std::to_string(s.x.size()) + " x values and " +
                        std::to_string(s.y.size()) + " y values");
      }
      if (s.color < -1) throw PlotError("plot: series '" + s.label + "' colour < -1");
    }
  }
}

// ---- polylines ------------------------------------------------------------------------------

using Pt = cv::Point2d;

cv::Point Fixed(const Pt& p) {
  const double lim = 1e6;
  return cv::Point(static_cast<int>(std::lround(std::clamp(p.x, -lim, lim) * kSub)),
                   static_cast<int>(std::lround(std::clamp(p.y, -lim, lim) * kSub)));
}

// compress consecutive points that fall in the same pixel column into first, min, max, last
std::vector<Pt> CompressColumns(const std::vector<Pt>& in) {
  if (in.size() < 4) return in;
  std::vector<Pt> out;
  out.reserve(std::min<size_t>(in.size(), 8192));
  size_t i = 0;
  while (i < in.size()) {
    const double col = std::floor(in[i].x);
    size_t j = i;
    size_t imin = i, imax = i;
    while (j < in.size() && std::floor(in[j].x) == col) {
      if (in[j].y < in[imin].y) imin = j;
      if (in[j].y > in[imax].y) imax = j;
      ++j;
    }
    const size_t last = j - 1;
    out.push_back(in[i]);
    size_t a = std::min(imin, imax), b = std::max(imin, imax);
    if (a != i && a != last) out.push_back(in[a]);
    if (b != i && b != last && b != a) out.push_back(in[b]);
    if (last != i) out.push_back(in[last]);
    i = j;
  }
  return out;
}

void DrawSolid(cv::Mat& img, const std::vector<Pt>& pts, const cv::Scalar& c, int thickness) {
  if (pts.size() == 1) {
    cv::circle(img, Fixed(pts[0]), static_cast<int>(thickness * kSub / 2), c, cv::FILLED, cv::LINE_AA, kShift);
    return;
  }
  std::vector<cv::Point> q;
  q.reserve(pts.size());
  for (const auto& p : pts) q.push_back(Fixed(p));
  const cv::Point* data = q.data();
  const int n = static_cast<int>(q.size());
  cv::polylines(img, &data, &n, 1, false, c, thickness, cv::LINE_AA, kShift);
}

// dashes of `on` px separated by `off` px, continuous along the polyline
void DrawDashed(cv::Mat& img, const std::vector<Pt>& pts, const cv::Scalar& c, int thickness, double on = 9.0,
                double off = 6.0) {
  if (pts.size() < 2) {
    DrawSolid(img, pts, c, thickness);
    return;
  }
  double phase = 0.0;  // distance into the current on+off period
  bool drawing = true;
  std::vector<Pt> run{pts[0]};
  for (size_t i = 1; i < pts.size(); ++i) {
    Pt a = pts[i - 1];
    const Pt b = pts[i];
    double seg = std::hypot(b.x - a.x, b.y - a.y);
    while (seg > 0.0) {
      const double left = (drawing ? on : off) - phase;
      if (seg < left) {
        phase += seg;
        if (drawing) run.push_back(b);
        seg = 0.0;
      } else {
        const double t = left / seg;
        const Pt m(a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t);
        if (drawing) {
          run.push_back(m);
          DrawSolid(img, run, c, thickness);
          run.clear();
        } else {
          run.assign(1, m);
        }
        drawing = !drawing;
        phase = 0.0;
        a = m;
        seg -= left;
      }
    }
  }
  if (drawing && run.size() >= 2) DrawSolid(img, run, c, thickness);
}

void DrawPolyline(cv::Mat& img, const std::vector<Pt>& pts, const cv::Scalar& c, int thickness, bool dashed) {
  if (pts.empty()) return;
  if (dashed) {
    DrawDashed(img, pts, c, thickness);
  } else {
    DrawSolid(img, pts, c, thickness);
  }
}

// ---- panel ----------------------------------------------------------------------------------

struct PanelGeometry {
  cv::Rect panel;  // whole panel in the image
  cv::Rect plot;   // plot area in the image
};

struct Mapper {
  Axis x, y;
  cv::Size size;  // plot area
  double X(double v) const { return (v - x.lo) / (x.hi - x.lo) * (size.width - 1); }
  double Y(double v) const { return (y.hi - v) / (y.hi - y.lo) * (size.height - 1); }
  double Yval(double value) const { return Y(y.log ? std::log10(value) : value); }
};

struct LegendEntry {
  std::string label;
  cv::Scalar colour;
  Style style = Style::kLine;
  bool dashed = false;
  bool shade = false;
};

void YRange(const Panel& p, double* lo, double* hi, bool* empty) {
  Range r;
  for (const auto& s : p.series) {
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (UsablePoint(s.x[i], s.y[i], p.log_y)) r.Add(p.log_y ? std::log10(s.y[i]) : s.y[i]);
    }
  }
  *empty = r.Empty();
  for (const auto& h : p.hlines) {
    if (!p.log_y || h.y > 0.0) r.Add(p.log_y ? std::log10(h.y) : h.y);
  }
  if (r.Empty()) {
    r.lo = p.log_y ? 0.0 : 0.0;
    r.hi = 1.0;
  }
  if (p.log_y) {
    *lo = std::floor(r.lo + 1e-9);
    *hi = std::ceil(r.hi - 1e-9);
    if (*hi <= *lo) *hi = *lo + 1.0;
    return;
  }
  if (r.hi - r.lo <= std::abs(r.hi) * 1e-12) {  // constant data: a non-zero range around it
    const double d = r.lo == 0.0 ? 1.0 : 0.1 * std::abs(r.lo);
    r.lo -= d;
    r.hi += d;
  } else {
    const double pad = 0.05 * (r.hi - r.lo);
    r.lo -= pad;
    r.hi += pad;
  }
  *lo = r.lo;
  *hi = r.hi;
}

void XRange(const Panel& p, double* lo, double* hi) {
  Range r;
  for (const auto& s : p.series) {
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (UsablePoint(s.x[i], s.y[i], p.log_y)) r.Add(s.x[i]);
    }
  }
  for (const auto& v : p.vlines) r.Add(v.x);
  for (const auto& sh : p.shades) {
    r.Add(sh.x0);
    r.Add(sh.x1);
  }
  if (r.Empty()) {
    r.lo = 0.0;
    r.hi = 1.0;
  }
  if (r.hi - r.lo <= std::abs(r.hi) * 1e-12) {
    const double d = r.lo == 0.0 ? 1.0 : 0.1 * std::abs(r.lo);
    r.lo -= d;
    r.hi += d;
  }
  *lo = r.lo;
  *hi = r.hi;
}

// the polyline(s) of one series in plot-area pixels, split at gaps
std::vector<std::vector<Pt>> SeriesRuns(const Series& s, const Mapper& m, bool log_y) {
  std::vector<std::vector<Pt>> runs;
  std::vector<Pt> cur;
  const auto flush = [&] {
    if (!cur.empty()) runs.push_back(std::move(cur));
    cur.clear();
  };
  for (size_t i = 0; i < s.x.size(); ++i) {
    if (!UsablePoint(s.x[i], s.y[i], log_y)) {
      flush();
      continue;
    }
    const Pt p(m.X(s.x[i]), m.Yval(s.y[i]));
    if (s.style == Style::kStep && !cur.empty()) {
      cur.emplace_back(p.x, cur.back().y);  // hold the previous value up to this x
    }
    cur.push_back(p);
  }
  flush();
  return runs;
}

void DrawMarkers(cv::Mat& img, cv::Mat& mask, const std::vector<Pt>& pts, const cv::Scalar& c) {
  // one marker per occupied pixel is enough (dense data become a band)
  cv::Mat seen(img.size(), CV_8U, cv::Scalar(0));
  for (const auto& p : pts) {
    const int ix = static_cast<int>(std::floor(p.x)), iy = static_cast<int>(std::floor(p.y));
    if (ix < -4 || iy < -4 || ix >= img.cols + 4 || iy >= img.rows + 4) continue;
    const int cx = std::clamp(ix, 0, img.cols - 1), cy = std::clamp(iy, 0, img.rows - 1);
    if (seen.at<uint8_t>(cy, cx)) continue;
    seen.at<uint8_t>(cy, cx) = 1;
    cv::circle(img, Fixed(p), static_cast<int>(3.2 * kSub), c, cv::FILLED, cv::LINE_AA, kShift);
    cv::circle(mask, Fixed(p), static_cast<int>(3.2 * kSub), cv::Scalar(255), cv::FILLED, cv::LINE_8, kShift);
  }
}

void DrawLegend(cv::Mat& plot_img, const cv::Mat& mask, const std::vector<LegendEntry>& entries) {
  if (entries.empty()) return;
  const int sample_w = 30, pad = 8, gap = 8, col_gap = 18, inset = 8;
  int text_h = 0;
  std::vector<int> item_w;  // sample + gap + text, per entry
  for (const auto& e : entries) {
    const cv::Size sz = TextSize(e.label, kLegendFont);
    text_h = std::max(text_h, sz.height);
    item_w.push_back(sample_w + gap + sz.width);
  }
  const int row_h = text_h + 9;
  const int n = static_cast<int>(entries.size());

  // layouts: one column, or as many columns as fit the width (entries in row-major order);
  // positions: the four corners and the top and bottom centres. The least data covered wins, a
  // small penalty per pixel of box area breaking ties towards compact boxes.
  struct Layout {
    int cols;
    std::vector<int> col_w;
    cv::Size size;
  };
  std::vector<Layout> layouts;
  for (int cols = 1; cols <= n; ++cols) {
    Layout l;
    l.cols = cols;
    l.col_w.assign(cols, 0);
    for (int i = 0; i < n; ++i) l.col_w[i % cols] = std::max(l.col_w[i % cols], item_w[i]);
    int w = 2 * pad + (cols - 1) * col_gap;
    for (const int cw : l.col_w) w += cw;
    const int rows = (n + cols - 1) / cols;
    l.size = cv::Size(w, 2 * pad + rows * row_h - 4);
    if (cols > 1 && w > plot_img.cols - 2 * inset) break;
    if (cols == 1 || cols == n || cols == 2 || cols == 3) layouts.push_back(l);
  }
  const cv::Rect area(0, 0, plot_img.cols, plot_img.rows);
  cv::Rect best;
  const Layout* best_layout = nullptr;
  double best_score = std::numeric_limits<double>::infinity();
  for (const auto& l : layouts) {
    const int bw = l.size.width, bh = l.size.height;
    const std::vector<cv::Point> pos = {
        {plot_img.cols - inset - bw, inset},
        {inset, inset},
        {plot_img.cols - inset - bw, plot_img.rows - inset - bh},
        {inset, plot_img.rows - inset - bh},
        {(plot_img.cols - bw) / 2, inset},
        {(plot_img.cols - bw) / 2, plot_img.rows - inset - bh},
    };
    for (size_t k = 0; k < pos.size(); ++k) {
      const cv::Rect r = cv::Rect(pos[k].x, pos[k].y, bw, bh) & area;
      if (r.area() <= 0) continue;
      // prefer corners (k < 4) and the upper right slightly on equal cover
      const double score = cv::countNonZero(mask(r)) + 0.002 * r.area() + 0.5 * k;
      if (score < best_score) {
        best_score = score;
        best = r;
        best_layout = &l;
      }
    }
  }
  if (best_layout == nullptr) return;
  cv::Mat roi = plot_img(best);
  cv::Mat white(roi.size(), roi.type(), kWhite);
  cv::addWeighted(roi, 0.12, white, 0.88, 0.0, roi);
  cv::rectangle(plot_img, best, cv::Scalar(190, 190, 190), 1, cv::LINE_8);
  for (int i = 0; i < n; ++i) {
    const LegendEntry& e = entries[i];
    const int col = i % best_layout->cols, row = i / best_layout->cols;
    int x0 = best.x + pad;
    for (int c = 0; c < col; ++c) x0 += best_layout->col_w[c] + col_gap;
    const int y = best.y + pad + row * row_h;
    const int cy = y + text_h / 2;
    if (e.shade) {
      const cv::Rect sw = cv::Rect(x0, y - 1, sample_w, text_h + 2) & area;
      if (sw.area() > 0) {
        cv::Mat s = plot_img(sw);
        cv::Mat fill(s.size(), s.type(), kShade);
        cv::addWeighted(s, 1.0 - 2 * kShadeAlpha, fill, 2 * kShadeAlpha, 0.0, s);
      }
    } else if (e.style == Style::kMarkers) {
      cv::circle(plot_img, Fixed(Pt(x0 + sample_w / 2.0, cy)), static_cast<int>(3.2 * kSub), e.colour, cv::FILLED,
                 cv::LINE_AA, kShift);
    } else {
      std::vector<Pt> seg = {Pt(x0, cy), Pt(x0 + sample_w, cy)};
      if (e.style == Style::kStep) {
        seg = {Pt(x0, cy + 4), Pt(x0 + sample_w / 2.0, cy + 4), Pt(x0 + sample_w / 2.0, cy - 4),
               Pt(x0 + sample_w, cy - 4)};
      }
      DrawPolyline(plot_img, seg, e.colour, kLineThickness, e.dashed);
    }
    PutText(plot_img, e.label, cv::Point(x0 + sample_w + gap, y + text_h), kLegendFont, kText);
  }
}

// rotated (bottom-to-top) text, centred on (cx, cy) of `img`
void PutTextVertical(cv::Mat& img, const std::string& s, int cx, int cy, const Font& f) {
  int base = 0;
  const cv::Size sz = TextSize(s, f, &base);
  cv::Mat t(sz.height + base + 4, sz.width + 4, CV_8UC3, kWhite);
  PutText(t, s, cv::Point(2, sz.height + 2), f, kText);
  cv::Mat r;
  cv::rotate(t, r, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect dst(cx - r.cols / 2, cy - r.rows / 2, r.cols, r.rows);
  const cv::Rect clipped = dst & cv::Rect(0, 0, img.cols, img.rows);
  if (clipped.area() <= 0) return;
  cv::Mat src = r(cv::Rect(clipped.x - dst.x, clipped.y - dst.y, clipped.width, clipped.height));
  cv::Mat out = img(clipped);
  cv::min(out, src, out);  // dark text on white: keeps whatever is darker
}

struct PanelAxes {
  Axis y;
  bool empty = true;
  int y_label_w = 0;  // widest y tick label (px)
};

PanelAxes BuildYAxis(const Panel& p, int plot_h) {
  PanelAxes pa;
  double lo = 0, hi = 1;
  YRange(p, &lo, &hi, &pa.empty);
  const int label_h = TextSize("0", kTickFont).height;
  if (p.log_y) {
    pa.y = MakeLogAxis(lo, hi, plot_h);
  } else {
    const int target = std::clamp(plot_h / 48, 3, 10);
    pa.y = MakeLinearAxis(lo, hi, target, [&](const std::vector<Tick>& ticks, double step) {
      return ticks.size() < 2 || step / (hi - lo) * plot_h >= 2.2 * label_h;
    });
  }
  for (const auto& t : pa.y.major) pa.y_label_w = std::max(pa.y_label_w, TickLabelWidth(t));
  return pa;
}

Axis BuildXAxis(const Panel& p, int plot_w) {
  double lo = 0, hi = 1;
  XRange(p, &lo, &hi);
  const int target = std::clamp(plot_w / 110, 3, 15);
  return MakeLinearAxis(lo, hi, target, [&](const std::vector<Tick>& ticks, double step) {
    int widest = 0;
    for (const auto& t : ticks) widest = std::max(widest, TickLabelWidth(t));
    return ticks.size() < 2 || step / (hi - lo) * plot_w >= widest + 18;
  });
}

void DrawPanel(cv::Mat& img, const Panel& p, const PanelGeometry& g, const PanelAxes& pa) {
  Mapper m;
  m.y = pa.y;
  m.x = BuildXAxis(p, g.plot.width);
  m.size = g.plot.size();
  cv::Mat plot = img(g.plot);
  cv::Mat mask(plot.size(), CV_8U, cv::Scalar(0));  // data pixels, for the legend placement

  // shaded intervals
  for (const auto& sh : p.shades) {
    if (!std::isfinite(sh.x0) || !std::isfinite(sh.x1)) continue;
    const double a = std::clamp(m.X(std::min(sh.x0, sh.x1)), -1.0, plot.cols + 1.0);
    const double b = std::clamp(m.X(std::max(sh.x0, sh.x1)), -1.0, plot.cols + 1.0);
    cv::Rect r(static_cast<int>(std::lround(a)), 0, std::max(1, static_cast<int>(std::lround(b - a))), plot.rows);
    r &= cv::Rect(0, 0, plot.cols, plot.rows);
    if (r.area() <= 0) continue;
    cv::Mat s = plot(r);
    cv::Mat fill(s.size(), s.type(), kShade);
    cv::addWeighted(s, 1.0 - kShadeAlpha, fill, kShadeAlpha, 0.0, s);
  }
  // grid
  for (const double v : m.y.minor) {
    const double y = m.Y(v);
    cv::line(plot, Fixed(Pt(0, y)), Fixed(Pt(plot.cols - 1, y)), kGridMinor, 1, cv::LINE_AA, kShift);
  }
  for (const auto& t : m.y.major) {
    const double y = m.Y(t.v);
    cv::line(plot, Fixed(Pt(0, y)), Fixed(Pt(plot.cols - 1, y)), kGridMajor, 1, cv::LINE_AA, kShift);
  }
  for (const auto& t : m.x.major) {
    const double x = m.X(t.v);
    cv::line(plot, Fixed(Pt(x, 0)), Fixed(Pt(x, plot.rows - 1)), kGridMajor, 1, cv::LINE_AA, kShift);
  }
  if (pa.empty) {
    const std::string s = "no data";
    const cv::Size sz = TextSize(s, kLabelFont);
    PutText(plot, s, cv::Point((plot.cols - sz.width) / 2, (plot.rows + sz.height) / 2), kLabelFont,
            cv::Scalar(150, 150, 150));
  }

  // data
  int next_colour = 0;
  std::vector<LegendEntry> legend;
  for (const auto& s : p.series) {
    const cv::Scalar c = Colour(s.color, &next_colour);
    for (auto& run : SeriesRuns(s, m, p.log_y)) {
      if (s.style == Style::kMarkers) {
        DrawMarkers(plot, mask, run, c);
      } else {
        const std::vector<Pt> pts = CompressColumns(run);
        DrawPolyline(plot, pts, c, kLineThickness, s.dashed);
        DrawPolyline(mask, pts, cv::Scalar(255), kLineThickness + 2, false);
      }
    }
    if (!s.label.empty()) legend.push_back({s.label, c, s.style, s.dashed, false});
  }
  for (const auto& sh : p.shades) {
    if (!sh.label.empty()) legend.push_back({sh.label, kShade, Style::kLine, false, true});
  }

  // horizontal lines (thresholds) and vertical markers, labels boxed so they stay readable
  // markers and thresholds: dark grey unless a palette colour is asked for
  const auto marker_colour = [](int idx) {
    if (idx < -1) throw PlotError("plot: line colour index < -1");
    return idx == -1 ? kMarkerGrey : kPalette[idx % kPaletteSize];
  };
  std::vector<cv::Rect> placed;
  for (const auto& h : p.hlines) {
    if (!std::isfinite(h.y) || (p.log_y && h.y <= 0.0)) continue;
    const cv::Scalar c = marker_colour(h.color);
    const double y = m.Yval(h.y);
    DrawPolyline(plot, {Pt(0, y), Pt(plot.cols - 1, y)}, c, 2, h.dashed);
    DrawPolyline(mask, {Pt(0, y), Pt(plot.cols - 1, y)}, cv::Scalar(255), 4, false);
  }
  for (const auto& v : p.vlines) {
    if (!std::isfinite(v.x)) continue;
    const cv::Scalar c = marker_colour(v.color);
    const double x = m.X(v.x);
    DrawPolyline(plot, {Pt(x, 0), Pt(x, plot.rows - 1)}, c, 2, false);
    DrawPolyline(mask, {Pt(x, 0), Pt(x, plot.rows - 1)}, cv::Scalar(255), 4, false);
  }
  for (const auto& h : p.hlines) {
    if (h.label.empty() || !std::isfinite(h.y) || (p.log_y && h.y <= 0.0)) continue;
    const double y = m.Yval(h.y);
    const cv::Size sz = TextSize(h.label, kSmallFont);
    int ty = static_cast<int>(y) - 6;
    if (ty - sz.height < 4) ty = static_cast<int>(y) + sz.height + 8;  // no room above: below
    cv::Point org(plot.cols - sz.width - 10, ty);
    PutTextBoxed(plot, h.label, org, kSmallFont, marker_colour(h.color));
    placed.emplace_back(org.x - 3, org.y - sz.height - 3, sz.width + 6, sz.height + 8);
  }
  for (const auto& v : p.vlines) {
    if (v.label.empty() || !std::isfinite(v.x)) continue;
    const double x = m.X(v.x);
    if (x < -1 || x > plot.cols) continue;
    const cv::Size sz = TextSize(v.label, kSmallFont);
    int tx = static_cast<int>(x) + 6;
    if (tx + sz.width + 4 > plot.cols) tx = static_cast<int>(x) - 6 - sz.width;
    int ty = 6 + sz.height;
    // stagger downwards until clear of the labels already placed
    for (int k = 0; k < 20; ++k) {
      const cv::Rect r(tx - 3, ty - sz.height - 3, sz.width + 6, sz.height + 8);
      bool clash = false;
      for (const auto& q : placed) clash = clash || (r & q).area() > 0;
      if (!clash) break;
      ty += sz.height + 8;
    }
    PutTextBoxed(plot, v.label, cv::Point(tx, ty), kSmallFont, marker_colour(v.color));
    placed.emplace_back(tx - 3, ty - sz.height - 3, sz.width + 6, sz.height + 8);
    cv::rectangle(mask, placed.back(), cv::Scalar(255), cv::FILLED);
  }
  for (const auto& r : placed) cv::rectangle(mask, r, cv::Scalar(255), cv::FILLED);

  DrawLegend(plot, mask, legend);

  // frame, ticks and tick labels (outside the plot area)
  cv::rectangle(img, cv::Rect(g.plot.x - 1, g.plot.y - 1, g.plot.width + 2, g.plot.height + 2), kFrame, 1, cv::LINE_8);
  const int label_h = TextSize("0", kTickFont).height;
  for (const auto& t : m.y.major) {
    const int y = g.plot.y + static_cast<int>(std::lround(m.Y(t.v)));
    cv::line(img, cv::Point(g.plot.x - 1 - kTickLen, y), cv::Point(g.plot.x - 2, y), kFrame, 1);
    if (t.text.empty()) continue;
    const int w = TickLabelWidth(t);
    DrawTickLabel(img, t, cv::Point(g.plot.x - kTickLen - 6 - w, y + label_h / 2));
  }
  for (const double v : m.y.minor) {
    const int y = g.plot.y + static_cast<int>(std::lround(m.Y(v)));
    cv::line(img, cv::Point(g.plot.x - 1 - kTickLen / 2, y), cv::Point(g.plot.x - 2, y), kFrame, 1);
  }
  for (const auto& t : m.x.major) {
    const int x = g.plot.x + static_cast<int>(std::lround(m.X(t.v)));
    const int yb = g.plot.y + g.plot.height;
    cv::line(img, cv::Point(x, yb + 1), cv::Point(x, yb + kTickLen), kFrame, 1);
    const int w = TickLabelWidth(t);
    DrawTickLabel(img, t, cv::Point(x - w / 2, yb + kTickLen + 6 + label_h));
  }

  // titles and axis labels
  if (!p.title.empty()) {
    const cv::Size sz = TextSize(p.title, kTitleFont);
    PutText(img, p.title, cv::Point(g.plot.x + (g.plot.width - sz.width) / 2, g.plot.y - 11), kTitleFont, kText);
  }
  if (!p.xlabel.empty()) {
    const cv::Size sz = TextSize(p.xlabel, kLabelFont);
    PutText(img, p.xlabel,
            cv::Point(g.plot.x + (g.plot.width - sz.width) / 2,
                      g.plot.y + g.plot.height + kTickLen + 6 + label_h + 12 + sz.height),
            kLabelFont, kText);
  }
  if (!p.ylabel.empty()) {
    const int cx = g.panel.x + 8 + TextSize(p.ylabel, kLabelFont).height / 2;
    PutTextVertical(img, p.ylabel, cx, g.plot.y + g.plot.height / 2, kLabelFont);
  }
}

std::vector<uint8_t> Render(const Figure& fig) {
  Validate(fig);
  const int title_band = fig.title.empty() ? 0 : kFigTitleBand;
  const int n = static_cast<int>(fig.panels.size());
  const int height = title_band + n * fig.panel_height;
  cv::Mat img(height, fig.width, CV_8UC3, kWhite);

  // vertical layout first (the y ticks depend on it), then one left margin for all panels
  std::vector<PanelAxes> axes;
  std::vector<int> top(n), plot_h(n);
  int left = 0;
  for (int i = 0; i < n; ++i) {
    const Panel& p = fig.panels[i];
    top[i] = p.title.empty() ? 14 : 36;
    plot_h[i] = std::max(20, fig.panel_height - top[i] - kBottomMargin);
    axes.push_back(BuildYAxis(p, plot_h[i]));
    const int ylabel_band = TextSize("Ag", kLabelFont).height + 16;
    left = std::max(left, ylabel_band + axes.back().y_label_w + kTickLen + 10);
  }
  left = std::max(left, 50);
  for (int i = 0; i < n; ++i) {
    PanelGeometry g;
    g.panel = cv::Rect(0, title_band + i * fig.panel_height, fig.width, fig.panel_height);
    g.plot = cv::Rect(left, g.panel.y + top[i], std::max(20, fig.width - left - kRightMargin), plot_h[i]);
    DrawPanel(img, fig.panels[i], g, axes[i]);
  }
  if (!fig.title.empty()) {
    const cv::Size sz = TextSize(fig.title, kFigTitleFont);
    PutText(img, fig.title, cv::Point((fig.width - sz.width) / 2, (title_band + sz.height) / 2 + 4), kFigTitleFont,
            kText);
  }
  std::vector<uint8_t> png;
  try {
    if (!cv::imencode(".png", img, png)) throw PlotError("plot: PNG encoding failed");
  } catch (const cv::Exception& e) {
    throw PlotError(std::string("plot: PNG encoding failed: ") + e.what());
  }
  return png;
}

}  // namespace

}  // namespace helisim::plot

// The module's one entry point (tools/plot_loader.cpp calls it through common::ModuleSymbol):
// renders `figure` and writes it to `path`; false with the reason in `error` on failure.
extern "C" bool helisim_plot_save_png(const helisim::plot::Figure* figure, const std::string* path,
                                      std::string* error) {
  using helisim::plot::PlotError;
  try {
    const std::vector<uint8_t> png = helisim::plot::Render(*figure);
    std::ofstream out(*path, std::ios::binary | std::ios::trunc);
    if (!out) throw PlotError("plot: cannot open '" + *path + "' for writing");
    out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    out.close();
    if (!out) throw PlotError("plot: writing '" + *path + "' failed");
    return true;
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
}
