// One 1920x1080 frame of each per-pixel technique on bench-spec's scenes (bench-wall,
// bench-sphere), through SceneRenderer + Renderer with the tile-by-tile RGBA8 resolve of `knurl
// bench`, at 1 and 2 threads. Counters: shaded frame pixels/s and covered pixels/s (what the
// functor really ran on).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/renderer.h"
#include "rasterizer/resolve.h"
#include "rasterizer/tile_resolve.h"
#include "scenes/builtin_scenes.h"
#include "scenes/scene_renderer.h"
#include "techniques/technique.h"

namespace knurl::bench {
namespace {

// Scenes are built once per process: generating their 1024x1024 textures costs more than a frame.
const Scene& CachedScene(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Scene>> scenes;
  auto& slot = scenes[name];
  if (!slot) slot = std::make_unique<Scene>(MakeBuiltinScene(name));
  return *slot;
}

void BM_TechniqueFrame(benchmark::State& state, const std::string& scene_name,
                       Technique technique) {
  const int threads = static_cast<int>(state.range(0));
  const Scene& scene = CachedScene(scene_name);
  RenderSettings settings;
  settings.technique = technique;
  SceneRenderer scene_renderer(scene, settings);
  FrameBuffer frame(scene_renderer.Width(), scene_renderer.Height());
  Renderer renderer(threads);
  const Encoding8 encoding = scene.linear_output ? Encoding8::kLinear : Encoding8::kSrgb;
  std::vector<uint8_t> pixels(static_cast<size_t>(frame.Width()) * frame.Height() * 4);
  const Renderer::TileDone resolve = [&](int tile, const FinishedTile& finished) {
    ResolveFinishedTile(finished, frame.TileRectOf(tile), frame.Width(), encoding, pixels.data());
  };
  const Renderer::TileColor tile_color = Renderer::TileColorFor(encoding);  // as knurl bench
  scene_renderer.Render(renderer, frame, 0, resolve, tile_color);  // warm-up: binner storage, caches
  for (auto _ : state) {
    scene_renderer.Render(renderer, frame, 0, resolve, tile_color);
    benchmark::DoNotOptimize(pixels.data());
  }
  const uint8_t clear[4] = {ToUnorm8(scene.clear_color.r), ToUnorm8(scene.clear_color.g),
                            ToUnorm8(scene.clear_color.b), ToUnorm8(scene.clear_color.a)};
  size_t covered = 0;
  for (size_t p = 0; p < pixels.size(); p += 4)
    covered += !std::equal(clear, clear + 4, pixels.data() + p);
  const double frame_pixels = static_cast<double>(frame.Width()) * frame.Height();
  state.counters["pixels/s"] =
      benchmark::Counter(frame_pixels, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["covered_px/s"] = benchmark::Counter(
      static_cast<double>(covered), benchmark::Counter::kIsIterationInvariantRate);
}

// Every technique but displacement (displacement_bench.cpp), on both bench scenes.
const bool kRegistered = [] {
  for (const char* scene : {"bench-wall", "bench-sphere"}) {
    for (const TechniqueInfo& info : AllTechniques()) {
      if (info.technique == Technique::kDisplacement) continue;
      const std::string name = std::string("BM_TechniqueFrame/") + scene + "/" + info.name;
      benchmark::RegisterBenchmark(name.c_str(), BM_TechniqueFrame, std::string(scene),
                                   info.technique)
          ->ArgName("threads")
          ->Arg(1)
          ->Arg(2)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->MinTime(0.2);
    }
  }
  return true;
}();

}  // namespace
}  // namespace knurl::bench
