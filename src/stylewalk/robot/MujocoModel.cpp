#include "stylewalk/robot/MujocoModel.hpp"

#include "stylewalk/io/Config.hpp"

namespace stylewalk::robot {

std::filesystem::path defaultModelPath() {
  return std::filesystem::path(STYLEWALK_ROOT) / "models" / "ergocub" / "ergocub.xml";
}

MjModelPtr loadModel(const std::filesystem::path& xml) {
  if (!std::filesystem::is_regular_file(xml)) throw io::InputError("model file not found: " + xml.string());
  char err[1000] = "";
  mjModel* m = mj_loadXML(xml.c_str(), nullptr, err, sizeof err);
  if (!m) throw io::InputError("model " + xml.string() + ": " + err);
  return MjModelPtr(m, [](const mjModel* p) { mj_deleteModel(const_cast<mjModel*>(p)); });
}

}  // namespace stylewalk::robot
