// `stylewalk play` under Xvfb (Mesa llvmpipe), driven by a scripted input file in lockstep: the whole stack in
// the window's run, each command followed, a mouse-drag push survived, screenshots that show the robot, the
// overlays and the text; and a clear exit 2 without a display.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "stylewalk/io/Image.hpp"

namespace fs = std::filesystem;
namespace io = stylewalk::io;
using Json = nlohmann::json;

namespace {

const fs::path kTmp = fs::temp_directory_path() / "stylewalk_play";

int sh(const std::string& cmd) { return std::system(cmd.c_str()); }

// Pixels of a region whose colour passes `keep`.
template <class Keep>
int countPixels(const io::Image& img, int x0, int y0, int w, int h, Keep keep) {
  int n = 0;
  for (int y = y0; y < y0 + h; ++y)
    for (int x = x0; x < x0 + w; ++x) {
      const auto* p = &img.rgb[3 * (y * img.width + x)];
      n += keep(p[0], p[1], p[2]);
    }
  return n;
}

}  // namespace

// 20 s: forward from 2 s, turn left from 8 s, a Ctrl+drag on the chest at 12 s (100 px: 68 N for 0.2 s), stop
// at 15 s. Measured: forward 1.10 of the reference speed, the turn 0.86 of its yaw rate, the push survived,
// standing 1.64 s after the stop (2.96 s before the network's stops were sped up: generation.stop_speedup).
TEST(Play, ScriptedInputWalksTurnsTakesADragPushAndStops) {
  fs::remove_all(kTmp);
  fs::create_directories(kTmp);
  std::ofstream(kTmp / "input.toml") << "[[event]]\nt = 2.0\nkey = \"w\"\naction = \"press\"\n"
                                     << "[[event]]\nt = 8.0\nkey = \"q\"\naction = \"press\"\n"
                                     << "[[event]]\nt = 12.0\ndrag = [-100, 0]\nheld = 0.2\n"
                                     << "[[event]]\nt = 15.0\nkey = \"space\"\n";
  const fs::path out = kTmp / "run";
  const std::string cmd = "xvfb-run -a -s '-screen 0 1280x1024x24' " + std::string(STYLEWALK_BINARY) +
                          " play --lockstep --input " + (kTmp / "input.toml").string() + " --duration 20 --out " +
                          out.string() + " --width 640 --height 480 --screenshots 5,12.1,19.5 > " +
                          (kTmp / "play.txt").string() + " 2>&1";
  ASSERT_EQ(sh(cmd), 0) << cmd << "\n" << std::ifstream(kTmp / "play.txt").rdbuf();
  const Json s = Json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(s["command"], "play");
  EXPECT_FALSE(s["fell"].get<bool>());
  ASSERT_EQ(s["pushes"].size(), 1u);
  EXPECT_NEAR(s["pushes"][0]["force_n"].get<double>(), 68.0, 1e-6);
  EXPECT_TRUE(s["pushes"][0]["survived"].get<bool>());
  const auto& segs = s["tracking"]["segments"];
  ASSERT_EQ(segs.size(), 4u);  // stop (before any key), forward, turn left, stop
  EXPECT_EQ(segs[1]["type"], "forward");
  EXPECT_GE(segs[1]["velocity_ratio"].get<double>(), 0.75);
  EXPECT_LE(segs[1]["velocity_ratio"].get<double>(), 1.25);
  EXPECT_EQ(segs[2]["type"], "turn_left");
  EXPECT_GE(segs[2]["yaw_rate_ratio"].get<double>(), 0.75);
  EXPECT_LE(segs[2]["yaw_rate_ratio"].get<double>(), 1.25);
  EXPECT_EQ(segs[3]["type"], "stop");
  ASSERT_FALSE(segs[3]["stop_latency_s"].is_null()) << "standing at the end";
  EXPECT_LE(segs[3]["stop_latency_s"].get<double>(), 2.0);  // the steerable walk's "every stop stands within 2 s"
  EXPECT_EQ(s["play"]["events"].size(), 5u);  // w, q, the drag, space pressed and let go
  EXPECT_TRUE(fs::exists(out / "report.md"));
  for (const char* shot : {"play_005000.png", "play_012100.png", "play_019500.png"}) {
    const auto img = io::readPng(out / "play" / shot);
    ASSERT_EQ(img.width, 640);
    double mean = 0;
    for (auto c : img.rgb) mean += c;
    mean /= img.rgb.size();
    EXPECT_GT(mean, 40.0) << shot << ": not black";
    const int text = countPixels(img, 5, 5, 200, 20, [](int r, int g, int b) { return r > 200 && g > 200 && b > 200; });
    EXPECT_GT(text, 40) << shot << ": the text";
    const int robot = countPixels(img, 220, 80, 200, 300, [](int r, int g, int b) {
      return std::abs(r - g) < 12 && std::abs(g - b) < 12 && r > 90 && r < 200;  // the grey links
    });
    EXPECT_GT(robot, 2000) << shot << ": the robot";
    const int green = countPixels(img, 0, 240, 640, 240, [](int r, int g, int b) { return g > 150 && r < 110 && b < 130; });
    if (std::string(shot) != "play_019500.png") EXPECT_GT(green, 50) << shot << ": the adjusted footsteps";
    else EXPECT_EQ(green, 0) << shot << ": standing, no landing ahead";
  }
  const auto pushed = io::readPng(out / "play" / "play_012100.png");
  const auto red = [](int r, int g, int b) { return r > 90 && g < 50 && b < 50 && r > 3 * g; };
  EXPECT_GT(countPixels(pushed, 0, 0, 640, 480, red), 100) << "the push arrow";
  EXPECT_LT(countPixels(io::readPng(out / "play" / "play_005000.png"), 0, 0, 640, 480, red), 20) << "no push at 5 s";
}

// R ends the run (a complete folder) and starts a new one from standing in OUT/after_reset_1, with the key still
// held as its first command; the session's time goes on across it.
TEST(Play, ResetStartsANewRunFolder) {
  const fs::path dir = kTmp / "reset";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "input.toml") << "[[event]]\nt = 1.0\nkey = \"w\"\naction = \"press\"\n"
                                    << "[[event]]\nt = 4.0\nkey = \"r\"\n";
  const std::string cmd = "xvfb-run -a -s '-screen 0 1280x1024x24' " + std::string(STYLEWALK_BINARY) +
                          " play --lockstep --input " + (dir / "input.toml").string() + " --duration 7 --out " +
                          (dir / "run").string() + " --width 320 --height 240 > " + (dir / "play.txt").string() + " 2>&1";
  ASSERT_EQ(sh(cmd), 0) << cmd << "\n" << std::ifstream(dir / "play.txt").rdbuf();
  const Json first = Json::parse(std::ifstream(dir / "run" / "summary.json"));
  const Json second = Json::parse(std::ifstream(dir / "run" / "after_reset_1" / "summary.json"));
  EXPECT_EQ(first["play"]["ended_by"], "reset");
  EXPECT_NEAR(first["sim_time_s"].get<double>(), 4.0, 0.01);
  EXPECT_EQ(second["play"]["ended_by"], "duration");
  EXPECT_NEAR(second["sim_time_s"].get<double>(), 3.0, 0.01);
  EXPECT_EQ(second["play"]["runs"], 2);
  EXPECT_EQ(second["joystick_schedule"].back()["type"], "forward");  // the key still held
  EXPECT_TRUE(fs::exists(dir / "run" / "report.md"));
  EXPECT_TRUE(fs::exists(dir / "run" / "after_reset_1" / "report.md"));
}

TEST(Play, WithoutADisplayExitsWith2AndWritesNothing) {
  const fs::path out = kTmp / "nodisplay";
  fs::remove_all(out);
  const std::string text = (kTmp / "nodisplay.txt").string();
  const int rc = sh("env -u DISPLAY " + std::string(STYLEWALK_BINARY) + " play --out " + out.string() + " > " + text + " 2>&1");
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  std::stringstream why;
  why << std::ifstream(text).rdbuf();
  EXPECT_NE(why.str().find("cannot open a window"), std::string::npos) << why.str();
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  const int style = sh("env -u DISPLAY " + std::string(STYLEWALK_BINARY) + " play --style bouncy --out " + out.string() +
                       " > " + text + " 2>&1");
  EXPECT_EQ(WEXITSTATUS(style), 2);
  std::stringstream why_style;
  why_style << std::ifstream(text).rdbuf();
  EXPECT_NE(why_style.str().find("not one the model walks (normal)"), std::string::npos) << why_style.str();
}
