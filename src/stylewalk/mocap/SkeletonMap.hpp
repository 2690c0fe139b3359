#pragma once
// Human -> robot mapping of one BVH skeleton (config/mocap/<skeleton>.toml): which human joint drives which
// robot link, and the calibration of the rest-pose offsets. Each mapped human joint frame is turned into an
// "anatomical" frame F (x forward, y left, z up when the human stands upright, arms down, facing +x) by
// constant axes from the file; the robot link target is then F * R_link(rest) (Darvish et al. 2019), with
// R_link(rest) the link orientation of the robot in its zero posture at the identity base.
#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "stylewalk/mocap/Bvh.hpp"

namespace stylewalk::mocap {

// The robot links that follow a human segment; kLinks[0] (root_link) gives the base orientation.
inline constexpr int kLinks = 13;
inline constexpr std::array<std::string_view, kLinks> kLinkNames = {
    "root_link",   "chest",      "head",        "l_upper_arm", "l_forearm",  "r_upper_arm", "r_forearm",
    "l_upper_leg", "l_lower_leg", "l_foot",     "r_upper_leg", "r_lower_leg", "r_foot"};

struct SegmentMap {
  std::string joint;                                  // human BVH joint
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns: anatomical x, y, z in the joint's local axes
  double weight = 1.0;                                // IK weight of the link's orientation task
};

struct SkeletonMap {
  std::string name;                     // e.g. "100style"
  std::array<SegmentMap, kLinks> segments;
  std::string style;                    // fixed style label; empty: the file name's style field (Bandai)
  double trim_start_s = 0;              // cut from the start of every clip (performer getting going)
  double trim_end_s = 0;                // cut from the end of the clips listed in trim_end_clips
  std::vector<std::string> trim_end_clips;
  std::vector<std::string> exclude;     // clip names (file stems) left out of datasets
  std::string licence, attribution;   // of the data recorded with this skeleton (dataset provenance)
  std::filesystem::path origin;

  // Throws io::InputError naming the file and key.
  static SkeletonMap fromFile(const std::filesystem::path& toml);
  // True when every mapped joint exists in the skeleton.
  bool matches(const BvhSkeleton& s) const;
  // The style label of a clip (its file stem).
  std::string styleOf(std::string_view clip) const;
};

// config/mocap/*.toml of the source tree.
std::filesystem::path defaultMappingDir();
// The first mapping in `dir` that matches the skeleton; throws io::InputError naming `file` when none does.
SkeletonMap findMapping(const std::filesystem::path& dir, const BvhSkeleton& s, const std::filesystem::path& file);

// Anatomical frames of the mapped segments in one frame, world (Z up).
std::array<Eigen::Matrix3d, kLinks> anatomicalFrames(const SkeletonMap& map, const BvhSkeleton& s,
                                                     const SkeletonPose& pose);

}  // namespace stylewalk::mocap
