#include "stylewalk/sim/Viewer.hpp"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "stylewalk/io/Files.hpp"
#include "stylewalk/io/Image.hpp"

namespace stylewalk::sim {

const char* const kViewKeys =
    "space play/pause, left/right seek 1 s (shift: 10 s), up/down speed, home restart, "
    "F footsteps, C CoM, Z ZMP, G contact forces, W swing feet, P push, H text, "
    "S shadows and reflections (costly on a software renderer), Q/esc quit; "
    "mouse: left drag orbits, right drag or wheel zooms";

namespace {

constexpr std::array<double, 7> kSpeeds = {0.1, 0.25, 0.5, 1.0, 2.0, 3.0, 4.0};
constexpr double kLogMinDt = 0.01;  // s between the rows kept from the log (100 Hz: smooth at any speed)

std::string glfwFailure() {
  const char* what = nullptr;
  glfwGetError(&what);
  return what ? what : "unknown GLFW error";
}

// GLFW and one window with MuJoCo's scene and render context; freed in reverse order.
class Window {
 public:
  Window(const mjModel* m, int w, int h) {
    if (!glfwInit()) {
      throw DisplayError("cannot open a window: " + glfwFailure() +
                         "; run it under X, or as `xvfb-run -a stylewalk view DIR`");
    }
    glfwWindowHint(GLFW_SAMPLES, 0);  // multisampling is costly on a software renderer
    win_ = glfwCreateWindow(w, h, "stylewalk view", nullptr, nullptr);
    if (!win_) {
      const std::string why = glfwFailure();
      glfwTerminate();
      throw DisplayError("cannot create a window with an OpenGL context: " + why);
    }
    glfwMakeContextCurrent(win_);
    glfwSwapInterval(1);
    mjv_defaultScene(&scn);
    mjv_makeScene(m, &scn, 4000);
    mjr_defaultContext(&con);
    mjr_makeContext(m, &con, mjFONTSCALE_150);
    mjv_defaultOption(&opt);
  }
  ~Window() {
    mjr_freeContext(&con);
    mjv_freeScene(&scn);
    glfwDestroyWindow(win_);
    glfwTerminate();
  }
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;
  GLFWwindow* get() const { return win_; }
  mjrRect viewport() const {
    mjrRect r{0, 0, 0, 0};
    glfwGetFramebufferSize(win_, &r.width, &r.height);
    return r;
  }

  mjvScene scn;
  mjrContext con;
  mjvOption opt;

 private:
  GLFWwindow* win_ = nullptr;
};

// What the keys and the mouse change.
struct ViewState {
  double t = 0;
  int speed = 3;  // index in kSpeeds
  bool paused = false, hud = true, quit = false, effects = true;
  Overlays overlays;
  mjvCamera cam;
  bool dragging_left = false, dragging_right = false;
  double mouse_x = 0, mouse_y = 0;
};

ViewState& stateOf(GLFWwindow* w) { return *static_cast<ViewState*>(glfwGetWindowUserPointer(w)); }

void onKey(GLFWwindow* w, int key, int, int action, int mods) {
  if (action == GLFW_RELEASE) return;
  ViewState& s = stateOf(w);
  const double seek = (mods & GLFW_MOD_SHIFT) ? 10.0 : 1.0;
  switch (key) {
    case GLFW_KEY_SPACE: s.paused = !s.paused; break;
    case GLFW_KEY_RIGHT: s.t += seek; break;
    case GLFW_KEY_LEFT: s.t -= seek; break;
    case GLFW_KEY_UP: s.speed = std::min<int>(s.speed + 1, kSpeeds.size() - 1); break;
    case GLFW_KEY_DOWN: s.speed = std::max(s.speed - 1, 0); break;
    case GLFW_KEY_HOME: s.t = -1e9; break;
    case GLFW_KEY_F: s.overlays.footsteps = !s.overlays.footsteps; break;
    case GLFW_KEY_C: s.overlays.com = !s.overlays.com; break;
    case GLFW_KEY_Z: s.overlays.zmp = !s.overlays.zmp; break;
    case GLFW_KEY_G: s.overlays.forces = !s.overlays.forces; break;
    case GLFW_KEY_W: s.overlays.swing = !s.overlays.swing; break;
    case GLFW_KEY_P: s.overlays.push = !s.overlays.push; break;
    case GLFW_KEY_H: s.hud = !s.hud; break;
    case GLFW_KEY_S: s.effects = !s.effects; break;
    case GLFW_KEY_Q:
    case GLFW_KEY_ESCAPE: s.quit = true; break;
    default: break;
  }
}

void onButton(GLFWwindow* w, int button, int action, int) {
  ViewState& s = stateOf(w);
  if (button == GLFW_MOUSE_BUTTON_LEFT) s.dragging_left = action == GLFW_PRESS;
  if (button == GLFW_MOUSE_BUTTON_RIGHT) s.dragging_right = action == GLFW_PRESS;
  glfwGetCursorPos(w, &s.mouse_x, &s.mouse_y);
}

void onMove(GLFWwindow* w, double x, double y) {
  ViewState& s = stateOf(w);
  const double dx = x - s.mouse_x, dy = y - s.mouse_y;
  s.mouse_x = x, s.mouse_y = y;
  if (s.dragging_left) s.cam.azimuth -= 0.3 * dx, s.cam.elevation = std::clamp(s.cam.elevation - 0.3 * dy, -89.0, 10.0);
  if (s.dragging_right) s.cam.distance = std::clamp(s.cam.distance * std::exp(0.005 * dy), 0.5, 20.0);
}

void onScroll(GLFWwindow* w, double, double dy) {
  ViewState& s = stateOf(w);
  s.cam.distance = std::clamp(s.cam.distance * std::exp(-0.1 * dy), 0.5, 20.0);
}

std::string hudText(const ViewState& s, const LogPlayback& log) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "t = %.2f / %.2f s\nspeed %gx%s", s.t, log.endTime(), kSpeeds[s.speed],
                s.paused ? "  (paused)" : "");
  return buf;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const auto k = v.begin() + static_cast<long>(q * (v.size() - 1));
  std::nth_element(v.begin(), k, v.end());
  return *k;
}

}  // namespace

ViewStats viewRun(const robot::MjModelPtr& model, const std::filesystem::path& dir, const ViewParams& p) {
  const mjModel* m = model.get();
  const LogPlayback log = LogPlayback::fromRun(m, dir, kLogMinDt);  // a bad folder fails before any window
  if (!p.screenshots.empty()) io::ensureDirectory(p.screenshot_dir);
  Window window(m, p.width, p.height);
  robot::MjDataPtr d(mj_makeData(m));
  ViewState s;
  s.t = log.startTime() + p.start;
  s.speed = static_cast<int>(std::min_element(kSpeeds.begin(), kSpeeds.end(), [&](double a, double b) {
                               return std::abs(a - p.speed) < std::abs(b - p.speed);
                             }) - kSpeeds.begin());
  s.hud = p.hud;
  s.effects = p.effects;
  s.overlays = p.overlays;
  s.cam = followCamera();
  glfwSetWindowUserPointer(window.get(), &s);
  glfwSetKeyCallback(window.get(), onKey);
  glfwSetMouseButtonCallback(window.get(), onButton);
  glfwSetCursorPosCallback(window.get(), onMove);
  glfwSetScrollCallback(window.get(), onScroll);

  std::vector<double> pass_ms;
  size_t next_shot = 0;
  auto wall = std::chrono::steady_clock::now();
  while (!glfwWindowShouldClose(window.get()) && !s.quit) {
    const bool shooting = next_shot < p.screenshots.size();
    if (shooting) s.t = log.startTime() + p.screenshots[next_shot];
    s.t = std::clamp(s.t, log.startTime(), log.endTime());
    const auto pass0 = std::chrono::steady_clock::now();
    const size_t row = log.rowAt(s.t);
    log.setState(row, d.get());
    follow(s.cam, d.get());
    mjv_updateScene(m, d.get(), &window.opt, nullptr, &s.cam, mjCAT_ALL, &window.scn);
    window.scn.flags[mjRND_SHADOW] = window.scn.flags[mjRND_REFLECTION] = s.effects;
    log.addOverlays(row, m, d.get(), &window.scn, s.overlays);
    const mjrRect vp = window.viewport();
    mjr_render(vp, &window.scn, &window.con);
    if (s.hud) {
      mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, vp, hudText(s, log).c_str(), nullptr, &window.con);
      mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, vp, "keys", "space F C Z G W P H S, arrows, Q", &window.con);
    }
    glFinish();  // the pass's time includes the GL work, not only its submission
    pass_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - pass0).count());
    if (shooting) {
      char name[40];
      std::snprintf(name, sizeof name, "view_%06ld.png", std::lround(p.screenshots[next_shot] * 1000));
      io::writePng(p.screenshot_dir / name, readPixels(vp, window.con));
      if (++next_shot == p.screenshots.size()) break;
      continue;
    }
    glfwSwapBuffers(window.get());
    glfwPollEvents();
    const auto now = std::chrono::steady_clock::now();
    if (!s.paused) s.t += kSpeeds[s.speed] * std::chrono::duration<double>(now - wall).count();
    if (s.t >= log.endTime()) s.paused = true;  // stays on the last frame
    wall = now;
  }
  return {static_cast<long>(pass_ms.size()), percentile(pass_ms, 0.5), percentile(pass_ms, 0.99)};
}

}  // namespace stylewalk::sim
