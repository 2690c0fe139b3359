#pragma once
// An external push: a horizontal force of `force_n` newtons held for `duration_s` on body `body` (at its
// CoM), starting at simulation time `t_s`, in direction `dir_deg` measured counter-clockwise from the
// robot's heading at push start (forward 0, left 90, backward 180, right 270).
#include <string>
#include <string_view>
#include <vector>

#include "stylewalk/robot/MujocoModel.hpp"

namespace stylewalk::io {
class Config;
}

namespace stylewalk::sim {

struct Push {
  double t_s = 0;
  double force_n = 0;
  double duration_s = 0.1;
  double dir_deg = 90;
  std::string body = "chest";
  std::string label = "";   // optional name in reports (a scenario's "A", "B", ...)
  std::string source = "";  // where it was given, for error messages: "--push 'SPEC'" or "config F: key 'pushes[i]'"
};

// Parses "t=S,f=N,dur=S,dir=left|right|forward|backward|DEG,body=NAME" (t and f required);
// throws io::InputError naming the bad field.
Push parsePush(std::string_view spec);

// `--retime-push LABEL=T`: the push labelled LABEL starts at T s instead (a sweep of a scenario's push over
// the gait phase: tools/push_sweep.py). Throws io::InputError when the spec is malformed or no push has LABEL.
void retimePush(std::vector<Push>& pushes, std::string_view spec);

// The pushes of a scenario file: an array of tables [[pushes]] with t (s, required), force (N, required),
// duration (s, default 0.1), dir (a direction name as in parsePush or degrees, default "left"), body (default
// "chest") and label (default ""). Bad values throw io::InputError naming the key (e.g. 'pushes[1].force').
std::vector<Push> pushesFromConfig(io::Config& c);
// Throws io::InputError naming the push's source if its body is not in the model.
void checkPushBodies(const std::vector<Push>& pushes, const mjModel* model);

}  // namespace stylewalk::sim
