#pragma once
// The estimation subcommands of `stylewalk`: record-joints (a 1 kHz joint dataset of the scripted
// walk) and tune-kf (GA tuning of the joint Kalman filters on it).
#include <CLI/CLI.hpp>
#include <memory>

#include "stylewalk/io/Config.hpp"

class EstimationCommands {
 public:
  explicit EstimationCommands(CLI::App& app);
  bool parsed() const;
  int run();  // io::InputError propagates (main exits 2)

 private:
  struct Args;
  std::shared_ptr<Args> a_;
  CLI::App* record_ = nullptr;
  CLI::App* tune_ = nullptr;
};
