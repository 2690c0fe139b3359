#pragma once
// The joint-position dataset of `stylewalk record-joints`: DIR/joints.json (manifest) + DIR/joints.f32
// (little-endian float32, sample-major: per sample the 26 encoder readings, the 26 true positions, the 26 true
// velocities, joints in the paper's order; rad and rad/s).
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "stylewalk/robot/Joints.hpp"
#include "stylewalk/tuning/KalmanObjective.hpp"

namespace stylewalk::tuning {

struct JointDataset {
  double rate_hz = 1000;
  std::vector<std::size_t> segment_starts = {0};  // the plant was reset here (the filter restarts)
  std::vector<float> encoder, s, ds;              // samples x 26, sample-major
  std::size_t samples() const { return encoder.size() / robot::kJoints; }
  void append(const robot::JointVector& enc, const robot::JointVector& pos, const robot::JointVector& vel);
  JointTrack track(int joint) const;  // one joint's encoders and true velocities
};

// Writes both files atomically (the manifest last); `extra` is merged into the manifest.
void writeJointDataset(const std::filesystem::path& dir, const JointDataset& d, const nlohmann::json& extra);
// Throws io::InputError naming the file for a missing, truncated or malformed dataset.
JointDataset readJointDataset(const std::filesystem::path& dir);

}  // namespace stylewalk::tuning
