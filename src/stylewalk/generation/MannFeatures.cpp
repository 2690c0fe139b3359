#include "stylewalk/generation/MannFeatures.hpp"

#include <utility>

#include "stylewalk/generation/Mann.hpp"
#include "stylewalk/io/Config.hpp"

namespace stylewalk::generation {

std::vector<std::string> mannStyles(const MannWeights& w) {
  std::vector<std::string> styles;
  for (size_t i = kInputSize; i < w.input_names.size(); ++i)
    if (w.input_names[i].rfind(kStyleInput, 0) == 0) styles.push_back(w.input_names[i].substr(std::string(kStyleInput).size()));
  return styles;
}

void checkMannLayout(const MannWeights& w, const std::string& origin) {
  const int styles = static_cast<int>(mannStyles(w).size());
  if (w.inputSize() != kInputSize + styles || w.outputSize() != kOutputSize) {
    throw io::InputError(origin + ": the model has " + std::to_string(w.inputSize()) + " inputs and " +
                         std::to_string(w.outputSize()) + " outputs; the generation needs " +
                         std::to_string(kInputSize) + " (and one style_<name> per style) and " +
                         std::to_string(kOutputSize));
  }
  const std::string s0 = "s_" + std::string(robot::kJointNames[0]), d0 = "ds_" + std::string(robot::kJointNames[0]);
  const std::pair<int, const char*> in[] = {{0, "base_pos_x_0"}, {kInFacing, "facing_x_0"},
                                            {kInVelocity, "base_vel_x_0"}, {kInJoints, s0.c_str()},
                                            {kInJoints + robot::kJoints, d0.c_str()}};
  const std::pair<int, const char*> out[] = {{0, "base_pos_x_6"}, {kOutFacing, "facing_x_6"},
                                             {kOutVelocity, "base_vel_x_6"}, {kOutJoints, s0.c_str()},
                                             {kOutBaseVelocity, "base_vx"}, {kOutBaseVelocity + 2, "base_yaw_rate"}};
  const auto check = [&](const std::vector<std::string>& names, const auto& expected, const char* what) {
    if (names.empty()) return;
    for (const auto& [i, name] : expected) {
      if (names[static_cast<size_t>(i)] != name) {
        throw io::InputError(origin + ": " + what + " feature " + std::to_string(i) + " is '" +
                             names[static_cast<size_t>(i)] + "', the generation expects '" + name + "'");
      }
    }
  };
  check(w.input_names, in, "input");
  check(w.output_names, out, "output");
}

}  // namespace stylewalk::generation
