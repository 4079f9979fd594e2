#include "tools/plot.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <unistd.h>

#include <gtest/gtest.h>

namespace helisim::plot {
namespace {

namespace fs = std::filesystem;

// the first palette entries (BGR), as documented in tools/plot.cpp: Okabe-Ito
const cv::Vec3b kBlue(178, 114, 0), kVermillion(0, 94, 213), kGreen(115, 158, 0), kPurple(167, 121, 204),
    kOrange(0, 159, 230), kSky(233, 180, 86);

fs::path TempPng(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("helisim_plot_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

cv::Mat SaveAndRead(const Figure& f, const std::string& name) {
  const fs::path p = TempPng(name);
  SavePng(f, p.string());
  cv::Mat img = cv::imread(p.string(), cv::IMREAD_COLOR);
  EXPECT_FALSE(img.empty()) << p;
  return img;
}

bool Near(const cv::Vec3b& a, const cv::Vec3b& b, int tol = 24) {
  return std::abs(a[0] - b[0]) <= tol && std::abs(a[1] - b[1]) <= tol && std::abs(a[2] - b[2]) <= tol;
}

/// Pixels of one colour: count, mean row and column, column extent.
struct Blob {
  int count = 0;
  double row = 0, col = 0;
  int col_min = 1 << 30, col_max = -1, row_min = 1 << 30, row_max = -1;
};

Blob Find(const cv::Mat& img, const cv::Vec3b& c, cv::Rect where = cv::Rect()) {
  if (where.area() == 0) where = cv::Rect(0, 0, img.cols, img.rows);
  Blob b;
  for (int r = where.y; r < where.y + where.height; ++r) {
    for (int k = where.x; k < where.x + where.width; ++k) {
      if (!Near(img.at<cv::Vec3b>(r, k), c)) continue;
      ++b.count;
      b.row += r;
      b.col += k;
      b.col_min = std::min(b.col_min, k);
      b.col_max = std::max(b.col_max, k);
      b.row_min = std::min(b.row_min, r);
      b.row_max = std::max(b.row_max, r);
    }
  }
  if (b.count > 0) {
    b.row /= b.count;
    b.col /= b.count;
  }
  return b;
}

Series Line(std::vector<double> x, std::vector<double> y, int colour, std::string label = "") {
  Series s;
  s.label = std::move(label);
  s.x = std::move(x);
  s.y = std::move(y);
  s.color = colour;
  return s;
}

TEST(Plot, SizeIsWidthByPanelsTimesHeight) {
  Figure f;
  f.width = 640;
  f.panel_height = 200;
  f.panels.resize(2);
  f.panels[0].series.push_back(Line({0, 1}, {0, 1}, -1));
  const cv::Mat img = SaveAndRead(f, "size.png");
  EXPECT_EQ(img.cols, 640);
  EXPECT_EQ(img.rows, 400);
  f.title = "with a title";
  const cv::Mat titled = SaveAndRead(f, "size_title.png");
  EXPECT_EQ(titled.cols, 640);
  EXPECT_GT(titled.rows, 400);
  EXPECT_LT(titled.rows, 480);
}

TEST(Plot, LinearAxisPutsCurvesWhereTheDataSay) {
  Figure f;
  f.width = 900;
  f.panel_height = 400;
  Panel p;
  p.xlabel = "t (s)";
  p.ylabel = "y (m)";
  // unlabelled series, so that no legend sample adds pixels of their colours
  p.series.push_back(Line({0, 10}, {0, 0}, 0));      // y = 0, blue
  p.series.push_back(Line({0, 10}, {10, 10}, 1));    // y = 10, vermillion
  p.series.push_back(Line({0, 10}, {5, 5}, 2));      // y = 5, green
  p.series.push_back(Line({0, 10}, {2.5, 2.5}, 4));  // y = 2.5, orange
  p.vlines.push_back({2.5, "", 5});                  // x = 2.5, sky blue
  f.panels.push_back(p);
  const cv::Mat img = SaveAndRead(f, "linear.png");
  const Blob a = Find(img, kBlue), b = Find(img, kVermillion), c = Find(img, kGreen), d = Find(img, kOrange),
             v = Find(img, kSky);
  ASSERT_GT(a.count, 100);
  ASSERT_GT(b.count, 100);
  ASSERT_GT(c.count, 100);
  ASSERT_GT(d.count, 100);
  ASSERT_GT(v.count, 100);
  // y grows upwards and the plot uses most of the panel
  EXPECT_GT(a.row, b.row + 0.6 * f.panel_height);
  // linear mapping: y = 5 halfway, y = 2.5 a quarter of the way from y = 0 to y = 10
  EXPECT_NEAR(c.row, 0.5 * (a.row + b.row), 2.0);
  EXPECT_NEAR(d.row, a.row + 0.25 * (b.row - a.row), 2.0);
  // lines are thin and horizontal
  EXPECT_LE(c.row_max - c.row_min, 4);
  // x: the data span the axis exactly (tight x range); the marker at 2.5 sits a quarter in
  EXPECT_GT(a.col_max - a.col_min, 0.8 * f.width);
  EXPECT_NEAR(v.col, a.col_min + 0.25 * (a.col_max - a.col_min), 2.0);
  EXPECT_LE(v.col_max - v.col_min, 4);
}

TEST(Plot, LogAxisIsLogarithmic) {
  Figure f;
  f.width = 700;
  f.panel_height = 360;
  Panel p;
  p.log_y = true;
  p.series.push_back(Line({0, 1}, {1, 1}, 0));
  p.series.push_back(Line({0, 1}, {100, 100}, 1));
  p.series.push_back(Line({0, 1}, {10, 10}, 2));
  p.series.push_back(Line({0, 0.5, 1}, {-1, 0, -3}, 3));  // non-positive: dropped
  f.panels.push_back(p);
  const cv::Mat img = SaveAndRead(f, "log.png");
  const Blob a = Find(img, kBlue), b = Find(img, kVermillion), c = Find(img, kGreen);
  ASSERT_GT(a.count, 100);
  ASSERT_GT(b.count, 100);
  EXPECT_GT(a.row, b.row + 50);
  EXPECT_NEAR(c.row, 0.5 * (a.row + b.row), 2.0);
  EXPECT_EQ(Find(img, kPurple).count, 0);
}

TEST(Plot, NanBreaksTheLine) {
  Figure f;
  f.width = 800;
  f.panel_height = 300;
  Panel p;
  std::vector<double> x, y;
  for (int i = 0; i <= 100; ++i) {
    x.push_back(i);
    y.push_back((i > 40 && i < 60) ? std::numeric_limits<double>::quiet_NaN() : 1.0);
  }
  p.series.push_back(Line(x, y, 0));
  p.series.push_back(Line({0, 100}, {0, 0}, 1));  // fixes the y range
  f.panels.push_back(p);
  const cv::Mat img = SaveAndRead(f, "nan.png");
  const Blob all = Find(img, kBlue);
  ASSERT_GT(all.count, 100);
  const auto column_of = [&](double xv) {
    return static_cast<int>(std::lround(all.col_min + xv / 100.0 * (all.col_max - all.col_min)));
  };
  const auto count_in_column = [&](double xv) {
    return Find(img, kBlue, cv::Rect(column_of(xv) - 1, 0, 3, img.rows)).count;
  };
  EXPECT_GT(count_in_column(20), 0);
  EXPECT_GT(count_in_column(80), 0);
  EXPECT_EQ(count_in_column(50), 0);
}

TEST(Plot, HugeSeriesKeepsASingleSampleSpike) {
  Figure f;
  f.width = 800;
  f.panel_height = 300;
  Panel p;
  const int n = 1000000;
  std::vector<double> x(n), y(n, 0.0);
  for (int i = 0; i < n; ++i) x[i] = i;
  y[n / 2 + 17] = 1.0;  // one sample in a million
  p.series.push_back(Line(x, y, 0));
  p.series.push_back(Line({0, 1e4}, {1.0, 1.0}, 1));  // reference at y = 1 (left end only)
  f.panels.push_back(p);
  const cv::Mat img = SaveAndRead(f, "spike.png");
  const Blob ref = Find(img, kVermillion);
  ASSERT_GT(ref.count, 0);
  // blue pixels at the height of y = 1: only the spike can put them there
  const Blob top = Find(img, kBlue, cv::Rect(0, static_cast<int>(ref.row) - 2, img.cols, 5));
  ASSERT_GT(top.count, 0);
  const Blob base = Find(img, kBlue);
  EXPECT_NEAR(top.col, base.col_min + 0.5 * (base.col_max - base.col_min), 3.0);
}

TEST(Plot, DegenerateInputsStillRender) {
  Figure f;
  f.width = 600;
  f.panel_height = 240;
  f.title = "degenerate";
  Panel empty;  // nothing at all
  empty.title = "empty";
  Panel p;
  p.title = "constant, empty, all-NaN, markers, step, dashed";
  p.series.push_back(Line({0, 1, 2}, {3, 3, 3}, 0, "constant"));
  p.series.push_back(Line({}, {}, 1, "empty"));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  p.series.push_back(Line({0, 1}, {nan, nan}, 2, "all NaN"));
  Series m = Line({0, 1, 2}, {2.9, 3.1, 3.0}, 3, "markers");
  m.style = Style::kMarkers;
  Series s = Line({0, 1, 2}, {2.8, 3.2, 3.0}, 4, "step");
  s.style = Style::kStep;
  s.dashed = true;
  p.series.push_back(m);
  p.series.push_back(s);
  p.shades.push_back({0.5, 1.5, "window"});
  p.hlines.push_back({3.05, "limit"});
  p.vlines.push_back({1.0, "event"});
  Panel lg;
  lg.log_y = true;
  lg.series.push_back(Line({0, 1}, {0.0, -1.0}, 0));  // nothing positive
  f.panels = {empty, p, lg};
  const cv::Mat img = SaveAndRead(f, "degenerate.png");
  EXPECT_EQ(img.cols, 600);
  // the constant series is drawn (its range was widened), away from the panel's edges
  const Blob c = Find(img, kBlue, cv::Rect(0, f.panel_height + 46, img.cols, f.panel_height));
  ASSERT_GT(c.count, 50);
}

TEST(Plot, Errors) {
  Figure f;
  f.panels.resize(1);
  f.panels[0].series.push_back(Line({0, 1}, {0, 1}, -1));
  EXPECT_THROW(SavePng(f, "/nonexistent-helisim-dir/x/plot.png"), PlotError);
  const fs::path dir = TempPng("a_directory");
  fs::create_directories(dir);
  EXPECT_THROW(SavePng(f, dir.string()), PlotError);
  Figure bad = f;
  bad.panels[0].series[0].y.pop_back();
  EXPECT_THROW(SavePng(bad, TempPng("bad.png").string()), PlotError);
  Figure none;
  EXPECT_THROW(SavePng(none, TempPng("none.png").string()), PlotError);
  Figure tiny = f;
  tiny.width = 10;
  EXPECT_THROW(SavePng(tiny, TempPng("tiny.png").string()), PlotError);
}

}  // namespace
}  // namespace helisim::plot
