// Microbenchmarks of the replay: drawing one 1280x720 frame with OSMesa and reading it back as the
// video takes it (RGBA), and that frame's conversion to yuv420p on the encoder's thread. The
// recording is render_bench's: three robots with estimates, sensors, messages and particle clouds.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "render/osmesa_backend.hpp"
#include "replay/recording.hpp"
#include "render/scene.hpp"
#include "render/yuv.hpp"
#include "tests/render/test_support.hpp"

namespace wmsim::render {
namespace {

constexpr int kWidth = 1280, kHeight = 720;

const Recording& recording(const Scenario& scenario) {
  static const Recording rec = [&] {
    const auto dir = testing::fresh_dir("frame_bench");
    testing::RunContent content;
    content.duration = 10.0;
    content.particles = true;
    testing::write_run(dir, scenario, content);
    return read_recording(dir.string(), scenario);
  }();
  return rec;
}

// The backend with the static picture drawn and frame `t` read back once (the atlas upload and
// the rasterizer's first compilations happen here, not in the timed loop).
struct Replay {
  const Scenario scenario;
  OsmesaBackend backend{kWidth, kHeight};
  ScenePainter painter{scenario, recording(scenario), backend, {}};
  std::vector<std::uint8_t> rgba = std::vector<std::uint8_t>(frame_bytes(PixelFormat::rgba, kWidth, kHeight));
  explicit Replay(double t) {
    painter.draw_static();
    painter.draw_frame(t);
    backend.read_pixels(rgba, PixelFormat::rgba);
  }
};

void BM_FrameRender(benchmark::State& state) {
  Replay r(0.0);
  int k = 0;
  for (auto _ : state) {
    r.painter.draw_frame((k++ % 300) / 30.0);
    r.backend.read_pixels(r.rgba, PixelFormat::rgba);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["triangles"] = static_cast<double>(r.backend.last_triangles());
}
BENCHMARK(BM_FrameRender)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RgbaToI420(benchmark::State& state) {
  Replay r(5.0);
  std::vector<std::uint8_t> i420(static_cast<std::size_t>(kWidth) * kHeight * 3 / 2);
  for (auto _ : state) {
    rgba_to_i420(r.rgba, kWidth, kHeight, i420);
    benchmark::DoNotOptimize(i420.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(r.rgba.size()));
}
BENCHMARK(BM_RgbaToI420)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace wmsim::render
