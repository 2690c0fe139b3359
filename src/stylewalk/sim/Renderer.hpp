#pragma once
// Offscreen rendering (OSMesa: no X needed) of a run's log into PNG frames, a contact sheet and, where
// ffmpeg is installed, an MP4.
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stylewalk/io/TickLog.hpp"
#include "stylewalk/robot/MujocoModel.hpp"
#include "stylewalk/sim/LogPlayback.hpp"

namespace stylewalk::sim {

struct RenderParams {
  int width = 640, height = 480;
  double fps = 30;
  bool frames = true;      // write frames/frame_NNNNN.png
  bool video = true;       // write video.mp4 when ffmpeg is on PATH
  int sheet_tiles = 12;    // frames in contact_sheet.png
  Overlays overlays = parseOverlays("push");  // `render --overlays`
  // Optional, per log row: end points of line segments (pairs, world) drawn as thin capsules, e.g. the human
  // skeleton next to the robot (stylewalk retarget).
  std::vector<std::vector<Eigen::Vector3d>> overlay;
};

struct RenderResult {
  int frames = 0;
  std::filesystem::path contact_sheet, video;  // video empty when not written
};

// Renders the robot state of each sampled log row (LogPlayback: columns base_*, s_<joint>, the overlays'
// optional ones; `footsteps` from the run's summary.json); throws io::InputError when the log lacks a column.
RenderResult renderLog(const robot::MjModelPtr& model, io::LogTable log, const std::filesystem::path& out,
                       const RenderParams& p, std::vector<Footstep> footsteps = {});

// Several runs side by side, in `cols` columns of tiles of p.width x p.height, each with the same camera
// following its own robot and labelled: from t0 to t1 s at p.fps into OUT/video.mp4 (ffmpeg), and the grid at
// each of `sheet_times` (one under the other) into OUT/contact_sheet.png. A run whose log ends earlier (a
// fall) holds its last row. Throws io::InputError for a run folder without log.csv.
struct GridRun {
  std::string label;
  std::filesystem::path dir;
};
RenderResult renderGrid(const robot::MjModelPtr& model, const std::vector<GridRun>& runs, const std::filesystem::path& out,
                        const RenderParams& p, int cols, double t0, double t1, const std::vector<double>& sheet_times);

}  // namespace stylewalk::sim
