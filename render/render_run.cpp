#include "render/render_run.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <vector>

#include "base/errors.hpp"
#if WMSIM_WITH_OSMESA
#include "render/osmesa_backend.hpp"
#else
#include "render/null_backend.hpp"
#endif
#include "render/png.hpp"
#include "replay/recording.hpp"
#include "render/scene.hpp"
#include "render/video.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;

std::string number_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// Removes a staging file or folder unless the work was committed.
struct Staging {
  fs::path path;
  bool committed = false;
  ~Staging() {
    if (!committed && !path.empty()) {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  }
};

void make_parent(const fs::path& p) {
  const fs::path parent = p.parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw InputError(parent.string() + ": cannot create the output folder (" + ec.message() + ")");
}

}  // namespace

void validate(const RenderOptions& o, bool video) {
  if (o.width < 16 || o.width > 7680 || o.height < 16 || o.height > 4320)
    throw InputError("--size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                     ": width must be 16 to 7680 px and height 16 to 4320 px");
  if (video && (o.width % 2 != 0 || o.height % 2 != 0))
    throw InputError("--size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                     ": an MP4 (yuv420p) needs an even width and height");
  if (!(std::isfinite(o.fps) && o.fps > 0.0 && o.fps <= 240.0))
    throw InputError("--fps " + number_text(o.fps) + ": must be more than 0 and at most 240");
  if (!(std::isfinite(o.speed) && o.speed > 0.0 && o.speed <= 1000.0))
    throw InputError("--speed " + number_text(o.speed) + ": must be more than 0 and at most 1000");
  if (!(std::isfinite(o.t_from) && o.t_from >= 0.0))
    throw InputError("--from " + number_text(o.t_from) + ": must be a time of 0 s or more");
  render::VideoSettings settings;
  if (!render::named_video_settings(o.quality, &settings))
    throw InputError("--quality " + o.quality + ": allowed: " + render::kVideoQualities);
  if (!(o.t_to > o.t_from))
    throw InputError("--to " + number_text(o.t_to) + ": must be later than --from " + number_text(o.t_from));
}

std::size_t frame_count(const RenderOptions& o, double t_end) {
  const double last = std::min(o.t_to, t_end);
  if (!(last >= o.t_from)) return 0;
  // A frame that falls on the end within rounding still counts.
  const double n = std::floor((last - o.t_from) * o.fps / o.speed + 1e-9);
  if (!(n < 1e15)) return static_cast<std::size_t>(1e15);  // saturates: far past any limit
  return static_cast<std::size_t>(n) + 1;
}

void render_run(const Scenario& scenario, const std::string& run_dir, const RenderOptions& options,
                const std::string& out_mp4, const std::string& frames_dir,
                const std::function<void(std::size_t frames, double video_seconds)>& on_start,
                const std::function<void(std::size_t done)>& on_frame) {
  if (out_mp4.empty() == frames_dir.empty())
    throw InputError("render: give exactly one of --out FILE.mp4 and --frames DIR");
  const bool video = !out_mp4.empty();
  validate(options, video);
#if !WMSIM_WITH_OSMESA
  throw std::runtime_error(
      "render: this wmsim was built without the OSMesa renderer (WMSIM_RENDER=OFF); build it "
      "with -DWMSIM_RENDER=ON and libosmesa6-dev to render");
#endif

  render::SceneOptions scene;
  scene.speed = options.speed;
  if (!options.focus.empty()) {
    std::string names;
    for (int i = 0; i < static_cast<int>(scenario.robots.team.size()); ++i) {
      if (scenario.robots.team[i].name == options.focus) scene.focus = i;
      names += (i ? ", " : "") + scenario.robots.team[i].name;
    }
    if (scene.focus < 0) throw InputError("--focus " + options.focus + ": not a robot of the run (" + names + ")");
  }
  fs::path title = fs::path(run_dir).filename();
  if (title.empty()) title = fs::path(run_dir).parent_path().filename();
  scene.title = title.string() + "  \xC2\xB7  " + scenario.estimators.variant + ", " +
                std::string(enum_name(scenario.network.condition));

  // Output checks come before the (possibly long) reading and rendering.
  Staging staging;
  std::error_code ec;
  if (video) {
    if (fs::is_directory(out_mp4, ec)) throw InputError(out_mp4 + ": is a folder, not a video file name");
    make_parent(out_mp4);
  } else {
    if (fs::exists(frames_dir, ec)) {
      if (!fs::is_directory(frames_dir, ec)) throw InputError(frames_dir + ": exists and is not a folder");
      if (!fs::is_empty(frames_dir, ec))
        throw InputError(frames_dir + ": exists and is not empty; choose a new folder for the frames");
    }
    make_parent(fs::absolute(frames_dir));
  }

  const replay::Recording rec = replay::read_recording(run_dir, scenario);
  const std::size_t frames = frame_count(options, rec.t_end);
  if (frames == 0)
    throw InputError("--from " + number_text(options.t_from) + ": after the end of the recording (" +
                     number_text(rec.t_end) + " s)");
  if (frames > options.max_frames)
    throw InputError("render: " + std::to_string(frames) + " frames (" + number_text(options.t_from) + " to " +
                     number_text(std::min(options.t_to, rec.t_end)) + " s at --speed " + number_text(options.speed) +
                     " and --fps " + number_text(options.fps) + ") is more than the limit of " +
                     std::to_string(options.max_frames) + "; raise --speed, narrow --from/--to, or raise --max-frames");
  if (on_start) on_start(frames, static_cast<double>(frames) / options.fps);

#if WMSIM_WITH_OSMESA
  render::OsmesaBackend backend(options.width, options.height);
#else
  render::NullBackend backend(options.width, options.height);  // not reached: refused above
#endif
  render::ScenePainter painter(scenario, rec, backend, scene);
  painter.draw_static();
  if (video) {
    render::VideoSettings settings;
    render::named_video_settings(options.quality, &settings);
    settings.input = render::PixelFormat::rgba;
    render::VideoEncoder encoder(out_mp4, options.width, options.height, options.fps, settings);
    for (std::size_t k = 0; k < frames; ++k) {
      painter.draw_frame(frame_time(options, k));
      backend.read_pixels(encoder.next_frame(), settings.input);
      encoder.submit_frame();
      if (on_frame) on_frame(k + 1);
    }
    encoder.finish();
    return;
  }

  fs::path dir = fs::absolute(frames_dir);
  if (dir.filename().empty()) dir = dir.parent_path();
  staging.path = dir;
  staging.path += ".partial";
  fs::remove_all(staging.path, ec);
  fs::create_directory(staging.path, ec);
  if (ec) throw InputError(staging.path.string() + ": cannot create the folder (" + ec.message() + ")");
  std::vector<std::uint8_t> rgb(render::frame_bytes(render::PixelFormat::rgb, options.width, options.height));
  char name[32];
  for (std::size_t k = 0; k < frames; ++k) {
    painter.draw_frame(frame_time(options, k));
    backend.read_rgb(rgb);
    std::snprintf(name, sizeof name, "frame_%06zu.png", k);
    render::write_png((staging.path / name).string(), options.width, options.height, rgb);
    if (on_frame) on_frame(k + 1);
  }
  fs::rename(staging.path, dir, ec);
  if (ec)
    throw std::runtime_error(dir.string() + ": cannot move the finished frames into place (" + ec.message() + ")");
  staging.committed = true;
}

}  // namespace wmsim
