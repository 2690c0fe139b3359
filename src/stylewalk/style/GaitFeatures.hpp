#pragma once
// Gait features per gait cycle (the left foot's support to the next), from any robot motion: a retargeted mocap clip, the
// network's output or a closed-loop run's measured joints. One code path for all three, so the style classifier
// compares like with like. A robot motion is brought back to human scale with the generation's scalings (γ, η).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stylewalk/mocap/Motion.hpp"
#include "stylewalk/robot/RobotModel.hpp"

namespace stylewalk::style {

// The generation's scalings of the human motion: lengths × spatial (γ), durations × time (η). A retargeted clip
// has 1, 1; a robot run the values in its summary (mann.spatial_scaling, mann.time_scaling).
struct GaitScale {
  double spatial = 1, time = 1;
};

struct GaitParams {
  // The support foot is the lower sole (by its lowest corner); it changes when the other is lower by
  // `support_switch` m (when the support foot lifts off: no chatter, and a shuffling swing foot that skims the
  // ground does not count). Both soles touch (double support) while both lowest corners are within
  // `contact_height` m of the ground (the lower sole's median height).
  double support_switch = 0.005, contact_height = 0.006;
  double min_support = 0.25;  // s of human time: a shorter support is the feet trading places, not a step
  double min_cycle = 0.6, max_cycle = 2.5;  // s of human time; a cycle outside is a stop or a stumble, not a gait
};

struct GaitCycle {
  double start = 0, duration = 0;  // s of the motion's own time
  Eigen::VectorXd features;        // gaitFeatureNames() order
};

// cadence (steps/min), stride (m), double support (fraction), the upper-body joints' mean and amplitude
// (max - min over the cycle; rad; the two arms averaged, the right arm mirrored onto the left), the chest's
// pitch (mean) and roll (amplitude) against gravity in the heading frame, arm swing (the elbows' fore-aft
// excursion from the pelvis, m) and the neck's pitch. Lengths and cadence at human scale (GaitScale).
const std::vector<std::string>& gaitFeatureNames();

std::vector<GaitCycle> gaitCycles(robot::RobotModel& model, const mocap::RobotMotion& m, const GaitScale& scale,
                                  const GaitParams& p = {});

// The mean of the joints `joints` (paper order indices) over the cycles of `m` against the gait phase, in `bins`
// equal parts of a cycle: rows the bins, columns the joints. Zeros without cycles.
Eigen::MatrixXd phaseProfile(const mocap::RobotMotion& m, const std::vector<GaitCycle>& cycles,
                             const std::vector<int>& joints, int bins = 50);

}  // namespace stylewalk::style
