#include "stylewalk/io/Plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb/stb_easy_font.h>
#pragma GCC diagnostic pop

namespace stylewalk::io {

namespace {

constexpr int kTextScale = 2;  // stb_easy_font glyphs are ~5 x 7 px; twice that is readable
constexpr Rgb kBlack = {0, 0, 0}, kGrid = {225, 225, 225};

struct Canvas {
  Image img;
  void set(int x, int y, const Rgb& c) {
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
    std::copy(c.begin(), c.end(), img.rgb.begin() + 3 * (static_cast<long>(y) * img.width + x));
  }
  void rect(int x0, int y0, int x1, int y1, const Rgb& c) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) set(x, y, c);
  }
  // Bresenham, `thick` px square pen.
  void line(int x0, int y0, int x1, int y1, const Rgb& c, int thick) {
    const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0), sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
    for (int err = dx + dy;;) {
      rect(x0 - thick / 2, y0 - thick / 2, x0 - thick / 2 + thick, y0 - thick / 2 + thick, c);
      if (x0 == x1 && y0 == y1) break;
      const int e2 = 2 * err;
      if (e2 >= dy) err += dy, x0 += sx;
      if (e2 <= dx) err += dx, y0 += sy;
    }
  }
  // Text with its top-left corner at (x, y); returns its width in px.
  int text(int x, int y, const std::string& s, const Rgb& c) {
    std::vector<char> buf(s.begin(), s.end());
    buf.push_back('\0');
    std::vector<float> quads(buf.size() * 300);  // ~270 bytes per character (stb_easy_font.h)
    unsigned char rgba[4] = {c[0], c[1], c[2], 255};
    const int n = stb_easy_font_print(0, 0, buf.data(), rgba, quads.data(), static_cast<int>(quads.size() * 4));
    for (int q = 0; q < n; ++q) {
      const float* v = &quads[static_cast<size_t>(q) * 16];  // 4 vertices of (x, y, z, rgba)
      rect(x + kTextScale * static_cast<int>(v[0]), y + kTextScale * static_cast<int>(v[1]),
           x + kTextScale * static_cast<int>(v[8]), y + kTextScale * static_cast<int>(v[9]), c);
    }
    return textWidth(s);
  }
  static int textWidth(const std::string& s) {
    std::vector<char> buf(s.begin(), s.end());
    buf.push_back('\0');
    return kTextScale * stb_easy_font_width(buf.data());
  }
};

std::string format(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

// Ticks at 1, 2 or 5 x 10^k, about 6 of them, and the range widened to whole ticks.
std::vector<double> niceTicks(double& lo, double& hi) {
  const double raw = (hi - lo) / 6.0, mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = mag * (raw / mag < 1.5 ? 1 : raw / mag < 3.5 ? 2 : raw / mag < 7.5 ? 5 : 10);
  lo = std::floor(lo / step + 1e-9) * step;
  hi = std::ceil(hi / step - 1e-9) * step;
  std::vector<double> t;
  for (double v = lo; v <= hi + 1e-9 * step; v += step) t.push_back(v);
  return t;
}

// Decades (log10 values) covering [lo, hi], the range widened to whole decades.
std::vector<double> decadeTicks(double& lo, double& hi) {
  lo = std::floor(lo), hi = std::max(std::ceil(hi), lo + 1);
  const int every = std::max(1, static_cast<int>((hi - lo) / 8) + 1);
  std::vector<double> t;
  for (double v = lo; v <= hi; v += every) t.push_back(v);
  return t;
}

bool usable(double x, double y, bool log_y) { return std::isfinite(x) && std::isfinite(y) && (!log_y || y > 0); }

}  // namespace

Rgb plotColor(int i) {
  static constexpr Rgb kPalette[] = {{31, 119, 180}, {214, 39, 40},  {44, 160, 44},  {255, 127, 14},
                                     {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127}};
  return kPalette[i % 8];
}

Image plotLines(const std::vector<PlotSeries>& series, const PlotOptions& o) {
  if (series.empty()) throw std::invalid_argument("plotLines: no series");
  if (o.width < 200 || o.height < 150) throw std::invalid_argument("plotLines: image under 200 x 150 px");
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : series) {
    if (s.x.size() != s.y.size()) throw std::invalid_argument("plotLines: x and y of '" + s.label + "' differ in size");
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!usable(s.x[i], s.y[i], o.log_y)) continue;
      const double y = o.log_y ? std::log10(s.y[i]) : s.y[i];
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // nothing to draw: empty axes
  if (x1 - x0 < 1e-12) x0 -= 0.5, x1 += 0.5;
  if (y1 - y0 < 1e-12) y0 -= 0.5, y1 += 0.5;
  const auto xt = niceTicks(x0, x1);
  const auto yt = o.log_y ? decadeTicks(y0, y1) : niceTicks(y0, y1);

  Canvas c{{o.width, o.height, std::vector<std::uint8_t>(3 * static_cast<size_t>(o.width) * o.height, 255)}};
  const int left = 90, right = o.width - 20, top = 50, bottom = o.height - 60;
  auto px = [&](double x) { return left + static_cast<int>(std::lround((x - x0) / (x1 - x0) * (right - left))); };
  auto py = [&](double y) { return bottom - static_cast<int>(std::lround((y - y0) / (y1 - y0) * (bottom - top))); };
  for (double t : xt) {
    c.line(px(t), top, px(t), bottom, kGrid, 1);
    const auto s = format(t);
    c.text(px(t) - Canvas::textWidth(s) / 2, bottom + 8, s, kBlack);
  }
  for (double t : yt) {
    c.line(left, py(t), right, py(t), kGrid, 1);
    const auto s = o.log_y ? "1e" + format(t) : format(t);
    c.text(left - 8 - Canvas::textWidth(s), py(t) - 6, s, kBlack);
  }
  c.line(left, top, left, bottom, kBlack, 1);
  c.line(left, bottom, right, bottom, kBlack, 1);
  c.text((left + right - Canvas::textWidth(o.title)) / 2, 12, o.title, kBlack);
  c.text((left + right - Canvas::textWidth(o.x_label)) / 2, o.height - 26, o.x_label, kBlack);
  c.text(10, top - 22, o.y_label + (o.log_y ? " (log)" : ""), kBlack);

  int legend_y = top + 8;
  for (size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    const Rgb color = s.auto_color ? plotColor(static_cast<int>(k)) : s.color;
    bool pen_down = false;
    int last_x = 0, last_y = 0;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!usable(s.x[i], s.y[i], o.log_y)) {
        pen_down = false;
        continue;
      }
      const int X = px(s.x[i]), Y = py(o.log_y ? std::log10(s.y[i]) : s.y[i]);
      if (pen_down) c.line(last_x, last_y, X, Y, color, s.thickness);
      else c.rect(X - 1, Y - 1, X + 1, Y + 1, color);
      pen_down = true, last_x = X, last_y = Y;
    }
    if (s.label.empty()) continue;
    const int w = Canvas::textWidth(s.label);
    c.rect(right - w - 44, legend_y + 5, right - w - 20, legend_y + 9, color);
    c.text(right - w - 12, legend_y, s.label, kBlack);
    legend_y += 20;
  }
  return c.img;
}

void writeLinePlot(const std::filesystem::path& png, const std::vector<PlotSeries>& series, const PlotOptions& o) {
  writePng(png, plotLines(series, o));
}

Image plotMatrix(const MatrixPlot& m) {
  if (m.rows.empty() || m.cols.empty() || m.values.size() != m.rows.size())
    throw std::invalid_argument("plotMatrix: labels and values differ in size");
  for (const auto& r : m.values)
    if (r.size() != m.cols.size()) throw std::invalid_argument("plotMatrix: labels and values differ in size");
  int label_w = Canvas::textWidth(m.row_label) + 10;
  for (const auto& r : m.rows) label_w = std::max(label_w, Canvas::textWidth(r) + 16);
  const int c = m.cell, top = 80, left = label_w + 24, n = static_cast<int>(m.cols.size());
  const int width = std::max(left + n * c + 20, Canvas::textWidth(m.title) + 40);
  Canvas cv{{width, top + static_cast<int>(m.rows.size()) * c + 50, {}}};
  cv.img.rgb.assign(static_cast<size_t>(cv.img.width) * cv.img.height * 3, 255);
  cv.text(20, 10, m.title, kBlack);
  cv.text(left, 36, m.col_label, kBlack);
  for (int j = 0; j < n; ++j) {  // column labels: as much of the name as fits the cell
    std::string s = m.cols[static_cast<size_t>(j)];
    while (s.size() > 1 && Canvas::textWidth(s) > c - 4) s.pop_back();
    cv.text(left + j * c + (c - Canvas::textWidth(s)) / 2, top - 16, s, kBlack);
  }
  for (size_t i = 0; i < m.rows.size(); ++i) {
    const int y = top + static_cast<int>(i) * c;
    cv.text(10, y + c / 2 - 7, m.rows[i], kBlack);
    double sum = 0;
    for (double v : m.values[i]) sum += v;
    for (int j = 0; j < n; ++j) {
      const double v = m.values[i][static_cast<size_t>(j)], share = sum > 0 ? v / sum : 0;
      const auto mix = [&](int white, int dark) { return static_cast<std::uint8_t>(std::lround(white + share * (dark - white))); };
      cv.rect(left + j * c + 1, y + 1, left + (j + 1) * c, y + c, {mix(255, 8), mix(255, 48), mix(255, 107)});
      const std::string t = format(v);
      cv.text(left + j * c + (c - Canvas::textWidth(t)) / 2, y + c / 2 - 7, t, share > 0.5 ? Rgb{255, 255, 255} : kBlack);
    }
  }
  cv.text(10, top + static_cast<int>(m.rows.size()) * c + 16, m.row_label, kBlack);
  return cv.img;
}

}  // namespace stylewalk::io
