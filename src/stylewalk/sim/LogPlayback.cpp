#include "stylewalk/sim/LogPlayback.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "stylewalk/io/Config.hpp"
#include "stylewalk/robot/Joints.hpp"

namespace stylewalk::sim {

namespace {

constexpr double kLookAhead = 1.0;       // s of the CoM and foot trajectories drawn ahead of the present
constexpr double kStepsAhead = 3.0;      // s: landings drawn up to this far ahead
constexpr double kStepsBehind = 0.5;     // s: and this long after they touched down
constexpr double kForceScale = 0.4 / 560.0;  // m per N: the robot's weight on one foot is 0.4 m long
constexpr double kPushScale = 0.6 / 68.0;    // m per N: the paper's 68 N push is 0.6 m long

}  // namespace

std::vector<Footstep> footstepsOf(const std::filesystem::path& summary) {
  std::vector<Footstep> steps;
  std::ifstream in(summary);
  if (!in) return steps;
  const auto s = nlohmann::json::parse(in, nullptr, false);
  if (s.is_discarded() || !s.contains("footsteps")) return steps;
  for (const auto& f : s["footsteps"]) {
    if (f.value("t_on", nlohmann::json()).is_null()) continue;
    steps.push_back({f["t_on"].get<double>(), f.value("yaw", 0.0),
                     {f["nominal"][0].get<double>(), f["nominal"][1].get<double>()},
                     {f["adjusted"][0].get<double>(), f["adjusted"][1].get<double>()}});
  }
  return steps;
}

Overlays parseOverlays(const std::string& list) {
  if (list == "all") return {};
  Overlays o{.push = false, .footsteps = false, .com = false, .zmp = false, .forces = false, .swing = false};
  if (list == "none") return o;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');) {
    bool* flag = item == "push" ? &o.push : item == "footsteps" ? &o.footsteps : item == "com" ? &o.com
               : item == "zmp" ? &o.zmp : item == "forces" ? &o.forces : item == "swing" ? &o.swing : nullptr;
    if (!flag) throw io::InputError("overlays: unknown '" + item + "' (all, none, or push, footsteps, com, zmp, forces, swing)");
    *flag = true;
  }
  return o;
}

mjvCamera followCamera() {
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  cam.type = mjCAMERA_FREE;  // set per frame, unfiltered so that the first frame is framed too
  cam.distance = 2.6, cam.azimuth = 150, cam.elevation = -12;
  return cam;
}

void follow(mjvCamera& cam, const mjData* d) { cam.lookat[0] = d->qpos[0], cam.lookat[1] = d->qpos[1], cam.lookat[2] = 0.6; }

namespace {

const char* const kOverlayPrefixes[] = {"push_f", "com_ref_", "com_", "zmp_ref_", "zmp_meas_", "l_contact_f",
                                        "r_contact_f", "l_sole_", "r_sole_", "l_foot_des_", "r_foot_des_"};

mjvGeom* newGeom(mjvScene* scn, int type, const float rgba[4]) {
  if (scn->ngeom >= scn->maxgeom) return nullptr;
  mjvGeom* g = scn->geoms + scn->ngeom++;
  mjv_initGeom(g, type, nullptr, nullptr, nullptr, rgba);
  return g;
}

}  // namespace

io::Image readPixels(const mjrRect& vp, const mjrContext& con) {
  std::vector<std::uint8_t> raw(3 * vp.width * vp.height);
  mjr_readPixels(raw.data(), nullptr, vp, &con);
  io::Image img{vp.width, vp.height, std::vector<std::uint8_t>(raw.size())};
  for (int y = 0; y < vp.height; ++y)  // OpenGL rows are bottom-up
    std::copy_n(raw.begin() + 3 * (vp.height - 1 - y) * vp.width, 3 * vp.width, img.rgb.begin() + 3 * y * vp.width);
  return img;
}

void addArrow(mjvScene* scn, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const float rgba[4], double width) {
  if ((b - a).norm() < 1e-6) return;
  if (mjvGeom* g = newGeom(scn, mjGEOM_ARROW, rgba))
    mjv_makeConnector(g, mjGEOM_ARROW, width, a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
}

void addCapsule(mjvScene* scn, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const float rgba[4], double radius) {
  if (mjvGeom* g = newGeom(scn, mjGEOM_CAPSULE, rgba))
    mjv_makeConnector(g, mjGEOM_CAPSULE, radius, a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
}

void addSphere(mjvScene* scn, const Eigen::Vector3d& at, const float rgba[4], double radius) {
  if (mjvGeom* g = newGeom(scn, mjGEOM_SPHERE, rgba)) {
    const mjtNum size[3] = {radius, radius, radius}, pos[3] = {at.x(), at.y(), at.z()};
    mjv_initGeom(g, mjGEOM_SPHERE, size, pos, nullptr, rgba);
  }
}

std::vector<std::string> LogPlayback::columnsOf(const std::filesystem::path& log_file) {
  std::vector<std::string> out;
  for (const auto& c : io::logColumns(log_file)) {
    bool want = c == "t" || c.rfind("base_", 0) == 0 || (c.rfind("s_", 0) == 0);
    for (const char* p : kOverlayPrefixes) want = want || c.rfind(p, 0) == 0;
    if (want) out.push_back(c);
  }
  return out;
}

LogPlayback LogPlayback::fromRun(const mjModel* m, const std::filesystem::path& dir, double min_dt) {
  const auto file = dir / "log.csv";
  return LogPlayback(m, io::readLog(file, columnsOf(file), min_dt), footstepsOf(dir / "summary.json"));
}

LogPlayback::LogPlayback(const mjModel* m, io::LogTable log, std::vector<Footstep> footsteps)
    : m_(m), log_(std::move(log)), footsteps_(std::move(footsteps)) {
  if (log_.rows.empty()) throw io::InputError("log has no rows to play back");
  t_ = log_.column("t");
  base_ = log_.column("base_x");  // base_x..base_z, base_qw..base_qz follow
  if (log_.column("base_qz") != base_ + 6) throw io::InputError("log: base_* columns out of order");
  for (auto name : robot::kJointNames) {
    joint_cols_.push_back(log_.column("s_" + std::string(name)));
    const int j = mj_name2id(m, mjOBJ_JOINT, std::string(name).c_str());
    if (j < 0) throw io::InputError("model has no joint '" + std::string(name) + "'");
    joint_adr_.push_back(m->jnt_qposadr[j]);
  }
  push_ = optional("push_fx"), com_ref_ = optional("com_ref_x"), com_ = optional("com_x");
  zmp_ref_ = optional("zmp_ref_x"), zmp_meas_ = optional("zmp_meas_x");
  l_force_ = optional("l_contact_fx"), r_force_ = optional("r_contact_fx");
  l_sole_ = optional("l_sole_x"), r_sole_ = optional("r_sole_x");
  l_des_ = optional("l_foot_des_x"), r_des_ = optional("r_foot_des_x");
}

int LogPlayback::optional(const char* name) const {
  const auto it = std::find(log_.columns.begin(), log_.columns.end(), name);
  return it == log_.columns.end() ? -1 : static_cast<int>(it - log_.columns.begin());
}

Eigen::Vector3d LogPlayback::vec(size_t row, int col, int n) const {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) v[k] = log_.rows[row][col + k];
  return v;
}

void LogPlayback::setLive(std::vector<double> row, PlanPreview preview) {
  if (row.size() != log_.columns.size()) throw std::logic_error("LogPlayback::setLive: a row of another log");
  log_.rows.assign(1, std::move(row));
  footsteps_ = std::move(preview.steps);
  com_path_ = std::move(preview.com);
}

size_t LogPlayback::rowAt(double t) const {
  const auto it = std::upper_bound(log_.rows.begin(), log_.rows.end(), t + 1e-9,
                                   [&](double v, const std::vector<double>& r) { return v < r[t_]; });
  return it == log_.rows.begin() ? 0 : static_cast<size_t>(it - log_.rows.begin()) - 1;
}

void LogPlayback::setState(size_t row, mjData* d) const {
  const auto& r = log_.rows[row];
  for (int k = 0; k < 7; ++k) d->qpos[k] = r[base_ + k];
  for (size_t j = 0; j < joint_cols_.size(); ++j) d->qpos[joint_adr_[j]] = r[joint_cols_[j]];
  mj_forward(m_, d);
}

Eigen::Vector3d LogPlayback::push(size_t row) const { return push_ < 0 ? Eigen::Vector3d::Zero() : vec(row, push_); }

void LogPlayback::addOverlays(size_t row, const mjModel* m, const mjData* d, mjvScene* scn, const Overlays& o) const {
  static const float kRed[4] = {0.9f, 0.15f, 0.1f, 1}, kOrange[4] = {1.0f, 0.55f, 0.1f, 1},
                     kBlue[4] = {0.2f, 0.45f, 1.0f, 1}, kWhite[4] = {1, 1, 1, 1}, kYellow[4] = {1.0f, 0.85f, 0.1f, 1},
                     kMagenta[4] = {0.85f, 0.2f, 0.85f, 1}, kGrey[4] = {0.6f, 0.6f, 0.6f, 0.6f},
                     kGreen[4] = {0.15f, 0.8f, 0.3f, 0.8f};
  const double t = time(row);
  const size_t ahead = rowAt(t + kLookAhead);
  const size_t stride = std::max<size_t>(1, (ahead - row) / 25);  // about 25 segments per trajectory
  const auto trail = [&](int col, int n, double z, const float rgba[4], double radius) {
    for (size_t k = row; k + stride <= ahead; k += stride) {
      Eigen::Vector3d a = vec(k, col, n), b = vec(k + stride, col, n);
      if (n == 2) a.z() = b.z() = z;
      addCapsule(scn, a, b, rgba, radius);
    }
  };
  if (o.push && push_ >= 0 && push(row).norm() > 1e-9) {
    const int chest = std::max(0, mj_name2id(m, mjOBJ_BODY, "chest"));
    const Eigen::Vector3d tip = Eigen::Map<const Eigen::Vector3d>(d->xipos + 3 * chest);
    addArrow(scn, tip - push(row) * kPushScale, tip, kRed, 0.02);
  }
  if (o.footsteps)
    for (const auto& f : footsteps_) {
      if (f.t_on < t - kStepsBehind || f.t_on > t + kStepsAhead) continue;
      const auto box = [&](const Eigen::Vector2d& p, const float rgba[4], double z) {
        const Eigen::Vector2d u(std::cos(f.yaw), std::sin(f.yaw));
        addCapsule(scn, Eigen::Vector3d(p.x() - 0.1 * u.x(), p.y() - 0.1 * u.y(), z),
                   Eigen::Vector3d(p.x() + 0.1 * u.x(), p.y() + 0.1 * u.y(), z), rgba, 0.025);
      };
      box(f.nominal, kGrey, 0.004);
      box(f.adjusted, kGreen, 0.008);
    }
  for (size_t k = 0; o.com && k + 1 < com_path_.size(); ++k) addCapsule(scn, com_path_[k], com_path_[k + 1], kBlue, 0.008);
  if (o.com && com_ref_ >= 0 && com_path_.empty()) trail(com_ref_, 3, 0, kBlue, 0.008);
  if (o.com && com_ >= 0) addSphere(scn, vec(row, com_), kWhite, 0.03);
  if (o.zmp && zmp_ref_ >= 0) addSphere(scn, vec(row, zmp_ref_, 2), kOrange, 0.02);
  if (o.zmp && zmp_meas_ >= 0) addSphere(scn, vec(row, zmp_meas_, 2), kRed, 0.02);
  if (o.forces)
    for (const auto& [force, sole] : {std::pair{l_force_, l_sole_}, std::pair{r_force_, r_sole_}})
      if (force >= 0 && sole >= 0) {
        const Eigen::Vector3d at = vec(row, sole);
        addArrow(scn, at, at + kForceScale * vec(row, force), kYellow, 0.015);
      }
  if (o.swing)
    for (int des : {l_des_, r_des_})
      if (des >= 0) trail(des, 3, 0, kMagenta, 0.006);
}

}  // namespace stylewalk::sim
