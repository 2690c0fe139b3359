#pragma once
// MANN training (paper III-A) with libtorch. This header is torch-free: libtorch is compiled only into
// learn/Training.cpp, so nothing that includes this pays its 20 s compile time.
//
// Training follows the authors' (reference-implementation.md §3): z-scored inputs and outputs (the
// dataset's statistics), MSE, AdamW whose learning rate and weight decay both follow cosine annealing
// with warm restarts (AdamWR, Loshchilov & Hutter), dropout before every layer, uniform
// ±sqrt(6/(fan_in+fan_out)) initial weights and zero biases.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <ostream>
#include <vector>

#include "stylewalk/generation/Mann.hpp"
#include "stylewalk/io/Config.hpp"
#include "stylewalk/io/Dataset.hpp"

namespace stylewalk::learn {

struct TrainParams {
  int epochs = 50;                // the authors' 50
  int batch_size = 32;            // samples per step
  std::uint64_t seed = 23456;     // initial weights, dropout, shuffling
  bool shuffle = false;           // the authors train in file order; true draws a new order every epoch
  double learning_rate = 1e-4;    // alpha, the peak of the cosine schedule
  // normalised weight decay lambda_norm: the decay per step is eta_t * lambda_norm / sqrt(batches * T_i)
  // (AdamW paper, eq. of the normalised decay), T_i the current restart period in epochs
  double weight_decay = 0.0025;
  int restart_period = 10;        // T_0, epochs of the first cosine period
  int restart_multiplier = 2;     // T_{i+1} = T_mult * T_i
  double dropout = 0.3;           // probability, before every layer of both networks
  int experts = 4;                // K
  int gating_hidden = 32;         // units of the two hidden gating layers
  int expert_hidden = 512;        // units of the two hidden expert layers
  int checkpoint_every = 10;      // epochs between kept checkpoints (last.pt is written every epoch)
  int threads = 2;                // torch intra-op threads (OpenBLAS/OpenMP)
  static TrainParams fromConfig(io::Config& c);  // keys learn.*
  void validate() const;                         // throws io::InputError naming the key
};

struct EpochRecord {
  int epoch = 0;                 // 1-based
  double train_loss = 0;         // mean MSE of the epoch's batches (dropout on), normalised units
  double validation_loss = 0;    // MSE on the validation clips (dropout off); NaN without validation clips
  double learning_rate = 0;      // at the end of the epoch
  double seconds = 0;            // wall time of the epoch's training steps
  double samples_per_s = 0;      // training samples / seconds
};

struct TrainOptions {
  std::filesystem::path checkpoint_dir;  // empty: no checkpoints
  std::filesystem::path resume;          // a checkpoint to continue from (same dataset shape and params)
  std::ostream* progress = nullptr;      // progress bar (carriage returns), e.g. &std::cerr
};

struct TrainResult {
  std::vector<EpochRecord> history;  // every epoch since the start, including those before a resume
  generation::MannWeights weights;   // the trained network with the dataset's normalisation
};

// Throws io::InputError for a dataset without training samples or a checkpoint that does not fit.
TrainResult train(const io::Dataset& d, const TrainParams& p, const TrainOptions& o = {});

// AdamWR's schedule at `epoch` (fractional, from 0): the multiplier eta of learning rate and weight decay,
// 0.5 (1 + cos(pi T_cur / T_i)), and the current period T_i in epochs.
struct WarmRestart {
  double eta = 1;
  int period = 1;
};
WarmRestart cosineWarmRestart(double epoch, int period, int multiplier);

// libtorch's forward pass (eval mode) of the exported weights on raw (unnormalised) rows of X: the
// reference the Eigen inference of generation::Mann is checked against.
io::FeatureMatrix predictWithTorch(const generation::MannWeights& w, const io::FeatureMatrix& X);

}  // namespace stylewalk::learn
