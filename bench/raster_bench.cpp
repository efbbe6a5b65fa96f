// Rasterizer stages on synthetic input, no technique involved: triangle setup alone and setup +
// binning of small triangles (triangles/s), near-plane clipping (triangles/s), fill of screen-covering triangles
// through the whole renderer (pixels/s) and the tile resolve to RGBA8 (pixels/s).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <random>
#include <vector>

#include "rasterizer/binner.h"
#include "rasterizer/clipper.h"
#include "rasterizer/frame_buffer.h"
#include "rasterizer/renderer.h"
#include "rasterizer/tile_resolve.h"
#include "rasterizer/triangle_setup_batch.h"
#include "tests/rasterizer/raster_test_util.h"
#include "tests/rasterizer/test_functors.h"

namespace knurl::bench {
namespace {

constexpr int kWidth = 1920;  // bench-spec.md section 1
constexpr int kHeight = 1080;
constexpr int kSmallTriangles = 100'000;
constexpr int kSurfaceVaryings = 12;  // what the surface techniques carry (surface_params.h)
constexpr uint32_t kSeed = 20261214;  // fixed: every run bins the same triangles

BinnerConfig FullHdConfig(int varying_count, CullMode cull) {
  BinnerConfig config;
  config.viewport = {kWidth, kHeight};
  config.tiles_x = (kWidth + kTileSize - 1) / kTileSize;
  config.tiles_y = (kHeight + kTileSize - 1) / kTileSize;
  config.varying_count = varying_count;
  config.cull = cull;
  config.guard_band = GuardBandNdc(kWidth, kHeight);
  return config;
}

// A vertex at pixel (x, y) with y up (so counter-clockwise in pixels is GL's front face), w = 1.
ClipVertex PixelVertex(double x, double y, float z, std::mt19937& rng) {
  std::uniform_real_distribution<float> any(0.0f, 1.0f);
  ClipVertex v{};
  v.clip = glm::vec4(static_cast<float>(2.0 * x / kWidth - 1.0),
                     static_cast<float>(2.0 * y / kHeight - 1.0), z, 1.0f);
  for (float& varying : v.varyings) varying = any(rng);
  return v;
}

// `count` front-facing triangles of 2-8 px across, anywhere on the screen: the vertices lie on a
// circle of that diameter around a random centre, at increasing angles (counter-clockwise).
std::vector<ClipVertex> SmallTriangles(int count) {
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> cx(4.0, kWidth - 4.0), cy(4.0, kHeight - 4.0),
      size(2.0, 8.0);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI / 3.0);
  std::uniform_real_distribution<float> depth(-0.9f, 0.9f);
  std::vector<ClipVertex> vertices;
  vertices.reserve(3 * static_cast<size_t>(count));
  for (int t = 0; t < count; ++t) {
    const double x = cx(rng), y = cy(rng), r = 0.5 * size(rng), a0 = angle(rng);
    const float z = depth(rng);
    for (int k = 0; k < 3; ++k) {
      const double a = a0 + k * 2.0 * M_PI / 3.0;
      vertices.push_back(PixelVertex(x + r * std::cos(a), y + r * std::sin(a), z, rng));
    }
  }
  return vertices;
}

// `count` triangles in front of a bench-spec camera (60°, 16:9, near 0.05) with one or two
// vertices behind the near plane, a few pixels to a few hundred pixels across on screen.
std::vector<ClipVertex> NearCrossingTriangles(int count) {
  const glm::mat4 projection = glm::perspective(glm::radians(60.0f), 16.0f / 9.0f, 0.05f, 20.0f);
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<float> xy(-0.1f, 0.1f), in_front(-0.3f, -0.06f),
      behind(-0.04f, 0.2f);
  std::uniform_real_distribution<float> any(0.0f, 1.0f);
  std::vector<ClipVertex> vertices;
  vertices.reserve(3 * static_cast<size_t>(count));
  for (int t = 0; t < count; ++t) {
    const int behind_count = 1 + t % 2;  // alternately 1 and 2 vertices cut off
    for (int k = 0; k < 3; ++k) {
      const float z = k < behind_count ? behind(rng) : in_front(rng);
      ClipVertex v{};
      v.clip = projection * glm::vec4(xy(rng), xy(rng), z, 1.0f);
      for (float& varying : v.varyings) varying = any(rng);
      vertices.push_back(v);
    }
  }
  return vertices;
}

// Setup + binning of small triangles, one chunk of kSmallTriangles through Binner::Add.
// Arg: varyings per vertex (0: position only; 12: a surface technique's).
void BM_SetupBinSmallTriangles(benchmark::State& state) {
  const int varyings = static_cast<int>(state.range(0));
  const std::vector<ClipVertex> vertices = SmallTriangles(kSmallTriangles);
  Binner binner;
  for (auto _ : state) {
    binner.Reset(FullHdConfig(varyings, CullMode::kBack));
    for (size_t i = 0; i < vertices.size(); i += 3)
      binner.Add(vertices[i], vertices[i + 1], vertices[i + 2]);
    benchmark::DoNotOptimize(binner.Arena());
  }
  state.counters["triangles/s"] =
      benchmark::Counter(kSmallTriangles, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["set_up"] = static_cast<double>(binner.SetUpTriangles());
}
BENCHMARK(BM_SetupBinSmallTriangles)
    ->Arg(0)
    ->Arg(kSurfaceVaryings)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.2);

// The same through Binner::AddIndexed: a grid of 4 px cells (two triangles each) whose shared
// vertices are projected once, as the displacement stage submits its patches.
void BM_SetupBinIndexedGrid(benchmark::State& state) {
  constexpr int kCellsX = 250, kCellsY = kSmallTriangles / 2 / kCellsX;  // 1000 x 800 px
  constexpr double kCell = 4.0;
  std::mt19937 rng(kSeed);
  std::vector<ClipVertex> vertices;
  for (int j = 0; j <= kCellsY; ++j) {
    for (int i = 0; i <= kCellsX; ++i)
      vertices.push_back(PixelVertex(400.0 + kCell * i, 100.0 + kCell * j, 0.5f, rng));
  }
  std::vector<uint32_t> triangles;
  for (int j = 0; j < kCellsY; ++j) {
    for (int i = 0; i < kCellsX; ++i) {
      const uint32_t a = j * (kCellsX + 1) + i, b = a + 1, c = a + kCellsX + 1, d = c + 1;
      triangles.insert(triangles.end(), {a, b, d, a, d, c});  // counter-clockwise, y up
    }
  }
  Binner binner;
  for (auto _ : state) {
    binner.Reset(FullHdConfig(kSurfaceVaryings, CullMode::kBack));
    binner.AddIndexed(vertices, triangles);
    benchmark::DoNotOptimize(binner.Arena());
  }
  state.counters["triangles/s"] = benchmark::Counter(static_cast<double>(triangles.size() / 3),
                                                     benchmark::Counter::kIsIterationInvariantRate);
  state.counters["set_up"] = static_cast<double>(binner.SetUpTriangles());
}
BENCHMARK(BM_SetupBinIndexedGrid)->Unit(benchmark::kMillisecond)->MinTime(0.2);

// Setup alone (no binning) of 2,048 of SmallTriangles (a chunk's worth, in cache), projected once:
// one triangle at a time (SetupProjectedTriangle, as clipped triangles are) or eight per vector
// (SetupProjectedTriangles, as an indexed batch's unclipped ones are). Args: 0 one at a time or 1
// batched; varyings per vertex.
void BM_TriangleSetup(benchmark::State& state) {
  constexpr int kTriangles = 2048;
  const bool batched = state.range(0) != 0;
  const int varyings = static_cast<int>(state.range(1));
  const std::vector<ClipVertex> clip = SmallTriangles(kTriangles);
  const Viewport viewport{kWidth, kHeight};
  std::vector<ScreenVertex> projected(clip.size());
  std::vector<uint32_t> corners(clip.size());
  for (size_t i = 0; i < clip.size(); ++i) {
    ProjectVertex(clip[i], viewport, projected[i]);
    corners[i] = static_cast<uint32_t>(i);
  }
  const size_t stride = (TriangleSetupBytes(varyings) + 7) & ~size_t{7};
  std::vector<std::byte> records(stride * kTriangles);
  size_t set_up = 0;
  for (auto _ : state) {
    if (batched) {
      set_up = SetupProjectedTriangles(projected, corners, varyings, viewport, CullMode::kBack, records.data(),
                                       stride);
    } else {
      set_up = 0;
      for (size_t i = 0; i < projected.size(); i += 3) {
        auto& record = *reinterpret_cast<TriangleSetup*>(records.data() + set_up * stride);
        set_up += SetupProjectedTriangle(projected[i], projected[i + 1], projected[i + 2], varyings, viewport,
                                         CullMode::kBack, record);
      }
    }
    benchmark::DoNotOptimize(records.data());
  }
  state.counters["triangles/s"] = benchmark::Counter(kTriangles, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["set_up"] = static_cast<double>(set_up);
}
BENCHMARK(BM_TriangleSetup)
    ->ArgsProduct({{0, 1}, {0, kSurfaceVaryings}})
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(0.2);

// Sutherland-Hodgman alone on triangles crossing the near plane (12 varyings carried).
void BM_ClipNearPlane(benchmark::State& state) {
  constexpr int kCount = 10'000;
  const std::vector<ClipVertex> vertices = NearCrossingTriangles(kCount);
  const float guard_band = GuardBandNdc(kWidth, kHeight);
  ClippedPolygon polygon;
  int64_t output_vertices = 0;
  for (auto _ : state) {
    for (size_t i = 0; i < vertices.size(); i += 3) {
      ClipTriangle(vertices[i], vertices[i + 1], vertices[i + 2], kSurfaceVaryings, guard_band,
                   polygon);
      output_vertices += polygon.count;
      benchmark::DoNotOptimize(polygon);
    }
  }
  state.counters["triangles/s"] =
      benchmark::Counter(kCount, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["vertices/triangle"] =
      static_cast<double>(output_vertices) / (static_cast<double>(kCount) * state.iterations());
}
BENCHMARK(BM_ClipNearPlane)->Unit(benchmark::kMicrosecond)->MinTime(0.2);

// The near-crossing triangles through Binner::Add: classify, clip, set up the fan, bin.
void BM_ClipSetupBinNearPlane(benchmark::State& state) {
  constexpr int kCount = 10'000;
  const std::vector<ClipVertex> vertices = NearCrossingTriangles(kCount);
  Binner binner;
  for (auto _ : state) {
    binner.Reset(FullHdConfig(kSurfaceVaryings, CullMode::kNone));
    for (size_t i = 0; i < vertices.size(); i += 3)
      binner.Add(vertices[i], vertices[i + 1], vertices[i + 2]);
    benchmark::DoNotOptimize(binner.Arena());
  }
  state.counters["triangles/s"] =
      benchmark::Counter(kCount, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["set_up"] = static_cast<double>(binner.SetUpTriangles());
}
BENCHMARK(BM_ClipSetupBinNearPlane)->Unit(benchmark::kMillisecond)->MinTime(0.2);

// Fill: `layers` full-screen quads of constant colour, each nearer than the last (so every layer
// passes the depth test and is shaded), through Renderer::RenderFrame with the tile-by-tile RGBA8
// resolve of `knurl bench`. Args: layers, threads.
void BM_FillFullScreen(benchmark::State& state) {
  const int layers = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  std::mt19937 rng(kSeed);
  std::vector<ClipVertex> vertices;
  for (int layer = 0; layer < layers; ++layer) {
    const float z = 0.5f - 0.1f * layer;  // NDC depth, decreasing: back to front
    const ClipVertex p0 = PixelVertex(0, 0, z, rng), p1 = PixelVertex(kWidth, 0, z, rng);
    const ClipVertex p2 = PixelVertex(kWidth, kHeight, z, rng),
                     p3 = PixelVertex(0, kHeight, z, rng);
    vertices.insert(vertices.end(), {p0, p1, p2, p0, p2, p3});
  }
  test::TriangleListSource source(vertices, 0);
  const test::ConstantColorParams params{glm::vec4(0.8f, 0.4f, 0.2f, 1.0f)};
  const DrawCommand draw{&source, test::ConstantColorShader(), &params, {}};
  FrameBuffer frame(kWidth, kHeight);
  Renderer renderer(threads);
  Rgba8Image pixels(static_cast<size_t>(kWidth) * kHeight * 4);
  const Renderer::TileDone resolve = [&](int tile, const FinishedTile& finished) {
    ResolveFinishedTile(finished, frame.TileRectOf(tile), kWidth, Encoding8::kLinear, pixels.data());
  };
  const glm::vec4 clear(0.05f, 0.07f, 0.12f, 1.0f);
  const auto tile_color = Renderer::TileColor::kLinearRgba8;  // as knurl bench
  renderer.RenderFrame(frame, clear, {&draw, 1}, OutputChannel::kColor, resolve, tile_color);  // warm-up
  for (auto _ : state) {
    renderer.RenderFrame(frame, clear, {&draw, 1}, OutputChannel::kColor, resolve, tile_color);
    benchmark::DoNotOptimize(pixels.data());
  }
  state.counters["pixels/s"] = benchmark::Counter(static_cast<double>(layers) * kWidth * kHeight,
                                                  benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_FillFullScreen)
    ->ArgNames({"layers", "threads"})
    ->ArgsProduct({{1, 4}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.2);

// Tile resolve alone: every tile of a 1920x1080 float frame to RGBA8, one thread. Arg: sRGB.
void BM_TileResolve(benchmark::State& state) {
  const Encoding8 encoding = state.range(0) ? Encoding8::kSrgb : Encoding8::kLinear;
  FrameBuffer frame(kWidth, kHeight);
  frame.EnsureStorage();
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<float> value(-0.1f,
                                              1.1f);  // some out of range: the clamp is exercised
  for (int tile = 0; tile < frame.TileCount(); ++tile) {
    float* color = frame.TileColor(tile);
    for (int i = 0; i < 4 * kPixelsPerTile; ++i) color[i] = value(rng);
  }
  Rgba8Image pixels(static_cast<size_t>(kWidth) * kHeight * 4);
  for (auto _ : state) {
    for (int tile = 0; tile < frame.TileCount(); ++tile) {
      ResolveTileRgba8(frame.TileColor(tile), frame.TileRectOf(tile), kWidth, encoding,
                       pixels.data());
    }
    benchmark::DoNotOptimize(pixels.data());
  }
  state.counters["pixels/s"] = benchmark::Counter(static_cast<double>(kWidth) * kHeight,
                                                  benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_TileResolve)
    ->ArgName("srgb")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.2);

}  // namespace
}  // namespace knurl::bench
