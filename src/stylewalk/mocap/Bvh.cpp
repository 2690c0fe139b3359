#include "stylewalk/mocap/Bvh.hpp"

#include <charconv>
#include <fstream>
#include <sstream>

#include "stylewalk/io/Config.hpp"

namespace stylewalk::mocap {

namespace {

constexpr double kCm = 0.01;

// Whitespace-separated tokens with their line numbers; the error messages name file and line.
class Tokens {
 public:
  Tokens(std::string_view text, const std::filesystem::path& origin) : text_(text), origin_(origin.string()) {}

  bool atEnd() {
    skipSpace(true);
    return pos_ >= text_.size();
  }
  int line() const { return line_; }
  std::string_view next(std::string_view expected) {
    if (atEnd()) fail("expected " + std::string(expected) + ", got end of file");
    const size_t start = pos_;
    while (pos_ < text_.size() && !isSpace(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
  }
  void expect(std::string_view word) {
    std::string quoted(1, '\'');
    quoted.append(word).push_back('\'');
    const auto t = next(quoted);
    if (t != word) fail("expected " + quoted + ", got '" + shown(t) + "'");
  }
  double number(std::string_view what) {
    const auto t = next(what);
    double v = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v))
      fail("expected " + std::string(what) + " (a number), got '" + shown(t) + "'");
    return v;
  }
  int count(std::string_view what, int lo, int hi) {
    const double v = number(what);
    if (v != std::floor(v) || v < lo || v > hi) {
      std::ostringstream got;
      got << v;
      fail("expected " + std::string(what) + " (an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
           "]), got " + got.str());
    }
    return static_cast<int>(v);
  }
  // Tokens left on the current line (the motion section has one frame per line).
  bool lineHasMore() {
    skipSpace(false);
    return pos_ < text_.size() && text_[pos_] != '\n' && text_[pos_] != '\r';
  }
  // A token as an error message shows it: at most 40 characters, bytes outside printable ASCII as \xNN (a binary
  // file is not echoed raw).
  static std::string shown(std::string_view t) {
    static const char* hex = "0123456789abcdef";
    std::string out;
    for (size_t i = 0; i < t.size() && i < 40; ++i) {
      const auto c = static_cast<unsigned char>(t[i]);
      if (c >= 0x20 && c < 0x7f) {
        out.push_back(static_cast<char>(c));
      } else {
        out += "\\x";
        out.push_back(hex[c >> 4]), out.push_back(hex[c & 15]);
      }
    }
    if (t.size() > 40) out += "... (" + std::to_string(t.size()) + " bytes)";
    return out;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw io::InputError(origin_ + ":" + std::to_string(line_) + ": " + what);
  }

 private:
  static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
  void skipSpace(bool newlines) {
    while (pos_ < text_.size() && isSpace(text_[pos_])) {
      if (text_[pos_] == '\n') {
        if (!newlines) return;
        ++line_;
      }
      ++pos_;
    }
  }
  std::string_view text_;
  std::string origin_;
  size_t pos_ = 0;
  int line_ = 1;
};

Channel parseChannel(Tokens& t) {
  static const std::pair<std::string_view, Channel> kNames[] = {
      {"Xposition", Channel::Xposition}, {"Yposition", Channel::Yposition}, {"Zposition", Channel::Zposition},
      {"Xrotation", Channel::Xrotation}, {"Yrotation", Channel::Yrotation}, {"Zrotation", Channel::Zrotation}};
  const auto name = t.next("a channel name");
  for (const auto& [n, c] : kNames)
    if (n == name) return c;
  t.fail("expected a channel name (Xposition .. Zrotation), got '" + Tokens::shown(name) + "'");
}

Eigen::Vector3d parseOffset(Tokens& t) {
  t.expect("OFFSET");
  Eigen::Vector3d o;
  for (int i = 0; i < 3; ++i) o[i] = t.number("an OFFSET coordinate") * kCm;
  return o;
}

void parseChannels(Tokens& t, BvhJoint& j, int& channels) {
  t.expect("CHANNELS");
  const int n = t.count("a channel count", 0, 6);
  j.first_channel = channels;
  for (int i = 0; i < n; ++i) j.channels.push_back(parseChannel(t));
  channels += n;
}

// JOINT/ROOT body after the name: { OFFSET .. CHANNELS .. (JOINT ..| End Site {..})* }
void parseJoint(Tokens& t, BvhSkeleton& s, std::string name, int parent) {
  const int id = static_cast<int>(s.joints.size());
  s.joints.push_back({});
  s.joints[id].name = std::move(name);
  s.joints[id].parent = parent;
  t.expect("{");
  s.joints[id].offset = parseOffset(t);
  parseChannels(t, s.joints[id], s.channels);
  for (;;) {
    const auto w = t.next("JOINT, End or '}'");
    if (w == "}") return;
    if (w == "JOINT") {
      parseJoint(t, s, std::string(t.next("a joint name")), id);
    } else if (w == "End") {
      t.expect("Site");
      t.expect("{");
      s.joints[id].end_site = parseOffset(t);
      s.joints[id].has_end_site = true;
      t.expect("}");
    } else {
      t.fail("expected JOINT, End or '}', got '" + Tokens::shown(w) + "'");
    }
  }
}

void parseMotion(Tokens& t, Bvh& b) {
  t.expect("MOTION");
  t.expect("Frames:");
  const int n = t.count("the frame count", 1, 10'000'000);  // a clip without frames is no clip
  t.expect("Frame");
  t.expect("Time:");
  b.frame_time = t.number("the frame time, s");
  if (!(b.frame_time > 0)) t.fail("expected a positive frame time, got " + std::to_string(b.frame_time));
  const int nc = b.skeleton.channels;
  b.frames.assign(n, std::vector<double>(nc));
  for (int k = 0; k < n; ++k) {
    if (t.atEnd()) t.fail("expected frame " + std::to_string(k + 1) + " of " + std::to_string(n) + ", got end of file");
    const int line = t.line();
    for (int c = 0; c < nc; ++c) {
      if (c > 0 && !t.lineHasMore())
        t.fail("expected " + std::to_string(nc) + " channel values in frame " + std::to_string(k + 1) + ", got " +
               std::to_string(c));
      b.frames[k][c] = t.number("a channel value");
    }
    if (t.lineHasMore() || t.line() != line)
      t.fail("expected " + std::to_string(nc) + " channel values in frame " + std::to_string(k + 1) + ", got more");
  }
  if (!t.atEnd()) t.fail("expected end of file after " + std::to_string(n) + " frames, got '" +
                         Tokens::shown(t.next("")) + "'");
}

Eigen::Matrix3d axisRotation(Channel c, double deg) {
  const double a = deg * M_PI / 180.0;
  const Eigen::Vector3d axis = c == Channel::Xrotation   ? Eigen::Vector3d::UnitX()
                               : c == Channel::Yrotation ? Eigen::Vector3d::UnitY()
                                                         : Eigen::Vector3d::UnitZ();
  return Eigen::AngleAxisd(a, axis).toRotationMatrix();
}

}  // namespace

int BvhSkeleton::find(std::string_view name) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

const Eigen::Matrix3d& bvhToWorld() {
  static const Eigen::Matrix3d C = (Eigen::Matrix3d() << 0, 0, 1, 1, 0, 0, 0, 1, 0).finished();
  return C;
}

Bvh parseBvh(std::string_view text, const std::filesystem::path& origin) {
  Tokens t(text, origin);
  Bvh b;
  b.file = origin;
  t.expect("HIERARCHY");
  t.expect("ROOT");
  parseJoint(t, b.skeleton, std::string(t.next("the root joint name")), -1);
  parseMotion(t, b);
  return b;
}

Bvh readBvh(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw io::InputError(file.string() + ": cannot open the BVH file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseBvh(ss.str(), file);
}

// Local rotation = product of the channel rotations in file order; position channels replace the offset.
SkeletonPose poseAt(const Bvh& bvh, int k) {
  const auto& s = bvh.skeleton;
  const auto& row = bvh.frames[k];
  const Eigen::Matrix3d& C = bvhToWorld();
  SkeletonPose p;
  p.position.resize(s.joints.size());
  p.rotation.resize(s.joints.size());
  for (size_t j = 0; j < s.joints.size(); ++j) {
    const auto& J = s.joints[j];
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d offset = J.offset;
    for (size_t c = 0; c < J.channels.size(); ++c) {
      const double v = row[J.first_channel + c];
      const auto ch = J.channels[c];
      if (ch <= Channel::Zposition) offset[static_cast<int>(ch)] = v * kCm;
      else R = R * axisRotation(ch, v);
    }
    if (J.parent < 0) {
      p.position[j] = C * offset;
      p.rotation[j] = C * R;
    } else {
      p.position[j] = p.position[J.parent] + p.rotation[J.parent] * offset;
      p.rotation[j] = p.rotation[J.parent] * R;
    }
  }
  return p;
}

}  // namespace stylewalk::mocap
