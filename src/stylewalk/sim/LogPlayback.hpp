#pragma once
// A run folder played back for the eye (the offscreen `render`, the `view` window): the log row at a time set
// into MuJoCo's data, and what the overlays draw from the log and summary.json. Needs the log's t, base_* and
// s_<joint> columns; every overlay column is optional (a log without it draws nothing for it).
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "stylewalk/io/Image.hpp"
#include "stylewalk/io/TickLog.hpp"

namespace stylewalk::sim {

// Which overlays to draw (each a key in the `view` window).
struct Overlays {
  bool push = true;       // the push force, an arrow at the chest
  bool footsteps = true;  // nominal (grey) and adjusted (green) landings of the next seconds, summary.json
  bool com = true;        // the CoM reference over the next second (blue) and the measured CoM (white)
  bool zmp = true;        // reference (orange) and measured (red) ZMP on the ground
  bool forces = true;     // the feet's contact forces (yellow arrows)
  bool swing = true;      // the desired foot trajectories over the next second (magenta)
};

// "all", "none" or a comma-separated list of push, footsteps, com, zmp, forces, swing; throws io::InputError
// naming a bad item.
Overlays parseOverlays(const std::string& list);

struct Footstep {
  double t_on = 0, yaw = 0;
  Eigen::Vector2d nominal, adjusted;
};

// What a live run shows beyond its log row (`stylewalk play`): the plan's landings of the next seconds and the
// CoM it will follow over the next second (in mpc: the NMPC's).
struct PlanPreview {
  std::vector<Footstep> steps;
  std::vector<Eigen::Vector3d> com;
};

class LogPlayback {
 public:
  // The columns the playback reads, for io::readLog's thinned reader (absent optional ones are left out).
  static std::vector<std::string> columnsOf(const std::filesystem::path& log_file);
  // `log` from the run folder's log.csv; `footsteps` from its summary.json (none when absent). Throws
  // io::InputError when the log lacks a needed column or has no rows, or the model a joint.
  LogPlayback(const mjModel* m, io::LogTable log, std::vector<Footstep> footsteps = {});
  // A run folder: log.csv read thinned to `min_dt` s, summary.json's footsteps.
  static LogPlayback fromRun(const mjModel* m, const std::filesystem::path& dir, double min_dt);

  double startTime() const { return log_.rows.front()[t_]; }
  double endTime() const { return log_.rows.back()[t_]; }
  size_t rows() const { return log_.rows.size(); }
  size_t rowAt(double t) const;  // the last row at or before t (the first one before the log starts)
  double time(size_t row) const { return log_.rows[row][t_]; }
  void setState(size_t row, mjData* d) const;  // qpos from the row, then mj_forward
  Eigen::Vector3d push(size_t row) const;      // world N (zero without push columns)
  // Appends the row's overlays to the scene (as many as it has room for).
  void addOverlays(size_t row, const mjModel* m, const mjData* d, mjvScene* scn, const Overlays& o) const;
  // Live: the log becomes this one row, the footsteps and the CoM path the preview's.
  void setLive(std::vector<double> row, PlanPreview preview);

 private:
  int optional(const char* name) const;  // column index or -1
  Eigen::Vector3d vec(size_t row, int col, int n = 3) const;

  const mjModel* m_;
  io::LogTable log_;
  std::vector<Footstep> footsteps_;
  std::vector<Eigen::Vector3d> com_path_;  // live: drawn instead of the log's CoM reference
  int t_, base_;
  std::vector<int> joint_cols_, joint_adr_;
  int push_, com_ref_, com_, zmp_ref_, zmp_meas_, l_force_, r_force_, l_sole_, r_sole_, l_des_, r_des_;
};

// The landings of a run's summary.json (none when it has no footsteps or no summary).
std::vector<Footstep> footstepsOf(const std::filesystem::path& summary_file);

// The camera of `render` and `view`: from behind on the left, following the base (follow() each frame).
mjvCamera followCamera();
void follow(mjvCamera& cam, const mjData* d);

// The pixels of a viewport just rendered, top row first.
io::Image readPixels(const mjrRect& viewport, const mjrContext& con);

// Geoms appended to a scene (nothing when it is full).
void addArrow(mjvScene* scn, const Eigen::Vector3d& from, const Eigen::Vector3d& to, const float rgba[4], double width);
void addCapsule(mjvScene* scn, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const float rgba[4], double radius);
void addSphere(mjvScene* scn, const Eigen::Vector3d& at, const float rgba[4], double radius);

}  // namespace stylewalk::sim
