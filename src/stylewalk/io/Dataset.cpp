#include "stylewalk/io/Dataset.hpp"

#include <cmath>
#include <fstream>

#include "stylewalk/io/Config.hpp"
#include "stylewalk/io/Files.hpp"

namespace stylewalk::io {

namespace {

using Json = nlohmann::json;

std::vector<float> toVector(const Eigen::VectorXf& v) { return {v.data(), v.data() + v.size()}; }

Eigen::VectorXf fromJson(const Json& j, const std::string& key, const std::string& origin) {
  if (!j.contains(key) || !j[key].is_array()) throw InputError(origin + ": missing array '" + key + "'");
  const auto v = j[key].get<std::vector<float>>();
  return Eigen::Map<const Eigen::VectorXf>(v.data(), static_cast<Eigen::Index>(v.size()));
}

void writeMatrix(const std::filesystem::path& file, const FeatureMatrix& m) {
  AtomicFile f(file);
  f.stream().write(reinterpret_cast<const char*>(m.data()), static_cast<std::streamsize>(m.size() * sizeof(float)));
  f.commit();
}

FeatureMatrix readMatrix(const std::filesystem::path& file, int rows, int cols) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError("cannot read " + file.string());
  const auto bytes = static_cast<std::uintmax_t>(rows) * cols * sizeof(float);
  if (std::filesystem::file_size(file) != bytes) {
    throw InputError(file.string() + ": expected " + std::to_string(bytes) + " bytes (" + std::to_string(rows) +
                     " x " + std::to_string(cols) + " float32), found " +
                     std::to_string(std::filesystem::file_size(file)));
  }
  FeatureMatrix m(rows, cols);
  in.read(reinterpret_cast<char*>(m.data()), static_cast<std::streamsize>(bytes));
  if (!in) throw InputError("cannot read " + file.string());
  return m;
}

}  // namespace

std::vector<int> Dataset::rows(bool validation) const {
  std::vector<int> r;
  for (const auto& c : clips) {
    if (c.validation != validation) continue;
    for (int i = 0; i < c.count; ++i) r.push_back(c.first + i);
  }
  return r;
}

void Dataset::computeNormalisation() {
  const auto train = rows(false);
  auto stats = [&](const FeatureMatrix& M, Eigen::VectorXf& mean, Eigen::VectorXf& std) {
    Eigen::VectorXd s = Eigen::VectorXd::Zero(M.cols()), s2 = s;
    for (int r : train) {
      const Eigen::VectorXd row = M.row(r).transpose().cast<double>();
      s += row, s2 += row.cwiseAbs2();
    }
    const double n = std::max<double>(1, static_cast<double>(train.size()));
    const Eigen::VectorXd m = s / n;
    const Eigen::VectorXd var = (s2 / n - m.cwiseAbs2()).cwiseMax(0.0);
    mean = m.cast<float>();
    std = var.cwiseSqrt().cast<float>().unaryExpr([](float x) { return x < kMinStd ? 1.0f : x; });
  };
  stats(X, x_mean, x_std);
  stats(Y, y_mean, y_std);
}

void Dataset::validate(const std::string& origin) const {
  auto fail = [&](const std::string& what) { throw InputError(origin + ": " + what); };
  if (X.rows() != Y.rows()) fail("inputs and outputs have different sample counts");
  if (static_cast<int>(input_names.size()) != inputSize()) fail("input_names does not match input_size");
  if (static_cast<int>(output_names.size()) != outputSize()) fail("output_names does not match output_size");
  int next = 0;
  for (const auto& c : clips) {
    if (c.first != next || c.count < 0) fail("clip '" + c.name + "' does not start where the previous one ends");
    next += c.count;
  }
  if (next != samples()) fail("clips cover " + std::to_string(next) + " of " + std::to_string(samples()) + " samples");
  if (x_mean.size() != inputSize() || x_std.size() != inputSize() || y_mean.size() != outputSize() ||
      y_std.size() != outputSize()) {
    fail("normalisation statistics do not match the feature sizes");
  }
  if (!(x_std.array() > 0).all() || !(y_std.array() > 0).all()) fail("a normalisation std is not positive");
  if (!x_mean.allFinite() || !x_std.allFinite() || !y_mean.allFinite() || !y_std.allFinite()) {
    fail("a normalisation statistic is not finite");
  }
  const auto finite = [&](const FeatureMatrix& m, const std::vector<std::string>& names, const char* what) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      for (Eigen::Index j = 0; j < m.cols(); ++j) {
        if (std::isfinite(m(i, j))) continue;
        fail(std::string(what) + " of sample " + std::to_string(i) + ", column " + std::to_string(j) + " (" +
             names[static_cast<size_t>(j)] + "), is not finite");
      }
    }
  };
  finite(X, input_names, "the input");
  finite(Y, output_names, "the output");
}

void writeDataset(const std::filesystem::path& dir, const Dataset& d) {
  d.validate(dir.string());
  ensureDirectory(dir);
  writeMatrix(dir / "inputs.f32", d.X);
  writeMatrix(dir / "outputs.f32", d.Y);
  Json j;
  j["format"] = "stylewalk-dataset";
  j["version"] = Dataset::kFormatVersion;
  j["samples"] = d.samples();
  j["input_size"] = d.inputSize();
  j["output_size"] = d.outputSize();
  j["input_names"] = d.input_names;
  j["output_names"] = d.output_names;
  j["clips"] = Json::array();
  for (const auto& c : d.clips) {
    j["clips"].push_back({{"name", c.name}, {"style", c.style}, {"first", c.first}, {"count", c.count},
                          {"validation", c.validation}, {"mirrored", c.mirrored}});
  }
  j["normalisation"] = {{"x_mean", toVector(d.x_mean)}, {"x_std", toVector(d.x_std)},
                        {"y_mean", toVector(d.y_mean)}, {"y_std", toVector(d.y_std)}};
  j["meta"] = d.meta;
  writeFileAtomically(dir / "dataset.json", j.dump(1) + "\n");
}

Dataset readDataset(const std::filesystem::path& dir) {
  const auto manifest = dir / "dataset.json";
  const std::string origin = manifest.string();
  std::ifstream in(manifest);
  if (!in) throw InputError("not a dataset (no " + origin + ")");
  Json j;
  try {
    j = Json::parse(in);
  } catch (const Json::exception& e) {
    throw InputError(origin + ": " + e.what());
  }
  try {
    if (j.value("format", "") != "stylewalk-dataset") throw InputError(origin + ": not a stylewalk dataset");
    if (j.at("version").get<int>() != Dataset::kFormatVersion) {
      throw InputError(origin + ": format version " + j.at("version").dump() + ", expected " +
                       std::to_string(Dataset::kFormatVersion));
    }
    Dataset d;
    const int n = j.at("samples").get<int>(), nx = j.at("input_size").get<int>(), ny = j.at("output_size").get<int>();
    if (n < 0 || nx <= 0 || ny <= 0) throw InputError(origin + ": samples, input_size and output_size must be positive");
    d.input_names = j.at("input_names").get<std::vector<std::string>>();
    d.output_names = j.at("output_names").get<std::vector<std::string>>();
    for (const auto& c : j.at("clips")) {
      d.clips.push_back({c.at("name").get<std::string>(), c.value("style", ""), c.at("first").get<int>(),
                         c.at("count").get<int>(), c.value("validation", false), c.value("mirrored", false)});
    }
    const auto& s = j.at("normalisation");
    d.x_mean = fromJson(s, "x_mean", origin), d.x_std = fromJson(s, "x_std", origin);
    d.y_mean = fromJson(s, "y_mean", origin), d.y_std = fromJson(s, "y_std", origin);
    d.meta = j.value("meta", Json::object());
    d.X = readMatrix(dir / "inputs.f32", n, nx);
    d.Y = readMatrix(dir / "outputs.f32", n, ny);
    d.validate(origin);
    return d;
  } catch (const Json::exception& e) {
    throw InputError(origin + ": " + e.what());
  }
}

}  // namespace stylewalk::io
