#pragma once
// A learnable synthetic MANN dataset for the tests: y = sin(A x) + B x for fixed random A (|A| ~ 0.6, smooth)
// and B; feature 0 is rescaled so that the z-scoring matters; clips of 40 samples, every fifth one for
// validation.
#include <random>
#include <string>

#include "stylewalk/io/Dataset.hpp"

namespace stylewalk::testing {

inline io::Dataset syntheticDataset(int samples, int in = 6, int out = 3, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.0f, 1.0f);
  auto random = [&](int r, int c) {
    io::FeatureMatrix m(r, c);
    for (int i = 0; i < m.size(); ++i) m.data()[i] = n(rng);
    return m;
  };
  const io::FeatureMatrix A = 0.6f * random(out, in), B = 0.3f * random(out, in);
  io::Dataset d;
  d.X = random(samples, in);
  d.Y = (d.X * A.transpose()).array().sin().matrix() + d.X * B.transpose();
  d.X.col(0) = 100.0f * d.X.col(0).array() + 50.0f;
  d.Y.col(0) *= 0.01f;
  for (int i = 0; i < in; ++i) d.input_names.push_back("x" + std::to_string(i));
  for (int i = 0; i < out; ++i) d.output_names.push_back("y" + std::to_string(i));
  for (int first = 0, c = 0; first < samples; first += 40, ++c) {
    d.clips.push_back({"clip" + std::to_string(c), "neutral", first, std::min(40, samples - first), c % 5 == 4, false});
  }
  d.computeNormalisation();
  return d;
}

}  // namespace stylewalk::testing
