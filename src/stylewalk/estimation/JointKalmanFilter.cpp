#include "stylewalk/estimation/JointKalmanFilter.hpp"

#include <cmath>
#include <sstream>

namespace stylewalk::estimation {

void KalmanParams::validate() const {
  if (!(lambda > 0 && r > 0 && q_pos >= 0 && q_vel >= 0 && q_acc >= 0) || !asVector().allFinite()) {
    throw io::InputError("Kalman parameters need lambda > 0, r > 0 and q_pos, q_vel, q_acc >= 0");
  }
}

Eigen::Matrix<double, KalmanParams::kSize, 1> KalmanParams::asVector() const {
  return (Eigen::Matrix<double, kSize, 1>() << lambda, q_pos, q_vel, q_acc, r).finished();
}

KalmanParams KalmanParams::fromVector(const Eigen::Matrix<double, kSize, 1>& xi) {
  return {xi[0], xi[1], xi[2], xi[3], xi[4]};
}

namespace {
constexpr const char* kKeys[KalmanParams::kSize] = {"lambda", "q_pos", "q_vel", "q_acc", "r"};

KalmanParams readParams(io::ConfigGroup table, const KalmanParams& def) {
  Eigen::Matrix<double, KalmanParams::kSize, 1> xi = def.asVector();
  for (int k = 0; k < KalmanParams::kSize; ++k) {
    // λ and R must be positive (1e-300 stands for "> 0" in the config's closed range)
    const double lo = (k == 0 || k == 4) ? 1e-300 : 0.0;
    xi[k] = table.number(kKeys[k], xi[k], lo, 1e12);
  }
  return KalmanParams::fromVector(xi);
}
}  // namespace

std::filesystem::path JointKalmanParams::shippedTuningPath() {
  return std::filesystem::path(STYLEWALK_ROOT) / "config" / "kalman.toml";
}

std::filesystem::path JointKalmanParams::shippedHistoryPath() {
  return std::filesystem::path(STYLEWALK_ROOT) / "config" / "kalman_history.csv";
}

JointKalmanParams JointKalmanParams::fromConfig(io::Config& c) {
  io::ConfigGroup g = c.group("estimation.kalman");
  const std::string key = g.full("tuning");
  const std::filesystem::path tuning = g.path("tuning", shippedTuningPath());  // "": none
  JointKalmanParams p;
  const KalmanParams defaults = readParams(g, KalmanParams{});
  p.joints.fill(defaults);
  if (!tuning.empty()) {
    if (!std::filesystem::is_regular_file(tuning)) {
      throw io::InputError("config " + c.origin() + ": key '" + key + "': no such file " + tuning.string());
    }
    io::Config t = io::Config::fromFile(tuning);  // only per-joint tables, e.g. what tune-kf writes
    for (int i = 0; i < robot::kJoints; ++i) {
      p.joints[i] = readParams(t.group(g.full("joints." + std::string(robot::kJointNames[i]))), p.joints[i]);
    }
    t.rejectUnknown();
  }
  p.tuning = tuning;
  // the history: given, or beside the tuning file as tune-kf writes them (the shipped one has its own name)
  const std::string history_key = g.full("tuning_history");
  if (!g.string("tuning_history", "").empty()) {
    p.tuning_history = g.path("tuning_history", {});
    if (!std::filesystem::is_regular_file(p.tuning_history)) {
      throw io::InputError("config " + c.origin() + ": key '" + history_key + "': no such file " +
                           p.tuning_history.string());
    }
  } else if (g.contains("joints")) {
    // the config's own tables win over the tuning file: their history is the one beside the config (tune-kf's
    // output folder passed as --config OUT/kalman.toml), if any
    const auto beside = std::filesystem::path(c.origin()).parent_path() / "history.csv";
    if (std::filesystem::is_regular_file(beside)) p.tuning_history = beside;
  } else if (!tuning.empty()) {
    const bool shipped = std::filesystem::exists(shippedTuningPath()) && std::filesystem::equivalent(tuning, shippedTuningPath());
    const auto beside = shipped ? shippedHistoryPath() : tuning.parent_path() / "history.csv";
    if (std::filesystem::is_regular_file(beside)) p.tuning_history = beside;
  }
  for (int i = 0; i < robot::kJoints; ++i) {
    p.joints[i] = readParams(g.group("joints." + std::string(robot::kJointNames[i])), p.joints[i]);
  }
  return p;
}

std::string JointKalmanParams::toToml() const {
  std::ostringstream os;
  os.precision(6);
  os << std::scientific;
  for (int i = 0; i < robot::kJoints; ++i) {
    os << "[estimation.kalman.joints." << robot::kJointNames[i] << "]\n";
    const auto xi = joints[i].asVector();
    for (int k = 0; k < KalmanParams::kSize; ++k) os << kKeys[k] << " = " << xi[k] << "\n";
    os << "\n";
  }
  return os.str();
}

JointKalmanFilter::JointKalmanFilter(const KalmanParams& p, double dt) : p_(p) {
  p.validate();
  F_ << 1, dt, 0,  //
      0, 1, dt,    //
      0, 0, 1;     // constant-acceleration model (paper, KF system dynamics)
  Q_ = Eigen::Vector3d(p.q_pos, p.q_vel, p.q_acc).asDiagonal();
  reset(0);
}

void JointKalmanFilter::reset(double s0) {
  x_ << s0, 0, 0;
  P_ = p_.lambda * Matrix3::Identity();  // P0 = λ I3
  K_.setZero();
  steady_ = false;
}

void JointKalmanFilter::update(double y) {
  x_ = F_ * x_;
  if (!steady_) P_ = F_ * P_ * F_.transpose() + Q_;
  // y = s + w, so H = e1: the innovation variance is P00 + R and the gain the first column of P over it.
  const double innovation = y - x_[0];
  if (!steady_) {
    const Vector3 k = P_.col(0) / (P_(0, 0) + p_.r);
    steady_ = (k - K_).cwiseAbs().maxCoeff() <= 1e-11 * k.cwiseAbs().maxCoeff();
    K_ = k;
    P_ -= K_ * P_.row(0);  // (I - K H) P
    P_ = 0.5 * (P_ + P_.transpose()).eval();
  }
  x_ += K_ * innovation;
}

JointVelocityEstimator::JointVelocityEstimator(const JointKalmanParams& p, double dt) {
  for (int i = 0; i < robot::kJoints; ++i) filters_[i] = JointKalmanFilter(p.joints[i], dt);
}

void JointVelocityEstimator::reset(const robot::JointVector& s0) {
  for (int i = 0; i < robot::kJoints; ++i) filters_[i].reset(s0[i]);
  ds_.setZero();
}

void JointVelocityEstimator::update(const robot::JointVector& encoders) {
  for (int i = 0; i < robot::kJoints; ++i) {
    filters_[i].update(encoders[i]);
    ds_[i] = filters_[i].velocity();
  }
}

}  // namespace stylewalk::estimation
