#pragma once
// `stylewalk generate`: trajectory generation alone, no physics. The MANN driven by a joystick
// (a preset or a schedule file), regenerated every delta_DNN from the state at the merge index as in the
// closed loop; writes the generated base, joints and contacts as the project's log, summary.json and a render.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace stylewalk::apps {

class GenerateCommand {
 public:
  explicit GenerateCommand(CLI::App& app);
  // The exit status when `generate` was parsed, nullopt otherwise; throws io::InputError for bad input.
  std::optional<int> run() const;

 private:
  struct Args {
    std::string joystick = "forward", out, model, config, style;
    double duration = 10;
    bool no_render = false;
  };
  Args a_;
  CLI::App* cmd_ = nullptr;
};

}  // namespace stylewalk::apps
