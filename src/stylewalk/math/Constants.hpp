#pragma once
// Physical constants shared by the layers (the MJCF's gravity is the same: MuJoCo's default).

namespace stylewalk::math {

constexpr double kGravity = 9.81;  // m/s^2, along -z of the world

}  // namespace stylewalk::math
