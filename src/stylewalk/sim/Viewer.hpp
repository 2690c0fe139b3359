#pragma once
// `stylewalk view DIR`: a run folder replayed in a window (GLFW + MuJoCo's renderer; Mesa's software renderer
// does, e.g. under Xvfb): play/pause, seek, speed 0.1x-4x, the overlays of LogPlayback toggled by keys, a camera
// that follows the robot and orbits with the mouse. With `screenshots` it renders those times to PNG files and
// returns without waiting for the wall clock (what the tests and scripts use).
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "stylewalk/robot/MujocoModel.hpp"
#include "stylewalk/sim/LogPlayback.hpp"

namespace stylewalk::sim {

// No display, no window or no GL context: the caller exits with 2 and this message.
struct DisplayError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ViewParams {
  int width = 1280, height = 720;  // px, the window
  double speed = 1.0;              // playback speed, 0.1-4
  double start = 0;                // s into the log
  bool hud = true;                 // the text in the corners (H)
  bool effects = true;             // shadows and reflections, as `render` draws them (S)
  Overlays overlays;
  std::vector<double> screenshots;           // s into the log: render these, write them, return
  std::filesystem::path screenshot_dir;      // where view_<ms>.png go
};

// The keys, for --help and the window's help text.
extern const char* const kViewKeys;

// Frames drawn and the time of their scene + overlay + render pass (what software rendering costs).
struct ViewStats {
  long frames = 0;
  double median_ms = 0, p99_ms = 0;
};

// Throws DisplayError (see above) or io::InputError (a bad run folder).
ViewStats viewRun(const robot::MjModelPtr& model, const std::filesystem::path& dir, const ViewParams& p);

// The live window of `stylewalk play`: draws the run's latest frame and hands the keys and drags to the run.
struct LiveFrame {
  std::vector<double> row;  // the latest log row (the run's log columns)
  PlanPreview preview;
  std::string hud;          // the text of the top-left corner
  double shot_t = -1;       // >= 0: written as a screenshot play_<ms>.png, then LiveCallbacks::shot_taken()
  bool finished = false;    // the run has ended: the window closes
};

struct LiveCallbacks {
  std::function<bool(LiveFrame&)> frame;  // the latest frame into the argument; false when nothing is new
  std::function<void()> shot_taken;
  // a key pressed or let go (names as walking::PlayInput takes them), and a Ctrl+drag on a body let go
  std::function<void(const std::string& key, bool press, bool ctrl)> key;
  std::function<void(const Eigen::Vector2d& drag_px, double camera_azimuth_deg, double held_s, const std::string& body)> drag;
  // a gamepad's sticks when they move (left x, left y, right x; -1..1, y down); its buttons come as keys: A
  // "space", Start "r", the d-pad with the left bumper Ctrl+"1" (up), "3" (left), "5" (down), "7" (right)
  std::function<void(double left_x, double left_y, double right_x)> sticks;
};

class PlayWindow {
 public:
  // Opens the window (throws DisplayError); `columns`: the run's log columns.
  PlayWindow(const robot::MjModelPtr& model, const std::vector<std::string>& columns, const ViewParams& p);
  ~PlayWindow();
  PlayWindow(const PlayWindow&) = delete;
  PlayWindow& operator=(const PlayWindow&) = delete;
  // Draws at up to p.fps (default 30) until the frame says finished or the window is closed. Call it on the
  // thread that opened the window, after the run's thread has started: it lowers the calling thread's priority.
  ViewStats run(const LiveCallbacks& cb, double fps = 30);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

extern const char* const kPlayKeys;  // for --help

}  // namespace stylewalk::sim
