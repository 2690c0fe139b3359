#include "stylewalk/generation/Mann.hpp"

#include <algorithm>
#include <fstream>
#include <new>

#include "stylewalk/io/Config.hpp"
#include "stylewalk/io/Files.hpp"

namespace stylewalk::generation {

namespace {

using Json = nlohmann::json;
using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
constexpr const char* kFormat = "stylewalk-mann";

// The tensors of the file in order, each with its shape (row-major) and its storage.
struct TensorRef {
  std::string name;
  std::vector<int> shape;
  Eigen::MatrixXf* matrix = nullptr;  // weights: rows = product of all but the last dimension
  Eigen::VectorXf* vector = nullptr;
};

std::vector<TensorRef> tensors(MannWeights& w) {
  std::vector<TensorRef> t;
  const int k = w.experts;
  for (int l = 0; l < 3; ++l) {
    auto& g = w.gating[l];
    t.push_back({"gating." + std::to_string(l) + ".weight", {int(g.w.rows()), int(g.w.cols())}, &g.w, nullptr});
    t.push_back({"gating." + std::to_string(l) + ".bias", {int(g.b.size())}, nullptr, &g.b});
  }
  for (int l = 0; l < 3; ++l) {
    auto& e = w.expert[l];
    const int out = static_cast<int>(e.w.rows()) / k;
    t.push_back({"expert." + std::to_string(l) + ".weight", {k, out, int(e.w.cols())}, &e.w, nullptr});
    t.push_back({"expert." + std::to_string(l) + ".bias", {k, out}, nullptr, &e.b});
  }
  t.push_back({"x_mean", {int(w.x_mean.size())}, nullptr, &w.x_mean});
  t.push_back({"x_std", {int(w.x_std.size())}, nullptr, &w.x_std});
  t.push_back({"y_mean", {int(w.y_mean.size())}, nullptr, &w.y_mean});
  t.push_back({"y_std", {int(w.y_std.size())}, nullptr, &w.y_std});
  return t;
}

long elements(const std::vector<int>& shape) {
  long n = 1;
  for (int s : shape) n *= s;
  return n;
}

// y = W x + b for a column-major W (rows x cols, leading dimension ld), as axpys over the columns: that loop
// vectorises without reassociating sums. Compiled for AVX-512, AVX2+FMA and plain x86-64, chosen at load time
// (ifunc): the project builds for generic x86-64, and these products are the whole cost of an inference.
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void axpys(
    const float* __restrict W, const float* __restrict b, const float* __restrict x, float* __restrict y, long rows,
    long cols, long ld) {
  for (long r = 0; r < rows; ++r) y[r] = b[r];
  for (long c = 0; c < cols; ++c) {
    const float xc = x[c];
    const float* __restrict w = W + c * ld;
    for (long r = 0; r < rows; ++r) y[r] += w[r] * xc;
  }
}

constexpr long kAlignFloats = 16;  // 64 bytes
long padded(long n) { return (n + kAlignFloats - 1) / kAlignFloats * kAlignFloats; }

void elu(Eigen::VectorXf& v) {
  v = v.unaryExpr([](float a) { return a > 0.0f ? a : std::expm1(a); });
}

}  // namespace

void MannWeights::validate(const std::string& origin) const {
  auto fail = [&](const std::string& what) { throw io::InputError(origin + ": " + what); };
  if (experts < 1) fail("experts must be >= 1");
  const int n = inputSize(), m = outputSize();
  if (n < 1 || m < 1) fail("empty input or output");
  if (x_std.size() != n || y_std.size() != m) fail("normalisation sizes differ from input/output sizes");
  auto chain = [&](const std::array<MannLayer, 3>& layers, int out, int per, const char* net) {
    int in = n;
    for (int l = 0; l < 3; ++l) {
      const auto& L = layers[l];
      const bool last = l == 2;
      if (L.w.cols() != in || L.w.rows() % per != 0 || L.b.size() != L.w.rows() ||
          (last && L.w.rows() != out * per)) {
        fail(std::string(net) + " layer " + std::to_string(l) + " has inconsistent shapes");
      }
      in = static_cast<int>(L.w.rows()) / per;
    }
  };
  chain(gating, experts, 1, "gating");
  chain(expert, m, experts, "expert");
  if (!input_names.empty() && static_cast<int>(input_names.size()) != n) fail("input_names does not match input_size");
  if (!output_names.empty() && static_cast<int>(output_names.size()) != m) fail("output_names does not match output_size");
}

void writeMann(const std::filesystem::path& file, const MannWeights& w) {
  w.validate(file.string());
  MannWeights copy = w;
  const auto refs = tensors(copy);
  Json manifest = {{"format", kFormat},           {"version", MannWeights::kFormatVersion},
                   {"experts", w.experts},        {"input_size", w.inputSize()},
                   {"output_size", w.outputSize()}, {"input_names", w.input_names},
                   {"output_names", w.output_names}, {"meta", w.meta}};
  manifest["tensors"] = Json::array();
  for (const auto& t : refs) manifest["tensors"].push_back({{"name", t.name}, {"shape", t.shape}});
  io::AtomicFile f(file);
  f.stream() << manifest.dump() << '\n';
  for (const auto& t : refs) {
    if (t.matrix) {
      const RowMajor r = *t.matrix;
      f.stream().write(reinterpret_cast<const char*>(r.data()), static_cast<std::streamsize>(r.size() * sizeof(float)));
    } else {
      f.stream().write(reinterpret_cast<const char*>(t.vector->data()),
                       static_cast<std::streamsize>(t.vector->size() * sizeof(float)));
    }
  }
  f.commit();
}

MannWeights readMann(const std::filesystem::path& file) {
  const std::string origin = file.string();
  std::ifstream in(file, std::ios::binary);
  if (!in) throw io::InputError("cannot read model file " + origin);
  std::string line;
  std::getline(in, line);
  const Json j = Json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("format", "") != kFormat) {
    throw io::InputError(origin + ": not a stylewalk MANN model (first line must be its JSON manifest)");
  }
  if (j.value("version", 0) != MannWeights::kFormatVersion) {
    throw io::InputError(origin + ": unsupported model version " + j.value("version", Json()).dump());
  }
  MannWeights w;
  try {
    w.experts = j.at("experts").get<int>();
    w.input_names = j.at("input_names").get<std::vector<std::string>>();
    w.output_names = j.at("output_names").get<std::vector<std::string>>();
    w.meta = j.value("meta", Json::object());
    const auto& list = j.at("tensors");
    const auto expected = tensors(w);  // only the names and the order are used from an empty model
    if (list.size() != expected.size()) throw io::InputError(origin + ": expected " + std::to_string(expected.size()) + " tensors");
    for (size_t i = 0; i < list.size(); ++i) {
      const auto name = list[i].at("name").get<std::string>();
      const auto shape = list[i].at("shape").get<std::vector<int>>();
      if (name != expected[i].name) throw io::InputError(origin + ": tensor " + std::to_string(i) + " is '" + name + "', expected '" + expected[i].name + "'");
      for (int s : shape)
        if (s < 1) throw io::InputError(origin + ": tensor '" + name + "' has an empty dimension");
      std::vector<float> data(static_cast<size_t>(elements(shape)));
      in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size() * sizeof(float)));
      if (!in) throw io::InputError(origin + ": truncated at tensor '" + name + "'");
      auto refs = tensors(w);
      if (refs[i].matrix) {
        const int cols = shape.back();
        *refs[i].matrix = Eigen::Map<const RowMajor>(data.data(), static_cast<long>(data.size()) / cols, cols);
      } else {
        *refs[i].vector = Eigen::Map<const Eigen::VectorXf>(data.data(), static_cast<long>(data.size()));
      }
    }
  } catch (const Json::exception& e) {
    throw io::InputError(origin + ": bad manifest: " + e.what());
  }
  if (in.peek() != std::char_traits<char>::eof()) throw io::InputError(origin + ": trailing bytes after the last tensor");
  w.validate(origin);
  return w;
}

Mann::Mann(MannWeights w) : w_(std::move(w)) {
  w_.validate("Mann");
  std::array<const MannLayer*, 6> layers{};
  long floats = 0;
  for (int l = 0; l < 3; ++l) {
    layers[l] = &w_.gating[l], layers[3 + l] = &w_.expert[l];
    floats += padded(w_.expert[l].w.rows());  // stacked output
  }
  for (const MannLayer* L : layers) floats += padded(L->w.rows()) * L->w.cols() + padded(L->w.rows());
  block_.reset(static_cast<float*>(std::aligned_alloc(kAlignFloats * sizeof(float), floats * sizeof(float))));
  if (!block_) throw std::bad_alloc();
  float* next = block_.get();
  std::fill(next, next + floats, 0.0f);
  for (int i = 0; i < 6; ++i) {
    const MannLayer& L = *layers[i];
    Operand& o = i < 3 ? gating_[i] : expert_[i - 3];
    o.rows = L.w.rows(), o.cols = L.w.cols(), o.ld = padded(o.rows);
    Eigen::Map<Eigen::MatrixXf, 0, Eigen::OuterStride<>>(next, o.rows, o.cols, Eigen::OuterStride<>(o.ld)) = L.w;
    o.w = next, next += o.ld * o.cols;
    Eigen::Map<Eigen::VectorXf>(next, o.rows) = L.b;
    o.b = next, next += o.ld;
  }
  for (int l = 0; l < 3; ++l) stacked_[l] = next, next += padded(expert_[l].rows);
  x_.resize(w_.inputSize());
  g0_.resize(gating_[0].rows);
  g1_.resize(gating_[1].rows);
  alpha_.resize(w_.experts);
  h0_.resize(expert_[0].rows / w_.experts);
  h1_.resize(expert_[1].rows / w_.experts);
  y_.resize(w_.outputSize());
}

void Mann::affine(const Operand& l, const float* x, float* y) { axpys(l.w, l.b, x, y, l.rows, l.cols, l.ld); }

void Mann::blend(const Operand& l, const Eigen::VectorXf& x, float* stacked, Eigen::VectorXf& y) const {
  affine(l, x.data(), stacked);
  const long out = y.size();
  y.setZero();
  for (int k = 0; k < w_.experts; ++k) y += alpha_[k] * Eigen::Map<const Eigen::VectorXf>(stacked + k * out, out);
}

const Eigen::VectorXf& Mann::predict(const Eigen::Ref<const Eigen::VectorXf>& x) {
  x_ = (x - w_.x_mean).cwiseQuotient(w_.x_std);
  // gating network -> alpha = softmax(.)
  affine(gating_[0], x_.data(), g0_.data());
  elu(g0_);
  affine(gating_[1], g0_.data(), g1_.data());
  elu(g1_);
  affine(gating_[2], g1_.data(), alpha_.data());
  alpha_ = (alpha_.array() - alpha_.maxCoeff()).exp();
  alpha_ /= alpha_.sum();
  // motion prediction network with the experts blended by alpha
  blend(expert_[0], x_, stacked_[0], h0_);
  elu(h0_);
  blend(expert_[1], h0_, stacked_[1], h1_);
  elu(h1_);
  blend(expert_[2], h1_, stacked_[2], y_);
  y_ = y_.cwiseProduct(w_.y_std) + w_.y_mean;
  return y_;
}

}  // namespace stylewalk::generation
