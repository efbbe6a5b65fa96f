// Cost of fetching a normal map texel: trilinear RGBA8 (4 gathers per level) against trilinear RG8
// (the two-channel layout: 2 pair gathers per level where no lane wraps), through the SIMD kernels
// the tests check against the scalar reference. Counter: samples/s.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "techniques/texture.h"
#include "techniques/texture_view.h"
#include "tests/techniques/height_search_kernels.h"
#include "tests/techniques/two_channel_kernels.h"

namespace {

using knurl::PackedTexture;

// A 1024^2 normal map of random bytes (sampling cost does not depend on the values).
knurl::Texture RandomMap() {
  std::mt19937 rng(1);
  std::uniform_int_distribution<uint32_t> byte(0, 255);
  knurl::TextureLevel level{1024, 1024, std::vector<uint32_t>(1024 * 1024)};
  for (uint32_t& t : level.texels) t = knurl::PackRgba8(byte(rng), byte(rng), byte(rng), 255);
  return knurl::MakeMipmappedTexture(std::move(level), 4, knurl::ColorSpace::kLinear, knurl::WrapMode::kRepeat,
                                     "bench normal");
}

// Coherent coordinates, as neighbouring pixels of a magnified-to-minified surface fetch them: a
// 128 x 128 raster of uv over one tile, LOD 0.5 (between levels 0 and 1, both sampled).
struct Points {
  std::vector<glm::vec2> uv;
  std::vector<float> lods;
};
Points Raster() {
  Points p;
  for (int y = 0; y < 128; ++y) {
    for (int x = 0; x < 128; ++x) {
      p.uv.push_back({(x + 0.3f) / 128.0f, (y + 0.7f) / 128.0f});
      p.lods.push_back(0.5f);
    }
  }
  return p;
}

void BM_NormalFetch(benchmark::State& state) {
  const bool two_channel = state.range(0) == 1;
  const knurl::Texture rgba = RandomMap();
  const knurl::Texture rg = knurl::ToRg8(rgba);
  const PackedTexture packed = two_channel ? PackedTexture(rg, PackedTexture::Layout::kRg8)
                                           : PackedTexture(rgba, PackedTexture::Layout::kRgba8);
  const Points p = Raster();
  for (auto _ : state) {
    if (two_channel) {
      benchmark::DoNotOptimize(knurl::test::RunSampleRgTrilinear(packed.View(), p.uv, p.lods).data());
    } else {
      benchmark::DoNotOptimize(knurl::test::RunSampleTrilinear(packed.View(), p.uv, p.lods).data());
    }
  }
  state.counters["samples/s"] =
      benchmark::Counter(static_cast<double>(p.uv.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["bytes/texel"] = static_cast<double>(packed.AllocatedBytes()) / rgba.levels[0].texels.size();
}
BENCHMARK(BM_NormalFetch)->Arg(0)->Arg(1)->ArgName("rg8")->Unit(benchmark::kMicrosecond)->MinTime(0.2);

}  // namespace
