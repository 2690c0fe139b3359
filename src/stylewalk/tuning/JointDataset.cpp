#include "stylewalk/tuning/JointDataset.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "stylewalk/io/Files.hpp"

namespace stylewalk::tuning {

namespace {
constexpr int kChannels = 3;  // encoder, s, ds
constexpr const char* kFormat = "stylewalk-joints-1";
}  // namespace

void JointDataset::append(const robot::JointVector& enc, const robot::JointVector& pos, const robot::JointVector& vel) {
  for (int i = 0; i < robot::kJoints; ++i) {
    encoder.push_back(static_cast<float>(enc[i]));
    s.push_back(static_cast<float>(pos[i]));
    ds.push_back(static_cast<float>(vel[i]));
  }
}

JointTrack JointDataset::track(int joint) const {
  JointTrack t;
  t.dt = 1.0 / rate_hz;
  t.segment_starts = segment_starts;
  const std::size_t n = samples();
  t.measured.resize(n);
  t.true_velocity.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    t.measured[k] = encoder[k * robot::kJoints + joint];
    t.true_velocity[k] = ds[k * robot::kJoints + joint];
  }
  return t;
}

void writeJointDataset(const std::filesystem::path& dir, const JointDataset& d, const nlohmann::json& extra) {
  io::ensureDirectory(dir);
  {
    io::AtomicFile f(dir / "joints.f32");
    for (std::size_t k = 0; k < d.samples(); ++k) {
      for (const auto* channel : {&d.encoder, &d.s, &d.ds}) {
        f.stream().write(reinterpret_cast<const char*>(channel->data() + k * robot::kJoints),
                         robot::kJoints * sizeof(float));
      }
    }
    f.commit();
  }
  nlohmann::json m = extra;
  m["format"] = kFormat;
  m["data"] = "joints.f32";
  m["rate_hz"] = d.rate_hz;
  m["samples"] = d.samples();
  m["segment_starts"] = d.segment_starts;
  m["joints"] = std::vector<std::string>(robot::kJointNames.begin(), robot::kJointNames.end());
  m["layout"] = "float32 little-endian, per sample: encoder[26] rad, s_true[26] rad, ds_true[26] rad/s";
  io::writeFileAtomically(dir / "joints.json", m.dump(2) + "\n");
}

JointDataset readJointDataset(const std::filesystem::path& dir) {
  const auto manifest = dir / "joints.json";
  std::ifstream in(manifest);
  if (!in) throw io::InputError("dataset " + manifest.string() + ": cannot be read (run stylewalk record-joints)");
  JointDataset d;
  std::size_t samples = 0;
  try {
    const auto m = nlohmann::json::parse(in);
    if (m.at("format") != kFormat) throw io::InputError("dataset " + manifest.string() + ": format is not " + kFormat);
    d.rate_hz = m.at("rate_hz").get<double>();
    samples = m.at("samples").get<std::size_t>();
    d.segment_starts = m.at("segment_starts").get<std::vector<std::size_t>>();
    if (m.at("joints").size() != robot::kJoints) throw io::InputError("dataset " + manifest.string() + ": not 26 joints");
  } catch (const nlohmann::json::exception& e) {
    throw io::InputError("dataset " + manifest.string() + ": " + e.what());
  }
  if (!(d.rate_hz > 0) || samples < 2 || d.segment_starts.empty() || d.segment_starts[0] != 0 ||
      !std::is_sorted(d.segment_starts.begin(), d.segment_starts.end()) || d.segment_starts.back() >= samples) {
    throw io::InputError("dataset " + manifest.string() + ": bad rate_hz, samples or segment_starts");
  }
  const auto data = dir / "joints.f32";
  std::ifstream bin(data, std::ios::binary);
  const std::size_t row = robot::kJoints * kChannels;
  if (!bin || std::filesystem::file_size(data) != samples * row * sizeof(float)) {
    throw io::InputError("dataset " + data.string() + ": missing or not " + std::to_string(samples) + " samples long");
  }
  std::vector<float> buffer(row);
  for (auto* c : {&d.encoder, &d.s, &d.ds}) c->reserve(samples * robot::kJoints);
  for (std::size_t k = 0; k < samples; ++k) {
    bin.read(reinterpret_cast<char*>(buffer.data()), row * sizeof(float));
    for (int c = 0; c < kChannels; ++c) {
      auto* out = c == 0 ? &d.encoder : c == 1 ? &d.s : &d.ds;
      out->insert(out->end(), buffer.begin() + c * robot::kJoints, buffer.begin() + (c + 1) * robot::kJoints);
    }
  }
  for (float v : d.encoder) {
    if (!std::isfinite(v)) throw io::InputError("dataset " + data.string() + ": non-finite encoder reading");
  }
  return d;
}

}  // namespace stylewalk::tuning
