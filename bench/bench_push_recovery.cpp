// Scenario benchmark: the largest lateral chest push (0.2 s) the walking stack survives, per adjustment mode,
// with the NMPC's step-adjustment boxes as configured and shrunk to zero, so that the gain from the NMPC and
// from step adjustment is a number. Prints one table; not a timed test.
// Run: build/bench/bench_push_recovery [max_force_n=70] [step_n=10] [config.toml (default: every key's default)]
// Two push timings on the scripted walk: in double support before the right swing (pushed to the right, the
// swing foot's outward side), and early in a left swing (pushed to the left, towards the swing foot).
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "stylewalk/io/Config.hpp"
#include "stylewalk/walking/Runner.hpp"
#include "stylewalk/walking/Walking.hpp"

namespace sw = stylewalk;

namespace {
struct Scenario {
  const char* name;
  double t_s, dir_deg;
};

// A pushed walk that falls does so within a few steps, but a growing lateral oscillation can take 4 s: the run
// goes on for this long after the push starts, and survived means no fall at all.
constexpr double kObserve = 6.0;  // s

struct Outcome {
  bool survived = false;
  double adjustment_m = 0;  // largest step adjustment of the run
};

Outcome pushed(const sw::robot::MjModelPtr& model, sw::walking::WalkingParams params, const Scenario& s, double f) {
  sw::sim::Plant plant(model, sw::sim::PlantParams{});
  sw::walking::Walking walker(model, params, plant.params().control_dt);
  sw::walking::RunOptions o;
  o.command = "walk";
  o.duration_s = s.t_s + kObserve;
  o.pushes = {{s.t_s, f, 0.2, s.dir_deg, "chest"}};
  o.out = std::filesystem::temp_directory_path() / "stylewalk_bench_push";
  const auto summary = sw::walking::run(plant, walker, o);
  return {!summary["fell"].get<bool>(),
          summary["max_step_adjustment_m"].get<double>()};
}
}  // namespace

int main(int argc, char** argv) {
  const double max_force = argc > 1 ? std::atof(argv[1]) : 70, step = argc > 2 ? std::atof(argv[2]) : 10;
  sw::io::Config config = argc > 3 ? sw::io::Config::fromFile(argv[3]) : sw::io::Config{};
  const sw::walking::WalkingParams configured = sw::walking::WalkingParams::fromConfig(config);
  const auto model = sw::robot::loadModel(sw::robot::defaultModelPath());
  const Scenario scenarios[] = {{"double support, pushed right", 7.7, -90}, {"early left swing, pushed left", 8.75, 90}};
  struct Mode {
    const char* name;
    sw::walking::AdjustMode adjust;
    bool zero_box;
  };
  const Mode modes[] = {{"none", sw::walking::AdjustMode::None, false},
                        {"rhp", sw::walking::AdjustMode::Rhp, false},
                        {"rhp, boxes 0", sw::walking::AdjustMode::Rhp, true},
                        {"mpc", sw::walking::AdjustMode::Mpc, false},
                        {"mpc, boxes 0", sw::walking::AdjustMode::Mpc, true}};
  std::printf("%-32s %-14s %s\n", "push (0.2 s, chest)", "adjustment", "largest survived [N] (step adjustment [m])");
  for (const auto& s : scenarios) {
    for (const auto& m : modes) {
      sw::walking::WalkingParams p = configured;
      p.adjust = m.adjust;
      if (m.zero_box) p.mpc.box_x = p.mpc.box_y_outward = Eigen::Vector2d::Zero();
      double largest = 0, adjustment = 0;
      for (double f = step; f <= max_force + 1e-9; f += step) {
        const Outcome o = pushed(model, p, s, f);
        if (!o.survived) break;
        largest = f, adjustment = o.adjustment_m;
      }
      std::printf("%-32s %-14s %5.0f (%.3f)\n", s.name, m.name, largest, adjustment);
      std::fflush(stdout);
    }
  }
  return 0;
}
