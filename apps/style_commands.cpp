#include "style_commands.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_checks.hpp"
#include "config_keys.hpp"
#include "walk_process.hpp"
#include "stylewalk/generation/Joystick.hpp"
#include "stylewalk/generation/Mann.hpp"
#include "stylewalk/generation/MannFeatures.hpp"
#include "stylewalk/io/Config.hpp"
#include "stylewalk/io/Files.hpp"
#include "stylewalk/io/Parallel.hpp"
#include "stylewalk/io/Plot.hpp"
#include "stylewalk/mocap/Bvh.hpp"
#include "stylewalk/mocap/CommandReference.hpp"
#include "stylewalk/mocap/DatasetBuilder.hpp"
#include "stylewalk/robot/MujocoModel.hpp"
#include "stylewalk/sim/Renderer.hpp"
#include "stylewalk/style/GaitFeatures.hpp"
#include "stylewalk/style/StyleClassifier.hpp"

namespace stylewalk::apps {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr double kRate = 50.0;  // Hz: motions are compared at the network's rate
constexpr const char* kWalkArgs = "walk_args.json";  // in a run folder: the arguments it was walked with

// A source of gait cycles: one mocap clip (with its mirrored copy) or one robot run.
struct Source {
  std::string name;  // clip name, or <style>_<command> for a run
  int style = 0;     // index into the styles
  std::vector<style::GaitCycle> cycles;
  Eigen::VectorXd log_prob;  // summed over the cycles (empty: no cycle)
  int predicted = -1;        // -1: no gait cycle to classify
  Json run;                  // a robot run's outcome (fell, fall time, folder)
  std::string command;       // a robot run's --joystick
  Eigen::MatrixXd posture, network;  // kPostureJoints against the gait phase: executed (or mocap), the network's
};

// The joints of the posture plots.
constexpr std::array<const char*, 4> kPostureJoints = {"torso_pitch", "l_shoulder_pitch", "l_shoulder_roll", "l_elbow"};

// The clips a style is judged on: walking forward and turning (the styles' folders hold nothing else).
bool isWalkingClip(const std::string& name) {
  const std::string t = mocap::clipMotionType(name, false);
  return t == "forward" || t == "turn_left" || t == "turn_right";
}

// A command as part of a folder name: a preset as it is, random:1 as random_1, a schedule file by its stem.
std::string folderName(const std::string& command) {
  std::string n = fs::exists(command) ? fs::path(command).stem().string() : command;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-') ch = '_';
  return n;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

class StyleEval {
 public:
  explicit StyleEval(const StyleEvalCommand::Args& a) : a_(a) {
    io::Config c;
    if (!a.config.empty()) c = io::Config::fromFile(a.config);
    const auto model_path = c.path("model.path", robot::defaultModelPath());
    retarget_ = mocap::RetargetParams::fromConfig(c);
    acceptEveryKey(c);
    c.rejectUnknown();
    model_ = robot::loadModel(model_path);
    const auto known = generation::mannStyles(generation::readMann(a.model));
    styles_ = a.styles.empty() ? known : a.styles;
    for (const auto& s : styles_)
      if (std::find(known.begin(), known.end(), s) == known.end())
        throw io::InputError("style-eval: style '" + s + "' is not one of the model's (" + join(known) + ")");
    if (styles_.size() < 2) throw io::InputError("style-eval: the model " + a.model + " has fewer than two styles");
    if (!fs::is_directory(a.mocap)) throw io::InputError("style-eval: no mocap folder " + a.mocap);
    for (const auto& c : a.commands) generation::JoystickSchedule::parse(c);  // a bad command before any walk
    jobs_ = a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    io::ensureDirectory(a.out);
  }

  int run() {
    auto clips = mocapSources();
    Eigen::MatrixXd X;
    std::vector<int> y, group;
    stack(clips, X, y, group);
    std::cerr << "style-eval: " << clips.size() << " clips, " << X.rows() << " gait cycles; classifier ("
              << a_.folds << "-fold by clip)\n";
    const style::ClassifierParams cp{a_.l2};
    const Eigen::MatrixXd held_out = style::crossValidated(X, y, group, k(), a_.folds, cp);
    long row = 0, cycles_right = 0;
    for (auto& c : clips) {
      c.log_prob = Eigen::VectorXd::Zero(k());
      for (size_t i = 0; i < c.cycles.size(); ++i, ++row) {
        c.log_prob += held_out.row(row).transpose();
        Eigen::Index best;
        held_out.row(row).maxCoeff(&best);
        cycles_right += best == c.style;
      }
      classify(c);
    }
    const auto classifier = style::StyleClassifier::fit(X, y, k(), cp);
    auto runs = a_.no_robot ? std::vector<Source>{} : robotSources(classifier);
    write(clips, runs, classifier, static_cast<double>(cycles_right) / std::max<long>(1, X.rows()));
    return 0;
  }

 private:
  int k() const { return static_cast<int>(styles_.size()); }

  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  }

  static void classify(Source& s) {
    if (s.cycles.empty()) return;
    Eigen::Index best;
    s.log_prob.maxCoeff(&best);
    s.predicted = static_cast<int>(best);
  }

  static void stack(const std::vector<Source>& sources, Eigen::MatrixXd& X, std::vector<int>& y, std::vector<int>& group) {
    long n = 0;
    for (const auto& s : sources) n += static_cast<long>(s.cycles.size());
    X.resize(n, static_cast<long>(style::gaitFeatureNames().size()));
    long r = 0;
    for (size_t g = 0; g < sources.size(); ++g)
      for (const auto& c : sources[g].cycles) {
        X.row(r++) = c.features.transpose();
        y.push_back(sources[g].style);
        group.push_back(static_cast<int>(g));
      }
  }

  // Every walking clip of the styles, retargeted as for the dataset, with its mirrored copy's cycles.
  std::vector<Source> mocapSources() {
    std::vector<mocap::ClipSource> clips;
    for (auto& c : mocap::findClips(a_.mocap, mocap::defaultMappingDir(), "", ""))
      if (std::count(styles_.begin(), styles_.end(), c.style) && isWalkingClip(c.name)) clips.push_back(c);
    for (const auto& s : styles_)
      if (std::none_of(clips.begin(), clips.end(), [&](const auto& c) { return c.style == s; }))
        throw io::InputError("style-eval: no walking clip of style '" + s + "' in " + a_.mocap);
    std::cerr << "style-eval: retargeting " << clips.size() << " clips\n";
    std::vector<Source> out(clips.size());
    std::vector<std::unique_ptr<mocap::Retargeter>> workers(static_cast<size_t>(jobs_));
    io::parallelFor(static_cast<int>(clips.size()), jobs_, [&](int i, int slot) {
      auto& r = workers[static_cast<size_t>(slot)];
      if (!r) r = std::make_unique<mocap::Retargeter>(model_, retarget_);
      const auto& c = clips[static_cast<size_t>(i)];
      const mocap::Bvh bvh = mocap::readBvh(c.file);
      const auto [first, count] = mocap::trimmedRange(bvh, c.map, c.file.stem().string());
      const mocap::RobotMotion m = mocap::retargetClip(*r, bvh, c.map, first, count);
      Source& s = out[static_cast<size_t>(i)];
      s.name = c.name;
      s.style = static_cast<int>(std::find(styles_.begin(), styles_.end(), c.style) - styles_.begin());
      s.cycles = style::gaitCycles(r->model(), m, {});
      s.posture = style::phaseProfile(m, s.cycles, postureJoints());
      for (auto& cycle : style::gaitCycles(r->model(), mocap::Mirror(r->model())(m), {})) s.cycles.push_back(cycle);
    });
    return out;
  }

  std::vector<std::string> walkArgs(const std::string& style, const std::string& command, const fs::path& dir) const {
    std::vector<std::string> args = {"--planner", "mann", "--adjust", a_.adjust, "--model", a_.model, "--style", style,
                                     "--joystick", command, "--duration", argNumber(a_.duration), "--log-rate",
                                     argNumber(kRate), "--out", dir.string(), "--no-report", "--quiet"};
    if (!a_.config.empty()) args.insert(args.end(), {"--config", a_.config});
    return args;
  }

  // One closed-loop walk per style and command (reused when a finished one is there), classified cycle by
  // cycle with the classifier fitted on all the mocap.
  std::vector<Source> robotSources(const style::StyleClassifier& classifier) {
    std::vector<std::pair<int, std::string>> cases;
    for (int s = 0; s < k(); ++s)
      for (const auto& c : a_.commands) cases.emplace_back(s, c);
    std::vector<Source> out(cases.size());
    const std::string exe = selfExecutable();
    endWalksOnSignal();
    std::cerr << "style-eval: " << cases.size() << " closed-loop walks of " << a_.duration << " s (" << jobs_
              << " at once)\n";
    robot::RobotModel model(model_);
    std::mutex model_mutex;
    io::parallelFor(static_cast<int>(cases.size()), jobs_, [&](int i, int slot) {
      const auto& [s, command] = cases[static_cast<size_t>(i)];
      Source& src = out[static_cast<size_t>(i)];
      src.style = s;
      src.name = styles_[static_cast<size_t>(s)] + "_" + folderName(command);
      const fs::path dir = fs::path(a_.out) / "robot" / src.name;
      const auto args = walkArgs(styles_[static_cast<size_t>(s)], command, dir);
      if (!finished(dir, args)) {
        fs::remove_all(dir);
        const int rc = runWalk(exe, args, dir, slot);
        if (rc != 0 || !finished(dir))
          throw std::runtime_error("style-eval: the walk in " + dir.string() + " failed (exit " + std::to_string(rc) +
                                   "; its output: " + (dir / "walk.txt").string() + ")");
        io::writeFileAtomically(dir / kWalkArgs, Json(args).dump() + "\n");
      }
      const Json summary = Json::parse(std::ifstream(dir / "summary.json"));
      const Json& mann = summary.at("mann");
      const style::GaitScale scale{mann.at("spatial_scaling").get<double>(), mann.at("time_scaling").get<double>()};
      const double start = mann.at("start_time_s").get<double>() + a_.settle;
      src.run = {{"dir", dir.string()}, {"fell", summary.at("fell")}, {"fall_time_s", summary.value("fall_time_s", Json())}};
      src.command = command;
      std::lock_guard lock(model_mutex);  // one kinematic model for the features of every run
      try {
        const auto executed = mocap::readMotionLog(dir / "log.csv", kRate, start);
        src.cycles = style::gaitCycles(model, executed, scale);
        src.posture = style::phaseProfile(executed, src.cycles, postureJoints());
        src.network = style::phaseProfile(mocap::readMotionLog(dir / "log.csv", kRate, start, "posture_"), src.cycles, postureJoints());
      } catch (const io::InputError&) {  // fell before the evaluated part began: no cycle
      }
      src.log_prob = Eigen::VectorXd::Zero(k());
      for (const auto& c : src.cycles) src.log_prob += classifier.logProbabilities(c.features);
      classify(src);
    });
    return out;
  }

  std::vector<int> postureJoints() const {
    std::vector<int> j;
    for (const char* name : kPostureJoints)
      j.push_back(static_cast<int>(std::find(robot::kJointNames.begin(), robot::kJointNames.end(), name) - robot::kJointNames.begin()));
    return j;
  }

  // Per style, OUT/posture/<style>.png: each posture joint against the gait phase, the mocap's mean over the
  // style's clips, and the network's and the executed mean over the style's runs of the first command.
  void writePostures(const std::vector<Source>& clips, const std::vector<Source>& runs) const {
    const fs::path dir = fs::path(a_.out) / "posture";
    io::ensureDirectory(dir);
    const auto mean = [&](const std::vector<Source>& from, int style, bool network) {
      Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(0, 0);
      double n = 0;
      for (const auto& s : from) {
        const auto& p = network ? s.network : s.posture;
        if (s.style != style || s.cycles.empty() || p.size() == 0 || (!s.command.empty() && s.command != a_.commands.front())) continue;
        sum = sum.size() ? Eigen::MatrixXd(sum + p) : p;
        n += 1;
      }
      return n > 0 ? Eigen::MatrixXd(sum / n) : sum;
    };
    for (int s = 0; s < k(); ++s) {
      const std::array<Eigen::MatrixXd, 3> curves = {mean(clips, s, false), mean(runs, s, true), mean(runs, s, false)};
      const std::array<const char*, 3> labels = {"mocap", "network", "executed"};
      std::vector<io::Image> tiles;
      for (size_t j = 0; j < kPostureJoints.size(); ++j) {
        std::vector<io::PlotSeries> series;
        for (size_t c = 0; c < curves.size(); ++c) {
          if (curves[c].size() == 0) continue;
          io::PlotSeries ps{labels[c], {}, {}};
          for (long b = 0; b < curves[c].rows(); ++b)
            ps.x.push_back(100.0 * (b + 0.5) / curves[c].rows()), ps.y.push_back(curves[c](b, static_cast<long>(j)) * 180 / M_PI);
          series.push_back(ps);
        }
        io::PlotOptions o;
        o.title = styles_[static_cast<size_t>(s)] + ": " + kPostureJoints[j];
        o.x_label = "% of the gait cycle (from the left foot's support)";
        o.y_label = "deg";
        o.width = 640, o.height = 400;
        tiles.push_back(io::plotLines(series, o));
      }
      io::writePng(dir / (styles_[static_cast<size_t>(s)] + ".png"), io::contactSheet(tiles, 2));
    }
  }

  // OUT/grid: the styles' runs of the first command side by side (video.mp4, contact_sheet.png).
  void writeGrid(const std::vector<Source>& runs) const {
    std::vector<sim::GridRun> grid;
    for (const auto& r : runs)
      if (r.command == a_.commands.front()) grid.push_back({styles_[static_cast<size_t>(r.style)], r.run["dir"].get<std::string>()});
    if (grid.empty()) return;
    const double start = Json::parse(std::ifstream(fs::path(grid.front().dir) / "summary.json"))["mann"]["start_time_s"].get<double>();
    sim::RenderParams p;
    p.width = 320, p.height = 240, p.fps = 15;
    p.overlays = sim::parseOverlays("none");
    std::cerr << "style-eval: rendering the grid of " << grid.size() << " runs\n";
    const auto res = sim::renderGrid(model_, grid, fs::path(a_.out) / "grid", p, 4, 0.0, a_.duration,
                                     {start + 0.5 * (a_.duration - start), a_.duration - 1.0});
    std::cerr << "style-eval: " << res.contact_sheet.string() << (res.video.empty() ? "" : ", " + res.video.string()) << "\n";
  }

  // A walk that ran to its end; with `args`, one of these arguments (a rerun with other options walks again).
  static bool finished(const fs::path& dir, const std::vector<std::string>& args = {}) {
    if (!fs::exists(dir / "summary.json") || !fs::exists(dir / "log.csv")) return false;
    if (!args.empty() && (!fs::exists(dir / kWalkArgs) || Json::parse(std::ifstream(dir / kWalkArgs)) != Json(args)))
      return false;
    return !Json::parse(std::ifstream(dir / "summary.json")).contains("interrupted");
  }

  // Rows: the true style; columns: the predicted, and a last one for a source without a gait cycle.
  std::vector<std::vector<double>> confusion(const std::vector<Source>& sources) const {
    std::vector<std::vector<double>> m(static_cast<size_t>(k()), std::vector<double>(static_cast<size_t>(k()) + 1, 0.0));
    for (const auto& s : sources) m[static_cast<size_t>(s.style)][s.predicted < 0 ? static_cast<size_t>(k()) : static_cast<size_t>(s.predicted)] += 1;
    return m;
  }

  static double accuracy(const std::vector<Source>& sources) {
    if (sources.empty()) return std::nan("");
    return static_cast<double>(std::count_if(sources.begin(), sources.end(), [](const Source& s) { return s.predicted == s.style; })) /
           static_cast<double>(sources.size());
  }

  double cycleAccuracy(const std::vector<Source>& runs, const style::StyleClassifier& c) const {
    long n = 0, right = 0;
    for (const auto& r : runs)
      for (const auto& cycle : r.cycles) ++n, right += c.predict(cycle.features) == r.style;
    return n ? static_cast<double>(right) / n : std::nan("");
  }

  // Per style, the median of every feature over the cycles of the given sources.
  Json gaitMedians(const std::vector<Source>& sources, int style) const {
    const auto& names = style::gaitFeatureNames();
    Json j = Json::object();
    std::vector<std::vector<double>> v(names.size());
    long cycles = 0;
    for (const auto& s : sources)
      if (s.style == style)
        for (const auto& c : s.cycles) {
          ++cycles;
          for (size_t f = 0; f < names.size(); ++f) v[f].push_back(c.features[static_cast<long>(f)]);
        }
    j["cycles"] = cycles;
    for (size_t f = 0; f < names.size(); ++f) j[names[f]] = cycles ? Json(median(v[f])) : Json();
    return j;
  }

  void writeCycles(const fs::path& file, const std::vector<Source>& sources) const {
    std::ostringstream s;
    s << "source,style,t_s,duration_s";
    for (const auto& n : style::gaitFeatureNames()) s << "," << n;
    s << "\n" << std::setprecision(6);
    for (const auto& src : sources)
      for (const auto& c : src.cycles) {
        s << src.name << "," << styles_[static_cast<size_t>(src.style)] << "," << c.start << "," << c.duration;
        for (long f = 0; f < c.features.size(); ++f) s << "," << c.features[f];
        s << "\n";
      }
    io::writeFileAtomically(file, s.str());
  }

  void write(const std::vector<Source>& clips, const std::vector<Source>& runs, const style::StyleClassifier& classifier,
             double mocap_cycle_accuracy) const {
    const fs::path out(a_.out);
    Json j;
    j["command"] = a_.command_line;
    j["styles"] = styles_;
    j["features"] = style::gaitFeatureNames();
    j["model"] = a_.model;
    j["mocap_clips"] = clips.size();
    j["mocap_accuracy"] = accuracy(clips);
    j["mocap_cycle_accuracy"] = mocap_cycle_accuracy;
    j["mocap_confusion"] = confusion(clips);
    j["robot_runs"] = runs.size();
    j["robot_accuracy"] = runs.empty() ? Json() : Json(accuracy(runs));
    j["robot_cycle_accuracy"] = runs.empty() ? Json() : Json(cycleAccuracy(runs, classifier));
    j["robot_confusion"] = confusion(runs);
    j["confusion_columns"] = styles_;
    j["confusion_columns"].push_back("no gait cycle");
    j["classifier"] = classifier.toJson();
    j["classifier"]["folds"] = a_.folds;
    Json gait = Json::object();
    for (int s = 0; s < k(); ++s) {
      Json g = {{"mocap", gaitMedians(clips, s)}};
      if (!runs.empty()) {
        g["robot"] = gaitMedians(runs, s);
        for (const char* f : {"cadence_spm", "stride_m"}) {
          const Json &m = g["mocap"][f], &r = g["robot"][f];
          g[std::string(f) + "_ratio"] = m.is_number() && r.is_number() ? Json(r.get<double>() / m.get<double>()) : Json();
        }
      }
      gait[styles_[static_cast<size_t>(s)]] = g;
    }
    j["gait"] = gait;
    Json jr = Json::array();
    for (const auto& r : runs) {
      Json x = r.run;
      x["style"] = styles_[static_cast<size_t>(r.style)];
      x["command"] = r.command;
      x["cycles"] = r.cycles.size();
      x["predicted"] = r.predicted < 0 ? Json() : Json(styles_[static_cast<size_t>(r.predicted)]);
      jr.push_back(x);
    }
    j["runs"] = jr;
    writeCycles(out / "mocap_cycles.csv", clips);
    if (!runs.empty()) writeCycles(out / "robot_cycles.csv", runs);
    writeConfusion(out / "confusion.png", clips, runs);
    writePostures(clips, runs);
    if (a_.render && !runs.empty()) writeGrid(runs);
    io::writeFileAtomically(out / "report.md", report(j));
    io::writeFileAtomically(out / "style_eval.json", j.dump(2) + "\n");  // last: its presence says the rest is there
    std::cout << "style-eval: mocap accuracy " << fixed(j["mocap_accuracy"].get<double>(), 3) << " (held-out clips)";
    if (!runs.empty()) std::cout << ", robot accuracy " << fixed(j["robot_accuracy"].get<double>(), 3) << " (" << runs.size() << " runs)";
    std::cout << "; " << (out / "style_eval.json").string() << "\n";
  }

  void writeConfusion(const fs::path& png, const std::vector<Source>& clips, const std::vector<Source>& runs) const {
    std::vector<std::string> cols = styles_;
    cols.push_back("none");
    io::MatrixPlot m{"mocap: held-out clips (" + std::to_string(clips.size()) + ")", "true style", "predicted", styles_,
                     cols, confusion(clips)};
    std::vector<io::Image> tiles = {io::plotMatrix(m)};
    if (!runs.empty()) {
      m.title = "robot: executed runs (" + std::to_string(runs.size()) + ")";
      m.values = confusion(runs);
      tiles.push_back(io::plotMatrix(m));
    }
    io::writePng(png, io::contactSheet(tiles, static_cast<int>(tiles.size())));
  }

  std::string report(const Json& j) const {
    std::ostringstream r;
    r << "# Style evaluation\n\n`" << a_.command_line << "`\n\n";
    r << "* Classifier: multinomial logistic regression (L2 " << a_.l2 << ") on " << j["features"].size()
      << " gait features per cycle; a clip (with its mirror) is classified by its cycles' summed log-probabilities.\n";
    r << "* Mocap, " << a_.folds << "-fold cross-validation by clip: **" << fixed(100 * j["mocap_accuracy"].get<double>(), 1)
      << " %** of " << j["mocap_clips"] << " clips (" << fixed(100 * j["mocap_cycle_accuracy"].get<double>(), 1)
      << " % of cycles).\n";
    if (j["robot_runs"].get<int>() > 0)
      r << "* Robot, executed motion (`walk --planner mann --adjust " << a_.adjust << " --config " << a_.config << "`, " << a_.duration
        << " s per style and command, the classifier fitted on all the mocap): **"
        << fixed(100 * j["robot_accuracy"].get<double>(), 1) << " %** of " << j["robot_runs"] << " runs ("
        << fixed(100 * j["robot_cycle_accuracy"].get<double>(), 1) << " % of cycles).\n";
    r << "\n![confusion](confusion.png)\n\n## Gait per style (medians over cycles; the robot's at human scale, "
         "cadence × η and stride / γ)\n\n";
    r << "| style | cycles mocap / robot | cadence mocap / robot (steps/min) | ratio | stride mocap / robot (m) | ratio "
         "| double support mocap / robot | arm swing mocap / robot (m) |\n|---|---|---|---|---|---|---|---|\n";
    const auto num = [](const Json& v, int d) { return v.is_number() ? fixed(v.get<double>(), d) : std::string("—"); };
    for (const auto& s : styles_) {
      const Json& g = j["gait"][s];
      const Json none;
      const Json& rb = g.contains("robot") ? g["robot"] : none;
      const auto pair = [&](const char* f, int d) {
        return num(g["mocap"][f], d) + " / " + (rb.is_null() ? "—" : num(rb[f], d));
      };
      r << "| " << s << " | " << g["mocap"]["cycles"] << " / " << (rb.is_null() ? Json("—") : rb["cycles"]) << " | "
        << pair("cadence_spm", 1) << " | " << num(g.value("cadence_spm_ratio", Json()), 2) << " | " << pair("stride_m", 2)
        << " | " << num(g.value("stride_m_ratio", Json()), 2) << " | " << pair("double_support", 2) << " | "
        << pair("arm_swing_m", 3) << " |\n";
    }
    if (j["robot_runs"].get<int>() > 0) {
      r << "\n## Robot runs\n\n| run | fell | cycles | predicted |\n|---|---|---|---|\n";
      for (const auto& x : j["runs"])
        r << "| " << x["style"].get<std::string>() << " " << x["command"].get<std::string>() << " | "
          << (x["fell"].get<bool>() ? "at " + num(x["fall_time_s"], 1) + " s" : "no") << " | " << x["cycles"] << " | "
          << (x["predicted"].is_null() ? "—" : x["predicted"].get<std::string>()) << " |\n";
    }
    r << "\nPer cycle: `mocap_cycles.csv`, `robot_cycles.csv`; everything: `style_eval.json`.\n";
    return r.str();
  }

  StyleEvalCommand::Args a_;
  robot::MjModelPtr model_;
  mocap::RetargetParams retarget_;
  std::vector<std::string> styles_;
  int jobs_ = 1;
};

}  // namespace

StyleEvalCommand::StyleEvalCommand(CLI::App& app, int argc, char** argv) {
  a_.command_line = commandLine(argc, argv);
  cmd_ = app.add_subcommand("style-eval", "style fidelity: gait features of the mocap and of the robot's walks, a style classifier, its confusion");
  auto* c = cmd_;
  a_.mocap = (fs::path(STYLEWALK_ROOT) / ".." / "shared" / "mocap").lexically_normal().string();
  a_.model = (fs::path(STYLEWALK_ROOT) / "models" / "mann" / "styles.mann").string();
  a_.config = (fs::path(STYLEWALK_ROOT) / "config" / "scenarios" / "styles.toml").string();
  c->add_option("--out", a_.out, "output folder: style_eval.json, confusion.png, report.md, robot/ (reused by a rerun)")->required();
  c->add_option("--mocap", a_.mocap, "mocap folder (default ../shared/mocap beside the project)");
  c->add_option("--model", a_.model, "style-conditioned MANN model")->check(CLI::ExistingFile);
  c->add_option("--styles", a_.styles, "styles, comma-separated (default: the model's)")->delimiter(',');
  c->add_option("--commands", a_.commands, "--joystick of the robot's walks, comma-separated")->delimiter(',');
  c->add_option("--duration", a_.duration, "s per robot walk")->check(kFinite & CLI::Range(2.0, 3600.0));
  c->add_option("--settle", a_.settle, "s after the network starts that are not evaluated")->check(kFinite & CLI::Range(0.0, 60.0));
  c->add_option("--adjust", a_.adjust, "trajectory adjustment of the walks")->check(CLI::IsMember({"mpc", "rhp", "timing"}));
  c->add_option("--config", a_.config, "TOML configuration of the walks and the retargeting (default config/scenarios/styles.toml)")
      ->check(CLI::ExistingFile);
  c->add_option("--l2", a_.l2, "the classifier's L2 penalty")->check(kFinite & CLI::Range(1e-6, 1e6));
  c->add_option("--folds", a_.folds, "cross-validation folds (by clip)")->check(CLI::Range(2, 50));
  c->add_option("--jobs", a_.jobs, "clips retargeted and walks run at once (0: the core count)")->check(CLI::Range(0, kMaxWalkSlots));
  c->add_flag("--no-robot", a_.no_robot, "the mocap part only: features and the cross-validated classifier");
  c->add_flag("--render", a_.render, "also OUT/grid: the styles' walks of the first command side by side (video, contact sheet)");
}

std::optional<int> StyleEvalCommand::run() const {
  if (!cmd_->parsed()) return std::nullopt;
  return StyleEval(a_).run();
}

}  // namespace stylewalk::apps
