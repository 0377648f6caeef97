#include "render/plot.h"

// stb_truetype's implementation is compiled once, in text_overlay.cc.
#include <stb/stb_truetype.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>

#include "render/png_io.h"
#include "render/text_overlay.h"
#include "sim/error.h"

namespace fathom::render {

namespace {

constexpr uint32_t kInk = 0x202020, kFrame = 0x404040, kGrid = 0xe3e3e3, kMarker = 0x808080,
                   kLegendBorder = 0xb0b0b0;
constexpr float kTitleFont = 18, kPanelTitleFont = 14, kLabelFont = 13, kTickFont = 12;

class Canvas {
 public:
  Canvas(int w, int h) : w_(w), h_(h), rgba_(static_cast<size_t>(w) * h * 4, 255) {}
  void Blend(int x, int y, uint32_t rgb, double a) {
    if (x < 0 || y < 0 || x >= w_ || y >= h_ || !(a > 0)) return;
    a = std::min(a, 1.0);
    uint8_t* p = &rgba_[(static_cast<size_t>(y) * w_ + x) * 4];
    for (int k = 0; k < 3; ++k) {
      const double c = (rgb >> (16 - 8 * k)) & 0xff;
      p[k] = static_cast<uint8_t>(std::lround(p[k] + (c - p[k]) * a));
    }
  }
  void Fill(int x0, int y0, int x1, int y1, uint32_t rgb, double a = 1) {  // [x0, x1) x [y0, y1)
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) Blend(x, y, rgb, a);
  }
  void Outline(int x0, int y0, int x1, int y1, uint32_t rgb) {  // the 1 px border of [x0, x1) x [y0, y1)
    Fill(x0, y0, x1, y0 + 1, rgb), Fill(x0, y1 - 1, x1, y1, rgb);
    Fill(x0, y0 + 1, x0 + 1, y1 - 1, rgb), Fill(x1 - 1, y0 + 1, x1, y1 - 1, rgb);
  }
  const uint8_t* data() const { return rgba_.data(); }

 private:
  int w_, h_;
  std::vector<uint8_t> rgba_;
};

// 8-bit coverage of rendered text.
struct Mask {
  int w = 0, h = 0;
  std::vector<uint8_t> a;
};

Mask RotatedLeft(const Mask& m) {  // 90 degrees counter-clockwise: reads bottom to top
  Mask r{m.h, m.w, std::vector<uint8_t>(m.a.size())};
  for (int y = 0; y < m.h; ++y)
    for (int x = 0; x < m.w; ++x)
      r.a[static_cast<size_t>(m.w - 1 - x) * r.w + y] = m.a[static_cast<size_t>(y) * m.w + x];
  return r;
}

// Draws `m` in `rgb` with the point (ax, ay) of its box (0 = left/top, 1 = right/bottom) at (x, y).
void DrawMask(Canvas& c, const Mask& m, double x, double y, double ax, double ay, uint32_t rgb) {
  const int x0 = static_cast<int>(std::lround(x - ax * m.w)), y0 = static_cast<int>(std::lround(y - ay * m.h));
  for (int j = 0; j < m.h; ++j)
    for (int i = 0; i < m.w; ++i) c.Blend(x0 + i, y0 + j, rgb, m.a[static_cast<size_t>(j) * m.w + i] / 255.0);
}

std::vector<int> Codepoints(const std::string& s) {  // UTF-8; '?' for malformed bytes
  std::vector<int> out;
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = s[i];
    const int n = c < 0x80 ? 0 : (c >> 5) == 6 ? 1 : (c >> 4) == 14 ? 2 : (c >> 3) == 30 ? 3 : -1;
    int cp = n < 0 || i + n >= s.size() ? -1 : (n == 0 ? c : c & (0x3f >> n));
    for (int k = 1; k <= n && cp >= 0; ++k)
      cp = (s[i + k] & 0xc0) == 0x80 ? (cp << 6) | (s[i + k] & 0x3f) : -1;
    out.push_back(cp < 0 ? '?' : cp);
    i += cp < 0 ? 1 : n + 1;
  }
  return out;
}

// A TrueType font, or nothing (ok() false) if the file is missing or not a font.
class Font {
 public:
  explicit Font(const std::string& path) {
    if (path.empty()) return;
    std::ifstream in(path, std::ios::binary);
    ttf_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    // Check the header and table directory fit before stb_truetype reads them.
    if (ttf_.size() < 12 || stbtt_GetFontOffsetForIndex(ttf_.data(), 0) != 0) return;
    if (ttf_.size() < 12 + 16u * ((ttf_[4] << 8) | ttf_[5])) return;
    ok_ = stbtt_InitFont(&info_, ttf_.data(), 0) != 0;
  }
  bool ok() const { return ok_; }

  Mask Render(const std::string& s, float size) const {
    Mask m;
    if (!ok_ || s.empty()) return m;
    const float scale = stbtt_ScaleForPixelHeight(&info_, size);
    int ascent = 0, descent = 0, gap = 0;
    stbtt_GetFontVMetrics(&info_, &ascent, &descent, &gap);
    const std::vector<int> cps = Codepoints(s);
    std::vector<float> pen(cps.size());
    float x = 1;
    for (size_t i = 0; i < cps.size(); ++i) {
      pen[i] = x;
      int advance = 0, bearing = 0;
      stbtt_GetCodepointHMetrics(&info_, cps[i], &advance, &bearing);
      x += advance * scale;
      if (i + 1 < cps.size()) x += scale * stbtt_GetCodepointKernAdvance(&info_, cps[i], cps[i + 1]);
    }
    m.w = static_cast<int>(std::ceil(x)) + 1;
    m.h = static_cast<int>(std::ceil((ascent - descent) * scale)) + 2;
    m.a.assign(static_cast<size_t>(m.w) * m.h, 0);
    const int baseline = 1 + static_cast<int>(std::lround(ascent * scale));
    for (size_t i = 0; i < cps.size(); ++i) {
      const float left = std::floor(pen[i]);
      int gw = 0, gh = 0, xoff = 0, yoff = 0;
      unsigned char* g =
          stbtt_GetCodepointBitmapSubpixel(&info_, scale, scale, pen[i] - left, 0, cps[i], &gw, &gh, &xoff, &yoff);
      if (!g) continue;
      for (int gy = 0; gy < gh; ++gy)
        for (int gx = 0; gx < gw; ++gx) {
          const int tx = static_cast<int>(left) + xoff + gx, ty = baseline + yoff + gy;
          if (tx < 0 || ty < 0 || tx >= m.w || ty >= m.h) continue;
          uint8_t& a = m.a[static_cast<size_t>(ty) * m.w + tx];
          a = std::max(a, g[gy * gw + gx]);
        }
      stbtt_FreeBitmap(g, nullptr);
    }
    return m;
  }

 private:
  std::vector<unsigned char> ttf_;
  stbtt_fontinfo info_{};
  bool ok_ = false;
};

double Sq(double v) { return v * v; }

struct Point {
  double x, y;  // px; NaN = a break in the line
};

// A line's coverage over the pixels [x0, x1) x [y0, y1): the maximum over its
// segments' capsules, composited once, so joints and dense data do not darken.
class LineLayer {
 public:
  LineLayer(int x0, int y0, int x1, int y1)
      : x0_(x0), y0_(y0), w_(std::max(x1 - x0, 0)), h_(std::max(y1 - y0, 0)),
        cov_(static_cast<size_t>(w_) * h_, 0.f) {}

  // Solid, or dashed along the path with the pattern restarting after each break.
  void Trace(const std::vector<Point>& pts, bool dashed, double width) {
    half_ = std::clamp(width, 0.5, 20.0) / 2;
    const double on = 6 * half_ + 3, off = 4 * half_ + 2;
    size_t run = 0;
    Point prev{0, 0};
    bool dash_on = true;
    double left = on;  // of the current dash or gap
    for (const Point& p : pts) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
        if (run == 1) Capsule(prev, prev, kDot);  // an isolated point: a dot
        run = 0;
        continue;
      }
      if (run++ == 0) {
        prev = p, dash_on = true, left = on;
        continue;
      }
      const double dx = p.x - prev.x, dy = p.y - prev.y, len = std::hypot(dx, dy);
      if (!dashed) {
        Capsule(prev, p);
      } else if (len > 0) {
        for (double s = 0;;) {
          const double rest = len - s, step = std::min(left, rest);
          if (dash_on) Capsule({prev.x + dx * s / len, prev.y + dy * s / len},
                               {prev.x + dx * (s + step) / len, prev.y + dy * (s + step) / len});
          left -= step;
          if (left <= 1e-9) dash_on = !dash_on, left = dash_on ? on : off;
          if (step >= rest) break;
          s += step;
        }
      }
      prev = p;
    }
    if (run == 1) Capsule(prev, prev, kDot);
  }

  // Composites what was traced since the last Flush and clears it.
  void Flush(Canvas& c, uint32_t rgb) {
    for (int j = dirty_[1]; j <= dirty_[3]; ++j)
      for (int i = dirty_[0]; i <= dirty_[2]; ++i) {
        float& a = cov_[static_cast<size_t>(j) * w_ + i];
        c.Blend(x0_ + i, y0_ + j, rgb, a);
        a = 0;
      }
    dirty_[0] = dirty_[1] = std::numeric_limits<int>::max(), dirty_[2] = dirty_[3] = -1;
  }

 private:
  static constexpr double kDot = 1.5;  // least radius of an isolated point's dot, px

  // Coverage of a pixel = half width + 1/2 - distance of its centre to the segment, in [0, 1].
  void Capsule(Point a, Point b, double min_half = 0) {
    const double r = std::max(half_, min_half) + 0.5;
    const double ax = a.x - x0_, ay = a.y - y0_, dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
    const double inv_len2 = len2 > 0 ? 1 / len2 : 0, inner2 = r > 1 ? Sq(r - 1) : -1;
    const int j0 = std::max(0, static_cast<int>(std::floor(std::min(ay, ay + dy) - r)));
    const int j1 = std::min(h_ - 1, static_cast<int>(std::floor(std::max(ay, ay + dy) + r)));
    for (int j = j0; j <= j1; ++j) {
      const double cy = j + 0.5;
      // Only the columns near the part of the segment within r of this row.
      double t0 = 0, t1 = 1;
      if (std::abs(dy) > 1e-12) {
        t0 = (cy - r - ay) / dy, t1 = (cy + r - ay) / dy;
        if (t0 > t1) std::swap(t0, t1);
        t0 = std::max(t0, 0.0), t1 = std::min(t1, 1.0);
        if (t0 > t1) continue;
      }
      const double xa = ax + dx * t0, xb = ax + dx * t1;
      const int i0 = std::max(0, static_cast<int>(std::floor(std::min(xa, xb) - r)));
      const int i1 = std::min(w_ - 1, static_cast<int>(std::floor(std::max(xa, xb) + r)));
      if (i0 > i1) continue;
      dirty_[0] = std::min(dirty_[0], i0), dirty_[1] = std::min(dirty_[1], j);
      dirty_[2] = std::max(dirty_[2], i1), dirty_[3] = std::max(dirty_[3], j);
      for (int i = i0; i <= i1; ++i) {
        const double px = i + 0.5 - ax, py = cy - ay;
        const double t = std::clamp((px * dx + py * dy) * inv_len2, 0.0, 1.0);
        const double d2 = Sq(px - t * dx) + Sq(py - t * dy);
        if (d2 >= r * r) continue;
        float& c = cov_[static_cast<size_t>(j) * w_ + i];
        c = std::max(c, d2 <= inner2 ? 1.f : static_cast<float>(std::min(r - std::sqrt(d2), 1.0)));
      }
    }
  }

  int x0_, y0_, w_, h_;
  double half_ = 0.75;
  std::vector<float> cov_;
  int dirty_[4] = {std::numeric_limits<int>::max(), std::numeric_limits<int>::max(), -1, -1};  // i0 j0 i1 j1
};

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  // The axis limits of plot.h: widened data span, +-10 % for constant data, [0, 1] for none.
  void Finish() {
    if (lo > hi) {
      lo = 0, hi = 1;
      return;
    }
    if (hi - lo <= 1e-12 * std::max({1.0, std::abs(lo), std::abs(hi)})) {
      const double pad = lo == 0 ? 1 : 0.1 * std::abs(lo);
      lo -= pad, hi += pad;
    }
    const double m = (hi - lo) * kPlotRangeMargin;
    lo -= m, hi += m;
  }
};

// Ticks at multiples of the 1-2-5 x 10^k step nearest above span / target.
std::vector<double> Ticks(const Range& r, int target, double* step) {
  const double span = r.hi - r.lo, raw = span / std::max(target, 1);
  std::vector<double> ticks;
  if (!(raw > 0) || !std::isfinite(raw)) return ticks;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  *step = 10 * mag;
  for (double m : {1.0, 2.0, 5.0})
    if (m * mag >= raw * (1 - 1e-9)) {
      *step = m * mag;
      break;
    }
  for (double k = std::ceil(r.lo / *step); k * *step <= r.hi + *step * 1e-9 && ticks.size() < 100; ++k)
    ticks.push_back(std::abs(k) < 0.5 ? 0.0 : k * *step);  // no "-0"
  return ticks;
}

std::string TickLabel(double v, double step) {
  char buf[40];
  const double mag = std::max(std::abs(v), step);
  if (mag >= 1e6 || step < 1e-4) {
    const int digits = static_cast<int>(std::floor(std::log10(mag)) - std::floor(std::log10(step))) + 1;
    std::snprintf(buf, sizeof buf, "%.*g", std::clamp(digits, 1, 15), v);
  } else {
    std::snprintf(buf, sizeof buf, "%.*f", std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9))), v);
  }
  return buf;
}

struct LegendEntry {
  Mask text;
  uint32_t rgb;
  bool dashed;
  double width;
};

void DrawPanel(Canvas& c, const Font& font, const PlotPanel& panel, int top, int width, int height) {
  const int bx0 = kPlotMarginLeft, bx1 = width - kPlotMarginRight;
  const int by0 = top + kPlotMarginTop, by1 = top + height - kPlotMarginBottom;
  Range xr, yr;
  for (const PlotSeries& s : panel.series)
    for (size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) xr.Add(s.x[i]), yr.Add(s.y[i]);
  for (double v : panel.vlines) xr.Add(v);
  xr.Finish(), yr.Finish();
  if (panel.equal_aspect && bx1 > bx0 && by1 > by0) {
    // Units per pixel of the wider-spread axis on both: the other axis grows about its centre.
    const double k = std::max((xr.hi - xr.lo) / (bx1 - bx0), (yr.hi - yr.lo) / (by1 - by0));
    const auto widen = [](Range& r, double span) {
      const double c = 0.5 * (r.lo + r.hi);
      r.lo = c - 0.5 * span, r.hi = c + 0.5 * span;
    };
    widen(xr, k * (bx1 - bx0)), widen(yr, k * (by1 - by0));
  }
  // Clamped so that degenerate spans cannot overflow the rasterizer's integers.
  auto px = [&](double v) { return std::clamp(bx0 + (v - xr.lo) / (xr.hi - xr.lo) * (bx1 - bx0), -1e6, 1e6); };
  auto py = [&](double v) { return std::clamp(by1 - (v - yr.lo) / (yr.hi - yr.lo) * (by1 - by0), -1e6, 1e6); };

  double xstep = 1, ystep = 1;
  for (double t : Ticks(xr, std::max(4, (bx1 - bx0) / 110), &xstep)) {
    const int col = static_cast<int>(std::floor(px(t)));
    if (col < bx0 || col >= bx1) continue;
    c.Fill(col, by0, col + 1, by1, kGrid);
    c.Fill(col, by1, col + 1, by1 + 4, kFrame);
    DrawMask(c, font.Render(TickLabel(t, xstep), kTickFont), px(t), by1 + 5, 0.5, 0, kInk);
  }
  for (double t : Ticks(yr, std::max(5, (by1 - by0) / 30), &ystep)) {
    const int row = static_cast<int>(std::floor(py(t)));
    if (row < by0 || row >= by1) continue;
    c.Fill(bx0, row, bx1, row + 1, kGrid);
    c.Fill(bx0 - 5, row, bx0 - 1, row + 1, kFrame);
    DrawMask(c, font.Render(TickLabel(t, ystep), kTickFont), bx0 - 7, py(t), 1, 0.5, kInk);
  }
  // The frame sits just outside the axes box.
  c.Outline(bx0 - 1, by0 - 1, bx1 + 1, by1 + 1, kFrame);

  LineLayer layer(bx0, by0, bx1, by1);  // reused: one line at a time
  std::vector<LegendEntry> legend;
  for (double v : panel.vlines) layer.Trace({{px(v), double(by0)}, {px(v), double(by1)}}, true, 1.2);
  layer.Flush(c, kMarker);
  for (const PlotSeries& s : panel.series) {
    std::vector<Point> pts(s.x.size());
    bool any = false;
    for (size_t i = 0; i < s.x.size(); ++i) {
      const bool ok = std::isfinite(s.x[i]) && std::isfinite(s.y[i]);
      pts[i] = ok ? Point{px(s.x[i]), py(s.y[i])} : Point{NAN, NAN};
      any = any || ok;
    }
    if (!any) continue;
    layer.Trace(pts, s.dashed, s.width_px);
    layer.Flush(c, s.rgb);
    if (!s.label.empty()) legend.push_back({font.Render(s.label, kTickFont), s.rgb, s.dashed, s.width_px});
  }
  if (!panel.vlines.empty() && !panel.vline_label.empty())
    legend.push_back({font.Render(panel.vline_label, kTickFont), kMarker, true, 1.2});

  if (font.ok() && !legend.empty()) {
    constexpr int kRow = 16, kPad = 5, kSwatch = 24;
    int text_w = 0;
    for (const LegendEntry& e : legend) text_w = std::max(text_w, e.text.w);
    const int w = kPad + kSwatch + 6 + text_w + kPad, h = 2 * kPad + kRow * static_cast<int>(legend.size());
    const int x0 = bx1 - 8 - w, y0 = by0 + 8;
    c.Fill(x0, y0, x0 + w, y0 + h, 0xffffff, 0.85);
    c.Outline(x0, y0, x0 + w, y0 + h, kLegendBorder);
    for (size_t i = 0; i < legend.size(); ++i) {
      const double cy = y0 + kPad + kRow * (i + 0.5);
      layer.Trace({{x0 + kPad + 2.0, cy}, {x0 + kPad + kSwatch - 2.0, cy}}, legend[i].dashed,
                  std::min(legend[i].width, 4.0));
      layer.Flush(c, legend[i].rgb);
      DrawMask(c, legend[i].text, x0 + kPad + kSwatch + 6, cy, 0, 0.5, kInk);
    }
  }

  DrawMask(c, font.Render(panel.title, kPanelTitleFont), 0.5 * (bx0 + bx1), top + 0.5 * kPlotMarginTop, 0.5, 0.5, kInk);
  DrawMask(c, font.Render(panel.x_label, kLabelFont), 0.5 * (bx0 + bx1), top + height - 2, 0.5, 1, kInk);
  DrawMask(c, RotatedLeft(font.Render(panel.y_label, kLabelFont)), 4, 0.5 * (by0 + by1), 0, 0.5, kInk);
}

}  // namespace

void WritePlotPng(const std::string& path, const PlotFigure& figure) {
  if (figure.panels.empty()) throw InputError(path, 0, "a plot needs at least one panel");
  if (figure.width < 160 || figure.width > 16384)
    throw InputError(path, 0, "plot width must be 160 to 16384 px, not " + std::to_string(figure.width));
  if (figure.panel_height < 100 || figure.panel_height > 4096)
    throw InputError(path, 0, "plot panel_height must be 100 to 4096 px, not " + std::to_string(figure.panel_height));
  const int title_h = figure.title.empty() ? 0 : kPlotTitleHeight;
  if (figure.panels.size() > static_cast<size_t>((32768 - title_h) / figure.panel_height))
    throw InputError(path, 0, "plot is taller than 32768 px (" + std::to_string(figure.panels.size()) + " panels)");
  for (size_t p = 0; p < figure.panels.size(); ++p)
    for (const PlotSeries& s : figure.panels[p].series)
      if (s.x.size() != s.y.size())
        throw InputError(path, 0, "plot panel " + std::to_string(p + 1) + ", series '" + s.label + "': x has " +
                                      std::to_string(s.x.size()) + " values but y has " + std::to_string(s.y.size()));

  const int height = title_h + static_cast<int>(figure.panels.size()) * figure.panel_height;
  Canvas canvas(figure.width, height);
  const Font font(DefaultFontPath());
  if (title_h > 0)
    DrawMask(canvas, font.Render(figure.title, kTitleFont), 0.5 * figure.width, 0.5 * title_h, 0.5, 0.5, kInk);
  for (size_t p = 0; p < figure.panels.size(); ++p)
    DrawPanel(canvas, font, figure.panels[p], title_h + static_cast<int>(p) * figure.panel_height, figure.width,
              figure.panel_height);
  WritePng(path, figure.width, height, canvas.data(), /*bottom_up=*/false);
}

}  // namespace fathom::render
