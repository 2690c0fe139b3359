#pragma once
// What a joystick command should give, measured on the training set: per motion type, the retargeted clips'
// speed and yaw rate (network time, robot scale), and the same after the generation's scalings (positions by
// gamma, time by eta). A clip's motion type comes from its name (Bandai "walk-back", "walk-turn-left", ...;
// 100STYLE "_FW", "_BW", "_ID"; a mirrored copy turns the other way). Each sample contributes the mean
// velocity over the next second (its window's point 1 s ahead: the frame-to-frame base velocity of the mocap
// is noisy) and the facing's turn over that second. Time-reversed clips are left out: the yardstick is what
// people do.
#include <string>

#include <nlohmann/json.hpp>

#include "stylewalk/io/Dataset.hpp"

namespace stylewalk::mocap {

// The name suffix of a clip played backwards (DatasetParams::reverse_forward).
inline constexpr const char* kReversedSuffix = "_reversed";

// "forward", "backward", "turn_left", "turn_right", "idle", or "" (a clip of no single type: transitions,
// sideways walks). A reversed forward clip is a backward one.
std::string clipMotionType(const std::string& clip_name, bool mirrored);

// {"motion_types": {TYPE: {clips, samples, speed_mps, forward_velocity_mps, lateral_velocity_mps,
//  yaw_rate_rad_s (medians), "scaled": the same at gamma, eta}}, "spatial_scaling", "time_scaling"}.
nlohmann::json commandReference(const io::Dataset& d, double spatial_scaling, double time_scaling);

}  // namespace stylewalk::mocap
