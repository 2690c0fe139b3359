#include "play_commands.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>
#include <utility>

#include "cli_checks.hpp"
#include "run_setup.hpp"
#include "stylewalk/io/Files.hpp"
#include "stylewalk/math/SO3.hpp"
#include "stylewalk/walking/PlayInput.hpp"
#include "stylewalk/walking/Report.hpp"
#include "stylewalk/walking/Runner.hpp"

namespace stylewalk::apps {

namespace {

using Json = nlohmann::json;

constexpr double kFrameInterval = 1.0 / 30;  // s of simulated time between the frames handed to the window
constexpr double kCommandRamp = 0.5;         // s from one joystick command to the next
constexpr double kSurvival = 10.0;           // s after a push without a fall: survived (as the summary judges)

// Between the run's thread and the window's.
struct Shared {
  std::mutex m;
  std::condition_variable shot_cv;
  std::vector<walking::InputEvent> live;  // from the window, for the next tick
  sim::LiveFrame frame;
  bool fresh = false, shot_pending = false;
};

// The run's side: input into the stack, frames out of it. Everything here runs on the run's thread.
class LiveSession {
 public:
  LiveSession(const PlayCommand::Args& a, Shared& shared, std::atomic<int>& stop, std::vector<walking::InputEvent> script,
              std::vector<double> shots, const std::vector<std::string>& columns)
      : a_(a), shared_(shared), stop_(stop), script_(std::move(script)), shots_(std::move(shots)),
        failed_col_(static_cast<int>(std::find(columns.begin(), columns.end(), "mpc_failed_solves") - columns.begin())),
        columns_(columns.size()) {}

  // A run (the first, or one after a reset) starts: its controller, and the session's time at its start (the
  // scripted events and the screenshots count the session's time). The keys still held are its first command.
  void attach(walking::Walking& controller, double t_offset, int run) {
    controller_ = &controller, offset_ = t_offset, run_ = run;
    if (style_.empty()) style_ = a_.style;
    last_push_.reset(), nmpc_ = Json(), next_frame_ = 0, next_timing_ = 0, reset_ = false;
    wall0_ = std::chrono::steady_clock::now();
    generation::JoystickInput first = input_.joystick();
    if (style_ != a_.style) first.style = style_;  // the new controller walks a_.style unless told
    if (!(first == generation::JoystickInput{})) controller.command(0.0, first, kCommandRamp);
  }
  bool takeReset() { return std::exchange(reset_, false); }
  Json takeEvents() { return std::exchange(events_, Json::array()); }

  void beforeTick(sim::Plant& plant, std::vector<sim::Push>& new_pushes) {
    const double t = plant.time();
    std::vector<walking::InputEvent> events;
    {
      std::lock_guard lock(shared_.m);
      events.swap(shared_.live);
    }
    for (auto& e : events) e.t = t;
    for (; next_event_ < script_.size() && script_[next_event_].t <= offset_ + t; ++next_event_)
      events.push_back(script_[next_event_]);
    for (const auto& e : events) apply(e, plant, new_pushes);
  }

  void afterRow(const sim::Plant& plant, const std::vector<double>& row) {
    const double t = plant.time();
    const bool shot = next_shot_ < shots_.size() && offset_ + t >= shots_[next_shot_];
    if (t < next_frame_ && !shot) return;
    next_frame_ = t + kFrameInterval;
    sim::LiveFrame f;
    f.row = row;
    controller_->preview(t, f.preview);
    f.hud = hud(plant, row);
    f.shot_t = shot ? shots_[next_shot_] : -1;
    std::unique_lock lock(shared_.m);
    shared_.frame = std::move(f);
    shared_.fresh = true;
    if (!shot) return;
    shared_.shot_pending = true;  // the run waits for the picture: a lockstep run has its shots at their times
    shared_.shot_cv.wait_for(lock, std::chrono::seconds(20), [&] { return !shared_.shot_pending; });
    ++next_shot_;
  }

  void finish() {
    std::lock_guard lock(shared_.m);
    shared_.frame.finished = true;
    shared_.fresh = true;
  }

  Json events() const { return events_; }

 private:
  void apply(const walking::InputEvent& e, sim::Plant& plant, std::vector<sim::Push>& new_pushes) {
    const double t = plant.time();
    const auto act = input_.apply(e, math::yawOf(plant.truth().base_quat.toRotationMatrix()));
    Json j = {{"t_s", t}};
    if (e.key.empty()) j["drag_px"] = {e.drag_px.x(), e.drag_px.y()}, j["body"] = e.body;
    else if (e.key == "gamepad") j["motion"] = {e.motion.x(), e.motion.y()}, j["facing"] = {e.facing.x(), e.facing.y()};
    else j["key"] = e.key, j["press"] = e.press, j["ctrl"] = e.ctrl;
    if (act.joystick) {
      controller_->command(t, *act.joystick, kCommandRamp);
      j["joystick"] = generation::motionType(*act.joystick);
    }
    if (act.push) {
      sim::Push p = *act.push;
      p.t_s = t;
      new_pushes.push_back(p);
      last_push_ = p;
      j["push"] = {{"force_n", p.force_n}, {"duration_s", p.duration_s}, {"dir_deg", p.dir_deg}, {"body", p.body}};
    }
    if (act.style) changeStyle(t, *act.style, j);
    events_.push_back(j);
    if (act.reset) reset_ = true, stop_ = SIGINT;  // the run ends at the next tick; a new one starts
  }

  void note(double t, const std::string& text) { note_ = text, note_until_ = t + 3; }

  // Key k: the model's k-th style, blended in over kStyleBlendTime (a model of one style has none to change to).
  void changeStyle(double t, int k, Json& j) {
    const auto& styles = controller_->styles();
    if (k > static_cast<int>(styles.size())) {
      note(t, "style " + std::to_string(k) + ": the model walks " +
                  (styles.empty() ? std::string("one style") : std::to_string(styles.size()) + " styles"));
      return;
    }
    generation::JoystickInput in = input_.joystick();
    in.style = style_ = styles[k - 1];
    controller_->command(t, in, kCommandRamp);
    note(t, "style " + style_);
    j["style"] = style_;
  }

  std::string hud(const sim::Plant& plant, const std::vector<double>& row) {
    const double t = plant.time();
    if (t >= next_timing_) {  // the NMPC's recent timing, once a second
      next_timing_ = t + 1;
      io::TimingTable table;
      controller_->addTimings(table);
      if (table.count("adjustment")) nmpc_ = table.at("adjustment").recent(100);  // the last 5-6 s
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
    char buf[512];
    int n = std::snprintf(buf, sizeof buf, "t = %.1f s   rtf %.2f   %s   style %s%s\njoystick: %s%s\n", t,
                          wall > 0 ? t / wall : 0.0, a_.adjust.c_str(), style_.c_str(), a_.lockstep ? "   lockstep" : "",
                          generation::motionType(input_.joystick()).c_str(),
                          run_ > 0 ? ("   (after reset " + std::to_string(run_) + ")").c_str() : "");
    if (!nmpc_.is_null())
      n += std::snprintf(buf + n, sizeof buf - n, "NMPC %.1f / %.1f ms (median / p99), failed %d, late %ld\n",
                         nmpc_["median_ms"].get<double>(), nmpc_["p99_ms"].get<double>(),
                         failed_col_ < static_cast<int>(columns_) ? static_cast<int>(row[failed_col_]) : 0,
                         nmpc_["deadline_misses"].get<long>());
    if (last_push_) {
      const double end = last_push_->t_s + last_push_->duration_s;
      const char* state = plant.fallen() ? "FELL" : t > end + kSurvival ? "survived" : "standing so far";
      n += std::snprintf(buf + n, sizeof buf - n, "last push: %.0f N x %.1f s at %.1f s: %s\n", last_push_->force_n,
                         last_push_->duration_s, last_push_->t_s, state);
    }
    if (plant.fallen()) n += std::snprintf(buf + n, sizeof buf - n, "FELL at %.1f s: R resets\n", plant.fallTime());
    if (t < note_until_) std::snprintf(buf + n, sizeof buf - n, "%s\n", note_.c_str());
    return buf;
  }

  const PlayCommand::Args& a_;
  Shared& shared_;
  std::atomic<int>& stop_;
  walking::Walking* controller_ = nullptr;
  double offset_ = 0;
  int run_ = 0;
  std::string style_;  // the style walked now
  bool reset_ = false;
  walking::PlayInput input_;
  std::vector<walking::InputEvent> script_;
  size_t next_event_ = 0;
  std::vector<double> shots_;
  size_t next_shot_ = 0;
  int failed_col_;
  size_t columns_;
  double next_frame_ = 0, next_timing_ = 0, note_until_ = -1;
  std::string note_;
  std::optional<sim::Push> last_push_;
  Json nmpc_;
  Json events_ = Json::array();
  std::chrono::steady_clock::time_point wall0_;
};

}  // namespace

PlayCommand::PlayCommand(CLI::App& app) {
  cmd_ = app.add_subcommand("play", std::string("drive the robot live in a window (the whole stack, paced to the wall "
                                                "clock); keys: ") + sim::kPlayKeys);
  cmd_->add_option("--out", a_.out, "run folder written (log.csv, summary.json, report.md); default out/play");
  cmd_->add_option("--config", a_.config, "TOML configuration (keys documented in config/default.toml)");
  cmd_->add_option("--adjust", a_.adjust, "trajectory adjustment: mpc (default) or rhp")->check(CLI::IsMember({"mpc", "rhp"}));
  cmd_->add_option("--style", a_.style, "walking style (generation.style): one of the model's (an unknown one lists them)");
  cmd_->add_option("--model", a_.model, "MANN model file (default: planner.mann.model of the config, else the shipped one)")
      ->check(CLI::ExistingFile);
  cmd_->add_option("--input", a_.input, "scripted input: [[event]] t = S, key = W, action = press|release|tap, "
                                        "ctrl = true; or drag = [dx, dy] (px), body, held (docs/cli.md)")
      ->check(CLI::ExistingFile);
  cmd_->add_option("--duration", a_.duration, "simulated time, s (default 3600; with --input: 5 s after its last event)")
      ->check(kDuration);
  cmd_->add_flag("--lockstep", a_.lockstep, "as fast as it computes, deterministic (the NMPC in the control tick)");
  cmd_->add_option("--screenshots", a_.screenshots, "T1,T2,...: s of simulated time; OUT/play/play_<ms>.png")
      ->delimiter(',')
      ->check(kFinite & CLI::Range(0.0, kMaxDuration));
  cmd_->add_option("--width", a_.view.width, "window width, px")->check(CLI::Range(64, 4096));
  cmd_->add_option("--height", a_.view.height, "window height, px")->check(CLI::Range(64, 4096));
  cmd_->add_option("--fps", a_.fps, "window frames per second (at most)")->check(kFinite & CLI::Range(1.0, 120.0));
  cmd_->add_flag("--effects", a_.effects,
                 "shadows and reflections from the start (V toggles them; off by default: on a software renderer they "
                 "cost 3x the frame time)");
}

std::optional<int> PlayCommand::run() const {
  if (!cmd_->parsed()) return std::nullopt;
  Args a = a_;
  Setup s = loadSetup(a.config, {}, {});
  if (!a.style.empty()) s.walking.mann.generator.style = a.style;
  if (!a.model.empty()) s.walking.mann.model = a.model;
  a.style = s.walking.mann.generator.style;
  const auto script = a.input.empty() ? std::vector<walking::InputEvent>{} : walking::readInputScript(a.input);
  if (!script.empty() && cmd_->count("--duration") == 0) a.duration = script.back().t + 5;
  std::vector<double> shots = a.screenshots;
  std::sort(shots.begin(), shots.end());
  s.walking.planner_kind = walking::PlannerKind::Mann;
  s.walking.adjust = walking::parseAdjustMode(a.adjust);
  s.walking.mann.joystick = "stop";  // standing until a key says otherwise
  s.walking.mann.duration = a.duration;
  s.walking.threaded = !a.lockstep;
  a.view.effects = a.effects;
  a.view.screenshot_dir = std::filesystem::path(a.out) / "play";
  auto first = std::make_unique<walking::Walking>(s.model, s.walking, s.plant.control_dt);
  const auto columns = walking::runLogColumns(*first);
  sim::PlayWindow window(s.model, columns, a.view);  // no display: DisplayError before any output

  Shared shared;
  std::atomic<int> stop{0};
  std::atomic<bool> window_closed{false};
  LiveSession session(a, shared, stop, script, shots, columns);
  walking::RunOptions o;
  o.command = "play";
  o.realtime = !a.lockstep;
  o.interrupt = &stop;
  o.pushes = s.pushes;
  o.stop_after_fall_s = 1e9;  // a fallen robot stays on screen until R or the window's end
  o.before_tick = [&](sim::Plant& p, std::vector<sim::Push>& pushes) { session.beforeTick(p, pushes); };
  o.after_row = [&](const sim::Plant& p, const std::vector<double>& row) { session.afterRow(p, row); };
  o.extra = {{"play", {{"lockstep", a.lockstep}, {"style", a.style}, {"input", a.input.empty() ? Json() : Json(a.input)}}}};
  std::vector<std::filesystem::path> folders;  // one run folder per reset: OUT, OUT/after_reset_1, ...
  Json summary;
  std::exception_ptr error;
  std::thread runner([&] {
    try {
      double t_offset = 0;
      for (int run = 0; !window_closed; ++run) {
        const std::filesystem::path out =
            run == 0 ? std::filesystem::path(a.out) : std::filesystem::path(a.out) / ("after_reset_" + std::to_string(run));
        s.walking.mann.duration = a.duration - t_offset;
        auto controller = run == 0 ? std::move(first) : std::make_unique<walking::Walking>(s.model, s.walking, s.plant.control_dt);
        sim::Plant plant(s.model, s.plant);
        session.attach(*controller, t_offset, run);
        o.out = out, o.duration_s = a.duration - t_offset;
        summary = walking::run(plant, *controller, o);
        const bool reset = session.takeReset();
        summary["play"]["events"] = session.takeEvents();
        summary["play"]["ended_by"] = reset ? "reset" : summary.contains("interrupted") ? "window" : "duration";
        summary.erase("interrupted");
        io::writeFileAtomically(out / "summary.json", summary.dump(2) + "\n");
        walking::writeWalkReport(out);
        folders.push_back(out);
        t_offset += summary["sim_time_s"].get<double>();
        if (!reset || t_offset >= a.duration) break;
        stop = 0;
      }
    } catch (...) {
      error = std::current_exception();
    }
    session.finish();
  });
  sim::LiveCallbacks cb;
  cb.frame = [&](sim::LiveFrame& f) {
    std::lock_guard lock(shared.m);
    if (!shared.fresh) return false;
    f = shared.frame;
    shared.fresh = false;
    return true;
  };
  cb.shot_taken = [&] {
    {
      std::lock_guard lock(shared.m);
      shared.shot_pending = false;
    }
    shared.shot_cv.notify_all();
  };
  cb.key = [&](const std::string& key, bool press, bool ctrl) {
    walking::InputEvent e;
    e.key = key, e.press = press, e.ctrl = ctrl;
    std::lock_guard lock(shared.m);
    shared.live.push_back(e);
  };
  cb.drag = [&](const Eigen::Vector2d& px, double azimuth, double held, const std::string& body) {
    walking::InputEvent e;
    e.key.clear(), e.drag_px = px, e.camera_azimuth_deg = azimuth, e.held_s = held, e.body = body;
    std::lock_guard lock(shared.m);
    shared.live.push_back(e);
  };
  cb.sticks = [&](double lx, double ly, double rx) {
    walking::InputEvent e;
    const auto in = walking::gamepadJoystick(lx, ly, rx);
    e.key = "gamepad", e.motion = in.motion, e.facing = in.facing;
    std::lock_guard lock(shared.m);
    shared.live.push_back(e);
  };
  const sim::ViewStats stats = window.run(cb, a.fps);
  window_closed = true;
  stop = SIGINT;  // the window closed first: the run ends at its next tick
  cb.shot_taken();
  runner.join();
  if (error) std::rethrow_exception(error);
  summary["play"]["window"] = {{"frames", stats.frames}, {"fps_asked", a.fps},
                               {"fps", stats.frames / std::max(summary["wall_time_s"].get<double>(), 1e-9)},
                               {"render_median_ms", stats.median_ms}, {"render_p99_ms", stats.p99_ms}};
  summary["play"]["runs"] = folders.size();
  io::writeFileAtomically(folders.back() / "summary.json", summary.dump(2) + "\n");
  std::cout << "play: " << summary["sim_time_s"].get<double>() << " s simulated, "
            << (summary["fell"].get<bool>() ? "FELL" : "no fall") << ", " << summary["pushes"].size()
            << " pushes, window " << stats.frames << " frames (render " << stats.median_ms << " ms median); run folder "
            << folders.back().string() << (folders.size() > 1 ? " (the last of " + std::to_string(folders.size()) + ")" : "")
            << "\n";
  return 0;
}

}  // namespace stylewalk::apps
