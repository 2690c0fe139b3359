#pragma once
// `stylewalk sweep`: the push-recovery map. For every adjustment mode, push direction and gait phase, the largest
// chest push a walk survives, found on a force grid; each case is a `stylewalk walk` of its own process, its
// result kept atomically as it finishes, so that a rerun skips what is done.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

namespace stylewalk::apps {

class SweepCommand {
 public:
  explicit SweepCommand(CLI::App& app);
  // The exit status when `sweep` was parsed, nullopt otherwise; throws io::InputError for bad input.
  std::optional<int> run() const;

  struct Args {
    std::string out, scenario;
    std::vector<std::string> modes{"none", "rhp", "mpc"};
    std::vector<double> directions{0, 45, 90, 135, 180, 225, 270, 315};
    int phases = 12;
    double push_duration = 0.2, max_force = 150, force_step = 10, steady = 8;
    std::string body = "chest";
    int jobs = 0;  // 0: the core count
  };

 private:
  Args a_;
  CLI::App* cmd_ = nullptr;
};

}  // namespace stylewalk::apps
