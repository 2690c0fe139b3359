#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "stylewalk/io/Plot.hpp"

namespace io = stylewalk::io;

namespace {
// Mean row and column count of the pixels of colour c.
struct Hits {
  int count = 0;
  double mean_row = 0;
  int min_col = 1 << 30, max_col = -1;
};
Hits find(const io::Image& img, const io::Rgb& c) {
  Hits h;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto* p = &img.rgb[3 * (static_cast<size_t>(y) * img.width + x)];
      if (p[0] != c[0] || p[1] != c[1] || p[2] != c[2]) continue;
      ++h.count, h.mean_row += y, h.min_col = std::min(h.min_col, x), h.max_col = std::max(h.max_col, x);
    }
  if (h.count) h.mean_row /= h.count;
  return h;
}
}  // namespace

TEST(Plot, DrawsEverySeriesWhereItsValuesAre) {
  io::PlotSeries high{"high", {0, 1, 2, 3}, {3, 3, 3, 3}}, low{"low", {0, 1, 2, 3}, {1, 1, 1, 1}};
  io::PlotOptions o;
  o.title = "two lines";
  const auto img = io::plotLines({high, low}, o);
  EXPECT_EQ(img.width, 900);
  EXPECT_EQ(img.height, 540);
  const auto h = find(img, io::plotColor(0)), l = find(img, io::plotColor(1));
  ASSERT_GT(h.count, 500);  // a 2 px line across the plot, plus the legend swatch
  ASSERT_GT(l.count, 500);
  EXPECT_LT(h.mean_row, l.mean_row);  // higher values are drawn higher up
  EXPECT_GT(h.max_col - h.min_col, 700);
}

TEST(Plot, LogAxisSkipsNonPositiveValuesAndGapsBreakTheLine) {
  io::PlotSeries s{"loss", {0, 1, 2, 3, 4}, {1.0, 0.1, 0.0, NAN, 1e-3}};
  io::PlotOptions o;
  o.log_y = true;
  const auto img = io::plotLines({s}, o);
  const auto a = find(img, io::plotColor(0));
  EXPECT_GT(a.count, 100);
  // the same series on a linear axis: 0 is drawn, only NaN breaks the line
  o.log_y = false;
  EXPECT_GT(find(io::plotLines({s}, o), io::plotColor(0)).count, 0);
}

TEST(Plot, ExplicitColoursAndBadInput) {
  io::PlotSeries s{"", {0, 1}, {0, 1}, {1, 2, 3}, false};
  const auto img = io::plotLines({s}, {});
  EXPECT_GT(find(img, {1, 2, 3}).count, 100);
  EXPECT_THROW(io::plotLines({}, {}), std::invalid_argument);
  EXPECT_THROW(io::plotLines({{"bad", {0, 1}, {0}}}, {}), std::invalid_argument);
  io::PlotOptions tiny;
  tiny.width = 50;
  EXPECT_THROW(io::plotLines({s}, tiny), std::invalid_argument);
}

TEST(Plot, WritesAPng) {
  const auto file = std::filesystem::temp_directory_path() / "stylewalk_plot.png";
  std::filesystem::remove(file);
  io::writeLinePlot(file, {{"a", {0, 1, 2}, {2, 1, 3}}}, {});
  EXPECT_GT(std::filesystem::file_size(file), 1000u);
}
