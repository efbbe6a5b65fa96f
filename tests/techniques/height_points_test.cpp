// The displacement stage's batched heights (techniques/height_points.h) equal the one-point
// reference bit for bit on every SIMD target, at ordinary, wrapped, huge and non-finite points, and
// both are the bilinear blend of the four texels around the point; heights sampled by LOD group
// equal the one-point trilinear height of each point's own LOD, also when fetched from the
// four-texel packing.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "techniques/height_points.h"
#include "tests/for_each_target.h"

namespace knurl::test {
namespace {

TextureLevel RandomLevel(int width, int height, uint32_t seed) {
  std::mt19937 rng(seed);
  TextureLevel level{width, height, std::vector<uint32_t>(static_cast<size_t>(width) * height)};
  for (uint32_t& t : level.texels) t = rng();  // every channel random: only R may be read
  return level;
}

struct Points {
  std::vector<float> u, v;
};

// 1,003 points (not a multiple of any lane count): random in [-3, 4), texel centres and corners,
// huge coordinates, and non-finite ones.
Points TestPoints(int width, int height) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> uv(-3.0f, 4.0f);
  Points p;
  const auto add = [&](float u, float v) { p.u.push_back(u), p.v.push_back(v); };
  for (int i = 0; i < 900; ++i) add(uv(rng), uv(rng));
  for (int i = 0; i < 40; ++i) add((i + 0.5f) / width, (i + 0.5f) / height);  // centres: weight 0
  for (int i = 0; i < 40; ++i) add(static_cast<float>(i) / width, static_cast<float>(-i) / height);
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  for (const float big : {16777216.0f, -16777216.0f, 3.0e9f, -7.5e20f, 1.0e38f}) add(big, 0.25f), add(0.75f, big);
  for (const float bad : {inf, -inf, nan}) add(bad, 0.5f), add(0.5f, bad), add(bad, bad);
  add(0.0f, 0.0f), add(1.0f, 1.0f), add(-0.0f, 0.999999f), add(0.5f, 0.5f), add(2.0f, -2.0f), add(0.1f, 0.9f);
  return p;
}

TEST_CASE("batched micro-vertex heights equal the one-point reference on every target", "[displacement][simd]") {
  struct Case {
    int width, height;
    WrapMode wrap;
  };
  for (const Case& c : {Case{64, 32, WrapMode::kRepeat}, Case{1, 1, WrapMode::kRepeat}, Case{48, 40, WrapMode::kRepeat},
                        Case{64, 64, WrapMode::kMirror}, Case{32, 64, WrapMode::kClamp}}) {
    const int width = c.width, height = c.height;
    const WrapMode wrap = c.wrap;
    const TextureLevel level = RandomLevel(width, height, static_cast<uint32_t>(width * 131 + height));
    const Points p = TestPoints(width, height);
    std::vector<float> expected(p.u.size());
    for (size_t i = 0; i < p.u.size(); ++i) expected[i] = BilinearHeight(level, wrap, glm::vec2(p.u[i], p.v[i]));
    INFO(width << "x" << height << " wrap " << static_cast<int>(wrap));
    ForEachTarget([&] {
      std::vector<float> got(p.u.size(), -1.0f);
      BilinearHeights(level, wrap, p.u.data(), p.v.data(), p.u.size(), got.data());
      int differing = 0;
      for (size_t i = 0; i < got.size(); ++i) differing += std::memcmp(&got[i], &expected[i], sizeof(float)) != 0;
      CHECK(differing == 0);
      // A count short of a whole batch writes only its own outputs.
      std::vector<float> few(8, -1.0f);
      BilinearHeights(level, wrap, p.u.data(), p.v.data(), 3, few.data());
      CHECK(std::memcmp(few.data(), expected.data(), 3 * sizeof(float)) == 0);
      CHECK(few[3] == -1.0f);
    });
  }
}

TEST_CASE("a micro-vertex height is the bilinear blend of the four texels around it", "[displacement]") {
  const TextureLevel level = RandomLevel(16, 8, 3);
  const auto r = [&](int x, int y) {
    const int wx = ((x % 16) + 16) % 16, wy = ((y % 8) + 8) % 8;
    return static_cast<double>(level.texels[static_cast<size_t>(wy) * 16 + wx] & 0xFFu) / 255.0;
  };
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uv(-1.0, 2.0);
  for (int i = 0; i < 200; ++i) {
    const float uf = static_cast<float>(uv(rng)), vf = static_cast<float>(uv(rng));
    const double u = uf, v = vf;
    const double x = u * 16 - 0.5, y = v * 8 - 0.5;
    const double x0 = std::floor(x), y0 = std::floor(y), fx = x - x0, fy = y - y0;
    const int ix = static_cast<int>(x0), iy = static_cast<int>(y0);
    const double exact = (r(ix, iy) * (1 - fx) + r(ix + 1, iy) * fx) * (1 - fy) +
                         (r(ix, iy + 1) * (1 - fx) + r(ix + 1, iy + 1) * fx) * fy;
    CHECK(BilinearHeight(level, WrapMode::kRepeat, glm::vec2(uf, vf)) ==
          Approx(exact).margin(1e-5));
  }
  CHECK(BilinearHeight(level, WrapMode::kRepeat, glm::vec2(std::nanf(""), 0.5f)) == 0.0f);
}

TEST_CASE("heights sampled by LOD group equal each point's one-point trilinear height", "[displacement][simd]") {
  // Groups as adaptive dicing makes them (5, one LOD each) and more, LODs between and on levels,
  // past the chain, negative and NaN; points of each group scattered through the list, one group
  // left empty.
  const std::vector<float> group_lod = {0.0f, 1.37f, 2.0f, 5.5f, std::nanf(""), -1.0f, 9.0f, 3.999f};
  const Points p = TestPoints(64, 64);
  std::mt19937 rng(11);
  std::vector<uint8_t> group(p.u.size());
  for (uint8_t& g : group) {
    do g = static_cast<uint8_t>(rng() % group_lod.size()); while (g == 2);
  }
  for (const HeightConvention convention : {HeightConvention::kHeight, HeightConvention::kDepth}) {
    for (const WrapMode wrap : {WrapMode::kRepeat, WrapMode::kMirror}) {
      const Texture texture = MakeMipmappedTexture(RandomLevel(64, 64, 21), 4, ColorSpace::kLinear, wrap, "random");
      const HeightMap map{texture, convention};
      std::vector<float> expected(p.u.size());
      for (size_t i = 0; i < p.u.size(); ++i) expected[i] = HeightAt(map, glm::vec2(p.u[i], p.v[i]), group_lod[group[i]]);
      // The same heights with the texture's four-texel packing beside it (the displacement stage's
      // fetch; mirror's levels go point by point and never read it).
      const PackedTexture footprint(texture, PackedTexture::Layout::kHeightFootprint);
      for (const HeightMap& sampled : {map, HeightMap{texture, convention, &footprint.View()}}) {
        INFO("wrap " << static_cast<int>(wrap) << (convention == HeightConvention::kDepth ? ", depth map" : "")
                     << (sampled.footprint ? ", four-texel words" : ""));
        ForEachTarget([&] {
          std::vector<float> got(p.u.size() + 1, -1.0f);
          HeightsInGroups(sampled, p.u.data(), p.v.data(), group.data(), p.u.size(), group_lod, got.data());
          int differing = 0;
          for (size_t i = 0; i < expected.size(); ++i) differing += std::memcmp(&got[i], &expected[i], sizeof(float)) != 0;
          CHECK(differing == 0);
          CHECK(got.back() == -1.0f);  // nothing past the points
        });
      }
    }
  }
  // The mips are really blended: a LOD between two levels gives neither level's height.
  const Texture texture = MakeMipmappedTexture(RandomLevel(64, 64, 21), 4, ColorSpace::kLinear, WrapMode::kRepeat, "r");
  const HeightMap map{texture, HeightConvention::kHeight};
  int blended = 0;
  for (size_t i = 0; i < 100; ++i) {
    const glm::vec2 uv(p.u[i], p.v[i]);
    const float h = HeightAt(map, uv, 1.5f);
    blended += h != HeightAt(map, uv, 1.0f) && h != HeightAt(map, uv, 2.0f);
  }
  CHECK(blended > 90);
}

}  // namespace
}  // namespace knurl::test
