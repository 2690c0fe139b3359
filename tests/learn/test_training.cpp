#include <gtest/gtest.h>

#include <filesystem>

#include "stylewalk/generation/Mann.hpp"
#include "stylewalk/learn/Training.hpp"
#include "SyntheticDataset.hpp"

namespace io = stylewalk::io;
namespace learn = stylewalk::learn;

namespace {

using stylewalk::testing::syntheticDataset;

learn::TrainParams small() {
  learn::TrainParams p;
  p.experts = 2;
  p.gating_hidden = 8;
  p.expert_hidden = 48;
  p.batch_size = 16;
  p.learning_rate = 3e-3;
  p.threads = 1;
  return p;
}

std::filesystem::path freshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace

TEST(Training, CosineWarmRestartsFollowThePeriods) {
  EXPECT_DOUBLE_EQ(learn::cosineWarmRestart(0, 10, 2).eta, 1.0);
  EXPECT_NEAR(learn::cosineWarmRestart(5, 10, 2).eta, 0.5, 1e-12);
  EXPECT_NEAR(learn::cosineWarmRestart(9.999, 10, 2).eta, 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(learn::cosineWarmRestart(10, 10, 2).eta, 1.0);  // restart
  EXPECT_EQ(learn::cosineWarmRestart(10, 10, 2).period, 20);
  EXPECT_NEAR(learn::cosineWarmRestart(20, 10, 2).eta, 0.5, 1e-12);
  EXPECT_EQ(learn::cosineWarmRestart(30, 10, 2).period, 40);
  EXPECT_EQ(learn::cosineWarmRestart(25, 10, 1).period, 10);
}

TEST(Training, OverfitsATinySubsetToNearZeroLoss) {
  auto d = syntheticDataset(32);
  for (auto& c : d.clips) c.validation = false;
  d.computeNormalisation();
  auto p = small();
  p.dropout = 0;
  p.batch_size = 32;
  p.epochs = 400;
  p.restart_period = p.epochs;  // one cosine decay, no restart
  const auto r = learn::train(d, p);
  ASSERT_EQ(r.history.size(), 400u);
  EXPECT_GT(r.history.front().train_loss, 0.3);
  EXPECT_LT(r.history.back().train_loss, 1e-3);
  EXPECT_TRUE(std::isnan(r.history.back().validation_loss));
  // the exported network reproduces the training targets in dataset units
  stylewalk::generation::Mann mann(r.weights);
  double worst = 0;
  for (int i = 0; i < d.samples(); ++i) {
    const Eigen::VectorXf x = d.X.row(i).transpose();
    worst = std::max(worst, double((mann.predict(x) - d.Y.row(i).transpose()).cwiseAbs().maxCoeff()));
  }
  EXPECT_LT(worst, 0.2 * d.y_std.maxCoeff()) << "final loss " << r.history.back().train_loss;
}

TEST(Training, ValidationLossDecreasesOnALearnableTask) {
  const auto d = syntheticDataset(1600);
  auto p = small();
  p.epochs = 12;
  p.restart_period = 4;
  p.dropout = 0;  // dropout in front of the first layer hides some of only 6 inputs: an irreducible loss
  p.shuffle = true;
  const auto r = learn::train(d, p);
  ASSERT_EQ(r.history.size(), 12u);
  EXPECT_LT(r.history.back().validation_loss, 0.5 * r.history.front().validation_loss);
  EXPECT_LT(r.history.back().train_loss, r.history.front().train_loss);
  EXPECT_GT(r.history.back().samples_per_s, 0.0);
}

TEST(Training, ResumeFromACheckpointContinuesIdentically) {
  const auto d = syntheticDataset(400);
  auto p = small();
  p.epochs = 6;
  p.restart_period = 2;
  p.checkpoint_every = 3;
  p.shuffle = true;  // with dropout: the data order and the dropout masks must both continue
  const auto straight_dir = freshDir("stylewalk_resume_a"), split_dir = freshDir("stylewalk_resume_b");
  const auto straight = learn::train(d, p, {.checkpoint_dir = straight_dir});
  EXPECT_TRUE(std::filesystem::exists(straight_dir / "epoch_0003.pt"));
  EXPECT_TRUE(std::filesystem::exists(straight_dir / "epoch_0006.pt"));
  auto first = p;
  first.epochs = 3;
  learn::train(d, first, {.checkpoint_dir = split_dir});
  const auto resumed = learn::train(d, p, {.checkpoint_dir = split_dir, .resume = split_dir / "last.pt"});
  ASSERT_EQ(resumed.history.size(), 6u);
  for (size_t e = 0; e < 6; ++e) {
    EXPECT_EQ(resumed.history[e].train_loss, straight.history[e].train_loss) << "epoch " << e + 1;
    EXPECT_EQ(resumed.history[e].validation_loss, straight.history[e].validation_loss) << "epoch " << e + 1;
  }
  for (int l = 0; l < 3; ++l) EXPECT_EQ(resumed.weights.expert[l].w, straight.weights.expert[l].w);
}

TEST(Training, ACheckpointOfAnotherNetworkIsRejected) {
  const auto d = syntheticDataset(120);
  auto p = small();
  p.epochs = 1;
  const auto dir = freshDir("stylewalk_resume_bad");
  learn::train(d, p, {.checkpoint_dir = dir});
  auto other = p;
  other.expert_hidden = 16;
  EXPECT_THROW(learn::train(d, other, {.resume = dir / "last.pt"}), io::InputError);
  EXPECT_THROW(learn::train(d, p, {.resume = dir / "missing.pt"}), io::InputError);
}

TEST(Training, ParamsAreValidated) {
  auto p = small();
  p.dropout = 1.0;
  EXPECT_THROW(p.validate(), io::InputError);
  io::Config c = io::Config::fromString("[learn]\nbatch_size = 0\n");
  EXPECT_THROW(learn::TrainParams::fromConfig(c), io::InputError);
}
