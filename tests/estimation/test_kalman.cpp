// JointKalmanFilter against a textbook Kalman filter, its noise reduction against finite differences, and its
// configuration.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include "stylewalk/estimation/JointKalmanFilter.hpp"

namespace est = stylewalk::estimation;

namespace {

constexpr double kDt = 0.001;
constexpr double kPi = 3.14159265358979323846;

// A joint trajectory with its exact velocity, and quantised noisy encoder readings of it.
struct Synthetic {
  std::vector<double> s, ds, y;
};

Synthetic synthetic(int n, double noise_std, double resolution, unsigned seed) {
  Synthetic d;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0, noise_std);
  for (int k = 0; k < n; ++k) {
    const double t = k * kDt, w1 = 2 * kPi * 0.8, w2 = 2 * kPi * 2.1;
    d.s.push_back(0.3 * std::sin(w1 * t) + 0.1 * std::sin(w2 * t + 1));
    d.ds.push_back(0.3 * w1 * std::cos(w1 * t) + 0.1 * w2 * std::cos(w2 * t + 1));
    const double q = d.s.back() + normal(rng);
    d.y.push_back(resolution > 0 ? resolution * std::round(q / resolution) : q);
  }
  return d;
}

// The textbook filter: general H, Joseph-form covariance update, no steady-state shortcut.
struct TextbookKf {
  Eigen::Matrix3d F, Q, P;
  Eigen::RowVector3d H{1, 0, 0};
  Eigen::Vector3d x;
  double R;
  TextbookKf(const est::KalmanParams& p, double dt, double s0) : R(p.r) {
    F << 1, dt, 0, 0, 1, dt, 0, 0, 1;
    Q = Eigen::Vector3d(p.q_pos, p.q_vel, p.q_acc).asDiagonal();
    P = p.lambda * Eigen::Matrix3d::Identity();
    x << s0, 0, 0;
  }
  void update(double y) {
    x = F * x;
    P = F * P * F.transpose() + Q;
    const double S = (H * P * H.transpose())(0, 0) + R;
    const Eigen::Vector3d K = P * H.transpose() / S;
    x += K * (y - (H * x)(0, 0));
    const Eigen::Matrix3d A = Eigen::Matrix3d::Identity() - K * H;
    P = A * P * A.transpose() + K * R * K.transpose();
  }
};

double rms(const std::vector<double>& e) {
  double s = 0;
  for (double v : e) s += v * v;
  return std::sqrt(s / e.size());
}

est::KalmanParams walkingParams() {
  est::KalmanParams p;
  p.lambda = 1e-2;
  p.q_pos = 0;
  p.q_vel = 0;
  p.q_acc = 4e-2;  // (jerk T)², jerk ~ 200 rad/s³
  p.r = 3.835e-4 * 3.835e-4 / 12 + 1e-8;  // quantisation + white noise
  return p;
}

}  // namespace

TEST(JointKalmanFilter, MatchesTextbookFilter) {
  const auto d = synthetic(6000, 1e-4, 3.835e-4, 3);
  for (const est::KalmanParams& p : {walkingParams(), est::KalmanParams{}, est::KalmanParams{10, 1e-6, 1e-3, 10, 1e-5}}) {
    est::JointKalmanFilter kf(p, kDt);
    kf.reset(d.y[0]);
    TextbookKf ref(p, kDt, d.y[0]);
    double max_pos = 0, max_vel = 0, max_acc = 0;
    for (size_t k = 1; k < d.y.size(); ++k) {
      kf.update(d.y[k]);
      ref.update(d.y[k]);
      max_pos = std::max(max_pos, std::abs(kf.position() - ref.x[0]));
      max_vel = std::max(max_vel, std::abs(kf.velocity() - ref.x[1]));
      max_acc = std::max(max_acc, std::abs(kf.acceleration() - ref.x[2]));
    }
    EXPECT_TRUE(kf.steadyState());  // the shortcut was taken, and changed nothing below
    EXPECT_LT(max_pos, 1e-10);
    EXPECT_LT(max_vel, 1e-8);
    EXPECT_LT(max_acc, 1e-6 * std::max(1.0, ref.x.cwiseAbs().maxCoeff()));
    EXPECT_LT((kf.covariance() - ref.P).cwiseAbs().maxCoeff(), 1e-9 * ref.P.cwiseAbs().maxCoeff());
  }
}

TEST(JointKalmanFilter, ConvergesToTheTrueStateWithoutNoise) {
  const auto d = synthetic(4000, 0, 0, 1);
  est::KalmanParams p = walkingParams();
  p.r = 1e-12;
  est::JointKalmanFilter kf(p, kDt);
  kf.reset(d.y[0]);
  for (size_t k = 1; k < d.y.size(); ++k) kf.update(d.y[k]);
  EXPECT_NEAR(kf.position(), d.s.back(), 1e-6);
  EXPECT_NEAR(kf.velocity(), d.ds.back(), 2e-3);
}

// On quantised noisy encoders the filter's velocity is closer to the truth than the best windowed finite
// difference (windows 1-20 ms).
TEST(JointKalmanFilter, BeatsFiniteDifferencesOnNoisyEncoders) {
  const auto d = synthetic(20000, 1e-4, 3.835e-4, 7);
  const int skip = 500;  // the filter's start-up
  est::JointKalmanFilter kf(walkingParams(), kDt);
  kf.reset(d.y[0]);
  std::vector<double> kf_err;
  for (size_t k = 1; k < d.y.size(); ++k) {
    kf.update(d.y[k]);
    if (static_cast<int>(k) >= skip) kf_err.push_back(kf.velocity() - d.ds[k]);
  }
  double best_fd = 1e9;
  int best_window = 0;
  for (int w : {1, 2, 5, 10, 20}) {
    std::vector<double> e;
    for (size_t k = skip; k < d.y.size(); ++k) e.push_back((d.y[k] - d.y[k - w]) / (w * kDt) - d.ds[k]);
    if (rms(e) < best_fd) best_fd = rms(e), best_window = w;
  }
  const double ratio = rms(kf_err) / best_fd;
  std::printf("velocity RMSE: KF %.4g rad/s, best finite difference (%d ms) %.4g rad/s, ratio %.3f\n", rms(kf_err),
              best_window, best_fd, ratio);
  EXPECT_LT(ratio, 0.7);
}

TEST(JointKalmanParams, DefaultsAndPerJointOverrides) {
  auto c = stylewalk::io::Config::fromString(R"(
[estimation.kalman]
tuning = ""
r = 2e-8
q_acc = 0.5
[estimation.kalman.joints.l_knee]
lambda = 3.0
q_vel = 0.0
)");
  const auto p = est::JointKalmanParams::fromConfig(c);
  c.rejectUnknown();
  EXPECT_EQ(p.joints[0].r, 2e-8);
  EXPECT_EQ(p.joints[0].q_acc, 0.5);
  EXPECT_EQ(p.joints[0].lambda, est::KalmanParams{}.lambda);
  EXPECT_EQ(p.joints[3].lambda, 3.0);   // l_knee
  EXPECT_EQ(p.joints[3].q_vel, 0.0);
  EXPECT_EQ(p.joints[3].r, 2e-8);       // the table's default
  // toToml reads back to the same values
  auto back = stylewalk::io::Config::fromString("estimation.kalman.tuning = \"\"\n" + p.toToml());
  const auto q = est::JointKalmanParams::fromConfig(back);
  back.rejectUnknown();
  for (int i = 0; i < stylewalk::robot::kJoints; ++i) {
    EXPECT_NEAR(q.joints[i].asVector()[4] / p.joints[i].asVector()[4], 1.0, 1e-6);
    EXPECT_NEAR(q.joints[i].lambda, p.joints[i].lambda, 1e-6 * p.joints[i].lambda);
  }
}

TEST(JointKalmanParams, TheShippedTuningUnderTheConfigsOwnTables) {
  // without a config: the shipped GA tuning (config/kalman.toml), one table per joint
  stylewalk::io::Config none;
  const auto shipped = est::JointKalmanParams::fromConfig(none);
  auto file = stylewalk::io::Config::fromFile(est::JointKalmanParams::shippedTuningPath());
  for (int i = 0; i < stylewalk::robot::kJoints; ++i) {
    const std::string t = "estimation.kalman.joints." + std::string(stylewalk::robot::kJointNames[i]) + ".";
    EXPECT_EQ(shipped.joints[i].r, file.number(t + "r", -1, -1, 1)) << i;
    EXPECT_EQ(shipped.joints[i].q_acc, file.number(t + "q_acc", -1, -1, 1e12)) << i;
    EXPECT_NE(shipped.joints[i].asVector(), est::KalmanParams{}.asVector()) << "joint " << i << " not tuned";
  }
  // a config's per-joint table overrides it; another tuning file replaces it; a missing one is an error
  auto c = stylewalk::io::Config::fromString("[estimation.kalman.joints.l_knee]\nr = 3e-9\n");
  const auto p = est::JointKalmanParams::fromConfig(c);
  EXPECT_EQ(p.joints[3].r, 3e-9);
  EXPECT_EQ(p.joints[3].lambda, shipped.joints[3].lambda);
  EXPECT_EQ(p.joints[4].asVector(), shipped.joints[4].asVector());
  const auto dir = std::filesystem::temp_directory_path() / "stylewalk_test_kalman_tuning";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "mine.toml") << "[estimation.kalman.joints.neck_yaw]\nq_vel = 1e-3\n";
  auto other = stylewalk::io::Config::fromString("[estimation.kalman]\ntuning = \"" + (dir / "mine.toml").string() +
                                                 "\"\nq_acc = 7.0\n");
  const auto q = est::JointKalmanParams::fromConfig(other);
  other.rejectUnknown();
  EXPECT_EQ(q.joints[17].q_vel, 1e-3);  // neck_yaw
  EXPECT_EQ(q.joints[17].q_acc, 7.0);
  EXPECT_EQ(q.joints[0].q_acc, 7.0);
  auto missing = stylewalk::io::Config::fromString("estimation.kalman.tuning = \"/nonexistent/kalman.toml\"\n");
  EXPECT_THROW(est::JointKalmanParams::fromConfig(missing), stylewalk::io::InputError);
  std::ofstream(dir / "typo.toml") << "[estimation.kalman.joints.neck_yaw]\nq_vell = 1e-3\n";
  auto typo = stylewalk::io::Config::fromString("estimation.kalman.tuning = \"" + (dir / "typo.toml").string() + "\"\n");
  EXPECT_THROW(est::JointKalmanParams::fromConfig(typo), stylewalk::io::InputError);
  std::filesystem::remove_all(dir);
}

namespace {
// `f` throws an InputError whose message names `key`.
template <typename F>
void expectInputErrorNaming(F&& f, const std::string& key, const char* what_was_accepted) {
  try {
    f();
    ADD_FAILURE() << what_was_accepted << " accepted";
  } catch (const stylewalk::io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(JointKalmanParams, BadKeysAndValuesAreNamed) {
  auto unknown = stylewalk::io::Config::fromString("[estimation.kalman.joints.l_kne]\nr = 1e-6\n");
  est::JointKalmanParams::fromConfig(unknown);
  expectInputErrorNaming([&] { unknown.rejectUnknown(); }, "estimation.kalman.joints.l_kne.r", "unknown joint");
  auto zero_r = stylewalk::io::Config::fromString("[estimation.kalman.joints.neck_yaw]\nr = 0.0\n");
  expectInputErrorNaming([&] { est::JointKalmanParams::fromConfig(zero_r); }, "estimation.kalman.joints.neck_yaw.r",
                         "r = 0");
}

TEST(JointKalmanParams, TheTuningsGaHistoryIsFoundBesideIt) {
  namespace fs = std::filesystem;
  // the shipped tuning: its history is shipped too
  stylewalk::io::Config none;
  const auto shipped = est::JointKalmanParams::fromConfig(none);
  EXPECT_TRUE(fs::equivalent(shipped.tuning, est::JointKalmanParams::shippedTuningPath()));
  ASSERT_FALSE(shipped.tuning_history.empty());
  EXPECT_TRUE(fs::equivalent(shipped.tuning_history, est::JointKalmanParams::shippedHistoryPath()));
  // another tuning file: tune-kf's history.csv beside it, if there is one
  const auto dir = fs::temp_directory_path() / "stylewalk_test_kalman_history";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "kalman.toml") << "[estimation.kalman.joints.neck_yaw]\nq_vel = 1e-3\n";
  const std::string tuning = "estimation.kalman.tuning = \"" + (dir / "kalman.toml").string() + "\"\n";
  auto without = stylewalk::io::Config::fromString(tuning);
  EXPECT_TRUE(est::JointKalmanParams::fromConfig(without).tuning_history.empty());
  std::ofstream(dir / "history.csv") << "generation,neck_yaw\n0,-1.0\n1,-0.9\n";
  auto with = stylewalk::io::Config::fromString(tuning);
  EXPECT_EQ(est::JointKalmanParams::fromConfig(with).tuning_history, dir / "history.csv");
  // a config with its own joint tables (tune-kf's kalman.toml as --config): the history beside the config
  auto own = stylewalk::io::Config::fromFile(dir / "kalman.toml");
  EXPECT_EQ(est::JointKalmanParams::fromConfig(own).tuning_history, dir / "history.csv");
  // no tuning: no history; a given history that is missing is an error naming the key
  auto off = stylewalk::io::Config::fromString("estimation.kalman.tuning = \"\"\n");
  const auto untuned = est::JointKalmanParams::fromConfig(off);
  EXPECT_TRUE(untuned.tuning.empty());
  EXPECT_TRUE(untuned.tuning_history.empty());
  auto missing = stylewalk::io::Config::fromString("estimation.kalman.tuning_history = \"/nonexistent/h.csv\"\n");
  expectInputErrorNaming([&] { est::JointKalmanParams::fromConfig(missing); }, "estimation.kalman.tuning_history",
                         "missing history");
  fs::remove_all(dir);
}
