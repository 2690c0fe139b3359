#pragma once
// The mocap subcommands of `stylewalk`: retarget FILE.bvh, dataset MOCAP_DIR.
#include <CLI/CLI.hpp>
#include <memory>

#include "stylewalk/io/Config.hpp"

struct MocapArgs;

class MocapCommands {
 public:
  // Registers `retarget` and `dataset` on the app; argv is recorded in the dataset's provenance.
  MocapCommands(CLI::App& app, int argc, char** argv);
  bool parsed() const;
  // Runs the parsed one; io::InputError propagates (main exits 2).
  int run();

 private:
  std::shared_ptr<MocapArgs> args_;
  CLI::App* retarget_ = nullptr;
  CLI::App* dataset_ = nullptr;
};
