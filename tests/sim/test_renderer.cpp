#include <gtest/gtest.h>

#include "stylewalk/io/Config.hpp"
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
