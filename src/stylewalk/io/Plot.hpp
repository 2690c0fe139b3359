#pragma once
// Line plots as PNG images, without an external plotting tool: several series, axes with ticks and
// labels, a legend, linear or logarithmic y. Text is drawn with stb_easy_font. Used for training curves
// and the experiments' figures.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "stylewalk/io/Image.hpp"

namespace stylewalk::io {

using Rgb = std::array<std::uint8_t, 3>;

struct PlotSeries {
  std::string label;          // legend entry; empty: not in the legend
  std::vector<double> x, y;   // same size; a non-finite point (or y <= 0 on a log axis) breaks the line
  Rgb color = {0, 0, 0};
  bool auto_color = true;     // true: the palette colour of the series' index, `color` ignored
  int thickness = 2;          // px of the line
};

struct PlotOptions {
  std::string title, x_label, y_label;
  bool log_y = false;
  int width = 900, height = 540;  // px
};

// Throws std::invalid_argument for no series, x/y of different sizes or a size under 200 x 150 px.
Image plotLines(const std::vector<PlotSeries>& series, const PlotOptions& options);
void writeLinePlot(const std::filesystem::path& png, const std::vector<PlotSeries>& series, const PlotOptions& options);

// A matrix of counts as a table of shaded cells (a confusion matrix: rows the true classes, columns the
// predicted): each cell shows its count, shaded by its share of its row (white 0 to dark blue 1). Throws
// std::invalid_argument when the labels do not match the matrix.
struct MatrixPlot {
  std::string title, row_label, col_label;
  std::vector<std::string> rows, cols;
  std::vector<std::vector<double>> values;  // rows.size() x cols.size()
  int cell = 56;                            // px
};
Image plotMatrix(const MatrixPlot& m);

// The i-th colour of the palette the plots use.
Rgb plotColor(int i);

}  // namespace stylewalk::io
