// Texture sampling throughput of the SIMD sampler (techniques/texture_sampler-inl.h) on the best
// target: bilinear on level 0, trilinear between two levels, and anisotropic filtering, over a
// 1024 x 1024 RGBA8 mip chain. Two access patterns: a coherent sweep (neighbouring lanes read
// neighbouring texels, as a rasterized quad does) and random coordinates (every gather misses).
// Counters: samples/s and texels/s (4 texel reads per bilinear sample, 8 per trilinear, 8 per
// anisotropic tap).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "bench/sampler_bench.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "techniques/texture.h"
#include "techniques/texture_sampler-inl.h"
#include "techniques/texture_view.h"

// Outside the per-target namespaces, defined once although this file is compiled per target.
#ifndef KNURL_BENCH_SAMPLER_FILTER_
#define KNURL_BENCH_SAMPLER_FILTER_
namespace knurl::bench {
enum class Filter : int { kBilinear, kTrilinear, kAnisotropic16 };
}  // namespace knurl::bench
#endif

HWY_BEFORE_NAMESPACE();
namespace knurl::bench {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET != HWY_SCALAR
namespace kn = knurl::HWY_NAMESPACE;

// Samples every (u[i], v[i]) once; returns the sum of red so nothing is optimised away. The
// footprint is fixed per call: trilinear at LOD 1.5, anisotropic 8:1 along u with Pmin = 1 texel.
float SampleAll(const TextureView& t, const float* HWY_RESTRICT u, const float* HWY_RESTRICT v, size_t count,
                Filter filter) {
  const kn::DF df;
  const size_t n = hn::Lanes(df);
  kn::VF sum = hn::Zero(df);
  const kn::VI level0 = hn::Zero(kn::DI());
  const kn::VF lod = hn::Set(df, 1.5f);
  const kn::VF du = hn::Set(df, 8.0f / t.level_widthf[0]), dv = hn::Set(df, 1.0f / t.level_heightf[0]);
  const kn::VF zero = hn::Zero(df);
  for (size_t i = 0; i + n <= count; i += n) {
    const kn::VF su = hn::LoadU(df, u + i), sv = hn::LoadU(df, v + i);
    switch (filter) {
      case Filter::kBilinear:
        sum = hn::Add(sum, kn::SampleBilinear(t, level0, su, sv).r);
        break;
      case Filter::kTrilinear:
        sum = hn::Add(sum, kn::SampleTrilinear(t, su, sv, lod).r);
        break;
      case Filter::kAnisotropic16:
        sum = hn::Add(sum, kn::SampleAnisotropic(t, su, sv, du, zero, zero, dv, 16).r);
        break;
    }
  }
  return hn::GetLane(hn::SumOfLanes(df, sum));
}
#else
float SampleAll(const TextureView&, const float*, const float*, size_t, Filter) { return 0.0f; }
#endif

}  // namespace HWY_NAMESPACE
}  // namespace knurl::bench
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace knurl::bench {
namespace {

HWY_EXPORT(SampleAll);

constexpr int kTextureSize = 1024;
constexpr size_t kSamples = 1 << 16;

const PackedTexture& RandomTexture() {
  static const PackedTexture packed = [] {
    std::mt19937 rng(3);
    TextureLevel level{kTextureSize, kTextureSize, std::vector<uint32_t>(kTextureSize * kTextureSize)};
    for (uint32_t& t : level.texels) t = rng();
    return PackedTexture(MakeMipmappedTexture(std::move(level), 4, ColorSpace::kLinear, WrapMode::kRepeat, "bench"),
                         PackedTexture::Layout::kRgba8);
  }();
  return packed;
}

// Coherent: rows of a 256 x 256 block, one texel apart (lanes along x, as in a tile row).
// Random: uniform over the texture.
void Coordinates(bool coherent, std::vector<float>& u, std::vector<float>& v) {
  u.resize(kSamples), v.resize(kSamples);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (size_t i = 0; i < kSamples; ++i) {
    if (coherent) {
      u[i] = (static_cast<float>(i % 256) + 0.3f) / kTextureSize;
      v[i] = (static_cast<float>(i / 256) + 0.6f) / kTextureSize;
    } else {
      u[i] = unit(rng), v[i] = unit(rng);
    }
  }
}

// range(0): Filter; range(1): 1 coherent, 0 random.
void BM_Sample(benchmark::State& state) {
  const auto filter = static_cast<Filter>(state.range(0));
  std::vector<float> u, v;
  Coordinates(state.range(1) != 0, u, v);
  const TextureView& t = RandomTexture().View();
  for (auto _ : state) {
    benchmark::DoNotOptimize(HWY_DYNAMIC_DISPATCH(SampleAll)(t, u.data(), v.data(), kSamples, filter));
  }
  // Anisotropic: 8:1 takes ceil(8 / 1) = 8 trilinear taps.
  const double texels_per_sample = filter == Filter::kBilinear ? 4.0 : filter == Filter::kTrilinear ? 8.0 : 64.0;
  state.counters["samples/s"] = benchmark::Counter(kSamples, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["texels/s"] =
      benchmark::Counter(kSamples * texels_per_sample, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(std::string(filter == Filter::kBilinear ? "bilinear" : filter == Filter::kTrilinear ? "trilinear" : "aniso16") +
                 (state.range(1) ? " coherent" : " random"));
}
BENCHMARK(BM_Sample)->ArgsProduct({{0, 1, 2}, {1, 0}})->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace knurl::bench
#endif  // HWY_ONCE
