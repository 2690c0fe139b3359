#include "stylewalk/walking/Report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "stylewalk/io/Config.hpp"
#include "stylewalk/io/Files.hpp"
#include "stylewalk/io/Plot.hpp"
#include "stylewalk/io/TickLog.hpp"
#include "stylewalk/math/SO3.hpp"

namespace stylewalk::walking {

namespace {
using Json = nlohmann::json;
constexpr double kGap = std::numeric_limits<double>::quiet_NaN();  // breaks a plotted line
constexpr double kFootLength = 0.233, kFootWidth = 0.097;          // m, the NMPC's contact rectangle
constexpr double kFigurePeriod = 0.02;                             // s between the log rows the figures use
// the joints of the posture figures: torso, then arms
constexpr std::array<const char*, 7> kPostureJoints = {"torso_pitch", "torso_roll", "torso_yaw", "l_shoulder_pitch",
                                                       "r_shoulder_pitch", "l_elbow", "r_elbow"};

// Appends the outline of a foot (sole origin x, y, heading yaw) to a series.
void addFoot(io::PlotSeries& s, double x, double y, double yaw) {
  const double c = std::cos(yaw), n = std::sin(yaw);
  for (const auto& [u, v] : {std::pair{1, 1}, {-1, 1}, {-1, -1}, {1, -1}, {1, 1}}) {
    const double a = 0.5 * kFootLength * u, b = 0.5 * kFootWidth * v;
    s.x.push_back(x + c * a - n * b);
    s.y.push_back(y + n * a + c * b);
  }
  s.x.push_back(kGap), s.y.push_back(kGap);
}

io::PlotSeries series(const std::string& label, io::Rgb color) {
  io::PlotSeries s;
  s.label = label, s.color = color, s.auto_color = false;
  return s;
}

// The row of the log at time t (the last one before it).
const std::vector<double>& rowAt(const io::LogTable& log, double t) {
  const int c = log.column("t");
  size_t i = 0;
  while (i + 1 < log.rows.size() && log.rows[i + 1][c] <= t) ++i;
  return log.rows.at(i);
}

// Two isolated white points that widen the shorter axis so that a metre is as long on both: the plot scales
// its axes to the data, and feet drawn on unequal axes look sheared.
io::PlotSeries equalAspect(const std::vector<io::PlotSeries>& all, double width_over_height) {
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (const auto& s : all)
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      lo[0] = std::min(lo[0], s.x[i]), hi[0] = std::max(hi[0], s.x[i]);
      lo[1] = std::min(lo[1], s.y[i]), hi[1] = std::max(hi[1], s.y[i]);
    }
  auto frame = series("", {255, 255, 255});
  if (lo[0] > hi[0]) return frame;
  const double w = std::max({hi[0] - lo[0], (hi[1] - lo[1]) * width_over_height, 0.1});
  const double h = w / width_over_height, cx = 0.5 * (lo[0] + hi[0]), cy = 0.5 * (lo[1] + hi[1]);
  frame.x = {cx - 0.5 * w, kGap, cx + 0.5 * w};
  frame.y = {cy - 0.5 * h, kGap, cy + 0.5 * h};
  return frame;
}

void writeTopView(const std::filesystem::path& dir, const Json& s, const io::LogTable& log) {
  auto nominal = series("nominal footsteps", {150, 150, 150}), adjusted = series("adjusted footsteps", {30, 90, 200});
  for (const auto& f : s.at("footsteps")) {
    addFoot(nominal, f.at("nominal")[0], f.at("nominal")[1], f.at("yaw"));
    addFoot(adjusted, f.at("adjusted")[0], f.at("adjusted")[1], f.at("yaw"));
  }
  auto ref = series("CoM reference", {230, 140, 20}), truth = series("CoM (true)", {20, 20, 20});
  const int rx = log.column("com_ref_x"), ry = log.column("com_ref_y"), tx = log.column("com_x"), ty = log.column("com_y");
  const int t = log.column("t");
  const double until = s.at("fell").get<bool>() ? s.at("fall_time_s").get<double>() : 1e300;  // not the fall itself
  for (size_t i = 0; i < log.rows.size() && log.rows[i][t] <= until; ++i) {
    ref.x.push_back(log.rows[i][rx]), ref.y.push_back(log.rows[i][ry]);
    truth.x.push_back(log.rows[i][tx]), truth.y.push_back(log.rows[i][ty]);
  }
  // a push: an arrow from the CoM, 5 mm per newton, in the push direction (relative to the heading)
  auto pushes = series("pushes (5 mm/N)", {210, 30, 30});
  const int qw = log.column("base_qw");
  for (const auto& p : s.at("pushes")) {
    if (!p.at("applied").get<bool>()) continue;
    const auto& r = rowAt(log, p.at("t_s"));
    const double heading = 2 * std::atan2(r[qw + 3], r[qw]), dir = heading + p.at("dir_deg").get<double>() * M_PI / 180;
    const double len = 0.005 * p.at("force_n").get<double>(), x0 = r[tx], y0 = r[ty];
    const double x1 = x0 + len * std::cos(dir), y1 = y0 + len * std::sin(dir);
    for (const double side : {0.85, -0.85}) {  // shaft, then one barb per side
      pushes.x.insert(pushes.x.end(), {x0, x1, x1 - 0.2 * len * std::cos(dir + side), kGap});
      pushes.y.insert(pushes.y.end(), {y0, y1, y1 - 0.2 * len * std::sin(dir + side), kGap});
    }
  }
  std::vector<io::PlotSeries> all = {nominal, adjusted, ref, truth};
  if (!pushes.x.empty()) all.push_back(pushes);
  all.push_back(equalAspect(all, 1.35));  // the plot area of 900 x 700 px, axes and margins off
  io::writeLinePlot(dir / "topview.png", all, {"top view: footsteps, CoM, pushes", "x (m)", "y (m)", false, 900, 700});
}

void writePosture(const std::filesystem::path& png, const io::LogTable& log, const std::vector<std::string>& joints,
                  const std::string& title) {
  std::vector<io::PlotSeries> all;
  const int t = log.column("t");
  for (size_t j = 0; j < joints.size(); ++j) {
    auto measured = series(joints[j], io::plotColor(static_cast<int>(j)));
    auto nominal = series("", io::plotColor(static_cast<int>(j)));
    const int m = log.column("s_" + joints[j]), n = log.column("posture_" + joints[j]);
    for (size_t i = 0; i < log.rows.size(); ++i) {
      measured.x.push_back(log.rows[i][t]), measured.y.push_back(log.rows[i][m]);
      // the nominal dashed: every other 0.1 s
      const bool on = static_cast<long>(log.rows[i][t] / 0.1) % 2 == 0;
      nominal.x.push_back(log.rows[i][t]), nominal.y.push_back(on ? log.rows[i][n] : kGap);
    }
    all.push_back(measured), all.push_back(nominal);
  }
  io::writeLinePlot(png, all, {title + " (solid: measured; dashed: nominal posture)", "t (s)", "rad", false, 900, 540});
}

std::string number(const Json& j, int precision = 3);

// Commanded (the reference of each joystick segment) against achieved (the true base and feet over 1 s windows,
// up to a fall) forward velocity and yaw rate. False without a tracking summary.
bool writeTracking(const std::filesystem::path& png, const Json& s, const io::LogTable& log) {
  if (!s.contains("tracking")) return false;
  const double t0 = s.at("mann").at("start_time_s").get<double>();
  auto v_ref = series("commanded forward velocity (reference, m/s)", {230, 140, 20});
  auto w_ref = series("commanded yaw rate (reference, rad/s)", {150, 60, 200});
  for (const auto& g : s.at("tracking").at("segments")) {
    const double a = t0 + g.at("t_s").get<double>(), b = a + g.at("duration_s").get<double>();
    const Json ref = g.value("reference", Json::object());
    const bool stop = g.at("type") == "stop";
    const double v = ref.contains("forward_velocity_mps") ? ref["forward_velocity_mps"].get<double>() : stop ? 0.0 : kGap;
    const double w = ref.contains("yaw_rate_deg_s") ? ref["yaw_rate_deg_s"].get<double>() * M_PI / 180 : stop ? 0.0 : kGap;
    v_ref.x.insert(v_ref.x.end(), {a, b, kGap}), v_ref.y.insert(v_ref.y.end(), {v, v, kGap});
    w_ref.x.insert(w_ref.x.end(), {a, b, kGap}), w_ref.y.insert(w_ref.y.end(), {w, w, kGap});
  }
  auto v = series("achieved forward velocity (1 s mean, m/s)", {20, 20, 20});
  auto w = series("achieved yaw rate (1 s mean, rad/s)", {30, 90, 200});
  const int t = log.column("t"), x = log.column("base_x"), y = log.column("base_y"), ly = log.column("l_sole_yaw"),
            ry = log.column("r_sole_yaw");
  // the heading is the true feet's mean yaw, as in summary.json's tracking (the pelvis swings within a step)
  const auto yaw = [&](size_t i) { return math::meanAngle(log.rows[i][ly], log.rows[i][ry]); };
  const double until = s.at("fell").get<bool>() ? s.at("fall_time_s").get<double>() : 1e300;
  constexpr double kWindow = 1.0;  // s
  for (size_t i = 0, j = 0; i < log.rows.size() && log.rows[i][t] <= until; ++i) {
    while (j < i && log.rows[j + 1][t] <= log.rows[i][t] - kWindow) ++j;
    if (log.rows[i][t] - log.rows[j][t] < kWindow - 1e-9) continue;
    const double dt = log.rows[i][t] - log.rows[j][t], turn = math::wrapAngle(yaw(i) - yaw(j));
    const double h = yaw(j) + 0.5 * turn;
    const double dx = log.rows[i][x] - log.rows[j][x], dy = log.rows[i][y] - log.rows[j][y];
    v.x.push_back(log.rows[i][t] - 0.5 * dt), v.y.push_back((std::cos(h) * dx + std::sin(h) * dy) / dt);
    w.x.push_back(log.rows[i][t] - 0.5 * dt), w.y.push_back(turn / dt);
  }
  io::writeLinePlot(png, {v_ref, v, w_ref, w}, {"joystick tracking", "t (s)", "m/s, rad/s", false, 900, 540});
  return true;
}

std::string trackingTable(const Json& s) {
  std::ostringstream md;
  md << "\n## Joystick tracking\n\nPer command: the true base's mean velocity along the heading (the true feet's mean "
     << "yaw) and the heading's rate after "
     << "the first " << number(s["tracking"].at("settle_s"), 1) << " s, against the training set's reference for the "
     << "motion type (scaled by gamma and eta); start latency: command to the first lift-off; stop latency: stop "
     << "command to the last touchdown, both feet down from then on (a foot counts as lifted once off the ground for "
     << number(s["tracking"].value("min_lift_s", 0.0), 2) << " s).\n\n| t (s) | command | duration (s) | forward "
     << "(m/s) | reference | ratio | yaw rate (deg/s) | reference | ratio | start latency (s) | stop latency (s) |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& g : s["tracking"].at("segments")) {
    const Json ref = g.value("reference", Json::object());
    md << "| " << number(g.at("t_s"), 1) << " | " << g.at("type").get<std::string>() << " | "
       << number(g.at("duration_s"), 1) << " | " << number(g.at("forward_velocity_mps")) << " | "
       << number(ref.value("forward_velocity_mps", Json())) << " | " << number(g.value("velocity_ratio", Json()), 2)
       << " | " << number(g.at("yaw_rate_deg_s"), 1) << " | " << number(ref.value("yaw_rate_deg_s", Json()), 1) << " | "
       << number(g.value("yaw_rate_ratio", Json()), 2) << " | " << number(g.at("start_latency_s"), 2) << " | "
       << number(g.at("stop_latency_s"), 2) << " |\n";
  }
  md << "\n![tracking](tracking.png)\n";
  return md.str();
}

// The GA convergence of the Kalman filter tuning the run used (tune-kf's history.csv: best objective G per
// generation per joint): the left-leg joints, as the paper's figure. False if the summary names no history or
// the file is gone or not tune-kf's.
bool writeKalmanHistory(const std::filesystem::path& png, const Json& s) {
  if (!s.contains("kalman_tuning") || !s["kalman_tuning"].value("history", Json()).is_string()) return false;
  const std::filesystem::path csv = s["kalman_tuning"]["history"].get<std::string>();
  if (!std::filesystem::is_regular_file(csv)) return false;
  io::LogTable h;
  try {
    h = io::readLog(csv);
    h.column("generation");
  } catch (const std::exception&) {
    return false;
  }
  std::vector<io::PlotSeries> all;
  for (const char* joint : {"l_hip_pitch", "l_hip_roll", "l_hip_yaw", "l_knee", "l_ankle_pitch", "l_ankle_roll"}) {
    const auto it = std::find(h.columns.begin(), h.columns.end(), joint);
    if (it == h.columns.end()) continue;
    auto line = series(joint, io::plotColor(static_cast<int>(all.size())));
    const int g = h.column("generation"), j = static_cast<int>(it - h.columns.begin());
    // G is negative and improves by a few per cent: its gain over the first generation, in % of |G_0|
    const double g0 = h.rows.empty() ? 0.0 : h.rows.front()[j];
    for (const auto& row : h.rows) line.x.push_back(row[g]), line.y.push_back(100 * (row[j] - g0) / std::abs(g0));
    all.push_back(line);
  }
  if (all.empty()) return false;
  io::writeLinePlot(png, all, {"KF tuning (GA): best objective G per generation, left leg", "generation",
                               "G - G(generation 0), % of |G(0)|", false, 900, 540});
  return true;
}

std::string number(const Json& j, int precision) {
  if (!j.is_number()) return "—";
  std::ostringstream o;
  o.precision(precision);
  o << std::fixed << j.get<double>();
  return o.str();
}

std::string pushName(const Json& p) {
  const std::string label = p.value("label", "");
  return "push " + (label.empty() ? "" : label + " ") + "(" + number(p.at("force_n"), 0) + " N on " +
         p.at("body").get<std::string>() + " at " + number(p.at("t_s"), 2) + " s)";
}

// The outcome in words: whether and when the robot fell, and each push.
std::string outcome(const Json& s) {
  std::ostringstream md;
  const bool fell = s.at("fell").get<bool>();
  if (fell) {
    md << "**The robot fell at " << number(s.at("fall_time_s"), 2) << " s** (of " << number(s.value("plan_end_time_s", Json()), 1)
       << " s planned; the run stops 1 s after a fall).";
  } else {
    md << "**The robot did not fall** in " << number(s.at("sim_time_s"), 1) << " s.";
  }
  if (s.contains("interrupted")) md << " **The run was interrupted** (signal " << s["interrupted"]["signal"] << ") there.";
  for (const auto& p : s.at("pushes")) {
    md << " The " << pushName(p) << " ";
    if (!p.at("applied").get<bool>()) {
      md << "was never applied (the run ended before it).";
    } else if (fell && s.at("fall_time_s").get<double>() < p.at("t_s").get<double>()) {
      md << "came after the fall.";
    } else if (p.at("survived").get<bool>()) {
      md << "was survived.";
    } else {
      md << "was **not survived**: the fall came " << number(Json(s.at("fall_time_s").get<double>() - p.at("t_s").get<double>()), 2)
         << " s after it began.";
    }
  }
  return md.str() + "\n\n";
}

std::string markdown(const Json& s, bool kalman_figure, bool tracking_figure) {
  std::ostringstream md;
  if (s.value("command", "") == "demo") {
    md << "# Experiment `" << s.value("experiment", "?") << "`: " << s.value("planner", "?") << " plan, adjustment "
       << s.value("adjust", "?") << "\n\n";
  } else {
    md << "# Walking run: " << s.value("planner", "?") << " plan, adjustment " << s.value("adjust", "?") << "\n\n";
  }
  md << outcome(s);
  md << "| | |\n|---|---|\n";
  md << "| fell | " << (s.at("fell").get<bool>() ? "**yes**, at " + number(s.at("fall_time_s"), 2) + " s" : "no") << " |\n";
  md << "| simulated | " << number(s.at("sim_time_s"), 1) << " s (real-time factor " << number(s.at("realtime_factor"), 2)
     << (s.value("realtime", false) ? ", paced to the wall clock, NMPC in its own thread" : ", lockstep") << ") |\n";
  md << "| distance | " << number(s.at("distance_m"), 2) << " m, " << s.at("steps") << " steps |\n";
  md << "| largest step adjustment | " << number(s.at("max_step_adjustment_m")) << " m " << s.at("max_step_adjustment_at").dump()
     << " |\n";
  md << "| NMPC solver failures | " << s.at("solver_failures") << " |\n";
  if (s.contains("joint_velocity_rmse_rad_s")) {
    const auto& v = s.at("joint_velocity_rmse_rad_s");
    md << "| joint velocity RMSE vs truth | Kalman " << number(v.at("kalman")) << ", finite differences "
       << number(v.at("finite_differences")) << " rad/s (ratio " << number(v.at("ratio"), 2) << ") |\n";
  }
  md << "\n![top view](topview.png)\n\n## Pushes\n\n| push | t (s) | force (N) | duration (s) | direction (deg) | body | survived "
        "| next landing moved towards it |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& p : s.at("pushes")) {
    const Json next = p.value("next_step", Json(nullptr));
    md << "| " << p.value("label", "") << " | " << number(p.at("t_s"), 2) << " | " << number(p.at("force_n"), 0) << " | " << number(p.at("duration_s"), 2)
       << " | " << number(p.at("dir_deg"), 0) << " | " << p.at("body").get<std::string>() << " | "
       << (!p.at("applied").get<bool>() ? "not applied" : p.at("survived").get<bool>() ? "yes" : "**no**") << " | "
       << (next.is_null() ? std::string("—")
                          : number(next.at("towards_push_m")) + " m (" + next.at("foot").get<std::string>() + ", " +
                                number(next.at("t_on"), 2) + " s)")
       << " |\n";
  }
  if (tracking_figure) md << trackingTable(s);
  md << "\n## Timing per layer (ms)\n\n| layer | calls | total (s) | median | p99 | max | deadline misses |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const auto& [layer, t] : s.at("timing").items()) {
    md << "| " << layer << " | " << t.at("calls") << " | "
       << (t.contains("total_ms") ? number(Json(t.at("total_ms").get<double>() / 1e3), 2) : "—") << " | "
       << number(t.at("median_ms")) << " | " << number(t.at("p99_ms"))
       << " | " << number(t.at("max_ms")) << " | " << t.at("deadline_misses") << " |\n";
  }
  md << "\nDeadlines: control 2 ms per tick, adjustment T_MPC per solve, generation delta_DNN per trajectory"
     << (s.value("realtime", false) ? " (paced run: a late NMPC plan or MANN trajectory was used late)"
                                    : " (lockstep run: a miss means the computation took longer than the period)")
     << ".";
  if (s.contains("realtime_lag")) {
    md << " Ticks that ended after their wall-clock slot: " << s["realtime_lag"].at("late_ticks") << " (at most "
       << number(s["realtime_lag"].at("max_ms"), 2) << " ms late).";
  }
  md << "\n";
  md << "\n## Posture: measured vs nominal (RMSE while walking, rad)\n\n| joint | RMSE |\n|---|---|\n";
  for (const auto& [joint, rmse] : s.at("postural_rmse_rad").items()) md << "| " << joint << " | " << number(rmse) << " |\n";
  md << "\n![torso](posture_torso.png)\n\n![arms](posture_arms.png)\n";
  if (s.contains("kalman_tuning")) {
    md << "\n## Joint velocity Kalman filters\n\nThe walk's joint velocities for the centroidal estimate: "
       << s.value("joint_velocity_source", "?") << ". Tuning: "
       << (s["kalman_tuning"].value("file", Json()).is_string() ? "`" + s["kalman_tuning"]["file"].get<std::string>() + "`"
                                                                : std::string("none (the [estimation.kalman] keys)"))
       << ".\n";
    if (kalman_figure) md << "\n![GA convergence of the KF tuning](kf_ga.png)\n";
  }
  return md.str();
}
}  // namespace

void writeWalkReport(const std::filesystem::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (!in) throw io::InputError("report: no summary.json in " + dir.string());
  const Json s = Json::parse(in, nullptr, false);
  const std::string command = s.is_discarded() ? "" : s.value("command", "");
  if ((command != "walk" && command != "demo" && command != "play") || !s.contains("footsteps")) {
    throw io::InputError("report: " + (dir / "summary.json").string() + " is not the summary of a walk");
  }
  // the columns the figures draw, at 50 Hz: the memory stays small however long the run was
  std::vector<std::string> columns = {"t", "base_x", "base_y", "base_qw", "base_qx", "base_qy", "base_qz",
                                      "com_x", "com_y", "com_ref_x", "com_ref_y", "l_sole_yaw", "r_sole_yaw"};
  for (const auto& j : kPostureJoints) columns.insert(columns.end(), {"s_" + std::string(j), "posture_" + std::string(j)});
  const io::LogTable log = io::readLog(dir / "log.csv", columns, kFigurePeriod);
  writeTopView(dir, s, log);
  writePosture(dir / "posture_torso.png", log, {kPostureJoints.begin(), kPostureJoints.begin() + 3}, "torso");
  writePosture(dir / "posture_arms.png", log, {kPostureJoints.begin() + 3, kPostureJoints.end()}, "arms");
  const bool kalman_figure = writeKalmanHistory(dir / "kf_ga.png", s);
  const bool tracking_figure = writeTracking(dir / "tracking.png", s, log);
  io::writeFileAtomically(dir / "report.md", markdown(s, kalman_figure, tracking_figure));
}

}  // namespace stylewalk::walking
