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
//
// With threads > 1 the expert layers are split by hidden unit: part p computes units [u_p, u_p+1) of every
// expert, blends them and applies the ELU, so the threads exchange only the blended activations (a 512-wide
// inference reads 5.8 MB of weights, which bounds one core at about 60 us by its L3 bandwidth). Each unit's
// sums are the same in the same order whatever the thread count, so the outputs are bit-identical. The caller's
// thread takes every part that no helper has claimed, so a helper without a core delays nothing but its own
// part; helpers spin for a while after an inference (a horizon runs its steps back to back), then sleep.
class Mann {
 public:
  static constexpr int kMaxThreads = 8;
  // threads: 1 .. kMaxThreads, the caller's thread included (throws std::invalid_argument otherwise).
  explicit Mann(MannWeights w, int threads = 1);
  ~Mann();
  Mann(const Mann&) = delete;
  Mann& operator=(const Mann&) = delete;
  // x: input in dataset units (not normalised); returns the output in dataset units, valid until the next call.
  const Eigen::VectorXf& predict(const Eigen::Ref<const Eigen::VectorXf>& x);
  // The blending coefficients of the last predict().
  const Eigen::VectorXf& gatingCoefficients() const { return alpha_; }
  const MannWeights& weights() const { return w_; }
  int threads() const;

 private:
  struct Work;  // the aligned operands, the activations and the helper threads; fixed in memory
  MannWeights w_;
  std::unique_ptr<Work> work_;
  Eigen::VectorXf x_, g0_, g1_, alpha_, y_;
};

}  // namespace stylewalk::generation
