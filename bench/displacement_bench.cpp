// Technique displacement on bench-sphere: bench-spec's uniform tessellation (level 16, 6.2M
// micro-triangles) and adaptive dicing at RenderSettings::dice_rate 1, 2 and 4 px, whole frames at
// 1920x1080. Counters: micro-triangles/s (diced and submitted to the binner), micro-triangles per
// frame, and the peak binned bytes of a wave — it must stay bounded as the dicing gets finer.
// Adaptive frames draw in their occlusion passes (patch_occlusion.h), as knurl bench does.
#include <benchmark/benchmark.h>

#include <memory>
#include <optional>
#include <vector>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/renderer.h"
#include "rasterizer/resolve.h"
#include "rasterizer/tile_resolve.h"
#include "scenes/builtin_scenes.h"
#include "scenes/scene_renderer.h"

namespace knurl::bench {
namespace {

const Scene& BenchSphere() {
  static const Scene scene = MakeBuiltinScene("bench-sphere");
  return scene;
}

// Arg 0: dice rate in pixels, 0 = bench-spec's uniform tessellation. Arg 1: threads.
void BM_DisplacementSphere(benchmark::State& state) {
  const int dice_rate = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const Scene& scene = BenchSphere();
  RenderSettings settings;
  settings.technique = Technique::kDisplacement;
  if (dice_rate > 0) settings.dice_rate = static_cast<float>(dice_rate);
  SceneRenderer scene_renderer(scene, settings);
  FrameBuffer frame(scene_renderer.Width(), scene_renderer.Height());
  Renderer renderer(threads);
  std::vector<uint8_t> pixels(static_cast<size_t>(frame.Width()) * frame.Height() * 4);
  const Renderer::TileDone resolve = [&](int tile, const FinishedTile& finished) {
    ResolveFinishedTile(finished, frame.TileRectOf(tile), frame.Width(), Encoding8::kLinear, pixels.data());
  };
  const Renderer::TileColor tile_color = Renderer::TileColor::kLinearRgba8;  // as knurl bench
  FrameStats stats = scene_renderer.Render(renderer, frame, 0, resolve, tile_color);  // warm-up
  for (auto _ : state) {
    stats = scene_renderer.Render(renderer, frame, 0, resolve, tile_color);
    benchmark::DoNotOptimize(pixels.data());
  }
  const double micro = static_cast<double>(stats.submitted_triangles);
  state.counters["micro_tris/s"] =
      benchmark::Counter(micro, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["micro_tris"] = micro;
  state.counters["set_up_tris"] = static_cast<double>(stats.set_up_triangles);
  state.counters["waves"] = static_cast<double>(stats.waves);
  state.counters["peak_binned_bytes"] =
      benchmark::Counter(static_cast<double>(stats.peak_binned_bytes),
                         benchmark::Counter::kDefaults, benchmark::Counter::kIs1024);
}
BENCHMARK(BM_DisplacementSphere)
    ->ArgNames({"dice_rate", "threads"})
    ->ArgsProduct({{0, 1, 2, 4}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.2);

}  // namespace
}  // namespace knurl::bench
