#pragma once
// Loading the MJCF. Only robot/ and sim/ include MuJoCo headers.
#include <filesystem>
#include <memory>

#include <mujoco/mujoco.h>

namespace stylewalk::robot {

using MjModelPtr = std::shared_ptr<const mjModel>;

// The model shipped with the project (models/ergocub/ergocub.xml in the source tree).
std::filesystem::path defaultModelPath();
// Throws io::InputError naming the file and MuJoCo's message.
MjModelPtr loadModel(const std::filesystem::path& xml);

struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

}  // namespace stylewalk::robot
