// Tests of render/plot.h: the documented layout (image size, where a value
// lands), line breaks at NaN/inf, degenerate data, line width and dashes,
// marker lines, text and the legend with and without a font, byte-identical
// output, errors, and speed on report-sized data. PNGs are read back with
// ReadPngRgb.
#include "render/plot.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <sstream>

#include "render/png_io.h"
#include "render/text_overlay.h"
#include "sim/error.h"
#include "support/world_fixture.h"

namespace fathom::render {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr uint32_t kRed = 0xff0000, kBlue = 0x1f77b4;

struct Image {
  int w = 0, h = 0;
  std::vector<uint8_t> rgb;
  const uint8_t* At(int x, int y) const { return &rgb[(static_cast<size_t>(y) * w + x) * 3]; }
  bool Red(int x, int y) const {
    const uint8_t* p = At(x, y);
    return p[0] > 180 && p[1] < 90 && p[2] < 90;
  }
  bool Dark(int x, int y) const {
    const uint8_t* p = At(x, y);
    return p[0] < 100 && p[1] < 100 && p[2] < 100;
  }
  int Count(int x0, int y0, int x1, int y1, bool (Image::*pred)(int, int) const) const {
    int n = 0;
    for (int y = std::max(y0, 0); y < std::min(y1, h); ++y)
      for (int x = std::max(x0, 0); x < std::min(x1, w); ++x) n += (this->*pred)(x, y);
    return n;
  }
};

Image Write(const PlotFigure& f, const std::string& name = "plot.png") {
  const std::string path = testing::TempDir("plot") + "/" + name;
  WritePlotPng(path, f);
  Image im;
  im.rgb = ReadPngRgb(path, &im.w, &im.h);
  return im;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// plot.h's layout: panel i's axes box and the linear maps of its axes.
struct Axes {
  double x0, y0, x1, y1;           // px
  double xlo, xhi, ylo, yhi;       // data limits after the 5 % margin
  double Px(double x) const { return x0 + (x - xlo) / (xhi - xlo) * (x1 - x0); }
  double Py(double y) const { return y1 - (y - ylo) / (yhi - ylo) * (y1 - y0); }
};
Axes AxesOf(const PlotFigure& f, int panel, double xmin, double xmax, double ymin, double ymax) {
  const int top = (f.title.empty() ? 0 : kPlotTitleHeight) + panel * f.panel_height;
  const double mx = (xmax - xmin) * kPlotRangeMargin, my = (ymax - ymin) * kPlotRangeMargin;
  return {double(kPlotMarginLeft), double(top + kPlotMarginTop), double(f.width - kPlotMarginRight),
          double(top + f.panel_height - kPlotMarginBottom), xmin - mx, xmax + mx, ymin - my, ymax + my};
}

PlotSeries Line(std::vector<double> x, std::vector<double> y, uint32_t rgb, const std::string& label = "") {
  PlotSeries s;
  s.x = std::move(x), s.y = std::move(y), s.rgb = rgb, s.label = label;
  return s;
}
PlotSeries Horizontal(double y, double x0, double x1, int n, uint32_t rgb) {
  PlotSeries s = Line({}, {}, rgb);
  for (int i = 0; i < n; ++i) s.x.push_back(x0 + (x1 - x0) * i / (n - 1)), s.y.push_back(y);
  return s;
}

// Sets $FATHOM_FONT for one scope.
class ScopedFont {
 public:
  explicit ScopedFont(const std::string& path) {
    if (const char* old = getenv("FATHOM_FONT")) old_ = old, had_ = true;
    setenv("FATHOM_FONT", path.c_str(), 1);
  }
  ~ScopedFont() { had_ ? setenv("FATHOM_FONT", old_.c_str(), 1) : unsetenv("FATHOM_FONT"); }

 private:
  std::string old_;
  bool had_ = false;
};

TEST(Plot, ImageIsWidthByTitleBandPlusPanels) {
  PlotFigure f;
  f.width = 900, f.panel_height = 220;
  f.panels.resize(3);
  f.panels[0].series.push_back(Horizontal(1, 0, 1, 2, kBlue));
  Image im = Write(f);
  EXPECT_EQ(im.w, 900);
  EXPECT_EQ(im.h, 3 * 220);
  f.title = "Surge";
  im = Write(f);
  EXPECT_EQ(im.w, 900);
  EXPECT_EQ(im.h, kPlotTitleHeight + 3 * 220);
}

TEST(Plot, RedLinesLandOnTheirRowsInTheirPanelsAndNowhereElse) {
  PlotFigure f;
  f.title = "Velocities";
  f.width = 800;
  f.panels.resize(3);
  f.panels[0].series.push_back(Line({0, 5}, {-3, 7}, kBlue));
  f.panels[1].series.push_back(Line({0, 10}, {0, 2}, kBlue));      // y range [0, 2]
  f.panels[1].series.push_back(Horizontal(1, 0, 10, 1001, kRed));  // on top
  f.panels[2].series.push_back(Line({0, 10}, {0, 10}, kBlue));     // y range [0, 10]: the margin matters
  f.panels[2].series.push_back(Horizontal(0.5, 2, 10, 50, kRed));
  const Image im = Write(f);
  struct Expected {
    Axes ax;
    double y, x0, x1;
  };
  const Expected lines[] = {{AxesOf(f, 1, 0, 10, 0, 2), 1, 0, 10}, {AxesOf(f, 2, 0, 10, 0, 10), 0.5, 2, 10}};
  EXPECT_NEAR(lines[0].ax.Py(1), 0.5 * (lines[0].ax.y0 + lines[0].ax.y1), 1e-9);
  for (int y = 0; y < im.h; ++y)
    for (int x = 0; x < im.w; ++x)
      if (im.Red(x, y)) {
        const int panel = (y - kPlotTitleHeight) / f.panel_height;
        ASSERT_TRUE(panel == 1 || panel == 2) << x << "," << y;
        const Expected& e = lines[panel - 1];
        ASSERT_LE(std::abs(y + 0.5 - e.ax.Py(e.y)), 2.0) << x << "," << y;
        ASSERT_GE(x, e.ax.Px(e.x0) - 2) << x << "," << y;
        ASSERT_LE(x, e.ax.Px(e.x1) + 2) << x << "," << y;
      }
  // Unbroken from end to end.
  for (const Expected& e : lines) {
    const int top = static_cast<int>(e.ax.y0), bottom = static_cast<int>(e.ax.y1);
    for (int x = static_cast<int>(e.ax.Px(e.x0)) + 2; x < e.ax.Px(e.x1) - 2; ++x)
      ASSERT_GE(im.Count(x, top, x + 1, bottom, &Image::Red), 1) << "column " << x;
  }
  // Anti-aliased: the blue diagonals have partly covered (light blue) pixels.
  const Axes& ax = lines[0].ax;
  int partial = 0;
  for (int y = static_cast<int>(ax.y0); y < ax.y1; ++y)
    for (int x = static_cast<int>(ax.x0); x < ax.x1; ++x) {
      const uint8_t* p = im.At(x, y);
      partial += p[2] > 200 && p[0] > 60 && p[0] < 220 && std::abs(p[0] - p[1]) > 20;
    }
  EXPECT_GT(partial, 50);
}

TEST(Plot, NonFinitePointsBreakTheLine) {
  PlotFigure f;
  f.panels.resize(1);
  PlotSeries s = Horizontal(1, 0, 10, 101, kRed);  // x = 0, 0.1, ..., 10
  for (int i = 41; i <= 59; ++i) s.y[i] = kNaN;    // nothing between x = 4 and 6
  s.x[80] = std::numeric_limits<double>::infinity();  // nor between 7.9 and 8.1
  f.panels[0].series.push_back(s);
  const Image im = Write(f);
  // y is constant: the line is at the box's middle.
  const Axes ax = AxesOf(f, 0, 0, 10, 0.9, 1.1);
  auto red_in = [&](double xa, double xb) {
    return im.Count(static_cast<int>(std::floor(ax.Px(xa))), 0, static_cast<int>(std::ceil(ax.Px(xb))), im.h,
                    &Image::Red);
  };
  EXPECT_EQ(im.Count(static_cast<int>(ax.Px(4)) + 3, 0, static_cast<int>(ax.Px(6)) - 2, im.h, &Image::Red), 0);
  EXPECT_EQ(im.Count(static_cast<int>(ax.Px(7.9)) + 3, 0, static_cast<int>(ax.Px(8.1)) - 2, im.h, &Image::Red), 0);
  EXPECT_GT(red_in(1, 3.9), ax.Px(3.9) - ax.Px(1) - 2);
  EXPECT_GT(red_in(6.1, 7.8), ax.Px(7.8) - ax.Px(6.1) - 2);
  EXPECT_GT(red_in(8.2, 9.9), ax.Px(9.9) - ax.Px(8.2) - 2);
  EXPECT_EQ(im.Count(0, 0, im.w, static_cast<int>(ax.Py(1)) - 3, &Image::Red), 0);
  EXPECT_EQ(im.Count(0, static_cast<int>(ax.Py(1)) + 3, im.w, im.h, &Image::Red), 0);
}

TEST(Plot, ConstantEmptyAndAllNanSeriesAreDrawableAndSingletonsAreDots) {
  PlotFigure f;
  f.panels.resize(4);
  f.panels[0].series.push_back(Horizontal(3, 0, 10, 50, kRed));
  f.panels[0].series.push_back(Line({}, {}, kRed, "empty"));
  f.panels[0].series.push_back(Line({1, 2, 3}, {kNaN, kNaN, kNaN}, kRed, "all NaN"));
  f.panels[1].series.push_back(Line({}, {}, kRed));  // only empty data: nothing red
  f.panels[1].series.push_back(Line({kNaN}, {kNaN}, kRed));
  f.panels[1].vlines = {kNaN};
  // panels[2] has no series.
  f.panels[3].series.push_back(Line({2, kNaN}, {5, 1}, kRed));  // one finite point
  const Image im = Write(f);
  ASSERT_EQ(im.w, f.width);
  ASSERT_EQ(im.h, 4 * f.panel_height);
  // The constant series sits on the middle row of its panel, across the box.
  const Axes a0 = AxesOf(f, 0, 0, 10, 2.7, 3.3);
  const double mid = 0.5 * (a0.y0 + a0.y1);
  EXPECT_NEAR(a0.Py(3), mid, 1e-9);
  EXPECT_EQ(im.Count(0, 0, im.w, static_cast<int>(mid) - 2, &Image::Red), 0);
  EXPECT_EQ(im.Count(0, static_cast<int>(mid) + 3, im.w, f.panel_height, &Image::Red), 0);
  EXPECT_GT(im.Count(0, 0, im.w, f.panel_height, &Image::Red), a0.Px(10) - a0.Px(0) - 4);
  EXPECT_EQ(im.Count(0, f.panel_height, im.w, 3 * f.panel_height, &Image::Red), 0);
  // The single point is a dot at the middle of its box (constant on both axes).
  const Axes a3 = AxesOf(f, 3, 0, 1, 0, 1);
  const int cx = static_cast<int>(0.5 * (a3.x0 + a3.x1)), cy = static_cast<int>(0.5 * (a3.y0 + a3.y1));
  const int dot = im.Count(cx - 3, cy - 3, cx + 4, cy + 4, &Image::Red);
  EXPECT_GE(dot, 1);
  EXPECT_EQ(im.Count(0, 3 * f.panel_height, im.w, im.h, &Image::Red), dot);
}

TEST(Plot, LineWidthAndDashesAreHonoured) {
  PlotFigure f;
  f.width = 600;
  f.panels.resize(2);
  PlotSeries wide = Horizontal(0.37, 0, 1, 2, kRed);
  wide.width_px = 6;
  f.panels[0].series.push_back(wide);
  PlotSeries dashed = Horizontal(0.37, 0, 1, 400, kRed);
  dashed.dashed = true;
  f.panels[1].series.push_back(dashed);
  const Image im = Write(f);
  const Axes a0 = AxesOf(f, 0, 0, 1, 0, 1);
  for (int x = static_cast<int>(a0.Px(0.1)); x < a0.Px(0.9); x += 17) {
    const int rows = im.Count(x, 0, x + 1, f.panel_height, &Image::Red);
    EXPECT_GE(rows, 5) << x;
    EXPECT_LE(rows, 7) << x;
  }
  // Dashes: most columns of the line red, and a gap every ~12 px.
  const Axes a1 = AxesOf(f, 1, 0, 1, 0, 1);
  int red_cols = 0, gaps = 0, cols = 0;
  bool prev = true;
  for (int x = static_cast<int>(a1.Px(0)) + 2; x < a1.Px(1) - 2; ++x, ++cols) {
    const bool red = im.Count(x, f.panel_height, x + 1, im.h, &Image::Red) > 0;
    red_cols += red;
    gaps += prev && !red;
    prev = red;
  }
  EXPECT_GT(red_cols, 0.45 * cols);
  EXPECT_LT(red_cols, 0.85 * cols);
  EXPECT_GE(gaps, cols / 16);
  EXPECT_LE(gaps, cols / 9);
}

TEST(Plot, MarkerLinesAreGreyDashedAndWidenTheXRange) {
  PlotFigure f;
  f.width = 700;
  f.panels.resize(1);
  f.panels[0].series.push_back(Horizontal(1, 0, 10, 11, kBlue));
  f.panels[0].vlines = {5, 20};
  const Image im = Write(f);
  const Axes ax = AxesOf(f, 0, 0, 20, 0.9, 1.1);
  auto grey = [&](int x, int y) {
    const uint8_t* p = im.At(x, y);
    return p[0] < 200 && std::abs(p[0] - p[1]) < 4 && std::abs(p[1] - p[2]) < 4;
  };
  for (double v : {5.0, 20.0}) {
    const int col = static_cast<int>(ax.Px(v));
    int rows = 0, span = 0;
    for (int y = static_cast<int>(ax.y0) + 1; y < ax.y1 - 1; ++y, ++span)
      rows += grey(col - 1, y) || grey(col, y) || grey(col + 1, y);
    EXPECT_GT(rows, 0.4 * span) << v;
    EXPECT_LT(rows, 0.9 * span) << v;  // dashed
  }
}

TEST(Plot, TextAndLegendAppearWithAFont) {
  if (DefaultFontPath().empty()) GTEST_SKIP() << "no font installed (fonts-dejavu-core)";
  PlotFigure f;
  f.title = "Surge velocity";
  f.panels.resize(1);
  f.panels[0].title = "u (\xce\xbd: UTF-8)";
  f.panels[0].x_label = "t [s]";
  f.panels[0].y_label = "u [m/s]";
  f.panels[0].series.push_back(Line({0, 10}, {2, 0}, kRed, "measured"));  // clear of the legend
  const Image im = Write(f);
  const Axes ax = AxesOf(f, 0, 0, 10, 0, 2);
  EXPECT_GT(im.Count(0, 0, im.w, kPlotTitleHeight, &Image::Dark), 40);                            // title
  EXPECT_GT(im.Count(0, kPlotTitleHeight, im.w, static_cast<int>(ax.y0) - 1, &Image::Dark), 10);  // panel title
  EXPECT_GT(im.Count(0, static_cast<int>(ax.y0), 20, static_cast<int>(ax.y1), &Image::Dark), 20);  // y label
  EXPECT_GT(im.Count(22, static_cast<int>(ax.y0), static_cast<int>(ax.x0) - 6, static_cast<int>(ax.y1),
                     &Image::Dark), 20);  // y tick labels
  EXPECT_GT(im.Count(0, static_cast<int>(ax.y1) + 5, im.w, im.h, &Image::Dark), 40);  // x ticks and label
  // The legend's red swatch, top right of the box, where the line is not.
  EXPECT_GT(im.Count(static_cast<int>(ax.x1) - 200, static_cast<int>(ax.y0) + 8, static_cast<int>(ax.x1),
                     static_cast<int>(ax.y0) + 40, &Image::Red), 15);
}

TEST(Plot, WithoutAFontThereIsNoTextButStillAPlot) {
  PlotFigure f;
  f.title = "Surge velocity";
  f.panels.resize(1);
  f.panels[0].title = "u";
  f.panels[0].series.push_back(Horizontal(1, 0, 10, 11, kRed));
  f.panels[0].series[0].label = "measured";
  const std::string dir = testing::TempDir("plot_font");
  { std::ofstream(dir + "/not_a_font.ttf") << "hello, this is not a TrueType font"; }
  for (const std::string font : {dir + "/missing.ttf", dir + "/not_a_font.ttf"}) {
    ScopedFont scoped(font);
    const Image im = Write(f);
    EXPECT_EQ(im.Count(0, 0, im.w, kPlotTitleHeight + kPlotMarginTop - 2, &Image::Dark), 0) << font;
    EXPECT_GT(im.Count(0, 0, im.w, im.h, &Image::Red), 500) << font;
  }
}

TEST(Plot, SameInputGivesIdenticalBytes) {
  PlotFigure f;
  f.title = "Identification";
  f.panels.resize(2);
  for (int p = 0; p < 2; ++p) {
    PlotSeries s = Line({}, {}, kBlue, "measured"), m = Line({}, {}, 0xd62728, "simulated");
    m.dashed = true;
    for (int i = 0; i < 500; ++i)
      s.x.push_back(0.1 * i), s.y.push_back(std::sin(0.05 * i + p)), m.x.push_back(0.1 * i),
          m.y.push_back(0.9 * std::sin(0.05 * i + p));
    f.panels[p].series = {s, m};
    f.panels[p].vlines = {30};
    f.panels[p].vline_label = "held out";
  }
  const std::string dir = testing::TempDir("plot_same");
  WritePlotPng(dir + "/a.png", f);
  WritePlotPng(dir + "/b.png", f);
  const std::string a = Slurp(dir + "/a.png");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, Slurp(dir + "/b.png"));
  f.panels[1].series[1].y[100] += 0.5;
  WritePlotPng(dir + "/c.png", f);
  EXPECT_NE(a, Slurp(dir + "/c.png"));
}

TEST(Plot, ErrorsNameThePath) {
  PlotFigure f;
  f.panels.resize(1);
  f.panels[0].series.push_back(Horizontal(1, 0, 1, 2, kRed));
  const std::string bad = "/nonexistent_fathom_dir/plot.png";
  try {
    WritePlotPng(bad, f);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
  const std::string path = testing::TempDir("plot_err") + "/p.png";
  f.panels[0].series[0].y.push_back(2);
  EXPECT_THROW(WritePlotPng(path, f), InputError);
  const std::string message = testing::Catch([&] { WritePlotPng(path, f); });
  EXPECT_NE(message.find(path + ": plot panel 1, series '': x has 2 values but y has 3"), std::string::npos) << message;
  EXPECT_NE(testing::Catch([&] { WritePlotPng(path, PlotFigure{}); }).find("at least one panel"), std::string::npos);
  PlotFigure narrow;
  narrow.panels.resize(1);
  narrow.width = 10;
  EXPECT_THROW(WritePlotPng(path, narrow), InputError);
}

TEST(Plot, ReportSizedFigureIsFast) {
  PlotFigure f;
  f.title = "Identification";
  for (int p = 0; p < 6; ++p) {
    PlotPanel panel;
    panel.title = "dof " + std::to_string(p);
    panel.x_label = "t [s]", panel.y_label = "v";
    for (int k = 0; k < 2; ++k) {
      PlotSeries s = Line({}, {}, k ? 0xd62728 : kBlue, k ? "simulated" : "measured");
      s.dashed = k == 1;
      uint32_t noise = 12345u + p;
      for (int i = 0; i < 10000; ++i) {
        noise = noise * 1664525u + 1013904223u;  // noisy data: long steep segments
        s.x.push_back(0.01 * i);
        s.y.push_back(std::sin(0.002 * i + p) + 0.3 * (noise >> 8) / double(1 << 24));
      }
      panel.series.push_back(s);
    }
    panel.vlines = {70};
    f.panels.push_back(panel);
  }
  const std::string path = testing::TempDir("plot_fast") + "/p.png";
  // CPU time, not wall time: the test machines' cores are shared.
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  WritePlotPng(path, f);
  const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "6 x 2 x 10000 points: " << cpu << " s CPU, " << wall << " s wall\n";
  EXPECT_LT(cpu, 0.5);
}

// equal_aspect: a circle of radius 1 drawn in a wide panel stays a circle
// (as many red pixels across as down), and its centre lands at the centre of
// the axes box; without it the same data fill the box and the circle is an
// ellipse as wide as the box.
TEST(Plot, EqualAspectKeepsCirclesRound) {
  PlotSeries c;
  for (int k = 0; k <= 360; ++k) {
    c.x.push_back(3.0 + std::cos(k * M_PI / 180)), c.y.push_back(-2.0 + std::sin(k * M_PI / 180));
  }
  c.rgb = kRed;
  c.width_px = 2;
  PlotFigure f;
  f.width = 900;
  f.panel_height = 400;
  PlotPanel p;
  p.series = {c};
  p.equal_aspect = true;
  f.panels = {p};
  const Image im = Write(f, "aspect.png");
  const auto extent = [&](const Image& m, int* w, int* h, double* cx, double* cy) {
    int x0 = m.w, x1 = -1, y0 = m.h, y1 = -1;
    for (int y = 0; y < m.h; ++y)
      for (int x = 0; x < m.w; ++x)
        if (m.Red(x, y)) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    *w = x1 - x0 + 1, *h = y1 - y0 + 1, *cx = 0.5 * (x0 + x1 + 1), *cy = 0.5 * (y0 + y1 + 1);
  };
  int w = 0, h = 0;
  double cx = 0, cy = 0;
  extent(im, &w, &h, &cx, &cy);
  const double box_w = 900 - kPlotMarginLeft - kPlotMarginRight, box_h = 400 - kPlotMarginTop - kPlotMarginBottom;
  // The y span (2 + 10 % margin) decides the scale: the circle is box_h / 2.2 px across both ways.
  EXPECT_NEAR(h, 2 * box_h / 2.2 + 2, 3);
  EXPECT_NEAR(w, h, 2);
  EXPECT_NEAR(cx, kPlotMarginLeft + box_w / 2, 1.5);
  EXPECT_NEAR(cy, kPlotMarginTop + box_h / 2, 1.5);
  f.panels[0].equal_aspect = false;
  const Image stretched = Write(f, "stretched.png");
  extent(stretched, &w, &h, &cx, &cy);
  EXPECT_NEAR(w, 2 * box_w / 2.2 + 2, 3);
  EXPECT_GT(w, 2 * h);
}

}  // namespace
}  // namespace fathom::render
