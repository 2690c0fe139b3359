#include "stylewalk/mocap/SkeletonMap.hpp"

#include <algorithm>
#include <sstream>

#include "stylewalk/io/Config.hpp"

namespace stylewalk::mocap {

namespace {

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// "+z -y +x": the anatomical x, y, z axes as signed local axes; must form a proper rotation.
Eigen::Matrix3d parseAxes(const std::string& text, const std::string& key, const std::filesystem::path& file) {
  const auto w = words(text);
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  const auto bad = [&] {
    return io::InputError("config " + file.string() + ": key '" + key + "': expected three signed axes like \"+z -y +x\" "
                          "forming a rotation, got \"" + text + "\"");
  };
  if (w.size() != 3) throw bad();
  for (int c = 0; c < 3; ++c) {
    if (w[c].size() != 2 || (w[c][0] != '+' && w[c][0] != '-') || w[c][1] < 'x' || w[c][1] > 'z') throw bad();
    A(w[c][1] - 'x', c) = w[c][0] == '+' ? 1.0 : -1.0;
  }
  if (std::abs(A.determinant() - 1.0) > 1e-9) throw bad();
  return A;
}

}  // namespace

SkeletonMap SkeletonMap::fromFile(const std::filesystem::path& toml) {
  auto c = io::Config::fromFile(toml);
  SkeletonMap m;
  m.origin = toml;
  m.name = c.string("name", toml.stem().string());
  for (int i = 0; i < kLinks; ++i) {
    const std::string key = "segment." + std::string(kLinkNames[i]);
    auto& s = m.segments[i];
    s.joint = c.string(key + ".joint", "");
    if (s.joint.empty()) throw io::InputError("config " + toml.string() + ": key '" + key + ".joint' is missing");
    s.axes = parseAxes(c.string(key + ".axes", "+x +y +z"), key + ".axes", toml);
    // Fine rest-pose correction about the anatomical y axis (e.g. a foot bone that points down to the toes).
    const double pitch = c.number(key + ".pitch_deg", 0.0, -90.0, 90.0) * M_PI / 180.0;
    s.axes = s.axes * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
    s.weight = c.number(key + ".weight", 1.0, 0.0, 1e3);
  }
  m.style = c.string("style", "");
  m.licence = c.string("licence", "");
  m.attribution = c.string("attribution", "");
  m.trim_start_s = c.number("trim.start_s", 0.0, 0.0, 60.0);
  m.trim_end_s = c.number("trim.end_s", 0.0, 0.0, 60.0);
  m.trim_end_clips = words(c.string("trim.end_clips", ""));
  m.exclude = words(c.string("exclude", ""));
  c.rejectUnknown();
  return m;
}

bool SkeletonMap::matches(const BvhSkeleton& s) const {
  return std::all_of(segments.begin(), segments.end(), [&](const SegmentMap& m) { return s.find(m.joint) >= 0; });
}

// Bandai names are dataset-N_<motion>_<style>_<take>; the style is the third field.
std::string SkeletonMap::styleOf(std::string_view clip) const {
  if (!style.empty()) return style;
  std::vector<std::string> f;
  std::string cur;
  for (char ch : clip) {
    if (ch == '_') f.push_back(cur), cur.clear();
    else cur.push_back(ch);
  }
  f.push_back(cur);
  return f.size() >= 4 ? f[2] : std::string(clip);
}

std::filesystem::path defaultMappingDir() { return std::filesystem::path(STYLEWALK_ROOT) / "config" / "mocap"; }

SkeletonMap findMapping(const std::filesystem::path& dir, const BvhSkeleton& s, const std::filesystem::path& file) {
  std::vector<std::filesystem::path> files;
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".toml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    auto m = SkeletonMap::fromFile(f);
    if (m.matches(s)) return m;
  }
  throw io::InputError(file.string() + ": no skeleton mapping in " + dir.string() + " matches its joints (root '" +
                       (s.joints.empty() ? std::string() : s.joints[0].name) + "')");
}

std::array<Eigen::Matrix3d, kLinks> anatomicalFrames(const SkeletonMap& map, const BvhSkeleton& s,
                                                     const SkeletonPose& pose) {
  std::array<Eigen::Matrix3d, kLinks> F;
  for (int i = 0; i < kLinks; ++i) F[i] = pose.rotation[s.find(map.segments[i].joint)] * map.segments[i].axes;
  return F;
}

}  // namespace stylewalk::mocap
