#include <gtest/gtest.h>

#include <fstream>
#include <limits>

#include "stylewalk/io/Config.hpp"
#include "stylewalk/io/Dataset.hpp"

namespace io = stylewalk::io;

namespace {
io::Dataset small() {
  io::Dataset d;
  d.input_names = {"a", "b", "c"};
  d.output_names = {"y"};
  d.X = io::FeatureMatrix::Random(10, 3);
  d.X.col(2).setConstant(4.0f);  // constant feature: std stored as 1
  d.Y = io::FeatureMatrix::Random(10, 1);
  d.clips = {{"one", "neutral", 0, 6, false, false}, {"two", "neutral", 6, 4, true, true}};
  d.meta["command"] = "test";
  d.computeNormalisation();
  return d;
}
std::filesystem::path fresh(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  return dir;
}
}  // namespace

TEST(Dataset, NormalisationUsesTrainingClipsOnly) {
  const auto d = small();
  EXPECT_NEAR(d.x_mean[0], d.X.col(0).head(6).mean(), 1e-6);
  EXPECT_FLOAT_EQ(d.x_mean[2], 4.0f);
  EXPECT_FLOAT_EQ(d.x_std[2], 1.0f);
  EXPECT_EQ(d.rows(true), (std::vector<int>{6, 7, 8, 9}));
}

TEST(Dataset, RoundTripsExactly) {
  const auto dir = fresh("stylewalk_dataset_rt");
  const auto d = small();
  io::writeDataset(dir, d);
  const auto r = io::readDataset(dir);
  EXPECT_EQ(r.X, d.X);
  EXPECT_EQ(r.Y, d.Y);
  EXPECT_EQ(r.x_std, d.x_std);
  EXPECT_EQ(r.input_names, d.input_names);
  ASSERT_EQ(r.clips.size(), 2u);
  EXPECT_TRUE(r.clips[1].validation && r.clips[1].mirrored);
  EXPECT_EQ(r.meta["command"], "test");
}

TEST(Dataset, InconsistentInputIsAnErrorNamingTheFile) {
  const auto dir = fresh("stylewalk_dataset_bad");
  auto d = small();
  d.clips[1].count = 3;  // leaves a sample uncovered
  EXPECT_THROW(io::writeDataset(dir, d), io::InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "dataset.json"));
  io::writeDataset(dir, small());
  std::filesystem::resize_file(dir / "inputs.f32", 20);  // truncated
  try {
    io::readDataset(dir);
    FAIL() << "truncated inputs accepted";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inputs.f32"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::readDataset(fresh("stylewalk_dataset_none")), io::InputError);
}

// A NaN in the data is an error naming the sample and the column, not a silently poisoned training.
TEST(Dataset, NonFiniteValuesAreErrorsNamingSampleAndColumn) {
  const auto dir = fresh("stylewalk_dataset_nan");
  io::writeDataset(dir, small());
  {
    std::fstream f(dir / "inputs.f32", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp((7 * 3 + 1) * sizeof(float));  // sample 7, column 1 ("b"): row-major float32
    const float nan = std::numeric_limits<float>::quiet_NaN();
    f.write(reinterpret_cast<const char*>(&nan), sizeof nan);
  }
  try {
    io::readDataset(dir);
    FAIL() << "a NaN sample accepted";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sample 7, column 1 (b)"), std::string::npos) << e.what();
  }
  auto d = small();
  d.Y(3, 0) = std::numeric_limits<float>::infinity();
  EXPECT_THROW(io::writeDataset(fresh("stylewalk_dataset_inf"), d), io::InputError);
}
