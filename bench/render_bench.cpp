// Replay rendering speed at 1280x720: frames per second drawing only (OSMesa + read-back), and
// drawing plus H.264 encoding through ffmpeg, over a hand-built 10 s recording of three robots
// with estimates, sensors, messages and particle clouds.
//
// Usage: render_bench [FRAMES] [QUALITY] [rgba|bgr|rgb] [FOCUS] [WxH]   (defaults: 300 frames,
// quality small, rgba as `wmsim render` uses them: converted to yuv420p on the encoder's thread
// (bgr and rgb hand ffmpeg packed RGB to convert itself), no focus robot, 1280x720). QUALITY is a
// `--quality` name or, to try other settings, PRESET:CRF[:X264PARAMS], e.g.
// ultrafast:28:mbtree=1:rc-lookahead=10:cabac=1:bframes=3:deblock=0,0. FOCUS is a robot's index (0 to 2) or -1 for
// none.

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "render/osmesa_backend.hpp"
#include "replay/recording.hpp"
#include "render/scene.hpp"
#include "render/video.hpp"
#include "tests/render/test_support.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// CPU seconds used so far by this process (all its threads) and its finished children (ffmpeg):
// steadier than wall time on a shared machine.
double cpu_seconds() {
  double s = 0.0;
  for (const int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
    rusage u{};
    getrusage(who, &u);
    s += static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace wmsim;
  const int frames = argc > 1 ? std::atoi(argv[1]) : 300;
  render::VideoSettings video;
  const std::string quality = argc > 2 ? argv[2] : "small";
  if (!render::named_video_settings(quality, &video)) {
    // PRESET:CRF[:X264PARAMS]
    const auto c1 = quality.find(':');
    if (c1 == std::string::npos) {
      std::fprintf(stderr, "render_bench: quality %s: allowed: %s, or PRESET:CRF[:X264PARAMS]\n", quality.c_str(),
                   render::kVideoQualities);
      return 2;
    }
    const auto c2 = quality.find(':', c1 + 1);
    video.preset = quality.substr(0, c1);
    video.crf = std::atoi(quality.substr(c1 + 1, c2 == std::string::npos ? std::string::npos : c2 - c1 - 1).c_str());
    video.x264_params = c2 == std::string::npos ? "" : quality.substr(c2 + 1);
  }
  const std::string layout = argc > 3 ? argv[3] : "rgba";
  video.input = layout == "rgb"   ? render::PixelFormat::rgb
                : layout == "bgr" ? render::PixelFormat::bgr
                                  : render::PixelFormat::rgba;
  render::SceneOptions scene;
  scene.focus = argc > 4 ? std::atoi(argv[4]) : -1;
  int width = 1280, height = 720;
  if (argc > 5 && std::sscanf(argv[5], "%dx%d", &width, &height) != 2) {
    std::fprintf(stderr, "render_bench: size %s: expected WxH\n", argv[5]);
    return 2;
  }
  const double fps = 30.0;

  Scenario scenario;
  const auto dir = render::testing::fresh_dir("bench_run");
  render::testing::RunContent content;
  content.duration = frames / fps + 0.1;
  content.particles = true;
  render::testing::write_run(dir, scenario, content);

  auto t0 = Clock::now();
  const replay::Recording rec = replay::read_recording(dir.string(), scenario);
  std::printf("recording: %zu particles, %zu messages, read in %.3f s\n", rec.particles.size(), rec.messages.size(),
              seconds_since(t0));

  render::OsmesaBackend backend(width, height);
  render::ScenePainter painter(scenario, rec, backend, scene);
  painter.draw_static();
  // Read back as the video takes it (RGBA), so both figures measure the same drawing path.
  std::vector<std::uint8_t> rgba(render::frame_bytes(render::PixelFormat::rgba, width, height));
  std::printf("backend: %s, %dx%d, focus %d\n", backend.renderer().c_str(), width, height, scene.focus);

  // Render only (warm-up frame first: the atlas upload and the JIT of the rasterizer's shaders).
  painter.draw_frame(0.0);
  backend.read_pixels(rgba, render::PixelFormat::rgba);
  t0 = Clock::now();
  double cpu0 = cpu_seconds();
  for (int k = 0; k < frames; ++k) {
    painter.draw_frame(k / fps);
    backend.read_pixels(rgba, render::PixelFormat::rgba);
  }
  const double render_s = seconds_since(t0), render_cpu = cpu_seconds() - cpu0;
  std::printf(
      "render only:     %4d frames in %6.3f s = %7.1f fps, %6.2f ms CPU a frame (%zu triangles in the last frame)\n",
      frames, render_s, frames / render_s, 1e3 * render_cpu / frames, backend.last_triangles());

  // Render + encode.
  const std::string out = (dir / "bench.mp4").string();
  t0 = Clock::now();
  cpu0 = cpu_seconds();
  {
    render::VideoEncoder encoder(out, width, height, fps, video);
    for (int k = 0; k < frames; ++k) {
      painter.draw_frame(k / fps);
      backend.read_pixels(encoder.next_frame(), video.input);
      encoder.submit_frame();
    }
    encoder.finish();
  }
  const double encode_s = seconds_since(t0), encode_cpu = cpu_seconds() - cpu0;
  std::printf(
      "render + encode: %4d frames in %6.3f s = %7.1f fps, %6.2f ms CPU a frame (preset %s, crf %d, x264 %s, %s, %.0f "
      "kB)\n",
      frames, encode_s, frames / encode_s, 1e3 * encode_cpu / frames, video.preset.c_str(), video.crf,
      video.x264_params.empty() ? "-" : video.x264_params.c_str(),
      video.input == render::PixelFormat::rgba  ? "rgba, yuv420p to ffmpeg"
      : video.input == render::PixelFormat::bgr ? "bgr24"
                                                : "rgb24",
      static_cast<double>(std::filesystem::file_size(out)) / 1024.0);
  return 0;
}
