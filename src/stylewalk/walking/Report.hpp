#pragma once
// The report of a walking run (paper Figs. 5-8 in spirit), from its folder alone (summary.json, log.csv):
//  topview.png        nominal vs adjusted footsteps, the CoM reference and the true CoM, the pushes as arrows;
//  posture_torso.png  torso joints, measured vs the nominal posture (the network's with --planner mann);
//  posture_arms.png   shoulder pitch and elbow joints, the same;
//  kf_ga.png          when the run names the GA history of its Kalman filter tuning: best objective per
//                     generation of the left-leg joints;
//  report.md          the outcome in words (fall and when, each push survived or not), the numbers: falls, distance, steps, step adjustment, pushes, per-layer timing, postural
//                     RMSE per joint, joint-velocity estimates, with the figures.
#include <filesystem>

namespace stylewalk::walking {

// Throws io::InputError when the folder lacks a walk's (or demo's) summary.json or log.csv.
void writeWalkReport(const std::filesystem::path& dir);

}  // namespace stylewalk::walking
