// Microbenchmarks of the replay: drawing one 1280x720 frame with OSMesa and reading it back as the
// video takes it (RGBA), and that frame's conversion to yuv420p on the encoder's thread. The
// recording is render_bench's: three robots with estimates, sensors, messages and particle clouds.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "render/osmesa_backend.hpp"
#include "render/recording.hpp"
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

void BM_FrameRender(benchmark::State& state) {
  const Scenario scenario;
  OsmesaBackend backend(kWidth, kHeight);
  ScenePainter painter(scenario, recording(scenario), backend, {});
  painter.draw_static();
  std::vector<std::uint8_t> rgba(frame_bytes(PixelFormat::kRgba, kWidth, kHeight));
  painter.draw_frame(0.0);  // the atlas upload and the rasterizer's first compilations
  backend.read_pixels(rgba, PixelFormat::kRgba);
  int k = 0;
  for (auto _ : state) {
    painter.draw_frame((k++ % 300) / 30.0);
    backend.read_pixels(rgba, PixelFormat::kRgba);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["triangles"] = static_cast<double>(backend.last_triangles());
}
BENCHMARK(BM_FrameRender)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RgbaToI420(benchmark::State& state) {
  const Scenario scenario;
  OsmesaBackend backend(kWidth, kHeight);
  ScenePainter painter(scenario, recording(scenario), backend, {});
  painter.draw_static();
  std::vector<std::uint8_t> rgba(frame_bytes(PixelFormat::kRgba, kWidth, kHeight));
  painter.draw_frame(5.0);
  backend.read_pixels(rgba, PixelFormat::kRgba);
  std::vector<std::uint8_t> i420(static_cast<std::size_t>(kWidth) * kHeight * 3 / 2);
  for (auto _ : state) {
    rgba_to_i420(rgba, kWidth, kHeight, i420);
    benchmark::DoNotOptimize(i420.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(rgba.size()));
}
BENCHMARK(BM_RgbaToI420)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace wmsim::render
