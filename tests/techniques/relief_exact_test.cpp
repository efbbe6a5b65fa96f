// relief-exact (techniques/height_field_traversal-inl.h, techniques/max_mip_chain.h) on every runnable
// Highway target: the chain's bounds, the traversal's hits against the double-precision march of
// height_field_exact_reference.h (bilinear and texel-flat, rays crossing texture borders), the step
// cap's fallback on a hostile height map, and the hard self-shadow against a marched shadow ray.
#include <hwy/targets.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "techniques/max_mip_chain.h"
#include "tests/rasterizer/test_functors.h"
#include "tests/techniques/height_field_exact_reference.h"
#include "tests/techniques/relief_exact_kernels.h"
#include "tests/for_each_target.h"

namespace knurl::test {
namespace {

// Smooth bumps plus per-texel noise, odd sizes (partial coarse cells): every cell differs.
Texture BumpyTexture(int width, int height, uint32_t seed, double noise) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-noise, noise);
  TextureLevel level{width, height, std::vector<uint32_t>(static_cast<size_t>(width) * height)};
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double h = 0.5 + 0.4 * std::sin(2 * M_PI * 3 * x / width) * std::cos(2 * M_PI * 2 * y / height) + jitter(rng);
      level.texels[static_cast<size_t>(y) * width + x] =
          PackRgba8(static_cast<uint32_t>(std::lround(std::clamp(h, 0.0, 1.0) * 255)), 0, 0, 255);
    }
  }
  return MakeMipmappedTexture(level, 1, ColorSpace::kLinear, WrapMode::kRepeat, "bumps");
}

std::vector<ViewRay> RandomRays(size_t count, uint32_t seed, float min_vz) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uv(-2.0f, 3.0f), angle(0.0f, 6.2831853f), vz(min_vz, 1.0f);
  std::vector<ViewRay> rays(count);
  for (ViewRay& r : rays) {
    const float z = vz(rng), a = angle(rng), xy = std::sqrt(1.0f - z * z);
    r = {uv(rng), uv(rng), xy * std::cos(a), xy * std::sin(a), z};
  }
  return rays;
}

// Distance in level-0 texels between a SIMD hit and the reference.
double TexelError(const ExactSearchHit& hit, const ReferenceHit& ref, const TextureLevel& level) {
  return std::hypot((hit.u - ref.uv.x) * level.width, (hit.v - ref.uv.y) * level.height);
}

// How a set of hits compares with the reference: `close` within 0.02 texel; `invalid` hits that are
// not on the surface (the ray's depth there differs from d by more than float error, taking the
// lower side of a texel-flat step); `late` hits deeper than a reference that disagrees. The march can only miss crossings thinner than its step (a ray clipping a texel's
// corner), never invent one, so a correct search may disagree only by being earlier.
struct Agreement {
  int close = 0, invalid = 0, late = 0;
  double worst = 0;
};
Agreement Compare(const std::vector<ExactSearchHit>& hits, const std::vector<ReferenceHit>& refs,
                  const std::vector<ViewRay>& rays, const ReferenceHeightField& field) {
  // Either side of the hit along the ray: 25 float ulps of a coordinate near 100 texels, and short
  // enough to stay in the texel a ray clipping a corner by 5e-4 texel hits (seen on 64x32).
  constexpr double kSideTexels = 2e-4;
  constexpr double kOnSurface = 1e-3; // float error of a hit on a slope of up to 256 per unit depth
  constexpr double kSlack = 2e-5;     // float error of the SIMD hit's depth
  Agreement a;
  for (size_t i = 0; i < hits.size(); ++i) {
    const ViewRay& r = rays[i];
    const glm::dvec2 g = glm::dvec2(r.vx, r.vy) * (field.scale / std::max(static_cast<double>(r.vz), 0.05));
    const glm::dvec2 uv(r.u, r.v);
    const double t = hits[i].depth;
    const double travel = std::max(std::abs(g.x) * field.level0->width, std::abs(g.y) * field.level0->height);
    const double side = kSideTexels / std::max(travel, 1e-3);
    const double d = std::min(field.Depth(uv - (t - side) * g), field.Depth(uv - (t + side) * g));
    a.invalid += d > t + kOnSurface;
    const double error = TexelError(hits[i], refs[i], *field.level0);
    a.worst = std::max(a.worst, error);
    if (error <= 0.02) ++a.close;
    else a.late += hits[i].depth > refs[i].depth + kSlack;
  }
  return a;
}

}  // namespace

TEST_CASE("max-mip chain: each cell holds the minimum depth of the level-0 cells it covers", "[relief-exact]") {
  const Texture texture = BumpyTexture(37, 23, 1, 0.2);  // odd sizes: partial cells on every level
  const TextureLevel& l = texture.levels[0];
  for (const ExactSurface surface : {ExactSurface::kBilinear, ExactSurface::kTexelFlat}) {
    const MaxMipChain chain(texture, false, surface);
    const MaxMipView& m = chain.View();
    REQUIRE(m.level_count == 7);  // 37 -> 19 -> 10 -> 5 -> 3 -> 2 -> 1
    auto depth = [&](int x, int y) { return 255u - (l.texels[(y % l.height) * l.width + x % l.width] & 0xFFu); };
    // Level 0: the cell's own corner depths (bilinear) or the texel's (flat).
    auto cell_min = [&](int x, int y) {
      if (surface == ExactSurface::kTexelFlat) return depth(x, y);
      return std::min({depth(x, y), depth(x + 1, y), depth(x, y + 1), depth(x + 1, y + 1)});
    };
    for (int y = 0; y < l.height; ++y) {
      for (int x = 0; x < l.width; ++x) {
        const uint32_t cell = m.cells[y * l.width + x];
        const uint32_t expected = surface == ExactSurface::kTexelFlat
                                      ? PackRgba8(depth(x, y), depth(x, y), depth(x, y), depth(x, y))
                                      : PackRgba8(depth(x, y), depth(x + 1, y), depth(x, y + 1), depth(x + 1, y + 1));
        REQUIRE(cell == expected);
      }
    }
    for (int k = 1; k < m.level_count; ++k) {
      const int size = 1 << k;
      for (int cy = 0; cy < m.level_height[k]; ++cy) {
        for (int cx = 0; cx < m.level_width[k]; ++cx) {
          uint32_t expected = 255;
          for (int y = cy * size; y < std::min((cy + 1) * size, l.height); ++y) {
            for (int x = cx * size; x < std::min((cx + 1) * size, l.width); ++x) expected = std::min(expected, cell_min(x, y));
          }
          INFO("level " << k << " cell " << cx << "," << cy);
          REQUIRE(m.cells[m.level_offset[k] + cy * m.level_width[k] + cx] == expected * 0x01010101u);
        }
      }
    }
  }
}

TEST_CASE("relief-exact hits the bilinear and texel-flat surfaces where a fine double march does", "[relief-exact]") {
  const std::vector<ViewRay> rays = RandomRays(4000, 3, 0.15f);  // uv in [-2, 3]: rays cross tile borders
  ExactSearchConfig config;
  config.scale = 0.1f;
  config.step_cap = 1 << 16;  // no fallback here: the traversal alone
  // Odd sizes (partial cells) and powers of two (cells found by masks) take different paths.
  const Texture odd = BumpyTexture(61, 45, 2, 0.15), power_of_two = BumpyTexture(64, 32, 2, 0.15);
  for (const Texture* field_texture : {&odd, &power_of_two}) {
    for (const ExactSurface surface : {ExactSurface::kBilinear, ExactSurface::kTexelFlat}) {
      const Texture& texture = *field_texture;
      INFO(texture.levels[0].width << "x" << texture.levels[0].height);
      const MaxMipChain chain(texture, false, surface);
      const ReferenceHeightField field{&texture.levels[0], false, surface, config.scale, 128.0};
      std::vector<ReferenceHit> refs;
      for (const ViewRay& r : rays) refs.push_back(ReferenceViewHit(field, {r.u, r.v}, {r.vx, r.vy, r.vz}));
      ForEachTarget([&] {
        const auto hits = RunExactSearch(chain.View(), config, rays);
        REQUIRE(hits.size() == rays.size());
        for (const ExactSearchHit& h : hits) REQUIRE(!h.capped);
        const Agreement a = Compare(hits, refs, rays, field);
        INFO((surface == ExactSurface::kBilinear ? "bilinear" : "texel-flat")
             << ": " << a.close << " of " << rays.size() << " within 0.02 texel (worst " << a.worst << "), " << a.invalid
             << " not on the surface, " << a.late << " later than the reference");
        CHECK(a.close >= 0.995 * rays.size());
        CHECK(a.invalid == 0);
        CHECK(a.late == 0);
      });
    }
  }
}

TEST_CASE("relief-exact does not depend on which tile a ray enters", "[relief-exact]") {
  const Texture texture = BumpyTexture(64, 64, 4, 0.1);
  const MaxMipChain chain(texture, false, ExactSurface::kBilinear);
  std::vector<ViewRay> rays = RandomRays(1000, 5, 0.2f), shifted = rays;
  for (ViewRay& r : shifted) r.u += 3.0f, r.v -= 2.0f;
  ForEachTarget([&] {
    const auto a = RunExactSearch(chain.View(), {}, rays), b = RunExactSearch(chain.View(), {}, shifted);
    // The shifted start differs in its last float bits, which may tip a ray grazing a peak.
    int same = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
      same += std::hypot(a[i].u + 3.0 - b[i].u, a[i].v - 2.0 - b[i].v) * 64 < 0.01;
    }
    INFO(same << " of " << rays.size() << " hits agree within 0.01 texel");
    CHECK(same >= 0.995 * rays.size());
  });
}

TEST_CASE("relief-exact's step cap bounds the work on a hostile height map and falls back to a crossing",
          "[relief-exact]") {
  // White noise of 0 and 255: no coarse cell is ever skippable, grazing rays cross many texels.
  std::mt19937 rng(6);
  TextureLevel level{64, 64, std::vector<uint32_t>(64 * 64)};
  for (uint32_t& t : level.texels) t = PackRgba8(rng() % 2 ? 255u : 0u, 0, 0, 255);
  const Texture texture = MakeMipmappedTexture(level, 1, ColorSpace::kLinear, WrapMode::kRepeat, "hostile");
  const MaxMipChain chain(texture, false, ExactSurface::kBilinear);
  const ReferenceHeightField field{&texture.levels[0], false, ExactSurface::kBilinear, 0.2, 128.0};
  std::vector<ViewRay> rays = RandomRays(2000, 7, 0.05f);
  ExactSearchConfig config;
  config.scale = 0.2f;
  config.step_cap = 12;
  std::vector<ReferenceHit> refs;
  for (const ViewRay& r : rays) refs.push_back(ReferenceViewHit(field, {r.u, r.v}, {r.vx, r.vy, r.vz}));
  ForEachTarget([&] {
    const auto hits = RunExactSearch(chain.View(), config, rays);
    int capped = 0;
    float most = 0;
    double worst_below = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
      most = std::max(most, hits[i].steps);
      if (!hits[i].capped) continue;
      ++capped;
      // The fallback ends on the far side of a crossing: at or below the surface.
      worst_below = std::max(worst_below, field.Depth({hits[i].u, hits[i].v}) - hits[i].depth);
    }
    std::vector<ExactSearchHit> exact_hits;
    std::vector<ReferenceHit> exact_refs;
    std::vector<ViewRay> exact_rays;
    for (size_t i = 0; i < rays.size(); ++i) {
      if (!hits[i].capped) exact_hits.push_back(hits[i]), exact_refs.push_back(refs[i]), exact_rays.push_back(rays[i]);
    }
    const Agreement a = Compare(exact_hits, exact_refs, exact_rays, field);
    INFO(capped << " of " << rays.size() << " capped, most steps " << most << "; capped hits at most " << worst_below
                << " above the surface; uncapped: " << a.close << " of " << exact_hits.size() << " within 0.02 texel, "
                << a.invalid << " not on the surface, " << a.late << " later than the reference");
    CHECK(capped > 100);
    CHECK(most <= config.step_cap + config.fallback_layers + config.refine_steps);
    CHECK(worst_below < 0.02);  // six bisections of a 1/32 step of a depth-1 ray: within 1/2048 of depth
    CHECK(a.close >= 0.98 * exact_hits.size());
    CHECK(a.invalid == 0);
    CHECK(a.late == 0);
  });
}

TEST_CASE("relief-exact's grouped traversals find exactly what the single one finds", "[relief-exact][simd]") {
  // Batches stepped in turn (as the rasterizer runs them) are independent lanes all the same: hits,
  // steps and caps are bit-identical, also when the step cap cuts rays short.
  const Texture smooth = BumpyTexture(64, 64, 4, 0.1);
  std::mt19937 rng(8);
  TextureLevel level{64, 64, std::vector<uint32_t>(64 * 64)};
  for (uint32_t& t : level.texels) t = PackRgba8(rng() % 2 ? 255u : 0u, 0, 0, 255);
  const Texture hostile = MakeMipmappedTexture(level, 1, ColorSpace::kLinear, WrapMode::kRepeat, "hostile");
  const std::vector<ViewRay> rays = RandomRays(3001, 12, 0.05f);  // odd: the last group is short
  for (const Texture* texture : {&smooth, &hostile}) {
    const MaxMipChain chain(*texture, false, ExactSurface::kBilinear);
    ExactSearchConfig single;
    single.scale = 0.2f;
    single.step_cap = 12;
    for (int group = 2; group <= 4; ++group) {
      ExactSearchConfig grouped = single;
      grouped.group = group;
      ForEachTarget([&] {
        const auto a = RunExactSearch(chain.View(), single, rays), b = RunExactSearch(chain.View(), grouped, rays);
        int differing = 0, capped = 0;
        for (size_t i = 0; i < rays.size(); ++i) {
          differing += a[i].u != b[i].u || a[i].v != b[i].v || a[i].depth != b[i].depth ||
                       a[i].steps != b[i].steps || a[i].capped != b[i].capped;
          capped += a[i].capped;
        }
        INFO(texture->name << ", groups of " << group << ": " << differing << " of " << rays.size() << " differ, "
                           << capped << " capped");
        CHECK(differing == 0);
        if (texture == &hostile) CHECK(capped > 100);
      });
    }
  }
}

TEST_CASE("relief-exact's hard self-shadow agrees with a marched shadow ray", "[relief-exact]") {
  const Texture texture = BumpyTexture(61, 45, 8, 0.1);
  const MaxMipChain chain(texture, false, ExactSurface::kBilinear);
  ExactSearchConfig config;
  config.scale = 0.1f;
  const ReferenceHeightField field{&texture.levels[0], false, ExactSurface::kBilinear, config.scale};
  const std::vector<ViewRay> rays = RandomRays(3000, 9, 0.3f);
  for (const glm::vec3 light : {glm::normalize(glm::vec3(-0.5f, 0.6f, 0.6f)), glm::normalize(glm::vec3(0.8f, 0.1f, 0.3f))}) {
    ForEachTarget([&] {
      const auto hits = RunExactSearch(chain.View(), config, rays);
      const auto lit = RunExactShadow(chain.View(), config, hits, light);
      int agree = 0, shadowed = 0;
      for (size_t i = 0; i < hits.size(); ++i) {
        const bool ref = ReferenceShadowed(field, {{hits[i].u, hits[i].v}, hits[i].depth}, light, 1e-3);
        agree += ref == (lit[i] < 0.5f);
        shadowed += ref;
      }
      INFO("light " << light.x << "," << light.y << "," << light.z << ": " << agree << " of " << hits.size()
                    << " agree, " << shadowed << " shadowed");
      CHECK(shadowed > 0.03 * hits.size());  // both outcomes occur often enough to count
      CHECK(shadowed < 0.9 * hits.size());
      CHECK(agree >= 0.995 * hits.size());
    });
  }
}

}  // namespace knurl::test
