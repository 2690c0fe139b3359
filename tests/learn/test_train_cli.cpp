// `stylewalk train` as a user runs it: outputs, resume, bad input (exit 2, nothing written).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "stylewalk/generation/Mann.hpp"
#include "SyntheticDataset.hpp"

namespace fs = std::filesystem;

namespace {

// One folder per test: ctest runs the tests of this file in parallel processes.
fs::path kTmp;

// Runs the binary with `args`; returns the exit status and puts stdout + stderr in `output`.
int train(const std::string& args, std::string& output) {
  const auto log = kTmp / "output.txt";
  const int st = std::system((std::string(STYLEWALK_BINARY) + " train " + args + " > " + log.string() + " 2>&1").c_str());
  std::stringstream s;
  s << std::ifstream(log).rdbuf();
  output = s.str();
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

class TrainCli : public ::testing::Test {
 protected:
  void SetUp() override {
    kTmp = fs::temp_directory_path() / "stylewalk_train_cli" / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(kTmp);
    fs::create_directories(kTmp);
    stylewalk::io::writeDataset(kTmp / "dataset", stylewalk::testing::syntheticDataset(400));
    std::ofstream(kTmp / "small.toml") << "[learn]\nexperts = 2\ngating_hidden = 8\nexpert_hidden = 32\nthreads = 1\n";
  }
  std::string common() const {
    return (kTmp / "dataset").string() + " --config " + (kTmp / "small.toml").string() + " --quiet";
  }
};

nlohmann::json summary(const fs::path& out) { return nlohmann::json::parse(std::ifstream(out / "summary.json")); }

}  // namespace

TEST_F(TrainCli, WritesModelLossCurveCheckpointsAndSummary) {
  std::string output;
  const auto out = kTmp / "run";
  ASSERT_EQ(train(common() + " --epochs 3 --out " + out.string(), output), 0) << output;
  const auto s = summary(out);
  EXPECT_EQ(s["command"], "train");
  ASSERT_EQ(s["epochs"].size(), 3u);
  EXPECT_GT(s["samples_per_s"].get<double>(), 0.0);
  EXPECT_GT(s["seconds_per_epoch"].get<double>(), 0.0);
  EXPECT_EQ(s["validation_samples"], 80);
  EXPECT_TRUE(s["final_validation_loss"].is_number());
  EXPECT_TRUE(fs::exists(out / "loss.png"));
  EXPECT_TRUE(fs::exists(out / "checkpoints" / "last.pt"));
  const auto model = stylewalk::generation::readMann(out / "model.mann");
  EXPECT_EQ(model.inputSize(), 6);
  EXPECT_EQ(model.experts, 2);
  EXPECT_EQ(model.meta["epochs_trained"], 3);

  // resume to 5 epochs: the first 3 are the checkpoint's
  const auto more = kTmp / "resumed";
  ASSERT_EQ(train(common() + " --epochs 5 --resume " + (out / "checkpoints" / "last.pt").string() + " --out " +
                      more.string(), output),
            0)
      << output;
  const auto r = summary(more);
  ASSERT_EQ(r["epochs"].size(), 5u);
  EXPECT_EQ(r["epochs"][2]["train_loss"], s["epochs"][2]["train_loss"]);
}

TEST_F(TrainCli, BadInputExitsTwoAndWritesNothing) {
  std::string output;
  const auto out = kTmp / "bad";
  EXPECT_EQ(train((kTmp / "no_dataset").string() + " --out " + out.string(), output), 2);
  EXPECT_NE(output.find("no_dataset"), std::string::npos) << output;
  std::ofstream(kTmp / "typo.toml") << "[learn]\nepochz = 3\n";
  EXPECT_EQ(train((kTmp / "dataset").string() + " --config " + (kTmp / "typo.toml").string() + " --out " + out.string(),
                  output),
            2);
  EXPECT_NE(output.find("learn.epochz"), std::string::npos) << output;
  EXPECT_EQ(train(common() + " --out " + out.string() + " --resume " + (kTmp / "small.toml").string(), output), 2);
  EXPECT_NE(output.find("checkpoint"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(out / "model.mann"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}
