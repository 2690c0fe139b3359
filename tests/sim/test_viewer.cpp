// `stylewalk view` under Xvfb (Mesa's software renderer), through the CLI: a run folder's frames as `render`
// draws them, the overlays and the text drawn on top, and a clear exit 2 without a display.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "stylewalk/io/Image.hpp"

namespace fs = std::filesystem;
namespace io = stylewalk::io;

namespace {

// one folder per test process: ctest runs each test in its own, two at a time, and each makes its own stand run
const fs::path kTmp = fs::temp_directory_path() / ("stylewalk_view_" + std::to_string(::getpid()));
const struct RemovedAtExit {
  ~RemovedAtExit() { fs::remove_all(kTmp); }
} kRemovedAtExit;

int sh(const std::string& cmd) { return std::system(cmd.c_str()); }

// A 2 s stand with a push at 1 s: a run folder to look at.
const fs::path& runFolder() {
  static const fs::path dir = [] {
    const fs::path d = kTmp / "stand";
    fs::remove_all(d);
    fs::create_directories(kTmp);
    EXPECT_EQ(sh(std::string(STYLEWALK_BINARY) + " stand --duration 2 --push t=0.9,f=60,dur=0.3,dir=left,body=chest --out " +
                 d.string() + " > " + (kTmp / "stand.txt").string() + " 2>&1"),
              0);
    return d;
  }();
  return dir;
}

int view(const std::string& args) {
  return sh("xvfb-run -a -s '-screen 0 1280x1024x24' " + std::string(STYLEWALK_BINARY) + " view " + runFolder().string() +
            " " + args + " > " + (kTmp / "view.txt").string() + " 2>&1");
}

double meanAbsDifference(const io::Image& a, const io::Image& b) {
  double sum = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) sum += std::abs(int(a.rgb[i]) - int(b.rgb[i]));
  return sum / a.rgb.size();
}

double meanAbsDifferenceIn(const io::Image& a, const io::Image& b, int x0, int y0, int w, int h) {
  double sum = 0;
  for (int y = y0; y < y0 + h; ++y)
    for (int x = x0; x < x0 + w; ++x)
      for (int c = 0; c < 3; ++c) sum += std::abs(int(a.rgb[3 * (y * a.width + x) + c]) - int(b.rgb[3 * (y * b.width + x) + c]));
  return sum / (3.0 * w * h);
}

}  // namespace

// The window shows what `render` writes: the same frame at the same time, with the same camera, up to the
// render's time stamp in the top-left corner: below it the mean absolute difference is under 0.5 of 255.
TEST(View, ShowsTheFramesThatRenderWrites) {
  ASSERT_EQ(sh(std::string(STYLEWALK_BINARY) + " render " + runFolder().string() + " --fps 10 --no-video > " +
               (kTmp / "render.txt").string() + " 2>&1"),
            0);
  ASSERT_EQ(view("--screenshots 0.5,1.0 --width 640 --height 480 --no-hud --overlays push"), 0)
      << std::ifstream(kTmp / "view.txt").rdbuf();
  for (const auto& [shot, frame] : {std::pair{"view_000500.png", "frame_00005.png"}, std::pair{"view_001000.png", "frame_00010.png"}}) {
    const auto v = io::readPng(runFolder() / "view" / shot);
    const auto r = io::readPng(runFolder() / "render" / "frames" / frame);
    ASSERT_EQ(v.width, r.width);
    ASSERT_EQ(v.height, r.height);
    const double below_stamp = meanAbsDifferenceIn(v, r, 0, 45, v.width, v.height - 45);
    EXPECT_LT(below_stamp, 0.5) << shot;
    std::cout << shot << ": mean |view - render| below the time stamp " << below_stamp << " of 255\n";
  }
}

// With the overlays and the text: the frame is not empty or black, the text is drawn in the top-left corner,
// and the overlays change the picture (the push arrow, the footsteps, the contact forces at 1.0 s).
TEST(View, DrawsTheOverlaysAndTheText) {
  ASSERT_EQ(view("--screenshots 1.0 --width 640 --height 480 --no-hud --overlays none"), 0);
  const auto plain = io::readPng(runFolder() / "view" / "view_001000.png");
  ASSERT_EQ(view("--screenshots 1.0 --width 640 --height 480"), 0);
  const auto full = io::readPng(runFolder() / "view" / "view_001000.png");
  double mean = 0, var = 0;
  for (auto c : full.rgb) mean += c;
  mean /= full.rgb.size();
  for (auto c : full.rgb) var += (c - mean) * (c - mean);
  EXPECT_GT(mean, 40.0);                                // not black
  EXPECT_GT(std::sqrt(var / full.rgb.size()), 20.0);   // not one colour
  EXPECT_GT(meanAbsDifferenceIn(full, plain, 0, 0, 160, 60), 20.0) << "the text";
  EXPECT_GT(meanAbsDifference(full, plain), 0.3) << "the overlays";
}

// No display, no run folder, a bad overlay name: exit 2 with a message naming the problem.
TEST(View, WithoutADisplayOrWithBadInputExitsWith2AndSaysWhy) {
  const std::string out = (kTmp / "nodisplay.txt").string();
  const int rc = sh("env -u DISPLAY " + std::string(STYLEWALK_BINARY) + " view " + runFolder().string() + " > " + out + " 2>&1");
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  std::stringstream text;
  text << std::ifstream(out).rdbuf();
  EXPECT_NE(text.str().find("cannot open a window"), std::string::npos) << text.str();
  EXPECT_NE(sh("xvfb-run -a " + std::string(STYLEWALK_BINARY) + " view " + (kTmp / "no_such_run").string() + " > " + out + " 2>&1"), 0);
  const int bad = view("--overlays push,bogus");
  ASSERT_TRUE(WIFEXITED(bad));
  EXPECT_EQ(WEXITSTATUS(bad), 2);
  std::stringstream why;
  why << std::ifstream(kTmp / "view.txt").rdbuf();
  EXPECT_NE(why.str().find("unknown 'bogus'"), std::string::npos) << why.str();
}
