#include "stylewalk/sim/Viewer.hpp"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "stylewalk/io/Files.hpp"
#include "stylewalk/io/Image.hpp"
#include "stylewalk/io/Timing.hpp"
#include "stylewalk/io/Worker.hpp"

namespace stylewalk::sim {

const char* const kViewKeys =
    "space play/pause, left/right seek 1 s (shift: 10 s), up/down speed, home restart, "
    "F footsteps, C CoM, Z ZMP, G contact forces, W swing feet, P push, H text, "
    "S shadows and reflections (costly on a software renderer), Q/esc quit; "
    "mouse: left drag orbits, right drag or wheel zooms";

const char* const kPlayKeys =
    "W/S or up/down forward/backward, A/D or left/right sideways, Q/E facing left/right, space stop, 1-7 style, "
    "Ctrl+1..8 push 68 N x 0.2 s (every 45 deg from forward), Ctrl+drag on a body push along the drag, R reset; "
    "F footsteps, C CoM, Z ZMP, G contact forces, X swing feet, P push, H text, V shadows and reflections, "
    "esc quit; mouse: left drag orbits, right drag or wheel zooms";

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
  Window(const mjModel* m, int w, int h) : model_(m) {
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
  const mjModel* model() const { return model_; }
  mjrRect viewport() const {
    mjrRect r{0, 0, 0, 0};
    glfwGetFramebufferSize(win_, &r.width, &r.height);
    return r;
  }

  mjvScene scn;
  mjrContext con;
  mjvOption opt;

 private:
  const mjModel* model_;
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

// One frame into the window: the robot at `row` of `log`, the camera following it, the overlays, the text (when
// the HUD is on: `top` at the top left, `keys_title` and `keys` at the bottom left), finished with glFinish so
// that a timing of it includes the GL work. Returns the viewport drawn.
mjrRect drawFrame(Window& w, mjData* d, ViewState& s, const LogPlayback& log, size_t row, const std::string& top,
                  const std::string& keys_title, const char* keys) {
  const mjModel* m = w.model();
  log.setState(row, d);
  follow(s.cam, d);
  mjv_updateScene(m, d, &w.opt, nullptr, &s.cam, mjCAT_ALL, &w.scn);
  w.scn.flags[mjRND_SHADOW] = w.scn.flags[mjRND_REFLECTION] = s.effects;
  log.addOverlays(row, m, d, &w.scn, s.overlays);
  const mjrRect vp = w.viewport();
  mjr_render(vp, &w.scn, &w.con);
  if (s.hud) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, vp, top.c_str(), nullptr, &w.con);
    mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, vp, keys_title.c_str(), keys, &w.con);
  }
  glFinish();
  return vp;
}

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

// The play window's state: the view's, the run's callbacks and a Ctrl+drag in progress.
struct PlayState : ViewState {
  const LiveCallbacks* cb = nullptr;
  const mjModel* m = nullptr;
  mjData* d = nullptr;
  mjvScene* scn = nullptr;
  mjvOption* opt = nullptr;
  bool ctrl_drag = false;
  double drag_x0 = 0, drag_y0 = 0;
  std::chrono::steady_clock::time_point drag_t0;
  std::string drag_body = "chest";
};

PlayState& playOf(GLFWwindow* w) { return static_cast<PlayState&>(stateOf(w)); }

std::string keyName(int key) {
  if (key >= GLFW_KEY_1 && key <= GLFW_KEY_8) return std::string(1, char('1' + key - GLFW_KEY_1));
  switch (key) {
    case GLFW_KEY_W: return "w";
    case GLFW_KEY_A: return "a";
    case GLFW_KEY_S: return "s";
    case GLFW_KEY_D: return "d";
    case GLFW_KEY_Q: return "q";
    case GLFW_KEY_E: return "e";
    case GLFW_KEY_R: return "r";
    case GLFW_KEY_UP: return "up";
    case GLFW_KEY_DOWN: return "down";
    case GLFW_KEY_LEFT: return "left";
    case GLFW_KEY_RIGHT: return "right";
    case GLFW_KEY_SPACE: return "space";
    default: return "";
  }
}

void onPlayKey(GLFWwindow* w, int key, int, int action, int mods) {
  PlayState& s = playOf(w);
  if (action == GLFW_REPEAT) return;
  const bool press = action == GLFW_PRESS;
  if (press) switch (key) {
      case GLFW_KEY_F: s.overlays.footsteps = !s.overlays.footsteps; return;
      case GLFW_KEY_C: s.overlays.com = !s.overlays.com; return;
      case GLFW_KEY_Z: s.overlays.zmp = !s.overlays.zmp; return;
      case GLFW_KEY_G: s.overlays.forces = !s.overlays.forces; return;
      case GLFW_KEY_X: s.overlays.swing = !s.overlays.swing; return;
      case GLFW_KEY_P: s.overlays.push = !s.overlays.push; return;
      case GLFW_KEY_H: s.hud = !s.hud; return;
      case GLFW_KEY_V: s.effects = !s.effects; return;
      case GLFW_KEY_ESCAPE: s.quit = true; return;
      default: break;
    }
  if (const std::string name = keyName(key); !name.empty()) s.cb->key(name, press, (mods & GLFW_MOD_CONTROL) != 0);
}

// The body under the cursor (MuJoCo's selection), or the chest.
std::string bodyAt(GLFWwindow* w, PlayState& s, double x, double y) {
  int width = 1, height = 1;
  glfwGetWindowSize(w, &width, &height);
  mjtNum point[3];
  int geom = -1, skin = -1;
  const int body = mjv_select(s.m, s.d, s.opt, double(width) / height, x / width, (height - y) / height, s.scn, point,
                              &geom, &skin);
  const char* name = body > 0 ? mj_id2name(s.m, mjOBJ_BODY, body) : nullptr;
  return name ? name : "chest";
}

void onPlayButton(GLFWwindow* w, int button, int action, int mods) {
  PlayState& s = playOf(w);
  double x = 0, y = 0;
  glfwGetCursorPos(w, &x, &y);
  if (button == GLFW_MOUSE_BUTTON_LEFT && action == GLFW_PRESS && (mods & GLFW_MOD_CONTROL)) {
    s.ctrl_drag = true, s.drag_x0 = x, s.drag_y0 = y, s.drag_t0 = std::chrono::steady_clock::now();
    s.drag_body = bodyAt(w, s, x, y);
    return;
  }
  if (button == GLFW_MOUSE_BUTTON_LEFT && action == GLFW_RELEASE && s.ctrl_drag) {
    s.ctrl_drag = false;
    const double held = std::chrono::duration<double>(std::chrono::steady_clock::now() - s.drag_t0).count();
    s.cb->drag({x - s.drag_x0, s.drag_y0 - y}, s.cam.azimuth, held, s.drag_body);
    return;
  }
  onButton(w, button, action, mods);
}

// The first gamepad plugged in (GLFW's mapping database; looked for every frame, so one plugged in later is
// found): its sticks when they move, its buttons as keys (LiveCallbacks). Returns its name, or "" for none.
struct GamepadReader {
  std::string poll(const LiveCallbacks& cb) {
    for (int jid = GLFW_JOYSTICK_1; jid <= GLFW_JOYSTICK_LAST; ++jid) {
      GLFWgamepadstate g;
      if (!glfwJoystickIsGamepad(jid) || !glfwGetGamepadState(jid, &g)) continue;
      const std::array<double, 3> axes = {g.axes[GLFW_GAMEPAD_AXIS_LEFT_X], g.axes[GLFW_GAMEPAD_AXIS_LEFT_Y],
                                          g.axes[GLFW_GAMEPAD_AXIS_RIGHT_X]};
      if (axes != axes_) cb.sticks(axes[0], axes[1], axes[2]), axes_ = axes;
      const bool bumper = g.buttons[GLFW_GAMEPAD_BUTTON_LEFT_BUMPER];
      const std::pair<int, const char*> keys[] = {
          {GLFW_GAMEPAD_BUTTON_A, "space"},    {GLFW_GAMEPAD_BUTTON_START, "r"},   {GLFW_GAMEPAD_BUTTON_DPAD_UP, "1"},
          {GLFW_GAMEPAD_BUTTON_DPAD_LEFT, "3"}, {GLFW_GAMEPAD_BUTTON_DPAD_DOWN, "5"}, {GLFW_GAMEPAD_BUTTON_DPAD_RIGHT, "7"}};
      for (const auto& [button, key] : keys) {
        const bool down = g.buttons[button] == GLFW_PRESS;
        if (down != (buttons_[button] != 0)) cb.key(key, down, bumper);
        buttons_[button] = down;
      }
      const char* name = glfwGetGamepadName(jid);
      return name ? name : "gamepad";
    }
    return "";
  }
  std::array<double, 3> axes_ = {0, 0, 0};
  std::array<unsigned char, GLFW_GAMEPAD_BUTTON_LAST + 1> buttons_{};
};

ViewStats statsOf(const io::TimingStats& pass) {
  const auto s = pass.summary();
  return {s["calls"].get<long>(), s["median_ms"].get<double>(), s["p99_ms"].get<double>()};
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

  io::TimingStats pass;  // the scene + overlay + render pass
  size_t next_shot = 0;
  auto wall = std::chrono::steady_clock::now();
  while (!glfwWindowShouldClose(window.get()) && !s.quit) {
    const bool shooting = next_shot < p.screenshots.size();
    if (shooting) s.t = log.startTime() + p.screenshots[next_shot];
    s.t = std::clamp(s.t, log.startTime(), log.endTime());
    const auto pass0 = std::chrono::steady_clock::now();
    const mjrRect vp = drawFrame(window, d.get(), s, log, log.rowAt(s.t), hudText(s, log), "keys",
                                 "space F C Z G W P H S, arrows, Q");
    pass.add(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - pass0).count());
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
  return statsOf(pass);
}


struct PlayWindow::Impl {
  Impl(const robot::MjModelPtr& model, const std::vector<std::string>& columns, const ViewParams& p)
      : model(model), p(p), window(model.get(), p.width, p.height), d(mj_makeData(model.get())),
        log(model.get(), io::LogTable{columns, {std::vector<double>(columns.size(), 0.0)}}) {}
  robot::MjModelPtr model;
  ViewParams p;
  Window window;
  robot::MjDataPtr d;
  LogPlayback log;
};

// Mesa's software renderer draws with one thread per core by default; with none it draws in the thread that
// renders, the window's, which run() then puts below the walking stack's threads.
bool renderInTheCallingThread() { return setenv("LP_NUM_THREADS", "0", 0) == 0; }

// The window's thread below the stack's (the control loop's, and its workers' at io::kWorkerNice): on a busy
// machine the control, NMPC and network threads run first.
void yieldToTheStack() {
  constexpr int kWindowNice = 19;
  if (!io::lowerThreadPriority(kWindowNice)) std::fprintf(stderr, "play: the window's thread keeps its priority\n");
}

PlayWindow::PlayWindow(const robot::MjModelPtr& model, const std::vector<std::string>& columns, const ViewParams& p)
    : impl_((renderInTheCallingThread(), std::make_unique<Impl>(model, columns, p))) {
  if (!p.screenshots.empty() || !p.screenshot_dir.empty()) io::ensureDirectory(p.screenshot_dir);
}

PlayWindow::~PlayWindow() = default;

ViewStats PlayWindow::run(const LiveCallbacks& cb, double fps) {
  yieldToTheStack();  // the run's thread, started before, keeps its own
  Impl& w = *impl_;
  const mjModel* m = w.model.get();
  PlayState s;
  s.cb = &cb, s.m = m, s.d = w.d.get(), s.scn = &w.window.scn, s.opt = &w.window.opt;
  s.hud = w.p.hud, s.effects = w.p.effects, s.overlays = w.p.overlays;
  s.cam = followCamera();
  GLFWwindow* win = w.window.get();
  glfwSetWindowUserPointer(win, static_cast<ViewState*>(&s));
  glfwSetKeyCallback(win, onPlayKey);
  glfwSetMouseButtonCallback(win, onPlayButton);
  glfwSetCursorPosCallback(win, onMove);
  glfwSetScrollCallback(win, onScroll);
  glfwSwapInterval(0);  // paced below, not by the display
  LiveFrame frame;
  GamepadReader gamepad;
  io::TimingStats pass;  // the scene + overlay + render pass
  const auto period = std::chrono::duration<double>(1.0 / fps);
  auto next = std::chrono::steady_clock::now();
  while (!glfwWindowShouldClose(win) && !s.quit) {
    const std::string pad = gamepad.poll(cb);
    if (cb.frame(frame)) w.log.setLive(frame.row, frame.preview);
    const auto pass0 = std::chrono::steady_clock::now();
    const mjrRect vp = drawFrame(w.window, w.d.get(), s, w.log, 0, frame.hud, pad.empty() ? "keys" : pad,
                                 "WASD QE space, Ctrl+1-8 push, F C Z G X P H V, esc");
    pass.add(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - pass0).count());
    if (frame.shot_t >= 0) {
      char name[40];
      std::snprintf(name, sizeof name, "play_%06ld.png", std::lround(frame.shot_t * 1000));
      io::writePng(w.p.screenshot_dir / name, readPixels(vp, w.window.con));
      frame.shot_t = -1;
      cb.shot_taken();
    }
    glfwSwapBuffers(win);
    glfwPollEvents();
    if (frame.finished) break;
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    const auto now = std::chrono::steady_clock::now();
    if (next < now) next = now;  // a slow frame is not caught up
    std::this_thread::sleep_until(next);
  }
  return statsOf(pass);
}

}  // namespace stylewalk::sim
