// relief-exact's per-pixel search (techniques/height_field_traversal-inl.h) on bench-wall's own
// rays: every covered pixel of the 1920x1080 frame, its uv and tangent-space view ray computed from
// bench-spec's camera, packed into lanes as the rasterizer packs them (2x2 quads in 4x4 blocks), on
// the bench height texture. Counters: rays/s; traversal steps per ray (mean and the p50/p90/p99/
// p99.9/max of the distribution); the share of rays that hit the step cap; lane utilisation = useful
// lane-steps / (batch iterations x lanes), the cost of lanes waiting for the slowest one.
// BM_ExactSearch: random rays at three view angles, beside BM_Search's rows.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "scenes/bench_spec.h"
#include "techniques/max_mip_chain.h"
#include "tests/techniques/relief_exact_kernels.h"

namespace {

using knurl::test::ExactSearchConfig;
using knurl::test::ExactSearchHit;
using knurl::test::ViewRay;
namespace bench_spec = knurl::bench_spec;

const knurl::MaxMipChain& BenchChain() {
  static const knurl::MaxMipChain chain(bench_spec::SpecTextures().height, false, knurl::ExactSurface::kBilinear);
  return chain;
}

// Pixel (x, y)'s ray on the wall z = 0 (uv = xy + 1, tangent frame = world axes), if it hits it.
bool WallRay(int x, int y, const glm::mat4& inverse, glm::vec3 eye, ViewRay& ray) {
  const glm::vec4 far = inverse * glm::vec4((x + 0.5f) / bench_spec::kFrameWidth * 2 - 1,
                                            1 - (y + 0.5f) / bench_spec::kFrameHeight * 2, 1.0f, 1.0f);
  const glm::vec3 dir = glm::normalize(glm::vec3(far) / far.w - eye);
  if (dir.z >= 0) return false;
  const glm::vec3 p = eye + dir * (-eye.z / dir.z);
  if (std::abs(p.x) > 1 || std::abs(p.y) > 1) return false;
  ray = {p.x + 1, p.y + 1, -dir.x, -dir.y, -dir.z};
  return true;
}

// Covered pixels in the rasterizer's lane order: 4x4 blocks, quad-major inside (frame_buffer.h).
// A partly covered block keeps its covered lanes together, as the rasterizer's masks do.
std::vector<ViewRay> BenchWallRays() {
  constexpr int kLaneX[16] = {0, 1, 0, 1, 2, 3, 2, 3, 0, 1, 0, 1, 2, 3, 2, 3};
  constexpr int kLaneY[16] = {0, 0, 1, 1, 0, 0, 1, 1, 2, 2, 3, 3, 2, 2, 3, 3};
  const bench_spec::Camera camera = bench_spec::WallCamera();
  const glm::mat4 inverse = glm::inverse(bench_spec::ProjectionMatrix() * bench_spec::ViewMatrix(camera));
  std::vector<ViewRay> rays;
  for (int by = 0; by < bench_spec::kFrameHeight; by += 4) {
    for (int bx = 0; bx < bench_spec::kFrameWidth; bx += 4) {
      for (int lane = 0; lane < 16; ++lane) {
        ViewRay r;
        if (WallRay(bx + kLaneX[lane], by + kLaneY[lane], inverse, camera.eye, r)) rays.push_back(r);
      }
    }
  }
  return rays;
}

void ReportSteps(benchmark::State& state, const std::vector<ExactSearchHit>& hits) {
  const size_t lanes = knurl::test::ExactSearchLanes();
  std::vector<float> steps;
  double total = 0, batch_work = 0, capped = 0;
  for (size_t i = 0; i < hits.size(); i += lanes) {
    float most = 0;
    for (size_t j = i; j < std::min(i + lanes, hits.size()); ++j) most = std::max(most, hits[j].steps);
    batch_work += most * lanes;
  }
  for (const ExactSearchHit& h : hits) steps.push_back(h.steps), total += h.steps, capped += h.capped;
  std::sort(steps.begin(), steps.end());
  auto quantile = [&](double q) { return steps[std::min(steps.size() - 1, static_cast<size_t>(q * steps.size()))]; };
  state.counters["steps/ray"] = total / hits.size();
  state.counters["p50"] = quantile(0.5);
  state.counters["p90"] = quantile(0.9);
  state.counters["p99"] = quantile(0.99);
  state.counters["p99.9"] = quantile(0.999);
  state.counters["max"] = steps.back();
  state.counters["capped%"] = 100 * capped / hits.size();
  state.counters["lane_util%"] = 100 * total / batch_work;
  state.counters["lanes"] = static_cast<double>(lanes);
}

void BM_ExactSearchBenchWall(benchmark::State& state) {
  static const std::vector<ViewRay> rays = BenchWallRays();
  ExactSearchConfig config;
  config.scale = static_cast<float>(bench_spec::kHeightScale);
  config.start_level = static_cast<int>(state.range(0));
  config.group = static_cast<int>(state.range(1));
  std::vector<ExactSearchHit> hits;
  for (auto _ : state) {
    hits = knurl::test::RunExactSearch(BenchChain().View(), config, rays);
    benchmark::DoNotOptimize(hits.data());
  }
  state.counters["rays/s"] = benchmark::Counter(static_cast<double>(rays.size()), benchmark::Counter::kIsIterationInvariantRate);
  ReportSteps(state, hits);
}
// The level the view ray starts at: 0 is relief-exact's (kExactStartLevel); the others show why.
// group:N steps N batches in turn, as the rasterizer runs relief-exact with N = kExactGroup
// (lane_util% is per batch).
BENCHMARK(BM_ExactSearchBenchWall)
    ->ArgNames({"start", "group"})
    ->Args({0, 1})->Args({1, 1})->Args({2, 1})->Args({3, 1})->Args({4, 1})->Args({0, 2})->Args({0, 3})->Args({0, 4})
    ->Unit(benchmark::kMillisecond)->MinTime(0.5);

void BM_ExactSearch(benchmark::State& state) {
  const float view_z = static_cast<float>(state.range(0)) / 100.0f;
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> uv(0.0f, 1.0f), angle(0.0f, 6.2831853f);
  std::vector<ViewRay> rays(16384);
  const float xy = std::sqrt(1.0f - view_z * view_z);
  for (ViewRay& r : rays) {
    const float a = angle(rng);
    r = {uv(rng), uv(rng), xy * std::cos(a), xy * std::sin(a), view_z};
  }
  ExactSearchConfig config;
  config.scale = static_cast<float>(bench_spec::kHeightScale);
  std::vector<ExactSearchHit> hits;
  for (auto _ : state) {
    hits = knurl::test::RunExactSearch(BenchChain().View(), config, rays);
    benchmark::DoNotOptimize(hits.data());
  }
  state.counters["rays/s"] = benchmark::Counter(static_cast<double>(rays.size()), benchmark::Counter::kIsIterationInvariantRate);
  ReportSteps(state, hits);
}
// v.z = 0.9 head-on-ish, 0.5 as on bench-wall, 0.2 grazing, on the bench height texture.
BENCHMARK(BM_ExactSearch)->Arg(90)->Arg(50)->Arg(20)->ArgName("vz%")->Unit(benchmark::kMicrosecond)->MinTime(0.1);

}  // namespace
