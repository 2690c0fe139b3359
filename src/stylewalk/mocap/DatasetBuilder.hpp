#pragma once
// Everything over a mocap folder: every BVH (or a --style / --clip subset) -> trimmed, retargeted,
// resampled to 50 Hz, mirrored -> MANN features -> one io::Dataset (split by clip, z-score statistics,
// provenance and licences in meta).
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "stylewalk/io/Dataset.hpp"
#include "stylewalk/mocap/Retargeter.hpp"

namespace stylewalk::mocap {

struct DatasetParams {
  double validation_fraction = 0.1;  // share of the clips (with their mirrored copies) held out, by clip
  double contact_height = 0.005;     // m, a sole corner this close to the ground touches it (slip metric)
  bool mirror = true;                // add the mirrored copy of every clip
  bool reverse_forward = false;      // add a time-reversed copy (and its mirror) of every forward and idle clip
  // With reverse_forward, only the clips of these styles (key `reverse_styles`, comma-separated); empty: all.
  std::vector<std::string> reverse_styles;
  // A style-conditioned dataset (key `styles`, comma-separated names): one input per style (style_<name>, 1 for
  // the clip's style, else 0) after the 124 features; clips of another style are left out. Empty: no style
  // input, every clip.
  std::vector<std::string> styles;
  // The training clips of each style repeated floor(largest style's frames / its frames) times (validation clips
  // once): every style about as many samples as the largest.
  bool balance_styles = false;
  int threads = 2;                   // clips retargeted in parallel
  static DatasetParams fromConfig(io::Config& c);  // [mocap.dataset]
};

// One BVH file of the folder and the mapping of its skeleton.
struct ClipSource {
  std::filesystem::path file;
  std::string name;   // path relative to the folder, without ".bvh"
  std::string style;
  SkeletonMap map;
};

// The clips of `dir` (recursively, sorted), excluded ones left out; `style` and `clip` (a substring of the
// name) filter when non-empty. Throws io::InputError for an unreadable file or a skeleton without mapping.
std::vector<ClipSource> findClips(const std::filesystem::path& dir, const std::filesystem::path& mapping_dir,
                                  const std::string& style, const std::string& clip);

// Quality of a retargeted motion. The stance foot holds the contact point of the base kinematics
// (RobotMotion::contact); a stance lasts while it does. A sole corner touches the
// ground while within contact_height of it. The stance slip of a step is the largest horizontal distance the
// contact corner has moved from where it touched down (a corner may touch before it takes the contact: heel
// to toe). The stance foot's other corners (which turn about the contact when the human foot pivots) and the
// other foot, when near the ground, are reported apart: a swing foot skims the ground (human toe clearance is ~1-2 cm) and in double support the
// robot's proportions differ from the human's.
struct MotionQuality {
  double max_stance_slip_m = 0;       // largest over the steps
  double max_stance_corner_slide_m = 0;  // the stance foot's touching corners that hold no contact
  double max_other_foot_slide_m = 0;  // the non-stance foot's touching corners
  double max_penetration_m = 0;       // deepest sole corner below the ground
  int joint_limit_violations = 0;     // frames with a joint outside the model's limits
  std::vector<double> step_slip_m;    // per stance (step)
};
MotionQuality assess(Retargeter& r, const RobotMotion& m, double contact_height);

// A whole clip: the link targets of the frames [first, first + count), resampled to 50 Hz, then the IK.
RobotMotion retargetClip(Retargeter& r, const Bvh& bvh, const SkeletonMap& map, int first, int count,
                         std::ostream* progress = nullptr);
// The frames kept after trimming.
std::pair<int, int> trimmedRange(const Bvh& bvh, const SkeletonMap& map, const std::string& clip_stem);

struct DatasetBuild {
  io::Dataset dataset;
  nlohmann::json summary;  // samples, input_size, output_size, clips, max_stance_slip_m, joint_limit_violations, ...
};
// `progress`: where the progress bar goes (nullptr: none). `command`: recorded in the provenance.
DatasetBuild buildDataset(const std::vector<ClipSource>& clips, const robot::MjModelPtr& model,
                          const RetargetParams& rp, const DatasetParams& dp, const std::string& command,
                          std::ostream* progress);

}  // namespace stylewalk::mocap
