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

  io::Image render(const mjModel* m, mjData* d, mjvCamera& cam, const LogPlayback& log, size_t row,
                   const Overlays& overlays, const std::string& text, const std::vector<Eigen::Vector3d>* lines) {
    static const float kLines[4] = {0.95f, 0.55f, 0.1f, 1.0f};
    mjv_updateScene(m, d, &opt_, nullptr, &cam, mjCAT_ALL, &scn_);
    log.addOverlays(row, m, d, &scn_, overlays);
    for (size_t i = 0; lines && i + 1 < lines->size(); i += 2) addCapsule(&scn_, (*lines)[i], (*lines)[i + 1], kLines, 0.015);
    mjrRect viewport{0, 0, w_, h_};
    mjr_render(viewport, &scn_, &con_);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, text.c_str(), nullptr, &con_);
    return readPixels(viewport, con_);
  }

 private:
  int w_, h_;
  std::vector<unsigned char> buffer_;
  OSMesaContext ctx_ = nullptr;
  mjvScene scn_;
  mjrContext con_;
  mjvOption opt_;
};

bool haveFfmpeg() { return std::system("command -v ffmpeg >/dev/null 2>&1") == 0; }

// An MP4 written through ffmpeg's stdin, frame by frame, renamed into place only when ffmpeg succeeded.
class VideoPipe {
 public:
  VideoPipe(const std::filesystem::path& out, int w, int h, double fps, bool wanted) : target_(out / "video.mp4"), tmp_(out / "video.tmp.mp4") {
    if (!wanted || !haveFfmpeg()) return;
    const std::string cmd = "ffmpeg -y -loglevel error -f rawvideo -pix_fmt rgb24 -s " + std::to_string(w) + "x" +
                            std::to_string(h) + " -r " + std::to_string(fps) +
                            " -i - -pix_fmt yuv420p -vcodec libx264 '" + tmp_.string() + "'";
    pipe_ = popen(cmd.c_str(), "w");
  }
  void add(const io::Image& img) {
    if (pipe_) std::fwrite(img.rgb.data(), 1, img.rgb.size(), pipe_);
  }
  // The video's path, or empty when none was written.
  std::filesystem::path finish() {
    if (pipe_ && pclose(pipe_) == 0) {
      std::filesystem::rename(tmp_, target_);
      return target_;
    }
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
    return {};
  }

 private:
  std::filesystem::path target_, tmp_;
  FILE* pipe_ = nullptr;
};

// Copies `tile` into `img` with its top-left corner at (x, y).
void blit(io::Image& img, const io::Image& tile, int x, int y) {
  for (int r = 0; r < tile.height; ++r)
    std::copy_n(tile.rgb.begin() + 3L * r * tile.width, 3L * tile.width, img.rgb.begin() + 3L * ((y + r) * img.width + x));
}

}  // namespace

RenderResult renderLog(const robot::MjModelPtr& model, io::LogTable log_table, const std::filesystem::path& out,
                       const RenderParams& p, std::vector<Footstep> footsteps) {
  const mjModel* m = model.get();
  const size_t n_rows = log_table.rows.size();
  const LogPlayback log(m, std::move(log_table), std::move(footsteps));
  if (!p.overlay.empty() && p.overlay.size() != n_rows) throw io::InputError("render: overlay needs one entry per log row");

  io::ensureDirectory(out);
  if (p.frames) io::ensureDirectory(out / "frames");
  robot::MjDataPtr d(mj_makeData(m));
  OffscreenContext ctx(m, p.width, p.height);
  mjvCamera cam = followCamera();

  VideoPipe video(out, p.width, p.height, p.fps, p.video);

  RenderResult res;
  std::vector<io::Image> sampled;
  const double t0 = log.startTime(), t1 = log.endTime();
  const int n_frames = std::max(1, static_cast<int>((t1 - t0) * p.fps) + 1);
  const int sheet_every = std::max(1, (n_frames + p.sheet_tiles - 1) / p.sheet_tiles);
  for (int f = 0; f < n_frames; ++f) {
    const size_t row = log.rowAt(t0 + f / p.fps);
    log.setState(row, d.get());
    follow(cam, d.get());
    char text[64];
    std::snprintf(text, sizeof text, "t = %.2f s", log.time(row));
    io::Image img = ctx.render(m, d.get(), cam, log, row, p.overlays, text, p.overlay.empty() ? nullptr : &p.overlay[row]);
    if (p.frames) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05d.png", f);
      io::writePng(out / "frames" / name, img);
    }
    video.add(img);
    if (f % sheet_every == 0) sampled.push_back(io::downscale(img, 2));
    ++res.frames;
  }
  res.video = video.finish();
  res.contact_sheet = out / "contact_sheet.png";
  io::writePng(res.contact_sheet, io::contactSheet(sampled, 4));
  return res;
}

RenderResult renderGrid(const robot::MjModelPtr& model, const std::vector<GridRun>& runs, const std::filesystem::path& out,
                        const RenderParams& p, int cols, double t0, double t1, const std::vector<double>& sheet_times) {
  const mjModel* m = model.get();
  std::vector<LogPlayback> logs;
  for (const auto& r : runs) logs.push_back(LogPlayback::fromRun(m, r.dir, 0.5 / p.fps));
  io::ensureDirectory(out);
  robot::MjDataPtr d(mj_makeData(m));
  OffscreenContext ctx(m, p.width, p.height);
  std::vector<mjvCamera> cams(runs.size(), followCamera());
  const int rows = (static_cast<int>(runs.size()) + cols - 1) / cols;
  const auto grid = [&](double t) {
    io::Image img{cols * p.width, rows * p.height, {}};
    img.rgb.assign(3L * img.width * img.height, 255);
    for (size_t k = 0; k < runs.size(); ++k) {
      const size_t row = logs[k].rowAt(t);
      logs[k].setState(row, d.get());
      follow(cams[k], d.get());
      char text[96];
      std::snprintf(text, sizeof text, "%s   t = %.1f s", runs[k].label.c_str(), t);
      const io::Image tile = ctx.render(m, d.get(), cams[k], logs[k], row, p.overlays, text, nullptr);
      blit(img, tile, static_cast<int>(k) % cols * p.width, static_cast<int>(k) / cols * p.height);
    }
    return img;
  };
  VideoPipe video(out, cols * p.width, rows * p.height, p.fps, p.video);
  RenderResult res;
  for (double t = t0; t <= t1 + 1e-9; t = t0 + ++res.frames / p.fps) video.add(grid(t));
  res.video = video.finish();
  std::vector<io::Image> sheet;
  for (double t : sheet_times) sheet.push_back(grid(t));
  res.contact_sheet = out / "contact_sheet.png";
  io::writePng(res.contact_sheet, io::contactSheet(sheet, 1));
  return res;
}

}  // namespace stylewalk::sim
