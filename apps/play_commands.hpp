#pragma once
// `stylewalk play`: the whole stack live in a window (network, NMPC in its thread, control at 500 Hz, paced to
// the wall clock), driven by the keyboard and the mouse, or by a scripted input file through the same code; the
// run is written as an ordinary run folder (log, summary with the commands and pushes as they came, report).
#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "stylewalk/sim/Viewer.hpp"

namespace stylewalk::apps {

class PlayCommand {
 public:
  explicit PlayCommand(CLI::App& app);
  // The exit status when `play` was parsed, nullopt otherwise; throws io::InputError for bad input.
  std::optional<int> run() const;

  struct Args {
    std::string out = "out/play", config, adjust = "mpc", style, model, input;
    std::vector<double> screenshots;  // s of simulated time
    double duration = 3600;  // s
    double fps = 30;         // window frames per second, at most
    bool lockstep = false;
    sim::ViewParams view;
    bool effects = false;  // shadows and reflections
  };

 private:
  Args a_;
  CLI::App* cmd_ = nullptr;
};

}  // namespace stylewalk::apps
