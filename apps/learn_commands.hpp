#pragma once
// The learning subcommands of the `stylewalk` command line: `train`, and `generate`
// (generate_commands.hpp).
#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "generate_commands.hpp"
#include "stylewalk/io/Config.hpp"

namespace stylewalk::apps {

class LearnCommands {
 public:
  explicit LearnCommands(CLI::App& app);  // registers the subcommands
  // The exit status when one of these subcommands was parsed, nullopt otherwise. Throws io::InputError
  // for bad input (the caller exits 2).
  std::optional<int> run() const;

 private:
  struct TrainArgs {
    std::string dataset, out, config, resume;
    int epochs = 0, batch_size = 0, seed = -1, threads = 0;  // 0 / -1: the config's value
    bool shuffle = false, quiet = false;
  };
  TrainArgs train_;
  CLI::App* train_cmd_ = nullptr;
  GenerateCommand generate_;
};

}  // namespace stylewalk::apps
