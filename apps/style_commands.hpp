#pragma once
// `stylewalk style-eval`: style fidelity measured. Gait features per gait cycle (style/GaitFeatures) of the
// retargeted mocap of every style and of the robot's executed motion in closed loop (one `walk` per style and
// command, each its own process), a logistic-regression classifier (style/StyleClassifier) cross-validated on
// the mocap by clip and then applied to the robot's runs; style_eval.json, confusion.png, report.md.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

namespace stylewalk::apps {

class StyleEvalCommand {
 public:
  StyleEvalCommand(CLI::App& app, int argc, char** argv);
  // The exit status when `style-eval` was parsed, nullopt otherwise; throws io::InputError for bad input.
  std::optional<int> run() const;

  struct Args {
    std::string out, mocap, model, config, adjust = "mpc";
    std::vector<std::string> styles;                    // empty: the model's
    std::vector<std::string> commands{"forward", "left"};  // --joystick of the robot's walks
    double duration = 20, settle = 3;  // s walked; s after the network starts that are not evaluated
    double l2 = 1.0;
    int folds = 5, jobs = 0;
    bool no_robot = false, render = false;
    std::string command_line;
  };

 private:
  Args a_;
  CLI::App* cmd_ = nullptr;
};

}  // namespace stylewalk::apps
