#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <thread>

#include "stylewalk/generation/Mann.hpp"
#include "stylewalk/io/Config.hpp"
#include "stylewalk/learn/Training.hpp"

namespace gen = stylewalk::generation;
namespace io = stylewalk::io;

namespace {

// The authors' ergoCub shape (124 inputs, 91 outputs, K = 4, 32 / 512 hidden) with Glorot-scaled random
// weights and biases, and non-trivial normalisation.
gen::MannWeights randomWeights(int in = 124, int out = 91, int k = 4, int gh = 32, int eh = 512) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  auto fill = [&](Eigen::MatrixXf m, float scale) { return m.unaryExpr([&](float) { return scale * u(rng); }).eval(); };
  auto layer = [&](int rows, int cols, int per) {
    const float a = std::sqrt(6.0f / static_cast<float>(rows / per + cols));
    return gen::MannLayer{fill(Eigen::MatrixXf(rows, cols), a), fill(Eigen::MatrixXf(rows, 1), 0.1f).col(0)};
  };
  gen::MannWeights w;
  w.experts = k;
  w.gating = {layer(gh, in, 1), layer(gh, gh, 1), layer(k, gh, 1)};
  w.expert = {layer(k * eh, in, k), layer(k * eh, eh, k), layer(k * out, eh, k)};
  w.x_mean = fill(Eigen::MatrixXf(in, 1), 2.0f).col(0);
  w.x_std = (fill(Eigen::MatrixXf(in, 1), 0.7f).array() + 1.0f).matrix().col(0);
  w.y_mean = fill(Eigen::MatrixXf(out, 1), 2.0f).col(0);
  w.y_std = (fill(Eigen::MatrixXf(out, 1), 0.7f).array() + 1.0f).matrix().col(0);
  for (int i = 0; i < in; ++i) w.input_names.push_back("x" + std::to_string(i));
  for (int i = 0; i < out; ++i) w.output_names.push_back("y" + std::to_string(i));
  w.meta["note"] = "test";
  return w;
}

std::filesystem::path tmpFile(const std::string& name) { return std::filesystem::temp_directory_path() / name; }

}  // namespace

TEST(Mann, EigenInferenceAgreesWithLibtorch) {
  const auto w = randomWeights();
  std::mt19937 rng(11);
  std::normal_distribution<float> n(0.0f, 1.0f);
  io::FeatureMatrix X(64, w.inputSize());
  for (int r = 0; r < X.rows(); ++r)
    for (int c = 0; c < X.cols(); ++c) X(r, c) = w.x_mean[c] + w.x_std[c] * 2.0f * n(rng);
  const auto Yt = stylewalk::learn::predictWithTorch(w, X);
  gen::Mann mann(w);
  double worst = 0;
  for (int r = 0; r < X.rows(); ++r) {
    const Eigen::VectorXf x = X.row(r).transpose();
    const Eigen::VectorXf y = mann.predict(x);
    worst = std::max(worst, double((y - Yt.row(r).transpose()).cwiseAbs().maxCoeff()));
    EXPECT_NEAR(mann.gatingCoefficients().sum(), 1.0f, 1e-6);
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_GT(Yt.cwiseAbs().maxCoeff(), 0.5f);  // not a trivially small output
}

// The hidden units split between threads (multiples of 16 units per part): the authors' shape in 2 and 3
// parts, and a narrow one whose 40 units leave parts of 16, 16, 8 and empty ones at 8 threads.
TEST(Mann, EveryThreadCountGivesBitIdenticalOutputs) {
  for (const int hidden : {512, 40}) {
    const auto w = randomWeights(124, 91, 4, 32, hidden);
    gen::Mann one(w);
    std::vector<std::unique_ptr<gen::Mann>> many;
    for (const int t : {2, 3, gen::Mann::kMaxThreads}) many.push_back(std::make_unique<gen::Mann>(w, t));
    EXPECT_EQ(many[0]->threads(), 2);
    std::mt19937 rng(5);
    std::normal_distribution<float> n(0.0f, 1.0f);
    for (int i = 0; i < 300; ++i) {  // back to back, as a horizon runs them
      Eigen::VectorXf x(w.inputSize());
      for (int c = 0; c < x.size(); ++c) x[c] = w.x_mean[c] + w.x_std[c] * 2.0f * n(rng);
      const Eigen::VectorXf y = one.predict(x);
      for (auto& m : many) {
        ASSERT_EQ(m->predict(x), y) << "hidden " << hidden << ", " << m->threads() << " threads, sample " << i;
        ASSERT_EQ(m->gatingCoefficients(), one.gatingCoefficients());
      }
      if (i == 150) std::this_thread::sleep_for(std::chrono::milliseconds(5));  // the helpers go to sleep
    }
  }
}

TEST(Mann, RejectsAThreadCountOutOfRange) {
  const auto w = randomWeights(6, 3, 3, 5, 7);
  EXPECT_THROW(gen::Mann(w, 0), std::invalid_argument);
  EXPECT_THROW(gen::Mann(w, gen::Mann::kMaxThreads + 1), std::invalid_argument);
}

TEST(Mann, BlendingTheOutputsEqualsBlendingTheWeights) {
  const auto w = randomWeights(6, 3, 3, 5, 7);
  gen::Mann mann(w);
  const Eigen::VectorXf x = Eigen::VectorXf::Random(6);
  const Eigen::VectorXf y = mann.predict(x);
  const Eigen::VectorXf a = mann.gatingCoefficients();
  // the definition: blend W_k and b_k first, then one affine layer per depth
  Eigen::VectorXf h = (x - w.x_mean).cwiseQuotient(w.x_std);
  for (int l = 0; l < 3; ++l) {
    const auto& L = w.expert[l];
    const long out = L.w.rows() / w.experts;
    Eigen::MatrixXf W = Eigen::MatrixXf::Zero(out, L.w.cols());
    Eigen::VectorXf b = Eigen::VectorXf::Zero(out);
    for (int k = 0; k < w.experts; ++k) W += a[k] * L.w.middleRows(k * out, out), b += a[k] * L.b.segment(k * out, out);
    h = W * h + b;
    if (l < 2) h = h.unaryExpr([](float v) { return v > 0 ? v : std::expm1(v); });
  }
  EXPECT_LT((h.cwiseProduct(w.y_std) + w.y_mean - y).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(Mann, ModelFileRoundTripsExactly) {
  const auto file = tmpFile("stylewalk_test_model.mann");
  const auto w = randomWeights(10, 4, 2, 3, 8);
  gen::writeMann(file, w);
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));
  const auto r = gen::readMann(file);
  EXPECT_EQ(r.experts, 2);
  for (int l = 0; l < 3; ++l) {
    EXPECT_EQ(r.gating[l].w, w.gating[l].w);
    EXPECT_EQ(r.gating[l].b, w.gating[l].b);
    EXPECT_EQ(r.expert[l].w, w.expert[l].w);
    EXPECT_EQ(r.expert[l].b, w.expert[l].b);
  }
  EXPECT_EQ(r.x_std, w.x_std);
  EXPECT_EQ(r.y_mean, w.y_mean);
  EXPECT_EQ(r.output_names, w.output_names);
  EXPECT_EQ(r.meta["note"], "test");
}

TEST(Mann, BadModelFilesAreInputErrorsNamingTheFile) {
  const auto file = tmpFile("stylewalk_test_bad.mann");
  gen::writeMann(file, randomWeights(10, 4, 2, 3, 8));
  std::filesystem::resize_file(file, std::filesystem::file_size(file) - 4);
  try {
    gen::readMann(file);
    FAIL() << "truncated file accepted";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stylewalk_test_bad.mann"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos);
  }
  std::ofstream(file) << "{\"format\":\"something else\"}\n";
  EXPECT_THROW(gen::readMann(file), io::InputError);
  EXPECT_THROW(gen::readMann(tmpFile("stylewalk_no_such.mann")), io::InputError);
  auto w = randomWeights(10, 4, 2, 3, 8);
  w.expert[1].w.conservativeResize(w.expert[1].w.rows(), 7);  // does not chain
  EXPECT_THROW(gen::writeMann(file, w), io::InputError);
}

// A manifest's shapes are checked against what the file holds before anything is allocated, and by rank.
TEST(Mann, ManifestShapesBeyondTheFileAreNamed) {
  const auto file = tmpFile("stylewalk_test_shape.mann");
  gen::writeMann(file, randomWeights(10, 4, 2, 3, 8));
  const auto rewrite = [&](const std::string& from, const std::string& to) {
    std::ifstream in(file, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t at = bytes.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    bytes.replace(at, from.size(), to);
    std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
  };
  const auto expectNamed = [&](const std::string& needle) {
    try {
      gen::readMann(file);
      FAIL() << "accepted: " << needle;
    } catch (const io::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  rewrite("\"shape\":[3,10]", "\"shape\":[300000,1000000]");  // the first gating weight, 1.2 TB claimed
  expectNamed("tensor 'gating.0.weight' needs more bytes than the file holds");
  gen::writeMann(file, randomWeights(10, 4, 2, 3, 8));
  rewrite("\"shape\":[3,10]", "\"shape\":[30]");
  expectNamed("tensor 'gating.0.weight' has rank 1, expected 2");
}
