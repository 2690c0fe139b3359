#include "stylewalk/generation/Mann.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <new>
#include <stdexcept>
#include <thread>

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

// Bytes of a file of `size` bytes after the stream's position.
std::uintmax_t remaining(std::ifstream& in, std::uintmax_t size) {
  const auto at = static_cast<std::uintmax_t>(in.tellg());
  return size > at ? size - at : 0;
}

// A manifest's shape: its rank, no empty dimension, and no more floats than the file still holds (a wrong
// manifest must not allocate what it claims).
void checkShape(const std::string& origin, const std::string& name, const std::vector<int>& shape, size_t rank,
                std::uintmax_t bytes_left) {
  const auto fail = [&](const std::string& what) { throw io::InputError(origin + ": tensor '" + name + "' " + what); };
  if (shape.size() != rank) fail("has rank " + std::to_string(shape.size()) + ", expected " + std::to_string(rank));
  std::uintmax_t floats = 1;
  for (int s : shape) {
    if (s < 1) fail("has an empty dimension");
    floats *= static_cast<std::uintmax_t>(s);
    if (floats > bytes_left / sizeof(float)) {
      fail("needs more bytes than the file holds after it (" + std::to_string(bytes_left) + "): truncated, or a wrong shape");
    }
  }
}

// y = W x + b for a column-major W (rows x cols, leading dimension ld), as axpys over the columns: that loop
// vectorises without reassociating sums. Compiled for AVX-512, AVX2+FMA and plain x86-64, chosen at load time
// (ifunc): the project builds for generic x86-64, and these products are the whole cost of an inference.
// STYLEWALK_NO_TARGET_CLONES builds one generic version (ThreadSanitizer crashes in the ifunc resolvers).
#ifdef STYLEWALK_NO_TARGET_CLONES
#define STYLEWALK_TARGET_CLONES
#else
#define STYLEWALK_TARGET_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
STYLEWALK_TARGET_CLONES void axpys(
    const float* __restrict W, const float* __restrict b, const float* __restrict x, float* __restrict y, long rows,
    long cols, long ld) {
  for (long r = 0; r < rows; ++r) y[r] = b[r];
  for (long c = 0; c < cols; ++c) {
    const float xc = x[c];
    const float* __restrict w = W + c * ld;
    for (long r = 0; r < rows; ++r) y[r] += w[r] * xc;
  }
}

constexpr long kAlignFloats = 16;  // 64 bytes: a cache line
long padded(long n) { return (n + kAlignFloats - 1) / kAlignFloats * kAlignFloats; }

void elu(float* v, long n) {
  Eigen::Map<Eigen::VectorXf> m(v, n);
  m = m.unaryExpr([](float a) { return a > 0.0f ? a : std::expm1(a); });
}

// y = sum_k alpha_k s_k over the experts' rows of one part (k ascending, as Eigen's y += alpha_k s_k did).
void blendExperts(const float* s, const float* alpha, int experts, long n, float* y) {
  std::fill(y, y + n, 0.0f);
  for (int k = 0; k < experts; ++k)
    for (long i = 0; i < n; ++i) y[i] += alpha[k] * s[k * n + i];
}

// Units [begin, end) of part p of `parts`; the boundaries are multiples of 16, so no two parts share a line.
std::pair<long, long> unitRange(long units, int parts, int p) {
  const long chunk = padded((units + parts - 1) / parts);
  return {std::min(units, p * chunk), std::min(units, (p + 1) * chunk)};
}

struct alignas(64) Counter {  // one per cache line: the threads poll them
  std::atomic<long> v{0};
};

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
  const auto size = std::filesystem::file_size(file);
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
      checkShape(origin, name, shape, expected[i].shape.size(), remaining(in, size));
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

// A product's operands in the aligned block: w column-major with leading dimension ld (a multiple of 16 floats).
struct Operand {
  const float *w = nullptr, *b = nullptr;
  long rows = 0, cols = 0, ld = 0;
  void apply(const float* x, float* y) const { axpys(w, b, x, y, rows, cols, ld); }
};

struct Mann::Work {
  // Units [begin, end) of every expert of one layer, their rows stacked expert by expert.
  struct Part {
    Operand op;
    long begin = 0, end = 0;
    float* stacked = nullptr;  // op's output, K * (end - begin)
  };
  struct Layer {
    std::vector<Part> parts;
    const float* in = nullptr;
    float* out = nullptr;  // the blended units
    bool elu = true;
  };

  int experts = 0, parts = 1;
  const float* alpha = nullptr;
  std::unique_ptr<float[], void (*)(void*)> block{nullptr, std::free};
  std::array<Operand, 3> gating;
  std::array<Layer, 3> expert;

  Counter epoch;  // the inference the caller has published
  std::array<Counter, 3> claimed, finished;  // per layer, parts claimed / done since the start: epoch * parts
  std::atomic<int> parked{0};
  std::atomic<bool> stop{false};
  std::vector<std::thread> helpers;

  void part(int l, long p) const {
    const Layer& L = expert[l];
    const Part& P = L.parts[p];
    const long n = P.end - P.begin;
    if (n == 0) return;
    P.op.apply(L.in, P.stacked);
    blendExperts(P.stacked, alpha, experts, n, L.out + P.begin);
    if (L.elu) elu(L.out + P.begin, n);
  }
  // Computes the parts of layer l of inference e that nobody has claimed yet.
  void claim(int l, long e) {
    std::atomic<long>& c = claimed[l].v;
    const long end = e * parts;
    for (long i = c.load(std::memory_order_relaxed); i < end;) {
      if (c.compare_exchange_weak(i, i + 1, std::memory_order_acq_rel, std::memory_order_relaxed)) {
        part(l, i - (end - parts));
        finished[l].v.fetch_add(1, std::memory_order_release);
        i = c.load(std::memory_order_relaxed);
      }
    }
  }
  void await(int l, long e) const {
    while (finished[l].v.load(std::memory_order_acquire) < e * parts) {
    }
  }
  void helper() {
    using Clock = std::chrono::steady_clock;
    constexpr auto kSpin = std::chrono::microseconds(500);  // then sleep until the next inference
    long seen = 0;
    for (;;) {
      long e = epoch.v.load();
      for (auto since = Clock::now(); e == seen; e = epoch.v.load()) {
        if (Clock::now() - since < kSpin) continue;
        parked.fetch_add(1);
        epoch.v.wait(seen);
        parked.fetch_sub(1);
        since = Clock::now();
      }
      if (stop.load()) return;
      seen = e;
      for (int l = 0; l < 3; ++l) {
        if (l > 0) await(l - 1, e);
        claim(l, e);
      }
    }
  }
};

Mann::Mann(MannWeights w, int threads) : w_(std::move(w)), work_(std::make_unique<Work>()) {
  w_.validate("Mann");
  if (threads < 1 || threads > kMaxThreads)
    throw std::invalid_argument("Mann: threads must be 1 .. " + std::to_string(kMaxThreads));
  Work& k = *work_;
  k.experts = w_.experts, k.parts = threads;
  const auto units = [&](int l) { return w_.expert[l].w.rows() / w_.experts; };
  long floats = 0;
  for (const MannLayer& L : w_.gating) floats += padded(L.w.rows()) * (L.w.cols() + 1);
  for (int l = 0; l < 3; ++l) {
    floats += padded(units(l));  // blended output
    for (int p = 0; p < threads; ++p) {
      const auto [begin, end] = unitRange(units(l), threads, p);
      floats += padded(w_.experts * (end - begin)) * (w_.expert[l].w.cols() + 2);  // weights, bias, stacked
    }
  }
  k.block.reset(static_cast<float*>(std::aligned_alloc(kAlignFloats * sizeof(float), floats * sizeof(float))));
  if (!k.block) throw std::bad_alloc();
  float* next = k.block.get();
  std::fill(next, next + floats, 0.0f);
  const auto take = [&](long n) { float* at = next; next += padded(n); return at; };
  using Strided = Eigen::Map<Eigen::MatrixXf, 0, Eigen::OuterStride<>>;
  for (int l = 0; l < 3; ++l) {
    const MannLayer& L = w_.gating[l];
    Operand& o = k.gating[l];
    o.rows = L.w.rows(), o.cols = L.w.cols(), o.ld = padded(o.rows);
    Strided(next, o.rows, o.cols, Eigen::OuterStride<>(o.ld)) = L.w;
    o.w = take(o.ld * o.cols);
    Eigen::Map<Eigen::VectorXf>(next, o.rows) = L.b;
    o.b = take(o.rows);
  }
  for (int l = 0; l < 3; ++l) {
    const MannLayer& L = w_.expert[l];
    Work::Layer& layer = k.expert[l];
    layer.elu = l < 2;
    layer.out = take(units(l));
    for (int p = 0; p < threads; ++p) {
      Work::Part part;
      std::tie(part.begin, part.end) = unitRange(units(l), threads, p);
      const long n = part.end - part.begin;
      Operand& o = part.op;
      o.rows = w_.experts * n, o.cols = L.w.cols(), o.ld = padded(o.rows);
      Strided W(next, o.rows, o.cols, Eigen::OuterStride<>(o.ld));
      Eigen::Map<Eigen::VectorXf> b(next + o.ld * o.cols, o.rows);
      for (int e = 0; e < w_.experts; ++e) {
        W.middleRows(e * n, n) = L.w.middleRows(e * units(l) + part.begin, n);
        b.segment(e * n, n) = L.b.segment(e * units(l) + part.begin, n);
      }
      o.w = take(o.ld * o.cols), o.b = take(o.rows);
      part.stacked = take(o.rows);
      layer.parts.push_back(part);
    }
  }
  x_.resize(w_.inputSize());
  g0_.resize(k.gating[0].rows);
  g1_.resize(k.gating[1].rows);
  alpha_.resize(w_.experts);
  y_.resize(w_.outputSize());
  k.alpha = alpha_.data();
  k.expert[0].in = x_.data();
  k.expert[1].in = k.expert[0].out;
  k.expert[2].in = k.expert[1].out;
  for (int t = 1; t < threads; ++t) k.helpers.emplace_back([&k] { k.helper(); });
}

Mann::~Mann() {
  work_->stop.store(true);
  work_->epoch.v.fetch_add(1);
  work_->epoch.v.notify_all();
  for (std::thread& t : work_->helpers) t.join();
}

int Mann::threads() const { return work_->parts; }

const Eigen::VectorXf& Mann::predict(const Eigen::Ref<const Eigen::VectorXf>& x) {
  Work& k = *work_;
  x_ = (x - w_.x_mean).cwiseQuotient(w_.x_std);
  // gating network -> alpha = softmax(.)
  k.gating[0].apply(x_.data(), g0_.data());
  elu(g0_.data(), g0_.size());
  k.gating[1].apply(g0_.data(), g1_.data());
  elu(g1_.data(), g1_.size());
  k.gating[2].apply(g1_.data(), alpha_.data());
  alpha_ = (alpha_.array() - alpha_.maxCoeff()).exp();
  alpha_ /= alpha_.sum();
  // motion prediction network with the experts blended by alpha, its parts shared with the helpers
  const long e = k.epoch.v.load(std::memory_order_relaxed) + 1;
  k.epoch.v.store(e);
  if (k.parked.load()) k.epoch.v.notify_all();
  for (int l = 0; l < 3; ++l) {
    k.claim(l, e);
    k.await(l, e);
  }
  y_ = Eigen::Map<const Eigen::VectorXf>(k.expert[2].out, y_.size()).cwiseProduct(w_.y_std) + w_.y_mean;
  return y_;
}

}  // namespace stylewalk::generation
