// `stylewalk retarget FILE.bvh --out DIR` and `stylewalk dataset MOCAP_DIR --out DIR` (docs/design/mocap-and-dataset.md).
#include "mocap_commands.hpp"

#include "cli_checks.hpp"
#include "config_keys.hpp"

#include <iostream>
#include <chrono>
#include <memory>

#include "stylewalk/io/Config.hpp"
#include "stylewalk/io/Files.hpp"
#include "stylewalk/learn/Training.hpp"
#include "stylewalk/generation/MannGenerator.hpp"
#include "stylewalk/mocap/CommandReference.hpp"
#include "stylewalk/mocap/DatasetBuilder.hpp"
#include "stylewalk/mocap/Features.hpp"
#include "stylewalk/robot/MujocoModel.hpp"
#include "stylewalk/sim/Renderer.hpp"
#include "stylewalk/walking/Walking.hpp"

namespace sw = stylewalk;
namespace fs = std::filesystem;

struct MocapArgs {
  std::string input, out, config, mappings;
  std::string style, clip;
  bool no_mirror = false, no_render = false;
  std::string command_line;
};

namespace {

// Config, model and parameters, all read and validated before anything is written.
struct MocapSetup {
  sw::robot::MjModelPtr model;
  sw::mocap::RetargetParams retarget;
  sw::mocap::DatasetParams dataset;
  fs::path mappings;
};

MocapSetup loadSetup(const MocapArgs& a) {
  sw::io::Config c;
  if (!a.config.empty()) c = sw::io::Config::fromFile(a.config);
  MocapSetup s;
  const auto model_path = c.path("model.path", sw::robot::defaultModelPath());
  s.retarget = sw::mocap::RetargetParams::fromConfig(c);
  s.dataset = sw::mocap::DatasetParams::fromConfig(c);
  acceptEveryKey(c);  // one config file serves every subcommand: the others' keys are valid
  c.rejectUnknown();
  s.model = sw::robot::loadModel(model_path);
  s.mappings = a.mappings.empty() ? sw::mocap::defaultMappingDir() : fs::path(a.mappings);
  return s;
}

// The human skeleton of every motion frame as bone segments, beside the robot: its pelvis 1 m to the left of the
// robot's base (the robot walks shorter steps, so a fixed offset would leave it behind).
std::vector<std::vector<Eigen::Vector3d>> skeletonOverlay(const sw::mocap::Bvh& bvh, const sw::mocap::SkeletonMap& map,
                                                          int first, const sw::mocap::RobotMotion& m) {
  std::vector<std::vector<Eigen::Vector3d>> out(m.size());
  const int n = static_cast<int>(bvh.frames.size());
  const int pelvis = bvh.skeleton.find(map.segments[0].joint);
  for (int k = 0; k < m.size(); ++k) {
    const int src = std::min(n - 1, first + static_cast<int>(std::lround(k / m.rate * bvh.rate())));
    const auto pose = sw::mocap::poseAt(bvh, src);
    Eigen::Vector3d shift = m.base_position[k] - pose.position[pelvis] + m.base_orientation[0] * Eigen::Vector3d::UnitY();
    shift.z() = 0;
    for (size_t j = 0; j < bvh.skeleton.joints.size(); ++j) {
      const int parent = bvh.skeleton.joints[j].parent;
      if (parent < 0 || (parent == 0 && pelvis != 0)) continue;  // Bandai: no bone from the static joint_Root
      out[k].push_back(pose.position[parent] + shift);
      out[k].push_back(pose.position[j] + shift);
    }
  }
  return out;
}

int retarget(const MocapArgs& a) {
  const auto s = loadSetup(a);
  const auto bvh = sw::mocap::readBvh(a.input);
  const auto map = sw::mocap::findMapping(s.mappings, bvh.skeleton, a.input);
  const auto [first, count] = sw::mocap::trimmedRange(bvh, map, fs::path(a.input).stem().string());
  sw::mocap::Retargeter r(s.model, s.retarget);
  const auto t0 = std::chrono::steady_clock::now();
  const auto motion = sw::mocap::retargetClip(r, bvh, map, first, count, &std::cerr);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto q = sw::mocap::assess(r, motion, s.dataset.contact_height);
  const fs::path out = a.out;
  sw::io::ensureDirectory(out);
  sw::mocap::writeMotionLog(out / "log.csv", motion);
  nlohmann::json summary = {{"command", "retarget"},
                            {"file", a.input},
                            {"skeleton", map.name},
                            {"licence", map.licence},
                            {"attribution", map.attribution},
                            {"source_rate_hz", bvh.rate()},
                            {"source_frames", count},
                            {"trimmed_from_frame", first},
                            {"rate_hz", motion.rate},
                            {"frames", motion.size()},
                            {"retarget_frames_per_s", count / std::max(wall, 1e-9)},
                            {"max_stance_slip_m", q.max_stance_slip_m},
                            {"max_penetration_m", q.max_penetration_m},
                            {"max_other_foot_slide_m", q.max_other_foot_slide_m},
                            {"step_slip_m", q.step_slip_m},
                            {"joint_limit_violations", q.joint_limit_violations},
                            {"log", "log.csv"}};
  if (!a.no_render && motion.size() > 0) {
    sw::sim::RenderParams p;
    p.overlay = skeletonOverlay(bvh, map, first, motion);
    std::cerr << "render: " << out.string() << "/render (about 0.1 s per frame) ...\n";
    const auto res = sw::sim::renderLog(s.model, sw::io::readLog(out / "log.csv"), out / "render", p);
    summary["render_frames"] = res.frames;
  }
  sw::io::writeFileAtomically(out / "summary.json", summary.dump(2) + "\n");
  std::cout << "retarget: " << count << " frames at " << bvh.rate() << " Hz -> " << motion.size()
            << " at 50 Hz, max stance slip " << q.max_stance_slip_m << " m, " << q.joint_limit_violations
            << " joint-limit violations; " << (out / "log.csv").string() << "\n";
  return 0;
}

int dataset(const MocapArgs& a) {
  auto s = loadSetup(a);
  if (a.no_mirror) s.dataset.mirror = false;
  const auto clips = sw::mocap::findClips(a.input, s.mappings, a.style, a.clip);
  if (clips.empty()) throw sw::io::InputError(a.input + ": no BVH clip matches the --style/--clip filter");
  auto b = sw::mocap::buildDataset(clips, s.model, s.retarget, s.dataset, a.command_line, &std::cerr);
  const fs::path out = a.out;
  sw::io::ensureDirectory(out);
  sw::io::writeDataset(out, b.dataset);
  // what each joystick command should give (the tracking tables compare with it), at the default gamma and eta
  const sw::generation::MannGeneratorParams g;
  sw::io::writeFileAtomically(out / "command_reference.json",
                              sw::mocap::commandReference(b.dataset, g.spatial_scaling, g.time_scaling).dump(2) + "\n");
  b.summary["dataset"] = "dataset.json";
  b.summary["command_reference"] = "command_reference.json";
  sw::io::writeFileAtomically(out / "summary.json", b.summary.dump(2) + "\n");
  std::cout << "dataset: " << clips.size() << " clips, " << b.dataset.samples() << " samples (" << b.dataset.inputSize()
            << " inputs, " << b.dataset.outputSize() << " outputs), max stance slip "
            << b.summary["max_stance_slip_m"].get<double>() << " m, " << b.summary["joint_limit_violations"]
            << " joint-limit violations; " << out.string() << "\n";
  return 0;
}

void addCommon(CLI::App* cmd, MocapArgs& a) {
  cmd->add_option("--out", a.out, "output folder")->required();
  cmd->add_option("--config", a.config, "TOML configuration ([mocap.*] keys in config/default.toml)");
  cmd->add_option("--mappings", a.mappings, "folder of skeleton mappings (default: config/mocap)")
      ->check(CLI::ExistingDirectory);
}

}  // namespace

MocapCommands::MocapCommands(CLI::App& app, int argc, char** argv) : args_(std::make_shared<MocapArgs>()) {
  auto& a = *args_;
  a.command_line = commandLine(argc, argv);
  retarget_ = app.add_subcommand("retarget", "retarget one BVH clip to the robot: DIR/log.csv, summary.json, render");
  retarget_->add_option("FILE", a.input, "BVH file")->required()->check(CLI::ExistingFile);
  addCommon(retarget_, a);
  retarget_->add_flag("--no-render", a.no_render, "do not render the robot next to the human skeleton");

  dataset_ = app.add_subcommand("dataset", "mocap folder -> retargeted, mirrored MANN training dataset in DIR");
  dataset_->add_option("MOCAP_DIR", a.input, "folder of BVH clips (searched recursively)")->required()
      ->check(CLI::ExistingDirectory);
  addCommon(dataset_, a);
  dataset_->add_option("--style", a.style, "only clips of this style (e.g. normal, elderly)");
  dataset_->add_option("--clip", a.clip, "only clips whose name contains this text");
  dataset_->add_flag("--no-mirror", a.no_mirror, "leave out the mirrored copies");
}

bool MocapCommands::parsed() const { return retarget_->parsed() || dataset_->parsed(); }

int MocapCommands::run() { return retarget_->parsed() ? retarget(*args_) : dataset(*args_); }
