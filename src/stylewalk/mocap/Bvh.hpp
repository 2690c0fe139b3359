#pragma once
// BVH motion capture files (Biovision hierarchy): skeleton, channels and frames, converted on reading to the
// project's units and axes: centimetres -> metres, Y up -> Z up (x_world = z_bvh, y_world = x_bvh,
// z_world = y_bvh, a proper rotation, so a human facing +Z in the file faces +X here). Joint frames keep
// the file's local axes: a joint's world rotation maps its own BVH axes into the Z-up world.
#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace stylewalk::mocap {

enum class Channel { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

struct BvhJoint {
  std::string name;
  int parent = -1;                  // index in BvhSkeleton::joints, -1 for the root
  Eigen::Vector3d offset;           // from the parent joint, metres, in the parent's local (file) axes
  std::vector<Channel> channels;    // in file order (3 or 6; rotations applied in this order)
  int first_channel = 0;            // column of the first channel in a frame
  Eigen::Vector3d end_site = Eigen::Vector3d::Zero();  // "End Site" offset, metres, when has_end_site
  bool has_end_site = false;
};

struct BvhSkeleton {
  std::vector<BvhJoint> joints;  // parents before children
  int channels = 0;
  int find(std::string_view name) const;  // -1 when absent
};

struct Bvh {
  BvhSkeleton skeleton;
  double frame_time = 0;                                   // s
  std::vector<std::vector<double>> frames;                 // raw channel values (cm, degrees) per frame
  std::filesystem::path file;
  double rate() const { return 1.0 / frame_time; }
};

// World poses of every joint in one frame (metres, Z up).
struct SkeletonPose {
  std::vector<Eigen::Vector3d> position;
  std::vector<Eigen::Matrix3d> rotation;  // joint's local (file) axes -> Z-up world
};

// Throws io::InputError "FILE:LINE: expected ..., got ..." for a malformed file.
Bvh readBvh(const std::filesystem::path& file);
Bvh parseBvh(std::string_view text, const std::filesystem::path& origin);

// Forward kinematics of frame k.
SkeletonPose poseAt(const Bvh& bvh, int k);

// The axes change Y up -> Z up as a rotation matrix (world = kBvhToWorld * bvh).
const Eigen::Matrix3d& bvhToWorld();

}  // namespace stylewalk::mocap
