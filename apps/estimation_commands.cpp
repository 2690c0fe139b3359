// `stylewalk record-joints --out DIR` and `stylewalk tune-kf DATA --out DIR` (docs/design/estimation.md).
#include "estimation_commands.hpp"

#include "cli_checks.hpp"

#include <chrono>
#include <fstream>
#include <iostream>

#include "stylewalk/estimation/JointKalmanFilter.hpp"
#include "stylewalk/io/Files.hpp"
#include "stylewalk/io/Plot.hpp"
#include "stylewalk/learn/Training.hpp"
#include "stylewalk/generation/MannGenerator.hpp"
#include "stylewalk/robot/MujocoModel.hpp"
#include "stylewalk/robot/Posture.hpp"
#include "stylewalk/tuning/KalmanTuning.hpp"
#include "stylewalk/walking/Runner.hpp"
#include "stylewalk/walking/Walking.hpp"
#include "config_keys.hpp"

namespace sw = stylewalk;
namespace fs = std::filesystem;

struct EstimationCommands::Args {
  std::string out, config, data, joints;
  double duration = 360;
  bool compare = false, quiet = false;
};

EstimationCommands::EstimationCommands(CLI::App& app) : a_(std::make_shared<Args>()) {
  auto& a = *a_;
  record_ = app.add_subcommand("record-joints", "walk the scripted plan repeatedly and record a 1 kHz joint dataset");
  record_->add_option("--out", a.out, "output folder: joints.json, joints.f32")->required();
  record_->add_option("--duration", a.duration, "recorded simulated time, s")->check(kDuration & CLI::PositiveNumber);
  record_->add_option("--config", a.config, "TOML configuration (plant, planner, control keys)");
  tune_ = app.add_subcommand("tune-kf", "GA tuning of the joint Kalman filters on a record-joints dataset");
  tune_->add_option("DATA", a.data, "dataset folder (joints.json, joints.f32)")->required();
  tune_->add_option("--out", a.out, "output folder: kalman.toml, history.csv, history.png, summary.json")->required();
  tune_->add_option("--config", a.config, "TOML configuration (keys estimation.tuning.*)");
  tune_->add_option("--joints", a.joints, "comma-separated joint names (default: all 26)");
  tune_->add_flag("--compare", a.compare, "also run pagmo's CMA-ES and DE on the same objective and budget");
  tune_->add_flag("--quiet", a.quiet, "no progress bar");
}

bool EstimationCommands::parsed() const { return record_->parsed() || tune_->parsed(); }

namespace {

sw::io::Config loadConfig(const std::string& file) {
  sw::io::Config c;
  if (!file.empty()) c = sw::io::Config::fromFile(file);
  return c;
}

// The scripted walk (walk --planner simple), from a fresh plant reset every plan length, until the duration.
int recordJoints(const std::string& config_file, const fs::path& out, double duration) {
  auto c = loadConfig(config_file);
  const auto model_path = c.path("model.path", sw::robot::defaultModelPath());
  auto plant_params = sw::sim::PlantParams::fromConfig(c);
  const auto walking = sw::walking::WalkingParams::fromConfig(c);
  acceptEveryKey(c);  // one config file serves every subcommand
  c.rejectUnknown();
  const auto model = sw::robot::loadModel(model_path);
  sw::tuning::JointDataset d;
  d.rate_hz = 1.0 / plant_params.physics_dt;
  const auto target = static_cast<std::size_t>(std::lround(duration * d.rate_hz));
  int repeats = 0, falls = 0;
  const auto start = std::chrono::steady_clock::now();
  sw::io::ProgressBar bar(&std::cerr, "record-joints", static_cast<int>(std::ceil(duration)));
  while (d.samples() < target) {
    if (repeats > 0) d.segment_starts.push_back(d.samples());
    plant_params.seed = 1 + repeats;  // each repeat its own sensor noise
    sw::sim::Plant plant(model, plant_params);
    plant.reset(sw::robot::initialPosture());
    plant.recordJointSamples(true);
    sw::walking::Walking controller(model, walking, plant_params.control_dt);
    sw::robot::JointVector ref = plant.truth().s, ref_vel = sw::robot::JointVector::Zero();
    const double end = controller.duration();
    while (plant.time() < end - 1e-9 && d.samples() < target && !plant.fallen()) {
      controller.step(plant.sensors(), ref, ref_vel);
      plant.step(ref, ref_vel);
      for (const auto& j : plant.jointSamples()) {
        if (d.samples() < target) d.append(j.encoder, j.s, j.ds);
      }
      bar.update(static_cast<int>(d.samples() / d.rate_hz), "repeat " + std::to_string(repeats + 1));
    }
    falls += plant.fallen();
    ++repeats;
  }
  bar.update(static_cast<int>(std::ceil(duration)), "done");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json extra = {{"command", "record-joints"}, {"source", "walk --planner simple, plant reset per repeat"},
                          {"repeats", repeats}, {"falls", falls}, {"duration_s", d.samples() / d.rate_hz},
                          {"wall_time_s", wall}, {"encoder_resolution_rad", plant_params.noise.encoder_resolution_rad},
                          {"encoder_std_rad", plant_params.noise.encoder_std_rad}};
  sw::tuning::writeJointDataset(out, d, extra);
  std::cout << "record-joints: " << d.samples() << " samples (" << repeats << " repeats, " << falls << " falls) in "
            << out.string() << "/joints.json\n";
  return 0;
}

// The 1-minute load average (/proc/loadavg), to read the timings by: the machine is shared. -1 if unknown.
double loadAverage() {
  std::ifstream f("/proc/loadavg");
  double l = -1;
  f >> l;
  return f ? l : -1.0;
}

std::vector<int> parseJoints(const std::string& list) {
  std::vector<int> joints;
  if (list.empty()) {
    for (int i = 0; i < sw::robot::kJoints; ++i) joints.push_back(i);
    return joints;
  }
  std::stringstream ss(list);
  for (std::string name; std::getline(ss, name, ',');) {
    const auto it = std::find(sw::robot::kJointNames.begin(), sw::robot::kJointNames.end(), name);
    if (it == sw::robot::kJointNames.end()) throw sw::io::InputError("--joints: unknown joint '" + name + "'");
    joints.push_back(static_cast<int>(it - sw::robot::kJointNames.begin()));
  }
  return joints;
}

void writeHistory(const fs::path& out, const std::vector<sw::tuning::JointResult>& results) {
  std::ostringstream csv;
  csv << "generation";
  for (const auto& r : results) csv << "," << sw::robot::kJointNames[r.joint];
  csv << "\n";
  std::vector<sw::io::PlotSeries> series;
  for (std::size_t g = 0; g < results.front().history.size(); ++g) {
    csv << g;
    for (const auto& r : results) csv << "," << std::setprecision(10) << r.history[g];
    csv << "\n";
  }
  for (const auto& r : results) {
    sw::io::PlotSeries s;
    s.label = std::string(sw::robot::kJointNames[r.joint]);
    for (std::size_t g = 0; g < r.history.size(); ++g) s.x.push_back(g), s.y.push_back(-r.history[g]);
    series.push_back(std::move(s));
  }
  sw::io::writeFileAtomically(out / "history.csv", csv.str());
  sw::io::writeLinePlot(out / "history.png", series,
                        {"KF tuning: best objective per generation", "generation", "-G (lower is better)", true});
}

int tuneKf(const std::string& config_file, const std::string& data, const fs::path& out, const std::string& joint_list,
           bool compare, bool quiet) {
  auto c = loadConfig(config_file);
  const auto p = sw::tuning::TuningParams::fromConfig(c);
  sw::estimation::JointKalmanParams defaults = sw::estimation::JointKalmanParams::fromConfig(c);
  acceptEveryKey(c);  // the other subcommands' keys are valid here
  c.rejectUnknown();
  const auto joints = parseJoints(joint_list);
  const auto dataset = sw::tuning::readJointDataset(data);  // everything is checked before any output
  sw::io::ensureDirectory(out);
  std::vector<sw::tuning::Method> methods = {sw::tuning::Method::PaperGa};
  if (compare) methods.insert(methods.end(), {sw::tuning::Method::Cmaes, sw::tuning::Method::De});
  sw::io::ProgressBar bar(quiet ? nullptr : &std::cerr, "tune-kf", static_cast<int>(joints.size() * p.ga.generations));
  const auto start = std::chrono::steady_clock::now();
  const double load_start = loadAverage();
  const auto all = sw::tuning::tuneJoints(dataset, joints, p, methods, &bar);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<sw::tuning::JointResult> ga;
  nlohmann::json per_joint = nlohmann::json::object();
  for (const auto& r : all) {
    auto& j = per_joint[std::string(sw::robot::kJointNames[r.joint])];
    if (r.method != sw::tuning::Method::PaperGa) {
      j["compare"][sw::tuning::methodName(r.method)] = {
          {"best_G", r.best_g}, {"time_s", r.seconds}, {"cpu_time_s", r.cpu_seconds}};
      continue;
    }
    ga.push_back(r);
    defaults.joints[r.joint] = r.xi;
    const auto xi = r.xi.asVector();
    j["best_G"] = r.best_g;
    j["time_s"] = r.seconds;
    j["cpu_time_s"] = r.cpu_seconds;
    j["xi"] = {{"lambda", xi[0]}, {"q_pos", xi[1]}, {"q_vel", xi[2]}, {"q_acc", xi[3]}, {"r", xi[4]}};
    j["kf_velocity_rmse"] = r.kf_velocity_rmse;
    j["fd_velocity_rmse"] = r.fd_velocity_rmse;
    j["fd_window_ms"] = r.fd_window_ms;
    j["kf_over_fd_rmse"] = r.kf_velocity_rmse / r.fd_velocity_rmse;
  }
  double time_sum = 0, cpu_sum = 0;
  for (const auto& r : ga) time_sum += r.seconds, cpu_sum += r.cpu_seconds;
  writeHistory(out, ga);
  sw::io::writeFileAtomically(out / "kalman.toml",
                              "# stylewalk tune-kf " + data + ": tuned joint Kalman filters (--config accepts it)\n\n" +
                                  defaults.toToml());
  nlohmann::json summary = {{"command", "tune-kf"}, {"data", data}, {"samples", dataset.samples()},
                            {"joints", per_joint}, {"threads", p.threads}, {"wall_time_s", wall},
                            {"load_average", {{"start", load_start}, {"end", loadAverage()}}},
                            {"mean_time_per_joint_s", time_sum / ga.size()},
                            {"mean_cpu_time_per_joint_s", cpu_sum / ga.size()},
                            {"ga", {{"generations", p.ga.generations}, {"population", p.population},
                                    {"parents", p.ga.parents}, {"tournament", p.ga.tournament},
                                    {"mutation_rate", p.ga.mutation_rate}, {"elitism", p.ga.elitism}}}};
  sw::io::writeFileAtomically(out / "summary.json", summary.dump(2) + "\n");
  std::cout << "tune-kf: " << ga.size() << " joints in " << wall << " s (" << time_sum / ga.size()
            << " s per joint, " << p.threads << " threads); " << (out / "kalman.toml").string() << "\n";
  return 0;
}

}  // namespace

int EstimationCommands::run() {
  const auto& a = *a_;
  if (record_->parsed()) return recordJoints(a.config, a.out, a.duration);
  return tuneKf(a.config, a.data, a.out, a.joints, a.compare, a.quiet);
}
