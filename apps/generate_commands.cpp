#include "generate_commands.hpp"

#include "cli_checks.hpp"

#include <chrono>
#include <cmath>
#include <iostream>

#include "config_keys.hpp"
#include "learn_commands.hpp"
#include "stylewalk/generation/MannGenerator.hpp"
#include "stylewalk/io/Files.hpp"
#include "stylewalk/io/TickLog.hpp"
#include "stylewalk/io/Timing.hpp"
#include "stylewalk/math/SO3.hpp"
#include "stylewalk/robot/Posture.hpp"
#include "stylewalk/sim/Renderer.hpp"
#include "stylewalk/walking/MannNominal.hpp"

namespace stylewalk::apps {

namespace {

using Json = nlohmann::json;
namespace gen = generation;

std::vector<std::string> logColumns() {
  std::vector<std::string> c = {"t", "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz"};
  for (auto n : robot::kJointNames) c.push_back("s_" + std::string(n));
  for (const char* n : {"com_x", "com_y", "com_z", "comvel_x", "comvel_y", "comvel_z", "angmom_x", "angmom_y",
                        "angmom_z", "l_contact", "r_contact", "l_step_x", "l_step_y", "l_step_yaw", "r_step_x",
                        "r_step_y", "r_step_yaw", "l_corner_z", "r_corner_z", "l_sole_x", "l_sole_y", "r_sole_x",
                        "r_sole_y"}) {
    c.push_back(n);
  }
  return c;
}

void logKnot(io::TickLog& log, const gen::GeneratedKnot& k, const gen::GenerationState& x, std::vector<double>& row) {
  row.clear();
  const auto& q = k.base_orientation;
  row.insert(row.end(), {k.t, k.base_position.x(), k.base_position.y(), k.base_position.z(), q.w(), q.x(), q.y(), q.z()});
  row.insert(row.end(), k.s.data(), k.s.data() + robot::kJoints);
  for (const auto* v : {&k.com, &k.com_velocity, &k.angular_momentum}) row.insert(row.end(), v->data(), v->data() + 3);
  row.insert(row.end(), {double(k.contact[0]), double(k.contact[1])});
  for (const auto& c : x.contact) row.insert(row.end(), {c.position.x(), c.position.y(), c.yaw});
  // the network's own feet (unscaled kinematics): what the contact trigger (C1) sees
  const auto& P = x.net.posture;
  row.insert(row.end(), {P.lowest_corner[0], P.lowest_corner[1]});
  for (const auto& sole : P.sole) row.insert(row.end(), {sole.translation().x(), sole.translation().y()});
  log.row(row);
}

struct Landing {
  int foot;
  double t;
  Eigen::Vector2d position, previous;  // this landing, the same foot's contact before it
};

// Step statistics of the landings, in robot time and scaled positions.
Json stepSummary(const std::vector<Landing>& landings) {
  double length = 0, time = 0;
  bool alternate = true;
  for (size_t i = 0; i < landings.size(); ++i) {
    length += (landings[i].position - landings[i].previous).norm();
    if (i > 0) {
      time += landings[i].t - landings[i - 1].t;
      alternate = alternate && landings[i].foot != landings[i - 1].foot;
    }
  }
  const double n = static_cast<double>(landings.size());
  Json j = {{"steps", landings.size()},
            {"mean_step_length_m", n > 0 ? Json(length / n) : Json()},
            {"mean_step_time_s", n > 1 ? Json(time / (n - 1)) : Json()},
            {"feet_alternate", alternate}};
  Json a = Json::array();
  for (const auto& l : landings) {
    a.push_back({{"foot", l.foot == 0 ? "left" : "right"}, {"t_s", l.t}, {"x", l.position.x()}, {"y", l.position.y()}});
  }
  j["landings"] = a;
  return j;
}

}  // namespace

GenerateCommand::GenerateCommand(CLI::App& app) {
  auto* c = cmd_ = app.add_subcommand("generate", "generate walking with the MANN from a joystick (no physics)");
  c->add_option("--joystick", a_.joystick, "forward, backward, left, right, stop, spot-left, spot-right, random:SEED or a schedule SCHEDULE.toml");
  c->add_option("--style", a_.style, "walking style (generation.style): one of the model's (an unknown one lists them)");
  c->add_option("--duration", a_.duration, "robot time to generate, s")->check(kDuration & CLI::PositiveNumber);
  c->add_option("--out", a_.out, "output folder: log.csv, summary.json, render/")->required();
  c->add_option("--model", a_.model, "MANN model file (default: the config's planner.mann.model, else models/mann/default.mann)");
  c->add_option("--config", a_.config, "TOML configuration (keys generation.*, documented in config/default.toml)");
  c->add_flag("--no-render", a_.no_render, "do not render the log");
}

std::optional<int> GenerateCommand::run() const {
  if (!cmd_->parsed()) return std::nullopt;
  // everything is read and checked before any output
  io::Config config = a_.config.empty() ? io::Config{} : io::Config::fromFile(a_.config);
  auto p = gen::MannGeneratorParams::fromConfig(config);
  if (!a_.style.empty()) p.style = a_.style;
  const auto model_param = walking::MannPlannerParams::fromConfig(config).model;  // as `walk` reads it
  acceptEveryKey(config);  // one config file serves every subcommand
  config.rejectUnknown();
  const auto schedule = gen::JoystickSchedule::parse(a_.joystick);
  const std::filesystem::path model_file = a_.model.empty() ? model_param : std::filesystem::path(a_.model);
  auto weights = gen::readMann(model_file);
  const auto model = robot::loadModel(robot::defaultModelPath());
  gen::MannTrajectoryGenerator generator(std::move(weights), model, p, model_file.string());
  gen::CommandTracker tracker(schedule, 0.0, gen::trackingParams(p));
  const std::filesystem::path out = a_.out;
  io::ensureDirectory(out);

  robot::RobotModel kin(model);
  const robot::JointVector s0 = robot::initialPosture();
  gen::MannPlanner planner(generator, generator.initialState(s0, robot::standingBasePose(kin, s0)));
  const auto& schedule_c2 = planner.schedule();
  io::TickLog log(out / "log.csv", logColumns());
  io::TimingTable timing;
  timing.emplace("generation", io::TimingStats(schedule_c2.period * 1e3));
  std::vector<double> row;
  std::vector<Landing> landings;
  const Eigen::Vector3d base0 = planner.restartState().base;
  const double yaw0 = math::yawOf(planner.restartState().net.posture.base_orientation.toRotationMatrix());
  double max_excess = 0, t = 0;
  int regenerations = 0;
  const auto start = std::chrono::steady_clock::now();
  const gen::GeneratedTrajectory* traj = nullptr;
  gen::GenerationState last = planner.restartState();
  for (bool done = false; !done; ++regenerations) {
    {
      io::ScopedTimer timer(timing.at("generation"));
      traj = &planner.next(schedule.at(t));
    }
    // the executed part: the knots before the merge index (the last trajectory up to the duration)
    for (int k = 0; k <= schedule_c2.merge_index && !done; ++k) {
      const auto& knot = traj->knots[static_cast<size_t>(k)];
      const auto& x = traj->states[static_cast<size_t>(k)];
      done = knot.t >= a_.duration - 1e-9;
      if (k == schedule_c2.merge_index && !done) break;  // the next trajectory starts here
      logKnot(log, knot, x, row);
      tracker.add(knot.t, knot.base_position.head<2>(), math::yawOf(knot.base_orientation.toRotationMatrix()),
                  knot.contact[0], knot.contact[1]);
      max_excess = std::max(max_excess, knot.joint_limit_excess);
      for (int f = 0; f < 2; ++f) {  // a landing: a new contact since the previous executed knot
        if (x.contact[f].t_on != last.contact[f].t_on) {
          landings.push_back({f, x.contact[f].t_on, x.contact[f].position.head<2>(), last.contact[f].position.head<2>()});
        }
      }
      last = x;
    }
    t = traj->knots[static_cast<size_t>(schedule_c2.merge_index)].t;
  }
  log.commit();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const Eigen::Vector3d base1 = last.base;
  Json summary = {{"command", "generate"},
                  {"model", std::filesystem::absolute(model_file).string()},
                  {"joystick", a_.joystick},
                  {"style", p.style},
                  {"joystick_schedule", schedule.toJson(last.t)},
                  {"tracking", tracker.summary()},
                  {"duration_s", last.t},
                  {"time_scaling", p.time_scaling},
                  {"spatial_scaling", p.spatial_scaling},
                  {"knot_period_s", p.knotPeriod()},
                  {"regeneration_period_s", schedule_c2.period},
                  {"merge_index", schedule_c2.merge_index},
                  {"regenerations", regenerations},
                  {"distance_m", (base1 - base0).head<2>().norm()},
                  {"final_base_xy", {base1.x() - base0.x(), base1.y() - base0.y()}},
                  {"yaw_change_deg",
                   math::wrapAngle(math::yawOf(last.net.posture.base_orientation.toRotationMatrix()) - yaw0) * 180 / M_PI},
                  {"final_contacts", {{"left", last.inContact(0)}, {"right", last.inContact(1)}}},
                  {"ends_in_double_support", last.inContact(0) && last.inContact(1)},
                  {"max_joint_limit_excess_rad", max_excess},
                  {"wall_time_s", wall},
                  {"timing", io::summarize(timing)},
                  {"log", "log.csv"}};
  summary.update(stepSummary(landings));
  if (!a_.no_render) {
    sim::RenderParams rp;
    const auto res = sim::renderLog(model, io::readLog(out / "log.csv"), out / "render", rp);
    summary["render"] = res.contact_sheet.lexically_relative(out).string();
  }
  io::writeFileAtomically(out / "summary.json", summary.dump(2) + "\n");
  std::cout << "generate: " << summary["distance_m"].get<double>() << " m, " << landings.size() << " steps in "
            << last.t << " s; summary in " << (out / "summary.json").string() << "\n";
  return 0;
}

}  // namespace stylewalk::apps
