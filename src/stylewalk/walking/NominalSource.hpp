#pragma once
// Where the walking stack's nominal plan comes from (the trajectory generation layer): the scripted
// SimplePlanner's whole walk at once (ScriptedNominal), or the network's trajectory regenerated every delta_DNN
// (MannNominal). The rest of the stack treats both alike.
#include <nlohmann/json.hpp>

#include "stylewalk/control/Plan.hpp"
#include "stylewalk/generation/Joystick.hpp"
#include "stylewalk/generation/SimplePlanner.hpp"
#include "stylewalk/io/Timing.hpp"
#include "stylewalk/robot/State.hpp"

namespace stylewalk::walking {

class NominalSource {
 public:
  virtual ~NominalSource() = default;
  virtual const char* name() const = 0;  // summary.json "planner"
  virtual double walkStart() const = 0;  // s: the first lift-off, or the network's start
  virtual double duration() const = 0;   // s: the walk's length (the run's default --duration)
  // A new nominal can replace the plan's future at t (a scripted plan never changes).
  virtual bool changes(double t) = 0;
  // The new nominal into the future of `plan` (steps keep their indices); true if it changed.
  virtual bool update(double t, control::Plan& plan) = 0;
  // The steps on the ground by t in the followed plan `control`, and where the nominal's base ends at t.
  virtual int steps(const control::Plan& control, double t) const = 0;
  virtual Eigen::Vector2d finalBase(double t) const = 0;
  virtual void observe(const robot::TrueState&) {}  // the true motion, at 50 Hz (the joystick's tracking)
  // A live joystick command from robot time t on (`stylewalk play`); false when the source takes none.
  virtual bool command(double /*t*/, const generation::JoystickInput& /*in*/, double /*ramp*/) { return false; }
  virtual const std::vector<std::string>& styles() {  // the styles a live command may name (none: one style)
    static const std::vector<std::string> kNone;
    return kNone;
  }
  virtual void addSummary(nlohmann::json&, double /*t_end*/) const {}
  virtual void addTimings(io::TimingTable&) const {}
};

// The SimplePlanner's walk: fixed from the start.
class ScriptedNominal final : public NominalSource {
 public:
  explicit ScriptedNominal(const generation::SimplePlan& plan)
      : walk_start_(std::min(plan.plan.feet[0].steps.front().t_off, plan.plan.feet[1].steps.front().t_off)),
        end_time_(plan.end_time),
        swings_(plan.swings),
        final_base_(plan.final_base_xy) {}
  const char* name() const override { return "simple"; }
  double walkStart() const override { return walk_start_; }
  double duration() const override { return end_time_; }
  bool changes(double) override { return false; }
  bool update(double, control::Plan&) override { return false; }
  int steps(const control::Plan&, double) const override { return swings_; }
  Eigen::Vector2d finalBase(double) const override { return final_base_; }

 private:
  double walk_start_, end_time_;
  int swings_;
  Eigen::Vector2d final_base_;
};

}  // namespace stylewalk::walking
