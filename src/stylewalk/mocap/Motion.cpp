#include "stylewalk/mocap/Motion.hpp"

#include <algorithm>
#include <string>

#include "stylewalk/io/Config.hpp"
#include "stylewalk/io/TickLog.hpp"

namespace stylewalk::mocap {

namespace {

const Eigen::Matrix3d kReflect = Eigen::Vector3d(1, -1, 1).asDiagonal();  // y -> -y

std::string partnerName(std::string_view n) {
  std::string s(n);
  if (s.rfind("l_", 0) == 0) s[0] = 'r';
  else if (s.rfind("r_", 0) == 0) s[0] = 'l';
  return s;
}

// World axis of every joint at the zero posture: the angular Jacobian column on a link below it.
std::array<Eigen::Vector3d, robot::kJoints> jointAxes(robot::RobotModel& model) {
  model.setState(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), robot::JointVector::Zero());
  std::array<Eigen::Vector3d, robot::kJoints> axis;
  axis.fill(Eigen::Vector3d::Zero());
  robot::Jacobian J;
  for (const char* link : {"l_foot", "r_foot", "head", "l_forearm", "r_forearm"}) {
    model.frameJacobian(model.frame(link), J);
    for (int j = 0; j < robot::kJoints; ++j)
      if (J.col(6 + j).tail<3>().norm() > 0.5) axis[j] = J.col(6 + j).tail<3>();
  }
  return axis;
}

}  // namespace

// A reflection M maps a rotation about a by q to one about -M a by q; the partner's axis is +-(-M a).
Mirror::Mirror(robot::RobotModel& model) {
  const auto axis = jointAxes(model);
  for (int j = 0; j < robot::kJoints; ++j) {
    partner_[j] = model.jointIndex(partnerName(robot::kJointNames[j]));
    const double c = axis[partner_[j]].dot(-(kReflect * axis[j]));
    if (std::abs(std::abs(c) - 1.0) > 1e-6)
      throw std::logic_error("mirror: joint " + std::string(robot::kJointNames[j]) + " has no mirrored partner axis");
    sign_[j] = c > 0 ? 1.0 : -1.0;
  }
}

robot::JointVector Mirror::joints(const robot::JointVector& s) const {
  robot::JointVector r;
  for (int j = 0; j < robot::kJoints; ++j) r[partner_[j]] = sign_[j] * s[j];
  return r;
}

RobotMotion Mirror::operator()(const RobotMotion& m) const {
  RobotMotion r = m;
  for (int k = 0; k < m.size(); ++k) {
    r.base_position[k] = kReflect * m.base_position[k];
    r.base_orientation[k] = Eigen::Quaterniond(kReflect * m.base_orientation[k].toRotationMatrix() * kReflect);
    r.joints[k] = joints(m.joints[k]);
    r.contact[k] = (m.contact[k] + 4) % 8 ^ 2;  // the partner foot's corner on the mirrored side
  }
  return r;
}

RobotMotion timeReversed(const RobotMotion& m) {
  RobotMotion r = m;
  std::reverse(r.base_position.begin(), r.base_position.end());
  std::reverse(r.base_orientation.begin(), r.base_orientation.end());
  std::reverse(r.joints.begin(), r.joints.end());
  std::reverse(r.contact.begin(), r.contact.end());
  return r;
}

void writeMotionLog(const std::filesystem::path& file, const RobotMotion& m) {
  std::vector<std::string> cols = {"t", "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz"};
  for (auto n : robot::kJointNames) cols.push_back("s_" + std::string(n));
  io::TickLog log(file, cols);
  std::vector<double> row(cols.size());
  for (int k = 0; k < m.size(); ++k) {
    const auto& p = m.base_position[k];
    const auto& q = m.base_orientation[k];
    row[0] = k / m.rate;
    row[1] = p.x(), row[2] = p.y(), row[3] = p.z();
    row[4] = q.w(), row[5] = q.x(), row[6] = q.y(), row[7] = q.z();
    for (int j = 0; j < robot::kJoints; ++j) row[8 + j] = m.joints[k][j];
    log.row(row);
  }
  log.commit();
}

RobotMotion readMotionLog(const std::filesystem::path& file, double rate, double start, const std::string& joints) {
  std::vector<std::string> cols = {"t", "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz"};
  for (auto n : robot::kJointNames) cols.push_back(joints + std::string(n));
  const auto header = io::logColumns(file);
  const bool has_fallen = std::find(header.begin(), header.end(), "fallen") != header.end();
  if (has_fallen) cols.push_back("fallen");
  const io::LogTable log = io::readLog(file, cols, 1.0 / rate - 1e-9);  // streamed: a long log stays small
  std::vector<int> at;  // the file's column order may differ from ours
  for (const auto& c : cols) at.push_back(log.column(c));
  RobotMotion m;
  m.rate = rate;
  for (const auto& row : log.rows) {
    const auto v = [&](int i) { return row[at[i]]; };
    if (has_fallen && v(8 + robot::kJoints) > 0.5) break;
    if (v(0) + 1e-9 < start) continue;
    m.base_position.emplace_back(v(1), v(2), v(3));
    m.base_orientation.push_back(Eigen::Quaterniond(v(4), v(5), v(6), v(7)).normalized());
    robot::JointVector s;
    for (int j = 0; j < robot::kJoints; ++j) s[j] = v(8 + j);
    m.joints.push_back(s);
  }
  if (m.size() < 2) throw io::InputError(file.string() + ": fewer than two rows from t = " + std::to_string(start) + " s");
  return m;
}

}  // namespace stylewalk::mocap
