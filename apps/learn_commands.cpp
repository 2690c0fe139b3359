#include "learn_commands.hpp"

#include <chrono>
#include <iostream>

#include "config_keys.hpp"
#include "stylewalk/io/Files.hpp"
#include "stylewalk/io/Plot.hpp"
#include "stylewalk/learn/Training.hpp"

namespace stylewalk::apps {

namespace {

using Json = nlohmann::json;

Json historyJson(const std::vector<learn::EpochRecord>& h) {
  auto finite = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  Json a = Json::array();
  for (const auto& e : h) {
    a.push_back({{"epoch", e.epoch}, {"train_loss", e.train_loss}, {"validation_loss", finite(e.validation_loss)},
                 {"learning_rate", e.learning_rate}, {"seconds", e.seconds}, {"samples_per_s", e.samples_per_s}});
  }
  return a;
}

void plotLoss(const std::filesystem::path& png, const std::vector<learn::EpochRecord>& h) {
  io::PlotSeries train{"training (dropout on)", {}, {}}, val{"validation", {}, {}};
  for (const auto& e : h) {
    train.x.push_back(e.epoch), train.y.push_back(e.train_loss);
    val.x.push_back(e.epoch), val.y.push_back(e.validation_loss);
  }
  io::writeLinePlot(png, {train, val}, {"MANN training: MSE of the z-scored outputs", "epoch", "loss", true});
}

}  // namespace

LearnCommands::LearnCommands(CLI::App& app) : generate_(app) {
  auto* c = train_cmd_ = app.add_subcommand("train", "train the MANN on a dataset folder (stylewalk dataset)");
  auto& a = train_;
  c->add_option("DATASET", a.dataset, "dataset folder (dataset.json, inputs.f32, outputs.f32)")->required();
  c->add_option("--out", a.out, "output folder: model.mann, loss.png, checkpoints/, summary.json")->required();
  c->add_option("--config", a.config, "TOML configuration (keys learn.*, documented in config/default.toml)");
  c->add_option("--epochs", a.epochs, "epochs in all, counting those of a resumed checkpoint (default learn.epochs)")
      ->check(CLI::PositiveNumber);
  c->add_option("--batch-size", a.batch_size, "samples per step (default learn.batch_size)")->check(CLI::PositiveNumber);
  c->add_option("--seed", a.seed, "random seed (default learn.seed)")->check(CLI::NonNegativeNumber);
  c->add_option("--threads", a.threads, "torch threads (default learn.threads)")->check(CLI::PositiveNumber);
  c->add_option("--resume", a.resume, "checkpoint to continue from (OUT/checkpoints/last.pt of an earlier run)");
  c->add_flag("--shuffle", a.shuffle, "a new sample order every epoch (default learn.shuffle)");
  c->add_flag("--quiet", a.quiet, "no progress bar");
}

std::optional<int> LearnCommands::run() const {
  if (const auto rc = generate_.run()) return rc;
  if (!train_cmd_->parsed()) return std::nullopt;
  const auto& a = train_;
  io::Config config = a.config.empty() ? io::Config{} : io::Config::fromFile(a.config);
  auto p = learn::TrainParams::fromConfig(config);
  acceptEveryKey(config);  // one config file serves every subcommand
  config.rejectUnknown();
  if (a.epochs > 0) p.epochs = a.epochs;
  if (a.batch_size > 0) p.batch_size = a.batch_size;
  if (a.seed >= 0) p.seed = static_cast<std::uint64_t>(a.seed);
  if (a.threads > 0) p.threads = a.threads;
  if (a.shuffle) p.shuffle = true;
  const auto dataset = io::readDataset(a.dataset);  // everything is read and checked before any output
  const std::filesystem::path out = a.out;
  io::ensureDirectory(out);

  const auto start = std::chrono::steady_clock::now();
  learn::TrainOptions o{out / "checkpoints", a.resume, a.quiet ? nullptr : &std::cerr};
  auto r = learn::train(dataset, p, o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const auto& last = r.history.back();
  double seconds = 0, samples = 0;
  for (const auto& e : r.history) seconds += e.seconds, samples += e.samples_per_s * e.seconds;
  const Json params = {{"epochs", p.epochs},         {"batch_size", p.batch_size},
                       {"seed", p.seed},             {"shuffle", p.shuffle},
                       {"learning_rate", p.learning_rate}, {"weight_decay", p.weight_decay},
                       {"restart_period", p.restart_period}, {"restart_multiplier", p.restart_multiplier},
                       {"dropout", p.dropout},       {"experts", p.experts},
                       {"gating_hidden", p.gating_hidden}, {"expert_hidden", p.expert_hidden},
                       {"threads", p.threads}};
  r.weights.meta = {{"dataset", std::filesystem::absolute(a.dataset).string()},
                    {"dataset_meta", dataset.meta},
                    {"train", params},
                    {"epochs_trained", last.epoch},
                    {"final_train_loss", last.train_loss},
                    {"final_validation_loss", std::isfinite(last.validation_loss) ? Json(last.validation_loss) : Json()}};
  generation::writeMann(out / "model.mann", r.weights);
  plotLoss(out / "loss.png", r.history);
  Json summary = {{"command", "train"},
                  {"dataset", std::filesystem::absolute(a.dataset).string()},
                  {"train_samples", dataset.rows(false).size()},
                  {"validation_samples", dataset.rows(true).size()},
                  {"input_size", dataset.inputSize()},
                  {"output_size", dataset.outputSize()},
                  {"params", params},
                  {"resumed_from", a.resume.empty() ? Json() : Json(a.resume)},
                  {"epochs", historyJson(r.history)},
                  {"final_train_loss", last.train_loss},
                  {"final_validation_loss", r.weights.meta["final_validation_loss"]},
                  {"samples_per_s", seconds > 0 ? samples / seconds : 0.0},
                  {"seconds_per_epoch", seconds / static_cast<double>(r.history.size())},
                  {"wall_time_s", wall},
                  {"model", "model.mann"},
                  {"loss_plot", "loss.png"}};
  io::writeFileAtomically(out / "summary.json", summary.dump(2) + "\n");
  std::cout << "train: " << last.epoch << " epochs, training loss " << last.train_loss << ", validation loss "
            << summary["final_validation_loss"].dump() << ", " << static_cast<long>(summary["samples_per_s"].get<double>())
            << " samples/s; model in " << (out / "model.mann").string() << "\n";
  return 0;
}

}  // namespace stylewalk::apps
