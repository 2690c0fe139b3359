#pragma once
// Mode-Adaptive Neural Network (paper III-A) inference with Eigen, float: the controller side of a model
// trained by learn/ (which is the only code that includes libtorch).
//
// The network: a gating network in -> 32 -> 32 -> K (ELU, softmax) gives the blending coefficients alpha;
// the motion prediction network in -> 512 -> 512 -> out (ELU) has K experts whose weights are blended
// with alpha. Because every layer is affine, blending the weights equals blending the expert outputs:
// (sum_k alpha_k W_k) x + sum_k alpha_k b_k = sum_k alpha_k (W_k x + b_k), so one matrix-vector product
// with the K experts stacked computes a layer. Inputs and outputs are z-scored with the training
// statistics carried by the model file.
//
// Model file (".mann", written atomically by writeMann):
//   line 1   JSON manifest, one line: {"format":"stylewalk-mann","version":1,"experts":K,"input_size":n,
//            "output_size":m,"input_names":[..],"output_names":[..],"meta":{..},
//            "tensors":[{"name":..,"shape":[..]},..]}
//   then     the tensors in manifest order, float32 little-endian, row-major (C order), nothing between:
//            gating.{0,1,2}.weight [out,in], gating.{0,1,2}.bias [out],
//            expert.{0,1,2}.weight [K,out,in], expert.{0,1,2}.bias [K,out],
//            x_mean, x_std, y_mean, y_std [n or m]
#include <array>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace stylewalk::generation {

// One affine layer y = w x + b. For the experts w is (K*out) x in: expert k's rows are k*out .. k*out+out-1.
struct MannLayer {
  Eigen::MatrixXf w;
  Eigen::VectorXf b;
};

struct MannWeights {
  static constexpr int kFormatVersion = 1;
  int experts = 4;
  std::array<MannLayer, 3> gating;  // in -> h -> h -> K
  std::array<MannLayer, 3> expert;  // stacked over the K experts: in -> h -> h -> out
  Eigen::VectorXf x_mean, x_std, y_mean, y_std;
  std::vector<std::string> input_names, output_names;
  nlohmann::json meta = nlohmann::json::object();  // provenance: dataset, training command, losses

  int inputSize() const { return static_cast<int>(x_mean.size()); }
  int outputSize() const { return static_cast<int>(y_mean.size()); }
  // Throws io::InputError (naming `origin`) when the shapes do not chain.
  void validate(const std::string& origin) const;
};

void writeMann(const std::filesystem::path& file, const MannWeights& w);
// Throws io::InputError naming the file and what is wrong.
MannWeights readMann(const std::filesystem::path& file);

// Inference, one sample at a time; every buffer is allocated once, in the constructor.
class Mann {
 public:
  explicit Mann(MannWeights w);
  // x: input in dataset units (not normalised); returns the output in dataset units, valid until the next call.
  const Eigen::VectorXf& predict(const Eigen::Ref<const Eigen::VectorXf>& x);
  // The blending coefficients of the last predict().
  const Eigen::VectorXf& gatingCoefficients() const { return alpha_; }
  const MannWeights& weights() const { return w_; }

 private:
  // A layer's operands in the aligned block: w column-major with leading dimension ld (a multiple of 16 floats).
  struct Operand {
    const float *w = nullptr, *b = nullptr;
    long rows = 0, cols = 0, ld = 0;
  };
  static void affine(const Operand& l, const float* x, float* y);
  // One expert layer: y = sum_k alpha_k (W_k x + b_k), the stacked W_k x + b_k in `stacked`.
  void blend(const Operand& l, const Eigen::VectorXf& x, float* stacked, Eigen::VectorXf& y) const;

  MannWeights w_;
  // The products' weights, biases and stacked outputs, copied into one 64-byte aligned block: Eigen aligns a
  // MatrixXf to 16 bytes only in this generic x86-64 build, and AVX-512 loads that straddle two cache lines
  // made the 512-wide model's inference 30 % slower (bench_generation: 112 instead of 84 us per step).
  std::unique_ptr<float[], void (*)(void*)> block_{nullptr, std::free};
  std::array<Operand, 3> gating_, expert_;
  std::array<float*, 3> stacked_{};
  Eigen::VectorXf x_, g0_, g1_, alpha_, h0_, h1_, y_;
};

}  // namespace stylewalk::generation
