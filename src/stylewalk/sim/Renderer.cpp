#include "stylewalk/sim/Renderer.hpp"

#include <GL/osmesa.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include <Eigen/Dense>

#include "stylewalk/io/Config.hpp"
#include "stylewalk/io/Files.hpp"
#include "stylewalk/io/Image.hpp"
#include "stylewalk/robot/Joints.hpp"

namespace stylewalk::sim {

namespace {

// One OSMesa context with MuJoCo's scene and render context on top.
class OffscreenContext {
 public:
  OffscreenContext(const mjModel* m, int w, int h) : w_(w), h_(h), buffer_(4 * w * h) {
    ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
    if (!ctx_ || !OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, w, h)) {
      throw std::runtime_error("OSMesa: cannot create an offscreen GL context");
    }
    mjv_defaultScene(&scn_);
    mjv_makeScene(m, &scn_, 2000);
    mjr_defaultContext(&con_);
    mjr_makeContext(m, &con_, mjFONTSCALE_150);
    mjr_setBuffer(mjFB_OFFSCREEN, &con_);
    if (con_.currentBuffer != mjFB_OFFSCREEN) throw std::runtime_error("MuJoCo: offscreen buffer not available");
    mjv_defaultOption(&opt_);
  }
  ~OffscreenContext() {
    mjr_freeContext(&con_);
    mjv_freeScene(&scn_);
    OSMesaDestroyContext(ctx_);
  }

  io::Image render(const mjModel* m, mjData* d, mjvCamera& cam, const Eigen::Vector3d& push, const std::string& text,
                   const std::vector<Eigen::Vector3d>* lines) {
    mjv_updateScene(m, d, &opt_, nullptr, &cam, mjCAT_ALL, &scn_);
    if (push.norm() > 1e-9 && scn_.ngeom < scn_.maxgeom) addPushArrow(m, d, push);
    if (lines) addLines(*lines);
    mjrRect viewport{0, 0, w_, h_};
    mjr_render(viewport, &scn_, &con_);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, text.c_str(), nullptr, &con_);
    io::Image img{w_, h_, std::vector<std::uint8_t>(3 * w_ * h_)};
    std::vector<std::uint8_t> raw(3 * w_ * h_);
    mjr_readPixels(raw.data(), nullptr, viewport, &con_);
    for (int y = 0; y < h_; ++y)  // OpenGL rows are bottom-up
      std::copy_n(raw.begin() + 3 * (h_ - 1 - y) * w_, 3 * w_, img.rgb.begin() + 3 * y * w_);
    return img;
  }

 private:
  void addPushArrow(const mjModel* m, const mjData* d, const Eigen::Vector3d& push) {
    const int chest = mj_name2id(m, mjOBJ_BODY, "chest");
    const Eigen::Vector3d tip = Eigen::Map<const Eigen::Vector3d>(d->xipos + 3 * std::max(chest, 0));
    const Eigen::Vector3d tail = tip - push * (0.6 / 68.0);  // 0.6 m for 68 N
    mjvGeom* g = scn_.geoms + scn_.ngeom++;
    const float rgba[4] = {0.9f, 0.15f, 0.1f, 1.0f};
    mjv_initGeom(g, mjGEOM_ARROW, nullptr, nullptr, nullptr, rgba);
    mjv_makeConnector(g, mjGEOM_ARROW, 0.02, tail.x(), tail.y(), tail.z(), tip.x(), tip.y(), tip.z());
  }

  void addLines(const std::vector<Eigen::Vector3d>& pts) {
    const float rgba[4] = {0.95f, 0.55f, 0.1f, 1.0f};
    for (size_t i = 0; i + 1 < pts.size() && scn_.ngeom < scn_.maxgeom; i += 2) {
      mjvGeom* g = scn_.geoms + scn_.ngeom++;
      mjv_initGeom(g, mjGEOM_CAPSULE, nullptr, nullptr, nullptr, rgba);
      const auto &a = pts[i], &b = pts[i + 1];
      mjv_makeConnector(g, mjGEOM_CAPSULE, 0.015, a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
    }
  }

  int w_, h_;
  std::vector<unsigned char> buffer_;
  OSMesaContext ctx_ = nullptr;
  mjvScene scn_;
  mjrContext con_;
  mjvOption opt_;
};

bool haveFfmpeg() { return std::system("command -v ffmpeg >/dev/null 2>&1") == 0; }

}  // namespace

RenderResult renderLog(const robot::MjModelPtr& model, const io::LogTable& log, const std::filesystem::path& out,
                       const RenderParams& p) {
  const mjModel* m = model.get();
  if (log.rows.empty()) throw io::InputError("log has no rows to render");
  const int t_col = log.column("t");
  const int base_col = log.column("base_x");  // base_x..base_z, base_qw..base_qz follow
  if (log.column("base_qz") != base_col + 6) throw io::InputError("log: base_* columns out of order");
  std::vector<int> joint_cols, joint_adr;
  for (auto name : robot::kJointNames) {
    joint_cols.push_back(log.column("s_" + std::string(name)));
    const int j = mj_name2id(m, mjOBJ_JOINT, std::string(name).c_str());
    if (j < 0) throw io::InputError("model has no joint '" + std::string(name) + "'");
    joint_adr.push_back(m->jnt_qposadr[j]);
  }
  const bool has_push = std::find(log.columns.begin(), log.columns.end(), "push_fx") != log.columns.end();
  const int push_col = has_push ? log.column("push_fx") : -1;
  if (!p.overlay.empty() && p.overlay.size() != log.rows.size())
    throw io::InputError("render: overlay needs one entry per log row");

  io::ensureDirectory(out);
  if (p.frames) io::ensureDirectory(out / "frames");
  robot::MjDataPtr d(mj_makeData(m));
  OffscreenContext ctx(m, p.width, p.height);
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  cam.type = mjCAMERA_FREE;  // follows the base (set per frame), unfiltered so frame 0 is framed too
  cam.distance = 2.6, cam.azimuth = 150, cam.elevation = -12;

  FILE* ffmpeg = nullptr;
  std::filesystem::path video_tmp = out / "video.tmp.mp4";
  if (p.video && haveFfmpeg()) {
    const std::string cmd = "ffmpeg -y -loglevel error -f rawvideo -pix_fmt rgb24 -s " + std::to_string(p.width) +
                            "x" + std::to_string(p.height) + " -r " + std::to_string(p.fps) +
                            " -i - -pix_fmt yuv420p -vcodec libx264 '" + video_tmp.string() + "'";
    ffmpeg = popen(cmd.c_str(), "w");
  }

  RenderResult res;
  std::vector<io::Image> sampled;
  const double t0 = log.rows.front()[t_col], t1 = log.rows.back()[t_col];
  const int n_frames = std::max(1, static_cast<int>((t1 - t0) * p.fps) + 1);
  const int sheet_every = std::max(1, (n_frames + p.sheet_tiles - 1) / p.sheet_tiles);
  size_t row = 0;
  for (int f = 0; f < n_frames; ++f) {
    const double t = t0 + f / p.fps;
    while (row + 1 < log.rows.size() && log.rows[row + 1][t_col] <= t + 1e-9) ++row;
    const auto& r = log.rows[row];
    for (int k = 0; k < 7; ++k) d->qpos[k] = r[base_col + k];
    for (size_t j = 0; j < joint_cols.size(); ++j) d->qpos[joint_adr[j]] = r[joint_cols[j]];
    mj_forward(m, d.get());
    cam.lookat[0] = d->qpos[0], cam.lookat[1] = d->qpos[1], cam.lookat[2] = 0.6;
    const Eigen::Vector3d push =
        has_push ? Eigen::Vector3d(r[push_col], r[push_col + 1], r[push_col + 2]) : Eigen::Vector3d::Zero();
    char text[64];
    std::snprintf(text, sizeof text, "t = %.2f s", r[t_col]);
    io::Image img = ctx.render(m, d.get(), cam, push, text, p.overlay.empty() ? nullptr : &p.overlay[row]);
    if (p.frames) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05d.png", f);
      io::writePng(out / "frames" / name, img);
    }
    if (ffmpeg) std::fwrite(img.rgb.data(), 1, img.rgb.size(), ffmpeg);
    if (f % sheet_every == 0) sampled.push_back(io::downscale(img, 2));
    ++res.frames;
  }
  if (ffmpeg && pclose(ffmpeg) == 0) {
    res.video = out / "video.mp4";
    std::filesystem::rename(video_tmp, res.video);
  } else {
    std::error_code ec;
    std::filesystem::remove(video_tmp, ec);
  }
  res.contact_sheet = out / "contact_sheet.png";
  io::writePng(res.contact_sheet, io::contactSheet(sampled, 4));
  return res;
}

}  // namespace stylewalk::sim
