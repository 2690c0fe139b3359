#pragma once
// An external push: a horizontal force of `force_n` newtons held for `duration_s` on body `body` (at its
// CoM), starting at simulation time `t_s`, in direction `dir_deg` measured counter-clockwise from the
// robot's heading at push start (forward 0, left 90, backward 180, right 270).
#include <string>
#include <string_view>

namespace stylewalk::sim {

struct Push {
  double t_s = 0;
  double force_n = 0;
  double duration_s = 0.1;
  double dir_deg = 90;
  std::string body = "chest";
};

// Parses "t=S,f=N,dur=S,dir=left|right|forward|backward|DEG,body=NAME" (t and f required);
// throws io::InputError naming the bad field.
Push parsePush(std::string_view spec);

}  // namespace stylewalk::sim
