#include "stylewalk/mocap/DatasetBuilder.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "stylewalk/io/Parallel.hpp"
#include "stylewalk/io/Progress.hpp"
#include "stylewalk/mocap/CommandReference.hpp"
#include "stylewalk/mocap/Features.hpp"

namespace stylewalk::mocap {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> names(const std::string& comma_separated) {
  std::vector<std::string> out;
  std::stringstream in(comma_separated);
  for (std::string s; std::getline(in, s, ',');)
    if (!s.empty()) out.push_back(s);
  return out;
}

}  // namespace

DatasetParams DatasetParams::fromConfig(io::Config& c) {
  io::ConfigGroup g = c.group("mocap.dataset");
  DatasetParams p;
  p.validation_fraction = g.number("validation_fraction", p.validation_fraction, 0.0, 0.9);
  p.contact_height = g.number("contact_height", p.contact_height, 0.0, 0.1);
  p.mirror = g.boolean("mirror", p.mirror);
  p.reverse_forward = g.boolean("reverse_forward", p.reverse_forward);
  p.balance_styles = g.boolean("balance_styles", p.balance_styles);
  p.styles = names(g.string("styles", ""));
  p.reverse_styles = names(g.string("reverse_styles", ""));
  for (const auto& s : p.reverse_styles)
    if (!p.styles.empty() && !std::count(p.styles.begin(), p.styles.end(), s))
      throw io::InputError(g.full("reverse_styles") + ": \"" + s + "\" is not one of " + g.full("styles"));
  p.threads = g.integer("threads", p.threads, 1, 64);
  return p;
}

std::vector<ClipSource> findClips(const fs::path& dir, const fs::path& mapping_dir, const std::string& style,
                                  const std::string& clip) {
  if (!fs::is_directory(dir)) throw io::InputError(dir.string() + ": not a folder");
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".bvh") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<ClipSource> out;
  for (const auto& f : files) {
    ClipSource c;
    c.file = f;
    c.name = f.lexically_relative(dir).replace_extension().generic_string();
    c.map = findMapping(mapping_dir, readBvh(f).skeleton, f);
    const std::string stem = f.stem().string();
    c.style = c.map.styleOf(stem);
    if (std::count(c.map.exclude.begin(), c.map.exclude.end(), stem)) continue;
    if (!style.empty() && c.style != style) continue;
    if (!clip.empty() && c.name.find(clip) == std::string::npos) continue;
    out.push_back(std::move(c));
  }
  return out;
}

std::pair<int, int> trimmedRange(const Bvh& bvh, const SkeletonMap& map, const std::string& clip_stem) {
  const int n = static_cast<int>(bvh.frames.size());
  const int first = std::min(n, static_cast<int>(std::lround(map.trim_start_s * bvh.rate())));
  const bool cut_end = std::count(map.trim_end_clips.begin(), map.trim_end_clips.end(), clip_stem) > 0;
  const int last = cut_end ? n - static_cast<int>(std::lround(map.trim_end_s * bvh.rate())) : n;
  return {first, std::max(0, last - first)};
}

RobotMotion retargetClip(Retargeter& r, const Bvh& bvh, const SkeletonMap& map, int first, int count,
                         std::ostream* progress) {
  std::vector<LinkTargets> targets;
  targets.reserve(count);
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  const int pelvis = bvh.skeleton.find(map.segments[0].joint);
  for (int k = first; k < first + count; ++k) {
    const auto pose = poseAt(bvh, k);
    if (k == first) start = pose.position[pelvis].head<2>();
    targets.push_back(r.targets(map, bvh.skeleton, pose));
  }
  return r.retarget(resample(targets, bvh.rate(), kFeatureRate), kFeatureRate, start, progress);
}

MotionQuality assess(Retargeter& r, const RobotMotion& m, double contact_height) {
  MotionQuality q;
  const auto& lo = r.model().jointLower();
  const auto& hi = r.model().jointUpper();
  std::array<bool, 8> touching{};
  std::array<Eigen::Vector2d, 8> touchdown;
  int before = -1;
  for (int k = 0; k < m.size(); ++k) {
    const auto& s = m.joints[k];
    if ((s.array() < lo.array() - 1e-9).any() || (s.array() > hi.array() + 1e-9).any()) ++q.joint_limit_violations;
    const auto c = r.soleCorners(m.base_orientation[k], s);
    const int contact = m.contact[k], stance = contact / 4;
    if (k == 0 || stance != before / 4) {  // a new step: the stance foot's corners start afresh
      q.step_slip_m.push_back(0.0);
      for (int i = 4 * stance; i < 4 * stance + 4; ++i) touching[i] = false;
    }
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d p = m.base_position[k] + c[i];
      const bool now = p.z() <= contact_height;
      q.max_penetration_m = std::max(q.max_penetration_m, -p.z());
      if (now && !touching[i]) touchdown[i] = p.head<2>();
      touching[i] = now;
      if (!now) continue;
      const double slide = (p.head<2>() - touchdown[i]).norm();
      if (i == contact) q.step_slip_m.back() = std::max(q.step_slip_m.back(), slide);
      else if (i / 4 == stance) q.max_stance_corner_slide_m = std::max(q.max_stance_corner_slide_m, slide);
      else q.max_other_foot_slide_m = std::max(q.max_other_foot_slide_m, slide);
    }
    before = contact;
  }
  for (double v : q.step_slip_m) q.max_stance_slip_m = std::max(q.max_stance_slip_m, v);
  return q;
}

namespace {

// One clip processed: the 50 Hz motion (and its mirror, and their time-reversed copies) with their quality.
struct ClipResult {
  RobotMotion motion, mirrored, reversed, reversed_mirrored;
  MotionQuality quality;
  int source_frames = 0;
  double rate = 0;
};

// Played backwards, a forward walk is a backward walk with the same gait, and a walk that ends standing gives a
// start from standing: the transitions the backward clips lack (most start mid-walk).
bool isReversible(const ClipSource& c, const DatasetParams& dp) {
  const std::string type = clipMotionType(c.name, false);
  const auto& rs = dp.reverse_styles;
  return dp.reverse_forward && (type == "forward" || type == "idle") &&
         (rs.empty() || std::count(rs.begin(), rs.end(), c.style));
}

ClipResult processClip(Retargeter& r, const Mirror& mirror, const ClipSource& c, const DatasetParams& dp) {
  const Bvh bvh = readBvh(c.file);
  const auto [first, count] = trimmedRange(bvh, c.map, c.file.stem().string());
  ClipResult res;
  res.source_frames = count;
  res.rate = bvh.rate();
  res.motion = retargetClip(r, bvh, c.map, first, count);
  res.quality = assess(r, res.motion, dp.contact_height);
  if (dp.mirror) res.mirrored = mirror(res.motion);
  if (isReversible(c, dp)) {
    res.reversed = timeReversed(res.motion);
    if (dp.mirror) res.reversed_mirrored = mirror(res.reversed);
  }
  return res;
}

// Validation clips spread evenly over the sorted list: clip i when floor((i+1) f) > floor(i f).
bool isValidation(int i, double f) { return std::floor((i + 1) * f) > std::floor(i * f); }

void addClip(io::Dataset& d, robot::RobotModel& model, const RobotMotion& m, const ClipSource& c, bool validation,
             const std::vector<std::string>& styles, bool mirrored, bool reversed = false) {
  io::DatasetClip clip;
  clip.name = c.name + (reversed ? kReversedSuffix : "") + (mirrored ? "_mirrored" : "");
  clip.style = c.style;
  clip.first = d.samples();
  clip.validation = validation;
  clip.mirrored = mirrored;
  io::FeatureMatrix X(0, kInputSize), Y(0, kOutputSize);
  appendFeatures(model, m, X, Y);
  const long r0 = d.X.rows(), n = X.rows();
  d.X.conservativeResize(r0 + n, d.X.cols());
  d.Y.conservativeResize(r0 + n, d.Y.cols());
  d.X.block(r0, 0, n, kInputSize) = X;
  d.Y.block(r0, 0, n, kOutputSize) = Y;
  for (size_t k = 0; k < styles.size(); ++k) d.X.col(kInputSize + static_cast<long>(k)).tail(n).setConstant(styles[k] == c.style);
  clip.count = d.samples() - clip.first;
  if (clip.count > 0) d.clips.push_back(clip);
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const auto k = v.begin() + static_cast<long>(p * (v.size() - 1));
  std::nth_element(v.begin(), k, v.end());
  return *k;
}

nlohmann::json provenance(const std::vector<ClipSource>& clips, const DatasetParams& dp, const std::string& command) {
  std::set<std::string> licences, attributions;
  nlohmann::json sources = nlohmann::json::array();
  for (const auto& c : clips) {
    licences.insert(c.map.licence);
    attributions.insert(c.map.attribution);
    sources.push_back({{"clip", c.name}, {"skeleton", c.map.name}, {"licence", c.map.licence}, {"style", c.style}});
  }
  return {{"command", command},
          {"generator", "stylewalk dataset"},
          {"rate_hz", kFeatureRate},
          {"window_offsets_s", {-1.0, -0.8, -0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2}},
          {"mirrored", dp.mirror},
          {"reverse_forward", dp.reverse_forward},
          {"reverse_styles", dp.reverse_styles},
          {"styles", dp.styles},
          {"validation_fraction", dp.validation_fraction},
          {"licences", licences},
          {"non_commercial", licences.count("CC BY-NC 4.0") > 0},
          {"attribution", attributions},
          {"sources", sources}};
}

}  // namespace

DatasetBuild buildDataset(const std::vector<ClipSource>& all_clips, const robot::MjModelPtr& model,
                          const RetargetParams& rp, const DatasetParams& dp, const std::string& command,
                          std::ostream* progress) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<ClipSource> clips;  // of the styles asked for (all of them without)
  for (const auto& c : all_clips)
    if (dp.styles.empty() || std::count(dp.styles.begin(), dp.styles.end(), c.style)) clips.push_back(c);
  std::vector<ClipResult> results(clips.size());
  std::atomic<int> done{0};
  io::ProgressBar bar(progress, "dataset", static_cast<int>(clips.size()));
  std::vector<std::unique_ptr<Retargeter>> retargeters(static_cast<size_t>(std::max(1, dp.threads)));
  std::vector<std::unique_ptr<Mirror>> mirrors(retargeters.size());
  io::parallelFor(static_cast<int>(clips.size()), dp.threads, [&](int i, int slot) {
    auto& r = retargeters[static_cast<size_t>(slot)];
    if (!r) r = std::make_unique<Retargeter>(model, rp), mirrors[static_cast<size_t>(slot)] = std::make_unique<Mirror>(r->model());
    results[i] = processClip(*r, *mirrors[static_cast<size_t>(slot)], clips[i], dp);
    bar.update(++done, clips[i].name);
  });
  const double retarget_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  DatasetBuild b;
  auto& d = b.dataset;
  d.input_names = inputNames();
  for (const auto& s : dp.styles) d.input_names.push_back(kStyleInputPrefix + s);
  d.output_names = outputNames();
  d.X.resize(0, kInputSize + static_cast<long>(dp.styles.size()));
  d.Y.resize(0, kOutputSize);
  robot::RobotModel fk(model);
  MotionQuality worst;
  long source_frames = 0, motion_frames = 0;
  std::map<std::string, double> frames_of;  // balance_styles: each style's training clips repeated towards the largest's
  for (size_t i = 0; i < clips.size(); ++i) frames_of[clips[i].style] += results[i].motion.size();
  double most = 0;
  for (const auto& [style, n] : frames_of) most = std::max(most, n);
  for (size_t i = 0; i < clips.size(); ++i) {
    const bool val = isValidation(static_cast<int>(i), dp.validation_fraction);
    const int copies = dp.balance_styles && !val ? std::max(1, static_cast<int>(most / frames_of[clips[i].style])) : 1;
    for (int k = 0; k < copies; ++k) {
      addClip(d, fk, results[i].motion, clips[i], val, dp.styles, false);
      if (dp.mirror) addClip(d, fk, results[i].mirrored, clips[i], val, dp.styles, true);
    }
    if (results[i].reversed.size() > 0) addClip(d, fk, results[i].reversed, clips[i], val, dp.styles, false, true);
    if (results[i].reversed_mirrored.size() > 0)
      addClip(d, fk, results[i].reversed_mirrored, clips[i], val, dp.styles, true, true);
    worst.max_stance_slip_m = std::max(worst.max_stance_slip_m, results[i].quality.max_stance_slip_m);
    worst.max_penetration_m = std::max(worst.max_penetration_m, results[i].quality.max_penetration_m);
    worst.max_other_foot_slide_m =
        std::max(worst.max_other_foot_slide_m, results[i].quality.max_other_foot_slide_m);
    worst.step_slip_m.insert(worst.step_slip_m.end(), results[i].quality.step_slip_m.begin(),
                             results[i].quality.step_slip_m.end());
    worst.joint_limit_violations += results[i].quality.joint_limit_violations;
    source_frames += results[i].source_frames;
    motion_frames += results[i].motion.size();
  }
  if (d.samples() == 0) throw io::InputError("no samples: every selected clip is shorter than the 2.24 s window, or of another style");
  d.computeNormalisation();
  d.meta = provenance(clips, dp, command);
  b.summary = {{"command", "dataset"},
               {"samples", d.samples()},
               {"input_size", d.inputSize()},
               {"output_size", d.outputSize()},
               {"clips", clips.size()},
               {"clips_of_other_styles", all_clips.size() - clips.size()},
               {"dataset_clips", d.clips.size()},
               {"validation_samples", d.rows(true).size()},
               {"max_stance_slip_m", worst.max_stance_slip_m},
               {"max_penetration_m", worst.max_penetration_m},
               {"max_other_foot_slide_m", worst.max_other_foot_slide_m},
               {"steps", worst.step_slip_m.size()},
               {"step_slip_p95_m", percentile(worst.step_slip_m, 0.95)},
               {"steps_slip_over_1cm", std::count_if(worst.step_slip_m.begin(), worst.step_slip_m.end(),
                                                     [](double v) { return v > 0.01; })},
               {"joint_limit_violations", worst.joint_limit_violations},
               {"source_frames", source_frames},
               {"motion_frames", motion_frames},
               {"retarget_wall_time_s", retarget_s},
               {"retarget_frames_per_s", source_frames / std::max(retarget_s, 1e-9)},
               {"non_commercial", d.meta["non_commercial"]}};
  return b;
}

}  // namespace stylewalk::mocap
