#pragma once
// The MANN training dataset (`stylewalk dataset` writes it, `stylewalk train` trains on it). A dataset is a folder:
//   dataset.json  manifest: format, sizes, feature names, clips (sample ranges, split, mirrored), z-score
//                 statistics of the training samples, free-form provenance ("meta")
//   inputs.f32    X, samples x input_size, float32 little-endian, row-major
//   outputs.f32   Y, samples x output_size, same layout
// The two binary files are written first and the manifest last, each atomically: a folder without
// dataset.json is not a dataset, so a failed run never leaves one that looks complete.
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace stylewalk::io {

using FeatureMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct DatasetClip {
  std::string name;       // e.g. "100style_neutral/Neutral_FW" (+ "_mirrored")
  std::string style;      // walking style label used by the --style filter
  int first = 0;          // first sample (row) of the clip
  int count = 0;          // number of samples
  bool validation = false;  // the split is by clip, never by frame
  bool mirrored = false;
};

struct Dataset {
  static constexpr int kFormatVersion = 1;
  std::vector<std::string> input_names, output_names;  // one per column
  std::vector<DatasetClip> clips;                      // cover the rows in order, without gaps
  FeatureMatrix X, Y;
  // z-score statistics over the training clips; std below kMinStd is stored as 1
  Eigen::VectorXf x_mean, x_std, y_mean, y_std;
  nlohmann::json meta = nlohmann::json::object();

  static constexpr float kMinStd = 1e-4f;
  int samples() const { return static_cast<int>(X.rows()); }
  int inputSize() const { return static_cast<int>(X.cols()); }
  int outputSize() const { return static_cast<int>(Y.cols()); }
  // Rows of the training (validation = false) or validation clips, in order.
  std::vector<int> rows(bool validation) const;
  // Fills x_mean .. y_std from the training rows.
  void computeNormalisation();
  // Throws InputError (naming `origin`) when sizes, names, clips or statistics are inconsistent.
  void validate(const std::string& origin) const;
};

void writeDataset(const std::filesystem::path& dir, const Dataset& d);
// Throws InputError naming the file and what is wrong.
Dataset readDataset(const std::filesystem::path& dir);

}  // namespace stylewalk::io
