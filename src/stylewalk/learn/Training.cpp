// The only translation unit that includes libtorch (about 20 s to compile).
#include "stylewalk/learn/Training.hpp"

#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>

#include "stylewalk/io/Files.hpp"

namespace stylewalk::learn {

namespace {

using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Clock = std::chrono::steady_clock;

struct NetShape {
  int input = 0, output = 0, experts = 4, gating_hidden = 32, expert_hidden = 512;
};

// Uniform ±sqrt(6 / (fan_in + fan_out)) (Glorot), the authors' initialisation.
torch::Tensor glorot(std::vector<int64_t> shape, int64_t fan_in, int64_t fan_out) {
  const double a = std::sqrt(6.0 / static_cast<double>(fan_in + fan_out));
  return torch::empty(shape).uniform_(-a, a);
}

// The MANN: gating network + K blended experts (see generation/Mann.hpp for the algebra).
struct MannNetImpl : torch::nn::Module {
  MannNetImpl(const NetShape& s, double dropout) : shape(s), dropout(dropout) {
    const int64_t g[4] = {s.input, s.gating_hidden, s.gating_hidden, s.experts};
    const int64_t e[4] = {s.input, s.expert_hidden, s.expert_hidden, s.output};
    for (int l = 0; l < 3; ++l) {
      gating_w[l] = register_parameter("gating" + std::to_string(l) + "_w", glorot({g[l + 1], g[l]}, g[l], g[l + 1]));
      gating_b[l] = register_parameter("gating" + std::to_string(l) + "_b", torch::zeros({g[l + 1]}));
      expert_w[l] = register_parameter("expert" + std::to_string(l) + "_w",
                                       glorot({s.experts, e[l + 1], e[l]}, e[l], e[l + 1]));
      expert_b[l] = register_parameter("expert" + std::to_string(l) + "_b", torch::zeros({s.experts, e[l + 1]}));
    }
  }

  torch::Tensor drop(const torch::Tensor& x) { return torch::dropout(x, dropout, is_training()); }

  // sum_k alpha_k (W_k x + b_k) for a batch, with one GEMM over the stacked experts.
  torch::Tensor blend(int l, const torch::Tensor& x, const torch::Tensor& alpha) {
    const int64_t k = shape.experts, out = expert_w[l].size(1);
    const auto stacked = torch::mm(x, expert_w[l].view({k * out, x.size(1)}).t()).view({x.size(0), k, out});
    return torch::bmm(alpha.unsqueeze(1), stacked).squeeze(1) + torch::mm(alpha, expert_b[l]);
  }

  torch::Tensor forward(const torch::Tensor& x) {
    auto g = x;
    for (int l = 0; l < 3; ++l) {
      g = torch::addmm(gating_b[l], drop(g), gating_w[l].t());
      if (l < 2) g = torch::elu(g);
    }
    const auto alpha = torch::softmax(g, 1);
    auto h = x;
    for (int l = 0; l < 3; ++l) {
      h = blend(l, drop(h), alpha);
      if (l < 2) h = torch::elu(h);
    }
    return h;
  }

  NetShape shape;
  double dropout;
  torch::Tensor gating_w[3], gating_b[3], expert_w[3], expert_b[3];
};
TORCH_MODULE(MannNet);

torch::Tensor toTensor(const Eigen::Ref<const RowMajor>& m) {
  return torch::from_blob(const_cast<float*>(m.data()), {m.rows(), m.cols()}, torch::kFloat32).clone();
}

Eigen::MatrixXf toMatrix(const torch::Tensor& t) {
  const auto c = t.detach().contiguous();
  return Eigen::Map<const RowMajor>(c.data_ptr<float>(), c.size(0), c.numel() / c.size(0));
}

Eigen::VectorXf toVector(const torch::Tensor& t) {
  const auto c = t.detach().contiguous();
  return Eigen::Map<const Eigen::VectorXf>(c.data_ptr<float>(), c.numel());
}

// z-scored rows of M (dataset units) as a tensor.
torch::Tensor normalisedRows(const io::FeatureMatrix& M, const std::vector<int>& rows, const Eigen::VectorXf& mean,
                             const Eigen::VectorXf& std) {
  RowMajor out(static_cast<long>(rows.size()), M.cols());
  for (size_t i = 0; i < rows.size(); ++i)
    out.row(static_cast<long>(i)) = (M.row(rows[i]) - mean.transpose()).cwiseQuotient(std.transpose());
  return toTensor(out);
}

generation::MannWeights exportWeights(MannNet& net, const io::Dataset& d) {
  generation::MannWeights w;
  w.experts = net->shape.experts;
  for (int l = 0; l < 3; ++l) {
    w.gating[l] = {toMatrix(net->gating_w[l]), toVector(net->gating_b[l])};
    w.expert[l] = {toMatrix(net->expert_w[l].reshape({-1, net->expert_w[l].size(2)})), toVector(net->expert_b[l])};
  }
  w.x_mean = d.x_mean, w.x_std = d.x_std, w.y_mean = d.y_mean, w.y_std = d.y_std;
  w.input_names = d.input_names, w.output_names = d.output_names;
  return w;
}

MannNet importWeights(const generation::MannWeights& w) {
  const int k = w.experts;
  NetShape s{w.inputSize(), w.outputSize(), k, static_cast<int>(w.gating[0].b.size()),
             static_cast<int>(w.expert[0].b.size()) / k};
  MannNet net(s, 0.0);
  torch::NoGradGuard no_grad;
  for (int l = 0; l < 3; ++l) {
    net->gating_w[l].copy_(toTensor(w.gating[l].w));
    net->gating_b[l].copy_(toTensor(w.gating[l].b.transpose()).view({-1}));
    net->expert_w[l].copy_(toTensor(w.expert[l].w).view_as(net->expert_w[l]));
    net->expert_b[l].copy_(toTensor(w.expert[l].b.transpose()).view_as(net->expert_b[l]));
  }
  return net;
}

double validationLoss(MannNet& net, const torch::Tensor& x, const torch::Tensor& y) {
  if (x.size(0) == 0) return std::numeric_limits<double>::quiet_NaN();
  torch::NoGradGuard no_grad;
  net->eval();
  double sum = 0;
  constexpr int64_t kChunk = 4096;
  for (int64_t i = 0; i < x.size(0); i += kChunk) {
    const int64_t n = std::min(kChunk, x.size(0) - i);
    sum += torch::mse_loss(net->forward(x.narrow(0, i, n)), y.narrow(0, i, n), at::Reduction::Sum).item<double>();
  }
  return sum / static_cast<double>(y.numel());
}

// Checkpoint: network, optimizer, torch's CPU generator (dropout), the history and the shape it belongs to.
constexpr int kHistoryColumns = 6;

torch::Tensor historyTensor(const std::vector<EpochRecord>& h) {
  auto t = torch::zeros({static_cast<int64_t>(h.size()), kHistoryColumns}, torch::kFloat64);
  for (size_t i = 0; i < h.size(); ++i) {
    const double row[kHistoryColumns] = {double(h[i].epoch), h[i].train_loss, h[i].validation_loss,
                                         h[i].learning_rate, h[i].seconds, h[i].samples_per_s};
    for (int c = 0; c < kHistoryColumns; ++c) t[static_cast<int64_t>(i)][c] = row[c];
  }
  return t;
}

std::vector<EpochRecord> historyFromTensor(const torch::Tensor& t) {
  std::vector<EpochRecord> h(static_cast<size_t>(t.size(0)));
  const auto a = t.accessor<double, 2>();
  for (size_t i = 0; i < h.size(); ++i) {
    const auto r = static_cast<int64_t>(i);
    h[i] = {static_cast<int>(a[r][0]), a[r][1], a[r][2], a[r][3], a[r][4], a[r][5]};
  }
  return h;
}

torch::Tensor shapeTensor(const NetShape& s, int64_t train_samples) {
  return torch::tensor({int64_t(s.input), int64_t(s.output), int64_t(s.experts), int64_t(s.gating_hidden),
                        int64_t(s.expert_hidden), train_samples});
}

void saveCheckpoint(const std::filesystem::path& file, MannNet& net, torch::optim::Optimizer& opt,
                    const std::vector<EpochRecord>& history, int64_t train_samples) {
  torch::serialize::OutputArchive ar, net_ar, opt_ar;
  net->save(net_ar);
  opt.save(opt_ar);
  ar.write("network", net_ar);
  ar.write("optimizer", opt_ar);
  ar.write("rng", at::detail::getDefaultCPUGenerator().get_state());
  ar.write("history", historyTensor(history));
  ar.write("shape", shapeTensor(net->shape, train_samples));
  auto tmp = file;
  tmp += ".tmp";
  ar.save_to(tmp.string());
  std::filesystem::rename(tmp, file);
}

std::vector<EpochRecord> loadCheckpoint(const std::filesystem::path& file, MannNet& net, torch::optim::Optimizer& opt,
                                        int64_t train_samples) {
  if (!std::filesystem::is_regular_file(file)) throw io::InputError("cannot read checkpoint " + file.string());
  torch::serialize::InputArchive ar, net_ar, opt_ar;
  torch::Tensor rng, history, shape;
  try {
    ar.load_from(file.string());
    ar.read("shape", shape);
    if (!torch::equal(shape, shapeTensor(net->shape, train_samples))) {
      throw io::InputError(file.string() + ": checkpoint of another network shape or dataset size");
    }
    ar.read("network", net_ar);
    ar.read("optimizer", opt_ar);
    ar.read("rng", rng);
    ar.read("history", history);
  } catch (const c10::Error& e) {
    throw io::InputError(file.string() + ": not a stylewalk training checkpoint (" + e.what_without_backtrace() + ")");
  }
  net->load(net_ar);
  opt.load(opt_ar);
  auto generator = at::detail::getDefaultCPUGenerator();
  generator.set_state(rng);
  return historyFromTensor(history);
}

void printProgress(std::ostream& os, int epoch, int epochs, double fraction, double loss, double val, double rate) {
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth);
  os << "\repoch " << epoch << "/" << epochs << " [" << std::string(filled, '#') << std::string(kWidth - filled, '.')
     << "] " << std::setw(3) << static_cast<int>(100 * fraction) << "%  train " << std::scientific
     << std::setprecision(3) << loss << "  val " << val << std::defaultfloat << "  " << static_cast<long>(rate)
     << " samples/s   " << std::flush;
}

}  // namespace

TrainParams TrainParams::fromConfig(io::Config& c) {
  io::ConfigGroup g = c.group("learn");
  TrainParams p;
  p.epochs = g.integer("epochs", p.epochs, 1, 100000);
  p.batch_size = g.integer("batch_size", p.batch_size, 1, 1 << 20);
  p.seed = static_cast<std::uint64_t>(g.integer("seed", static_cast<int>(p.seed), 0, 1 << 30));
  p.shuffle = g.boolean("shuffle", p.shuffle);
  p.learning_rate = g.number("learning_rate", p.learning_rate, 1e-8, 1.0);
  p.weight_decay = g.number("weight_decay", p.weight_decay, 0.0, 10.0);
  p.restart_period = g.integer("restart_period", p.restart_period, 1, 100000);
  p.restart_multiplier = g.integer("restart_multiplier", p.restart_multiplier, 1, 100);
  p.dropout = g.number("dropout", p.dropout, 0.0, 0.95);
  p.experts = g.integer("experts", p.experts, 1, 64);
  p.gating_hidden = g.integer("gating_hidden", p.gating_hidden, 1, 4096);
  p.expert_hidden = g.integer("expert_hidden", p.expert_hidden, 1, 8192);
  p.checkpoint_every = g.integer("checkpoint_every", p.checkpoint_every, 1, 100000);
  p.threads = g.integer("threads", p.threads, 1, 256);
  p.validate();
  return p;
}

void TrainParams::validate() const {
  auto check = [](bool ok, const char* key) {
    if (!ok) throw io::InputError(std::string("learn.") + key + " is out of range");
  };
  check(epochs >= 1, "epochs");
  check(batch_size >= 1, "batch_size");
  check(learning_rate > 0, "learning_rate");
  check(weight_decay >= 0, "weight_decay");
  check(restart_period >= 1, "restart_period");
  check(restart_multiplier >= 1, "restart_multiplier");
  check(dropout >= 0 && dropout < 1, "dropout");
  check(experts >= 1, "experts");
  check(gating_hidden >= 1, "gating_hidden");
  check(expert_hidden >= 1, "expert_hidden");
  check(checkpoint_every >= 1, "checkpoint_every");
  check(threads >= 1, "threads");
}

WarmRestart cosineWarmRestart(double epoch, int period, int multiplier) {
  double t = epoch, T = period;
  while (t >= T) t -= T, T *= multiplier;
  return {0.5 * (1.0 + std::cos(M_PI * t / T)), static_cast<int>(T)};
}

TrainResult train(const io::Dataset& d, const TrainParams& p, const TrainOptions& o) {
  p.validate();
  d.validate("dataset");
  const auto train_rows = d.rows(false), val_rows = d.rows(true);
  if (train_rows.empty()) throw io::InputError("dataset has no training clips");
  torch::set_num_threads(p.threads);
  at::globalContext().setFlushDenormal(true);  // denormal gradients and Adam moments are slow on the CPU
  torch::manual_seed(p.seed);
  const auto x = normalisedRows(d.X, train_rows, d.x_mean, d.x_std);
  const auto y = normalisedRows(d.Y, train_rows, d.y_mean, d.y_std);
  const auto xv = normalisedRows(d.X, val_rows, d.x_mean, d.x_std);
  const auto yv = normalisedRows(d.Y, val_rows, d.y_mean, d.y_std);
  const int64_t n = x.size(0);
  const int64_t batches = (n + p.batch_size - 1) / p.batch_size;

  MannNet net(NetShape{d.inputSize(), d.outputSize(), p.experts, p.gating_hidden, p.expert_hidden}, p.dropout);
  // torch's AdamW decays by lr * weight_decay; with lr = eta alpha, weight_decay = lambda / alpha gives the
  // AdamWR decay eta * lambda, both annealed by the same eta.
  torch::optim::AdamW opt(net->parameters(), torch::optim::AdamWOptions(p.learning_rate));
  auto& group = static_cast<torch::optim::AdamWOptions&>(opt.param_groups()[0].options());

  TrainResult r;
  if (!o.resume.empty()) r.history = loadCheckpoint(o.resume, net, opt, n);
  if (!o.checkpoint_dir.empty()) io::ensureDirectory(o.checkpoint_dir);

  std::vector<int64_t> order(static_cast<size_t>(n));
  for (int epoch = static_cast<int>(r.history.size()); epoch < p.epochs; ++epoch) {
    std::iota(order.begin(), order.end(), 0);
    if (p.shuffle) {
      std::mt19937_64 gen(p.seed + static_cast<std::uint64_t>(epoch));  // same order after a resume
      std::shuffle(order.begin(), order.end(), gen);
    }
    const auto perm = torch::from_blob(order.data(), {n}, torch::kInt64);
    const double last_val = r.history.empty() ? std::numeric_limits<double>::quiet_NaN() : r.history.back().validation_loss;
    net->train();
    double loss_sum = 0;
    const auto start = Clock::now();
    auto last_print = start;
    for (int64_t b = 0; b < batches; ++b) {
      const auto s = cosineWarmRestart(epoch + static_cast<double>(b) / batches, p.restart_period, p.restart_multiplier);
      const double lambda = p.weight_decay / std::sqrt(static_cast<double>(batches) * s.period);
      group.lr(s.eta * p.learning_rate).weight_decay(lambda / p.learning_rate);
      const int64_t first = b * p.batch_size, size = std::min<int64_t>(p.batch_size, n - first);
      const auto idx = perm.narrow(0, first, size);
      const auto loss = torch::mse_loss(net->forward(x.index_select(0, idx)), y.index_select(0, idx));
      opt.zero_grad();
      loss.backward();
      opt.step();
      loss_sum += loss.item<double>() * static_cast<double>(size);
      const auto now = Clock::now();
      if (o.progress && now - last_print > std::chrono::milliseconds(200)) {
        const double secs = std::chrono::duration<double>(now - start).count();
        printProgress(*o.progress, epoch + 1, p.epochs, double(b + 1) / batches, loss_sum / double(first + size), last_val,
                      double(first + size) / secs);
        last_print = now;
      }
    }
    EpochRecord e;
    e.epoch = epoch + 1;
    e.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    e.samples_per_s = static_cast<double>(n) / e.seconds;
    e.train_loss = loss_sum / static_cast<double>(n);
    e.learning_rate = group.lr();
    e.validation_loss = validationLoss(net, xv, yv);
    r.history.push_back(e);
    if (o.progress) {
      printProgress(*o.progress, e.epoch, p.epochs, 1.0, e.train_loss, e.validation_loss, e.samples_per_s);
      *o.progress << "\n";
    }
    if (!o.checkpoint_dir.empty()) {
      saveCheckpoint(o.checkpoint_dir / "last.pt", net, opt, r.history, n);
      if (e.epoch % p.checkpoint_every == 0 || e.epoch == p.epochs) {
        std::ostringstream name;
        name << "epoch_" << std::setw(4) << std::setfill('0') << e.epoch << ".pt";
        saveCheckpoint(o.checkpoint_dir / name.str(), net, opt, r.history, n);
      }
    }
  }
  r.weights = exportWeights(net, d);
  return r;
}

io::FeatureMatrix predictWithTorch(const generation::MannWeights& w, const io::FeatureMatrix& X) {
  w.validate("predictWithTorch");
  auto net = importWeights(w);
  net->eval();
  torch::NoGradGuard no_grad;
  const RowMajor xn = (X.rowwise() - w.x_mean.transpose()).array().rowwise() / w.x_std.transpose().array();
  const auto yn = net->forward(toTensor(xn)).contiguous();
  RowMajor y = Eigen::Map<const RowMajor>(yn.data_ptr<float>(), yn.size(0), yn.size(1));
  return (y.array().rowwise() * w.y_std.transpose().array()).rowwise() + w.y_mean.transpose().array();
}

}  // namespace stylewalk::learn
