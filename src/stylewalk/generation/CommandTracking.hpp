#pragma once
// How well the walking followed each joystick command (summary.json "tracking"): one entry per command of
// the schedule with the commanded motion and facing, the achieved mean velocity in the heading frame (the
// heading the caller gives: generate the network's base yaw, walk the true feet's mean yaw; forward, lateral)
// and the heading's rate, over the segment after its first `settle_s`; the start latency (command to the first
// lift-off), the steps (touchdowns after at least min_lift_s off the ground), the stop latency (a stop command
// to the last touchdown after which both feet stay down); and the same against the training set's reference for
// that motion type (mocap/CommandReference, scaled by the run's gamma and eta).
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "stylewalk/generation/Joystick.hpp"

namespace stylewalk::generation {

std::filesystem::path defaultCommandReferencePath();  // models/mann/command_reference.json
// Throws io::InputError naming the file when it is missing or not a command reference.
nlohmann::json readCommandReference(const std::filesystem::path& file);

struct TrackingParams {
  double settle_s = 2.0;          // s after a command's start left out of its mean velocities (the transition)
  double spatial_scaling = 0.6;   // gamma of the run
  double time_scaling = 3.0;      // eta of the run
  // s a foot must stay off the ground for a lift-off (and its next landing a step): a lightly loaded foot of a
  // standing robot flickers across the force threshold, which is no step (the shortest swing: 0.3 s at eta 3)
  double min_lift_s = 0.1;
  nlohmann::json reference;       // readCommandReference(); null: no ratios
};

class CommandTracker {
 public:
  // `t0`: the robot time at which the schedule's time 0 is (walk: the network's start).
  CommandTracker(const JoystickSchedule& schedule, double t0, TrackingParams p);
  // One sample of the robot (world xy, heading yaw, feet on the ground), in time order; a few per step suffice.
  void add(double t, const Eigen::Vector2d& base_xy, double yaw, bool left_down, bool right_down);
  nlohmann::json summary() const;  // the segments up to the last sample

 private:
  struct Segment {
    double t_start = 0, t_end = 0;  // robot time of the command and of its last sample
    JoystickInput command;
    double distance_x = 0, distance_y = 0, yaw_change = 0, measured_s = 0;  // after settle_s, heading frame
    double first_lift_off = -1, last_touchdown = -1;  // robot time, -1: none
    int touchdowns = 0;
    bool ends_down = false;                            // both feet down at its last sample
  };
  void startSegment(size_t index, double t);
  nlohmann::json segmentJson(const Segment& s) const;

  const JoystickSchedule& schedule_;
  double t0_;
  TrackingParams p_;
  std::vector<Segment> segments_;
  size_t command_ = 0;
  bool has_last_ = false;
  double last_t_ = 0, last_yaw_ = 0;
  Eigen::Vector2d last_xy_ = Eigen::Vector2d::Zero();
  bool last_down_[2] = {true, true};  // the sample's
  bool lifted_[2] = {false, false};    // off the ground for min_lift_s at least
  double off_since_[2] = {0, 0};       // robot time of the first sample off the ground
};

}  // namespace stylewalk::generation
