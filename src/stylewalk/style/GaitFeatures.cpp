#include "stylewalk/style/GaitFeatures.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "stylewalk/math/SO3.hpp"

namespace stylewalk::style {

namespace {

enum Feature {
  kCadence, kStride, kDoubleSupport, kTorsoPitchMean, kTorsoPitchAmp, kTorsoRollAmp, kTorsoYawAmp,
  kShoulderPitchMean, kShoulderPitchAmp, kShoulderRollMean, kShoulderRollAmp, kShoulderYawMean, kShoulderYawAmp,
  kElbowMean, kElbowAmp, kChestPitchMean, kChestRollAmp, kArmSwing, kNeckPitchMean, kFeatures
};

// What one frame contributes: the soles' heights, the base on the ground, the upper body.
struct Frame {
  std::array<double, 2> sole_z{};  // left, right: the height of the sole's lowest corner
  Eigen::Vector2d base = Eigen::Vector2d::Zero();
  double chest_pitch = 0, chest_roll = 0;
  std::array<double, 2> elbow_x{};  // left, right: fore-aft from the pelvis in the heading frame
};

struct Kinematics {
  robot::Frame l_sole, r_sole, chest, l_elbow, r_elbow;
  Eigen::Matrix3d chest_zero;  // the chest's orientation at the zero posture, upright base
  Eigen::Vector2d sole_half;
};

// The height of the sole's lowest corner: a foot rolling heel to toe still touches (its centre rises).
double lowestCorner(const Eigen::Isometry3d& sole, const Eigen::Vector2d& half) {
  double z = 1e300;
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0}) z = std::min(z, (sole * Eigen::Vector3d(sx * half.x(), sy * half.y(), 0)).z());
  return z;
}

Kinematics kinematics(robot::RobotModel& model) {
  Kinematics k{model.frame("l_sole"), model.frame("r_sole"), model.frame("chest"), model.frame("l_forearm"),
               model.frame("r_forearm"), Eigen::Matrix3d::Identity(), model.soleHalfSize()};
  model.setState(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), robot::JointVector::Zero());
  k.chest_zero = model.framePose(k.chest).linear();
  return k;
}

Frame frameOf(robot::RobotModel& model, const Kinematics& k, const mocap::RobotMotion& m, int i) {
  model.setState(m.base_position[i], m.base_orientation[i], m.joints[i]);
  Frame f;
  for (int side = 0; side < 2; ++side) f.sole_z[side] = lowestCorner(model.framePose(side == 0 ? k.l_sole : k.r_sole), k.sole_half);
  f.base = m.base_position[i].head<2>();
  const Eigen::Matrix3d heading = math::rotZ(-math::yawOf(m.base_orientation[i].toRotationMatrix()));
  const Eigen::Vector3d up = heading * model.framePose(k.chest).linear() * k.chest_zero.transpose() * Eigen::Vector3d::UnitZ();
  f.chest_pitch = std::atan2(up.x(), up.z());
  f.chest_roll = std::atan2(up.y(), up.z());
  for (int side = 0; side < 2; ++side) {
    const auto& elbow = side == 0 ? k.l_elbow : k.r_elbow;
    f.elbow_x[side] = (heading * (model.framePose(elbow).translation() - m.base_position[i])).x();
  }
  return f;
}

// The support foot per frame (0 left, 1 right): the lower sole, by its lowest corner; it changes only when the
// other sole is lower by `p.support_switch` m, i.e. when the support foot lifts off (a shuffling swing foot skims
// the ground, but never below the foot that holds the robot). And whether both soles touch (double support).
struct Support {
  std::vector<int> foot;
  std::vector<bool> both;
};

Support support(const std::vector<Frame>& frames, const GaitParams& p) {
  std::vector<double> low;
  for (const auto& f : frames) low.push_back(std::min(f.sole_z[0], f.sole_z[1]));
  std::nth_element(low.begin(), low.begin() + static_cast<long>(low.size() / 2), low.end());
  const double ground = low[low.size() / 2];  // the support foot's usual height (retargeted feet penetrate at times)
  Support s;
  int foot = frames.front().sole_z[0] <= frames.front().sole_z[1] ? 0 : 1;
  for (const auto& f : frames) {
    if (f.sole_z[1 - foot] < f.sole_z[foot] - p.support_switch) foot = 1 - foot;
    s.foot.push_back(foot);
    s.both.push_back(std::max(f.sole_z[0], f.sole_z[1]) - ground < p.contact_height);
  }
  return s;
}

// A support shorter than `min_frames` is not a step (the two feet trading places in double support): it is
// given to the foot before it.
void mergeShortSupports(std::vector<int>& foot, int min_frames) {
  for (size_t a = 0; a < foot.size();) {
    size_t b = a;
    while (b < foot.size() && foot[b] == foot[a]) ++b;
    if (a > 0 && b - a < static_cast<size_t>(min_frames)) std::fill(foot.begin() + static_cast<long>(a), foot.begin() + static_cast<long>(b), foot[a - 1]);
    a = b;
  }
}

// The frames at which the left foot becomes the support foot.
std::vector<int> leftSupportStarts(const std::vector<int>& foot) {
  std::vector<int> t;
  for (size_t i = 1; i < foot.size(); ++i)
    if (foot[i] == 0 && foot[i - 1] == 1) t.push_back(static_cast<int>(i));
  return t;
}

struct Range {
  double lo = 1e300, hi = -1e300, sum = 0;
  int n = 0;
  void add(double v) { lo = std::min(lo, v), hi = std::max(hi, v), sum += v, ++n; }
  double mean() const { return sum / n; }
  double amplitude() const { return hi - lo; }
};

}  // namespace

const std::vector<std::string>& gaitFeatureNames() {
  static const std::vector<std::string> names = {
      "cadence_spm",        "stride_m",           "double_support",     "torso_pitch_mean", "torso_pitch_amp",
      "torso_roll_amp",     "torso_yaw_amp",      "shoulder_pitch_mean", "shoulder_pitch_amp",
      "shoulder_roll_mean", "shoulder_roll_amp",  "shoulder_yaw_mean",  "shoulder_yaw_amp", "elbow_mean",
      "elbow_amp",          "chest_pitch_mean",   "chest_roll_amp",     "arm_swing_m",      "neck_pitch_mean"};
  return names;
}

std::vector<GaitCycle> gaitCycles(robot::RobotModel& model, const mocap::RobotMotion& m, const GaitScale& scale,
                                  const GaitParams& p) {
  if (m.size() < 2) return {};
  const Kinematics k = kinematics(model);
  const mocap::Mirror mirror(model);
  std::vector<Frame> frames;
  for (int i = 0; i < m.size(); ++i) frames.push_back(frameOf(model, k, m, i));
  Support sup = support(frames, p);
  mergeShortSupports(sup.foot, static_cast<int>(std::lround(p.min_support * scale.time * m.rate)));
  const auto left = leftSupportStarts(sup.foot);
  const auto joint = [&](const char* name) { return model.jointIndex(name); };
  const int torso_pitch = joint("torso_pitch"), torso_roll = joint("torso_roll"), torso_yaw = joint("torso_yaw");
  const int neck_pitch = joint("neck_pitch");
  const std::array<int, 4> arm = {joint("l_shoulder_pitch"), joint("l_shoulder_roll"), joint("l_shoulder_yaw"),
                                  joint("l_elbow")};
  std::vector<GaitCycle> cycles;
  for (size_t c = 0; c + 1 < left.size(); ++c) {
    const int a = left[c], b = left[c + 1];
    const double duration = (b - a) / m.rate, human = duration / scale.time;
    if (human < p.min_cycle || human > p.max_cycle) continue;
    Range tp, tr, ty, np, cp, cr;
    std::array<std::array<Range, 2>, 4> arms;
    std::array<Range, 2> elbow_x;
    int both = 0;
    for (int i = a; i < b; ++i) {
      const auto& s = m.joints[i];
      tp.add(s[torso_pitch]), tr.add(s[torso_roll]), ty.add(s[torso_yaw]), np.add(s[neck_pitch]);
      for (size_t j = 0; j < arm.size(); ++j) {
        const int r = mirror.partner(arm[j]);
        arms[j][0].add(s[arm[j]]), arms[j][1].add(mirror.sign(r) * s[r]);  // the right arm as a left one
      }
      cp.add(frames[i].chest_pitch), cr.add(frames[i].chest_roll);
      for (int side = 0; side < 2; ++side) elbow_x[side].add(frames[i].elbow_x[side]);
      both += sup.both[static_cast<size_t>(i)];
    }
    Eigen::VectorXd f(kFeatures);
    f[kCadence] = 120.0 / human;
    f[kStride] = (frames[b].base - frames[a].base).norm() / scale.spatial;
    f[kDoubleSupport] = static_cast<double>(both) / (b - a);
    f[kTorsoPitchMean] = tp.mean(), f[kTorsoPitchAmp] = tp.amplitude();
    f[kTorsoRollAmp] = tr.amplitude(), f[kTorsoYawAmp] = ty.amplitude();
    for (size_t j = 0; j < arm.size(); ++j) {
      f[kShoulderPitchMean + 2 * static_cast<int>(j)] = 0.5 * (arms[j][0].mean() + arms[j][1].mean());
      f[kShoulderPitchAmp + 2 * static_cast<int>(j)] = 0.5 * (arms[j][0].amplitude() + arms[j][1].amplitude());
    }
    f[kChestPitchMean] = cp.mean(), f[kChestRollAmp] = cr.amplitude();
    f[kArmSwing] = 0.5 * (elbow_x[0].amplitude() + elbow_x[1].amplitude());
    f[kNeckPitchMean] = np.mean();
    cycles.push_back({a / m.rate, duration, f});
  }
  return cycles;
}

Eigen::MatrixXd phaseProfile(const mocap::RobotMotion& m, const std::vector<GaitCycle>& cycles,
                             const std::vector<int>& joints, int bins) {
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(bins, static_cast<long>(joints.size()));
  Eigen::VectorXd count = Eigen::VectorXd::Zero(bins);
  for (const auto& c : cycles) {
    const int a = static_cast<int>(std::lround(c.start * m.rate)), n = static_cast<int>(std::lround(c.duration * m.rate));
    for (int i = 0; i < n && a + i < m.size(); ++i) {
      const int bin = std::min(bins - 1, i * bins / n);
      for (size_t j = 0; j < joints.size(); ++j) sum(bin, static_cast<long>(j)) += m.joints[static_cast<size_t>(a + i)][joints[j]];
      count[bin] += 1;
    }
  }
  for (int b = 0; b < bins; ++b)
    if (count[b] > 0) sum.row(b) /= count[b];
  return sum;
}

}  // namespace stylewalk::style
