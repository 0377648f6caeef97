// Line charts as PNG files, drawn on the CPU (no OpenGL): the figures of
// `fathom identify` reports, e.g. measured vs simulated velocity over time,
// one panel per degree of freedom.
//
// A figure is a title band (kPlotTitleHeight px tall if `title` is not empty,
// else absent) above the panels, stacked top to bottom, each panel_height px
// tall and `width` px wide, so the image is
//   width x (title band + panels.size() * panel_height).
// Inside panel i (top row t = title band + i * panel_height) the axes box, the
// region the data is drawn in, spans the continuous pixel coordinates
//   x in [kPlotMarginLeft, width - kPlotMarginRight],
//   y in [t + kPlotMarginTop, t + panel_height - kPlotMarginBottom]
// (pixel (c, r) covers [c, c+1) x [r, r+1)). Each axis is scaled linearly to
// the panel's finite data (vlines included in x), widened by kPlotRangeMargin
// of the span on both sides; a constant series gets a span of 20 % of its
// value (2 if the value is 0), a panel without data [0, 1] on both axes. A
// panel with equal_aspect (a map, e.g. a top view) then widens the axis with
// fewer pixels per unit about its centre so that one unit is as long on both.
// Ticks are at 1-2-5 x 10^k steps with labels, a light grid, axis labels and
// a legend box at the top-right of the axes box listing the series with a
// non-empty label (and vline_label) in their colour and line style.
//
// Lines are anti-aliased (coverage of the capsule around each segment, the
// maximum over a series' segments, so joints are not darker). A non-finite
// point breaks a series' line; empty or all-NaN series draw nothing.
// Text uses stb_truetype and DefaultFontPath() (render/text_overlay.h); if
// that font is missing or unreadable the figure is drawn without text.
// Output depends only on the input and the font: same input, same bytes.
//
// Errors: fathom::InputError (sim/error.h) naming `path` for a figure that
// cannot be drawn (no panels, sizes too small or too large, x and y of a
// series of different lengths); std::runtime_error naming `path` if the file
// cannot be written.
#ifndef FATHOM_RENDER_PLOT_H_
#define FATHOM_RENDER_PLOT_H_

#include <cstdint>
#include <string>
#include <vector>

namespace fathom::render {

inline constexpr int kPlotTitleHeight = 36;  // px, only when PlotFigure::title != ""
inline constexpr int kPlotMarginLeft = 72;   // px, y tick labels and y label
inline constexpr int kPlotMarginRight = 16;
inline constexpr int kPlotMarginTop = 24;     // panel title
inline constexpr int kPlotMarginBottom = 40;  // x tick labels and x label
inline constexpr double kPlotRangeMargin = 0.05;

struct PlotSeries {
  std::string label;       // legend text, "" = not in the legend
  std::vector<double> x, y;  // same length; non-finite values break the line
  uint32_t rgb = 0x1f77b4;   // 0xRRGGBB
  bool dashed = false;
  double width_px = 1.5;     // clamped to [0.5, 20]
};

struct PlotPanel {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;  // drawn in order, the last on top
  std::vector<double> vlines;      // vertical marker lines at these x (e.g. start of held-out data), grey dashed
  std::string vline_label;         // legend text for the markers, "" = none
  bool equal_aspect = false;       // same scale on x and y (see above)
};

struct PlotFigure {
  std::string title;
  std::vector<PlotPanel> panels;
  int width = 1200;        // px, at least 160
  int panel_height = 260;  // px, at least 100
};

// Draws `figure` as described above and writes it as an 8-bit RGB PNG.
void WritePlotPng(const std::string& path, const PlotFigure& figure);

}  // namespace fathom::render

#endif  // FATHOM_RENDER_PLOT_H_
