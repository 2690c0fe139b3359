#include <gtest/gtest.h>

#include "stylewalk/io/Config.hpp"
#include "stylewalk/io/Image.hpp"
#include "stylewalk/io/TickLog.hpp"
#include "stylewalk/robot/Joints.hpp"
#include "stylewalk/robot/Posture.hpp"
#include "stylewalk/sim/Renderer.hpp"

namespace sw = stylewalk;

TEST(Renderer, RendersFramesAndAContactSheetFromALog) {
  sw::io::LogTable log;
  log.columns = {"t", "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz"};
  for (auto n : sw::robot::kJointNames) log.columns.push_back("s_" + std::string(n));
  for (auto n : {"push_fx", "push_fy", "push_fz"}) log.columns.push_back(n);
  const auto s = sw::robot::initialPosture();
  for (int k = 0; k < 3; ++k) {
    std::vector<double> r = {0.1 * k, 0.1 * k, 0, 0.78, 1, 0, 0, 0};
    for (int i = 0; i < sw::robot::kJoints; ++i) r.push_back(s[i]);
    for (double f : {0.0, k == 1 ? 50.0 : 0.0, 0.0}) r.push_back(f);
    log.rows.push_back(r);
  }
  const auto out = std::filesystem::temp_directory_path() / "stylewalk_render";
  std::filesystem::remove_all(out);
  sw::sim::RenderParams p;
  p.width = 160, p.height = 120, p.fps = 10, p.video = false;
  const auto res = sw::sim::renderLog(sw::robot::loadModel(sw::robot::defaultModelPath()), log, out, p);
  EXPECT_EQ(res.frames, 3);
  EXPECT_TRUE(std::filesystem::exists(out / "frames" / "frame_00002.png"));
  EXPECT_TRUE(std::filesystem::exists(res.contact_sheet));
  EXPECT_GT(std::filesystem::file_size(res.contact_sheet), 1000u);
  log.columns[1] = "x";  // a log without the base columns is an input error
  EXPECT_THROW(sw::sim::renderLog(sw::robot::loadModel(sw::robot::defaultModelPath()), log, out, p),
               sw::io::InputError);
}

// Runs side by side: each tile its own run (here: a robot standing in one and 1 m to the side in the other),
// the grid's size from the tiles, a contact sheet with one grid per time asked, the shorter run held at its end.
TEST(Renderer, RendersRunsSideBySide) {
  const auto root = std::filesystem::temp_directory_path() / "stylewalk_render_grid";
  std::filesystem::remove_all(root);
  std::vector<std::string> cols = {"t", "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz"};
  for (auto n : sw::robot::kJointNames) cols.push_back("s_" + std::string(n));
  const auto s = sw::robot::initialPosture();
  std::vector<sw::sim::GridRun> runs;
  for (int run = 0; run < 3; ++run) {
    const auto dir = root / ("run" + std::to_string(run));
    std::filesystem::create_directories(dir);
    sw::io::TickLog log(dir / "log.csv", cols);
    for (int k = 0; k < (run == 2 ? 2 : 6); ++k) {
      std::vector<double> r = {0.1 * k, 0.1 * k, run == 1 ? 1.0 : 0.0, 0.78, 1, 0, 0, 0};
      for (int i = 0; i < sw::robot::kJoints; ++i) r.push_back(s[i]);
      log.row(r);
    }
    log.commit();
    runs.push_back({"run " + std::to_string(run), dir});
  }
  sw::sim::RenderParams p;
  p.width = 160, p.height = 120, p.fps = 10, p.video = false;
  const auto res = sw::sim::renderGrid(sw::robot::loadModel(sw::robot::defaultModelPath()), runs, root / "grid", p, 2, 0.0,
                                       0.5, {0.1, 0.4});
  EXPECT_EQ(res.frames, 6);
  const auto sheet = sw::io::readPng(res.contact_sheet);
  EXPECT_EQ(sheet.width, 2 * 160 + 2 * 4);      // the sheet's 4 px margins
  EXPECT_EQ(sheet.height, 2 * 2 * 120 + 3 * 4);  // two grids of two rows
  // the fourth tile is empty (three runs): white; the others rendered
  const auto pixel = [&](int x, int y) { return sheet.rgb[3 * (static_cast<size_t>(y + 4) * sheet.width + x + 4)]; };
  EXPECT_EQ(pixel(160 + 80, 120 + 60), 255);
  for (const auto& [x, y] : {std::pair{80, 110}, {240, 110}, {80, 230}}) EXPECT_LT(pixel(x, y), 255) << x << " " << y;
  runs.push_back({"missing", root / "none"});
  EXPECT_THROW(sw::sim::renderGrid(sw::robot::loadModel(sw::robot::defaultModelPath()), runs, root / "grid", p, 2, 0.0, 0.5, {0.1}),
               sw::io::InputError);
  std::filesystem::remove_all(root);
}
