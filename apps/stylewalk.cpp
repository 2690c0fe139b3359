// stylewalk: the one command line of the project. `stylewalk --help` lists the subcommands.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <iostream>
#include <optional>
#include <sstream>

#include "cli_checks.hpp"
#include "config_keys.hpp"
#include "play_commands.hpp"
#include "run_setup.hpp"
#include "estimation_commands.hpp"
#include "learn_commands.hpp"
#include "mocap_commands.hpp"
#include "style_commands.hpp"
#include "sweep_commands.hpp"
#include "stylewalk/generation/MannGenerator.hpp"
#include "stylewalk/io/Config.hpp"
#include "stylewalk/io/Files.hpp"
#include "stylewalk/learn/Training.hpp"
#include "stylewalk/robot/Posture.hpp"
#include "stylewalk/sim/Renderer.hpp"
#include "stylewalk/sim/Viewer.hpp"
#include "stylewalk/walking/Report.hpp"
#include "stylewalk/walking/Stand.hpp"
#include "stylewalk/walking/Runner.hpp"
#include "stylewalk/walking/Walking.hpp"

namespace sw = stylewalk;

namespace {

// Options every run subcommand takes.
struct RunArgs {
  std::string config, out;
  std::vector<std::string> pushes, retimed;
  double duration = 10;
  double log_rate_hz = 500;
  bool quiet = false;
};

void addRunOptions(CLI::App* cmd, RunArgs& a, double default_duration) {
  a.duration = default_duration;
  cmd->add_option("--config", a.config, "TOML configuration (keys documented in config/default.toml)");
  cmd->add_option("--out", a.out, "output folder: log.csv and summary.json")->required();
  cmd->add_option("--duration", a.duration, "simulated time, s (walk: 0 = until the plan ends)")
      ->check(kDuration);
  cmd->add_option("--push", a.pushes, "t=S,f=N,dur=S,dir=left|right|forward|backward|DEG,body=NAME (repeatable)");
  cmd->add_option("--retime-push", a.retimed, "LABEL=S: the config's push LABEL starts at S s instead (repeatable)");
  cmd->add_option("--log-rate", a.log_rate_hz, "rows of log.csv per simulated second (500: every tick; 50: 1/10 the size)")
      ->check(kFinite & CLI::Range(1.0, 500.0));
  cmd->add_flag("--quiet", a.quiet, "no progress line (there is none when stderr is not a terminal)");
}

// SIGINT or SIGTERM outside a run: the process ends as by default, without its temporary files.
extern "C" void onTerminate(int signal) {
  sw::io::removeTemporaryFiles();
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

// The signal that ended a run early (SIGINT, SIGTERM), 0 while none; a second one ends the process at once.
std::atomic<int> g_interrupt{0};
extern "C" void onInterrupt(int signal) {
  g_interrupt = signal;
  std::signal(signal, onTerminate);
}

// What every run subcommand shares: a progress line on a terminal unless --quiet, and Ctrl-C (or SIGTERM) ends
// the run with its log and summary up to then.
sw::walking::RunOptions runOptions(const RunArgs& a, const std::string& command, double duration) {
  sw::walking::RunOptions o;
  o.command = command;
  o.duration_s = duration;
  o.out = a.out;
  o.log_rate_hz = a.log_rate_hz;
  o.progress = !a.quiet && isatty(STDERR_FILENO) ? &std::cerr : nullptr;
  o.interrupt = &g_interrupt;
  std::signal(SIGINT, onInterrupt);
  std::signal(SIGTERM, onInterrupt);
  return o;
}

// The exit code of a finished run: 0, or 128 + the signal that interrupted it (the shell's convention), said.
int runExitCode(const nlohmann::json& summary, const std::string& out) {
  if (!summary.contains("interrupted")) return 0;
  std::cerr << "stylewalk: interrupted at " << summary["interrupted"]["at_s"].get<double>() << " s simulated; "
            << out << " holds the run up to then (summary.json: \"interrupted\")\n";
  return 128 + summary["interrupted"]["signal"].get<int>();
}

using sw::apps::Setup;
Setup loadSetup(const RunArgs& a) { return sw::apps::loadSetup(a.config, a.pushes, a.retimed); }

int stand(const RunArgs& a) {
  Setup s = loadSetup(a);
  sw::sim::Plant plant(s.model, s.plant);
  sw::walking::StandController controller(sw::robot::initialPosture());
  sw::walking::RunOptions o = runOptions(a, "stand", a.duration);
  o.pushes = s.pushes;
  const auto summary = sw::walking::run(plant, controller, o);
  std::cout << "stand: " << (summary["fell"].get<bool>() ? "FELL" : "no fall") << ", "
            << summary["sim_time_s"].get<double>() << " s simulated, summary in " << a.out << "/summary.json\n";
  return runExitCode(summary, a.out);
}

struct WalkArgs {
  RunArgs run;
  std::string planner;   // empty: planner.source of the config (default simple)
  std::string adjust;    // empty: adjustment.mode of the config (default none)
  std::string joystick;  // empty: planner.mann.joystick of the config
  std::string model;     // empty: planner.mann.model of the config
  std::string style;     // empty: generation.style of the config
  bool realtime = false; // pace to the wall clock, the NMPC in its own thread
  bool no_report = false; // log and summary only (the sweep's cases)
};

// `walk` and `demo`: the run, its summary (command, extra keys merged in) and its report.
nlohmann::json walkAndReport(const WalkArgs& a, const std::string& command, const nlohmann::json& extra) {
  Setup s = loadSetup(a.run);
  if (!a.adjust.empty()) s.walking.adjust = sw::walking::parseAdjustMode(a.adjust);
  if (!a.planner.empty()) s.walking.planner_kind = sw::walking::parsePlannerKind(a.planner);
  // the network's plan walks with the NMPC unless told otherwise: without it (`none`) it falls within seconds
  if (a.adjust.empty() && s.walking.planner_kind == sw::walking::PlannerKind::Mann &&
      !s.config.contains("adjustment.mode"))
    s.walking.adjust = sw::walking::AdjustMode::Mpc;
  if (!a.joystick.empty()) s.walking.mann.joystick = a.joystick;
  if (!a.model.empty()) s.walking.mann.model = a.model;
  if (!a.style.empty()) s.walking.mann.generator.style = a.style;
  s.walking.threaded = a.realtime;
  sw::sim::Plant plant(s.model, s.plant);
  sw::walking::Walking controller(s.model, s.walking, s.plant.control_dt);
  sw::walking::RunOptions o = runOptions(a.run, command, a.run.duration > 0 ? a.run.duration : controller.duration());
  o.pushes = s.pushes;
  o.realtime = a.realtime;
  o.extra = extra;
  o.extra["config"] = a.run.config.empty() ? nlohmann::json(nullptr)
                                           : nlohmann::json(std::filesystem::absolute(a.run.config).string());
  const auto summary = sw::walking::run(plant, controller, o);
  if (!a.no_report) sw::walking::writeWalkReport(a.run.out);
  return summary;
}

int walk(const WalkArgs& a) {
  const auto summary = walkAndReport(a, "walk", nlohmann::json::object());
  std::cout << "walk: " << (summary["fell"].get<bool>() ? "FELL" : "no fall") << ", " << summary["steps"]
            << " steps, " << summary["distance_m"].get<double>() << " m from the start, final base "
            << summary["final_base_error_m"].get<double>() << " m from the plan; summary in " << a.run.out
            << "/summary.json" << (a.no_report ? "" : ", report in " + a.run.out + "/report.md") << "\n";
  return runExitCode(summary, a.run.out);
}

struct DemoArgs {
  WalkArgs walk;
  std::string experiment = "mpc";
};

// `demo`: one of the paper's experiments (config/experiments/<name>.toml unless --config) end to end.
int demo(DemoArgs a) {
  const std::filesystem::path scenario =
      std::filesystem::path(STYLEWALK_ROOT) / "config" / "experiments" / (a.experiment + ".toml");
  if (a.walk.run.config.empty()) a.walk.run.config = scenario.string();
  const auto summary = walkAndReport(a.walk, "demo", {{"experiment", a.experiment}});
  std::cout << "demo (" << a.experiment << "): " << summary["sim_time_s"].get<double>() << " s simulated, ";
  if (summary["fell"].get<bool>()) {
    std::cout << "the robot FELL at " << summary["fall_time_s"].get<double>() << " s";
  } else {
    std::cout << "no fall";
  }
  for (const auto& p : summary["pushes"]) {
    const std::string label = p["label"].get<std::string>();
    std::cout << "; push " << (label.empty() ? "" : label + " ") << "at " << p["t_s"].get<double>() << " s: "
              << (!p["applied"].get<bool>() ? "not reached" : p["survived"].get<bool>() ? "survived" : "not survived");
  }
  std::cout << "\nreport in " << a.walk.run.out << "/report.md, summary in " << a.walk.run.out << "/summary.json\n";
  return runExitCode(summary, a.walk.run.out);
}

struct RenderArgs {
  std::string dir, model;
  sw::sim::RenderParams p;
  bool no_frames = false, no_video = false;
  std::string overlays = "push";
};

struct ViewArgs {
  std::string dir, model, overlays = "all";
  sw::sim::ViewParams p;
  bool no_hud = false, no_effects = false;
};

sw::robot::MjModelPtr modelOrDefault(const std::string& file) {
  return sw::robot::loadModel(file.empty() ? sw::robot::defaultModelPath() : std::filesystem::path(file));
}

// DIR, --model, --width, --height of `render` and `view`.
void addPictureOptions(CLI::App* cmd, std::string& dir, std::string& model, int& width, int& height) {
  cmd->add_option("DIR", dir, "run folder (log.csv; summary.json for the footsteps)")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--model", model, "MJCF (default: the shipped ergoCub model)");
  cmd->add_option("--width", width, "image width, px (even)")->check(CLI::Range(64, 4096));
  cmd->add_option("--height", height, "image height, px (even)")->check(CLI::Range(64, 4096));
}

int view(ViewArgs& a) {
  const auto model = modelOrDefault(a.model);
  a.p.hud = !a.no_hud;
  a.p.effects = !a.no_effects;
  a.p.overlays = sw::sim::parseOverlays(a.overlays);
  a.p.screenshot_dir = std::filesystem::path(a.dir) / "view";
  sw::sim::ViewStats stats;
  try {
    stats = sw::sim::viewRun(model, a.dir, a.p);
  } catch (const sw::sim::DisplayError& e) {
    std::cerr << "stylewalk: view: " << e.what() << "\n";
    return 2;
  }
  std::cout << "view: " << stats.frames << " frames, scene + overlays + render " << stats.median_ms << " ms median, "
            << stats.p99_ms << " ms p99";
  if (!a.p.screenshots.empty()) std::cout << "; " << a.p.screenshots.size() << " screenshots in " << a.p.screenshot_dir.string();
  std::cout << "\n";
  return 0;
}

int report(const std::string& dir) {
  sw::walking::writeWalkReport(dir);
  std::cout << "report: " << dir << "/report.md, topview.png, posture_torso.png, posture_arms.png"
            << (std::filesystem::exists(std::filesystem::path(dir) / "kf_ga.png") ? ", kf_ga.png" : "") << "\n";
  return 0;
}

int render(RenderArgs& a) {
  const std::filesystem::path dir = a.dir;
  const auto model = modelOrDefault(a.model);
  if (a.p.width > model->vis.global.offwidth || a.p.height > model->vis.global.offheight) {
    throw sw::io::InputError("--width/--height exceed the model's offscreen buffer (" +
                             std::to_string(model->vis.global.offwidth) + "x" +
                             std::to_string(model->vis.global.offheight) + ")");
  }
  const auto log = sw::io::readLog(dir / "log.csv");
  a.p.frames = !a.no_frames;
  a.p.video = !a.no_video;
  a.p.overlays = sw::sim::parseOverlays(a.overlays);
  const auto res = sw::sim::renderLog(model, std::move(log), dir / "render", a.p, sw::sim::footstepsOf(dir / "summary.json"));
  std::cout << "render: " << res.frames << " frames, " << res.contact_sheet.string()
            << (res.video.empty() ? std::string(" (no ffmpeg: no video)") : ", " + res.video.string()) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"stylewalk: stylistic humanoid walking with a DNN-driven nonlinear MPC (MuJoCo simulation)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("stylewalk ") + STYLEWALK_VERSION);

  RunArgs stand_args;
  auto* stand_cmd = app.add_subcommand("stand", "hold the initial walking posture under position control");
  addRunOptions(stand_cmd, stand_args, 10.0);

  WalkArgs walk_args;
  auto* walk_cmd = app.add_subcommand(
      "walk", "walk in MuJoCo: a scripted plan (forward, a 90 deg turn, lateral steps, stop) or the MANN from a joystick");
  addRunOptions(walk_cmd, walk_args.run, 0.0);
  walk_cmd->add_option("--planner", walk_args.planner,
                       "plan source: simple (model-based footsteps + DCM) or mann (the network from --joystick)")
      ->check(CLI::IsMember({"simple", "mann"}));
  walk_cmd->add_option("--joystick", walk_args.joystick,
                       "mann: forward, backward, left, right, stop, spot-left, spot-right, random:SEED (2-10 s "
                       "segments) or a schedule SCHEDULE.toml (times from the start)");
  walk_cmd->add_option("--model", walk_args.model, "mann: MANN model file (default models/mann/default.mann)")
      ->check(CLI::ExistingFile);
  walk_cmd->add_option("--style", walk_args.style, "mann: walking style (generation.style): one of the model's");
  walk_cmd->add_option("--adjust", walk_args.adjust)->check(CLI::IsMember(sw::walking::adjustModeNames()));
  walk_cmd->get_option("--adjust")->description(
      "trajectory adjustment: none, mpc (measured feedback), rhp (receding-horizon planner) or timing (mpc with "
      "step timing adaptation); default: adjustment.mode of the config, else mpc with --planner mann and none "
      "with simple");

  walk_cmd->add_flag("--realtime", walk_args.realtime,
                     "pace the simulation to the wall clock (real-time factor 1), the NMPC in its own thread");
  walk_cmd->add_flag("--no-report", walk_args.no_report, "write log.csv and summary.json only (`report` writes it later)");

  DemoArgs demo_args;
  auto* demo_cmd = app.add_subcommand(
      "demo", "one of the paper's experiments end to end (MANN -> NMPC -> control, pushes), with its report");
  addRunOptions(demo_cmd, demo_args.walk.run, 0.0);
  demo_cmd->get_option("--config")->description("scenario file instead of config/experiments/<experiment>.toml");
  demo_cmd->get_option("--duration")->description("simulated time, s (0 = the scenario's planner.mann.duration)");
  demo_cmd->add_option("--experiment", demo_args.experiment, "mpc (T_MPC 50 ms, gamma 0.6) or rhp (60 ms, gamma 0.7)")
      ->check(CLI::IsMember({"mpc", "rhp"}));
  demo_cmd->add_option("--joystick", demo_args.walk.joystick,
                       "instead of the experiment's schedule: a preset, random:SEED or a schedule SCHEDULE.toml");
  demo_cmd->add_option("--style", demo_args.walk.style, "walking style (generation.style): one of the model's");
  demo_cmd->add_option("--model", demo_args.walk.model, "MANN model file (default: the experiment's)")->check(CLI::ExistingFile);
  demo_cmd->add_flag("--realtime", demo_args.walk.realtime,
                     "pace the simulation to the wall clock (real-time factor 1), the NMPC in its own thread");

  std::string report_dir;
  auto* report_cmd = app.add_subcommand("report", "(re)write a walk's report: DIR/report.md and its figures");
  report_cmd->add_option("DIR", report_dir, "run folder of `walk` or `demo` (summary.json, log.csv)")->required()->check(CLI::ExistingDirectory);

  RenderArgs render_args;
  auto* render_cmd = app.add_subcommand("render", "render a run's log into DIR/render: PNG frames, contact sheet, MP4");
  addPictureOptions(render_cmd, render_args.dir, render_args.model, render_args.p.width, render_args.p.height);
  render_cmd->add_option("--fps", render_args.p.fps, "frames per second of simulated time")
      ->check(kFinite & CLI::Range(1.0, 500.0));
  render_cmd->add_flag("--no-frames", render_args.no_frames, "do not write the individual PNG frames");
  render_cmd->add_flag("--no-video", render_args.no_video, "do not write video.mp4");
  render_cmd->add_option("--overlays", render_args.overlays,
                         "what to draw on the robot: all, none, or a list of push, footsteps, com, zmp, forces, swing "
                         "(default push)");

  ViewArgs view_args;
  auto* view_cmd = app.add_subcommand("view", std::string("replay a run folder in a window; keys: ") + sw::sim::kViewKeys);
  addPictureOptions(view_cmd, view_args.dir, view_args.model, view_args.p.width, view_args.p.height);
  view_cmd->add_option("--speed", view_args.p.speed, "playback speed (0.1-4)")->check(kFinite & CLI::Range(0.1, 4.0));
  view_cmd->add_option("--start", view_args.p.start, "s into the log to start at")->check(kFinite & CLI::Range(0.0, 1e6));
  view_cmd->add_flag("--no-hud", view_args.no_hud, "no text in the window");
  view_cmd->add_flag("--no-effects", view_args.no_effects, "no shadows or reflections (3x faster on a software renderer)");
  view_cmd->add_option("--overlays", view_args.overlays,
                       "the overlays shown at the start (keys toggle them): all (default), none, or a list of push, "
                       "footsteps, com, zmp, forces, swing");
  view_cmd->add_option("--screenshots", view_args.p.screenshots,
                       "T1,T2,...: s into the log; render those frames to DIR/view/view_<ms>.png and exit")
      ->delimiter(',')
      ->check(kFinite & CLI::Range(0.0, kMaxDuration));

  const sw::apps::LearnCommands learn_commands(app);

  MocapCommands mocap(app, argc, argv);
  EstimationCommands estimation(app);
  const sw::apps::SweepCommand sweep(app);
  const sw::apps::StyleEvalCommand style_eval(app, argc, argv);
  const sw::apps::PlayCommand play(app);

  std::signal(SIGINT, onTerminate);
  std::signal(SIGTERM, onTerminate);
  if (argc > 1 && argv[1][0] != '-') {  // CLI11 would only say that a subcommand is required
    try {
      app.get_subcommand(argv[1]);
    } catch (const CLI::OptionNotFound&) {
      std::cerr << "stylewalk: unknown subcommand '" << argv[1] << "' (stylewalk --help lists them)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {  // --help and --version exit 0; an unknown or bad option is bad input
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (mocap.parsed()) return mocap.run();
    if (estimation.parsed()) return estimation.run();
    if (const auto rc = learn_commands.run()) return *rc;
    if (const auto rc = sweep.run()) return *rc;
    if (const auto rc = style_eval.run()) return *rc;
    if (const auto rc = play.run()) return *rc;
    if (stand_cmd->parsed()) return stand(stand_args);
    if (walk_cmd->parsed()) return walk(walk_args);
    if (demo_cmd->parsed()) return demo(demo_args);
    if (render_cmd->parsed()) return render(render_args);
    if (view_cmd->parsed()) return view(view_args);
    if (report_cmd->parsed()) return report(report_dir);
  } catch (const sw::io::InputError& e) {
    std::cerr << "stylewalk: error: " << e.what() << "\n";
    return 2;
  } catch (const sw::sim::DisplayError& e) {
    std::cerr << "stylewalk: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "stylewalk: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
