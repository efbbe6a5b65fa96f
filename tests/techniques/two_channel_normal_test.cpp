// Two-channel tangent-space normal maps (--normal-format rg): RG8 storage of 2 bytes per texel in
// the Texture and in its PackedTexture, the SIMD RG sampler against the scalar reference, the
// rebuilt z on hostile texels, and images rendered from an RG map against those of its RGB source.
#include <hwy/targets.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "scenes/procedural_textures.h"
#include "scenes/shapes.h"
#include "techniques/texture.h"
#include "techniques/texture_sampler_reference.h"
#include "techniques/texture_view.h"
#include "tests/rasterizer/test_functors.h"
#include "tests/techniques/surface_images.h"
#include "tests/techniques/two_channel_kernels.h"
#include "tests/for_each_target.h"

namespace knurl {
namespace {

using test::ForEachTarget;

// width x height random bytes in all four channels (seeded), with the mip chain down to 1 x 1.
Texture RandomRgba(int width, int height, uint32_t seed, WrapMode wrap) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<uint32_t> byte(0, 255);
  TextureLevel level{width, height, std::vector<uint32_t>(static_cast<size_t>(width) * height)};
  for (uint32_t& t : level.texels) t = PackRgba8(byte(rng), byte(rng), byte(rng), byte(rng));
  return MakeMipmappedTexture(std::move(level), 4, ColorSpace::kLinear, wrap, "random");
}

size_t TexelCount(const Texture& t) {
  size_t n = 0;
  for (const TextureLevel& level : t.levels) n += static_cast<size_t>(level.width) * level.height;
  return n;
}

TEST_CASE("a two-channel texture holds 2 bytes per texel, unpacked and packed; RGBA8 holds 4",
          "[two_channel]") {
  const Texture rgba = RandomRgba(256, 256, 1, WrapMode::kRepeat);
  const Texture rg = ToRg8(rgba);
  REQUIRE(rg.format == TexelFormat::kRg8);
  REQUIRE(rg.levels.size() == rgba.levels.size());
  for (size_t k = 0; k < rg.levels.size(); ++k) {
    const TextureLevel& a = rgba.levels[k];
    const TextureLevel& b = rg.levels[k];
    REQUIRE(b.texels.empty());
    REQUIRE(b.rg.size() == a.texels.size());
    for (size_t i = 0; i < a.texels.size(); ++i) REQUIRE(b.rg[i] == (a.texels[i] & 0xFFFFu));
  }
  const size_t texels = TexelCount(rgba);  // 256^2 * 4/3 rounded: every level down to 1 x 1
  CHECK(texels == 87381);
  CHECK(rgba.TexelBytes() == 4 * texels);
  CHECK(rg.TexelBytes() == 2 * texels);
  // The packed buffers add 16 spare texels for the gathers (rounded up to whole 4-byte words).
  const PackedTexture packed_rgba(rgba, PackedTexture::Layout::kRgba8);
  const PackedTexture packed_rg(rg, PackedTexture::Layout::kRg8);
  CHECK(packed_rgba.AllocatedBytes() == 4 * (texels + 16));
  CHECK(packed_rg.AllocatedBytes() == (2 * (texels + 16) + 3) / 4 * 4);
  const double level0 = 256.0 * 256.0;
  INFO("bytes per level-0 texel, mip chain included: RGBA8 " << packed_rgba.AllocatedBytes() / level0 << ", RG8 "
                                                             << packed_rg.AllocatedBytes() / level0);
  CHECK(packed_rg.AllocatedBytes() / level0 < 2.0 * 4.0 / 3.0 + 0.001);
  // Packing an RGBA8 texture as RG8 keeps the same two bytes.
  const PackedTexture packed_from_rgba(rgba, PackedTexture::Layout::kRg8);
  CHECK(packed_from_rgba.AllocatedBytes() == packed_rg.AllocatedBytes());
  CHECK(std::equal(packed_rg.View().rg8, packed_rg.View().rg8 + 2 * texels, packed_from_rgba.View().rg8));
}

TEST_CASE("an sRGB texture cannot become a two-channel normal map", "[two_channel]") {
  Texture srgb = RandomRgba(4, 4, 2, WrapMode::kRepeat);
  srgb.color_space = ColorSpace::kSrgb;
  srgb.name = "albedo.png";
  CHECK_THROWS_WITH(ToRg8(srgb), Catch::Contains("albedo.png") && Catch::Contains("linear"));
}

TEST_CASE("SIMD two-channel bilinear and trilinear equal the scalar reference for every wrap mode",
          "[two_channel][sampler]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> coordinate(-2.0f, 3.0f), lod(-1.0f, 7.5f);
  std::uniform_int_distribution<int> level(0, 6);
  std::vector<glm::vec2> uv;
  std::vector<int> levels;
  std::vector<float> lods;
  for (int i = 0; i < 2000; ++i) {
    uv.push_back({coordinate(rng), coordinate(rng)});
    levels.push_back(level(rng));
    lods.push_back(lod(rng));
  }
  // The last column and row, where the +x neighbour is not the next texel in memory.
  for (const float u : {0.0f, 1.0f, -1.0f, 1.0f - 0.25f / 64, 0.25f / 64}) {
    for (const float v : {0.0f, 1.0f, 0.5f / 32, 1.0f - 0.25f / 32}) {
      uv.push_back({u, v});
      levels.push_back(0);
      lods.push_back(0.0f);
    }
  }
  ForEachTarget([&] {
    for (const WrapMode wrap : {WrapMode::kRepeat, WrapMode::kClamp, WrapMode::kMirror}) {
      const Texture rg = ToRg8(RandomRgba(64, 32, 6, wrap));
      REQUIRE(rg.levels.size() == 7);
      const PackedTexture packed(rg, PackedTexture::Layout::kRg8);
      const std::vector<glm::vec2> bilinear = test::RunSampleRgBilinear(packed.View(), levels, uv);
      const std::vector<glm::vec2> trilinear = test::RunSampleRgTrilinear(packed.View(), uv, lods);
      REQUIRE(bilinear.size() == uv.size());
      REQUIRE(trilinear.size() == uv.size());
      double bilinear_error = 0.0, trilinear_error = 0.0;
      for (size_t i = 0; i < uv.size(); ++i) {
        const glm::vec4 b = SampleBilinear(rg, levels[i], uv[i]);
        const glm::vec4 t = SampleAtLod(rg, uv[i], lods[i]);
        REQUIRE(b.b == 0.0f);  // RG8 has no blue
        bilinear_error = std::max({bilinear_error, static_cast<double>(std::abs(bilinear[i].x - b.r)),
                                   static_cast<double>(std::abs(bilinear[i].y - b.g))});
        trilinear_error = std::max({trilinear_error, static_cast<double>(std::abs(trilinear[i].x - t.r)),
                                    static_cast<double>(std::abs(trilinear[i].y - t.g))});
      }
      INFO("wrap " << static_cast<int>(wrap) << ": max error bilinear " << bilinear_error << ", trilinear "
                   << trilinear_error);
      // As the RGBA8 sampler: float texel coordinates below 256 round the fraction by <= 2^-17.
      CHECK(bilinear_error <= 1e-5);
      CHECK(trilinear_error <= 1e-5);
    }
  });
}

TEST_CASE("the rebuilt z is never NaN: every byte pair, and hostile values, decode to a unit normal with z >= 0",
          "[two_channel]") {
  std::vector<glm::vec2> rg;
  for (int r = 0; r < 256; ++r) {
    for (int g = 0; g < 256; ++g) rg.push_back({r / 255.0f, g / 255.0f});
  }
  // Values no filter of bytes produces, as a corrupt or hand-edited texel might after decoding.
  for (const glm::vec2 c : {glm::vec2(-1.0f, 2.0f), glm::vec2(1e6f, -1e6f), glm::vec2(0.5f, 0.5f)}) rg.push_back(c);
  ForEachTarget([&] {
    for (const bool green_down : {false, true}) {
      const std::vector<glm::vec3> n = test::RunDecodeNormalRg(rg, green_down);
      REQUIRE(n.size() == rg.size());
      double worst_length = 0.0, worst_reference = 0.0;
      for (size_t i = 0; i < rg.size(); ++i) {
        INFO("rg " << rg[i].x << ", " << rg[i].y);
        REQUIRE(std::isfinite(n[i].x));
        REQUIRE(std::isfinite(n[i].y));
        REQUIRE(std::isfinite(n[i].z));
        REQUIRE(n[i].z >= 0.0f);
        worst_length = std::max(worst_length, std::abs(glm::length(glm::dvec3(n[i])) - 1.0));
        // Reference in double: z = sqrt(max(0, 1 - x^2 - y^2)), then normalised.
        const double x = 2.0 * rg[i].x - 1.0, y = (green_down ? -1.0 : 1.0) * (2.0 * rg[i].y - 1.0);
        const glm::dvec3 expected = glm::normalize(glm::dvec3(x, y, std::sqrt(std::max(0.0, 1.0 - x * x - y * y))));
        worst_reference = std::max(worst_reference, glm::length(glm::dvec3(n[i]) - expected));
      }
      INFO("green down " << green_down << ": max | |n| - 1 | " << worst_length << ", max |n - reference| "
                         << worst_reference);
      CHECK(worst_length <= 1e-5);
      CHECK(worst_reference <= 1e-5);
    }
  });
}

Scene QuadScene(Material material) {
  Scene s;
  s.name = "two-channel";
  s.camera.eye = {0.6f, 0.5f, 2.0f};
  s.light.direction = glm::normalize(glm::vec3(-0.5f, 0.6f, 0.6f));
  SceneObject object;
  object.name = "quad";
  object.mesh = std::make_shared<Mesh>(MakeQuad(2.0f, 2.0f));
  object.material = std::move(material);
  s.objects.push_back(std::move(object));
  return s;
}

// Bricks of 256^2 texels and their RGB tangent-space normal map, baked for `height_scale`.
Material Bricks(double height_scale = 0.08) {
  BrickParams bricks;
  bricks.size = 256;
  bricks.mortar = 6.0;
  bricks.bevel = 3.0;
  bricks.noise_cell = 4;
  const TextureLevel height = BrickHeight(bricks);
  Material m;
  m.height = std::make_shared<Texture>(MakeMipmappedTexture(height, 1, ColorSpace::kLinear, WrapMode::kRepeat, "h"));
  m.normal = std::make_shared<Texture>(MakeMipmappedTexture(BakeNormalMap(height, height_scale * bricks.size, true), 4,
                                                            ColorSpace::kLinear, WrapMode::kRepeat, "n"));
  m.albedo = std::make_shared<Texture>(MakeMipmappedTexture(TextureLevel{1, 1, {PackRgba8(110, 110, 110, 255)}}, 4,
                                                            ColorSpace::kLinear, WrapMode::kRepeat, "grey"));
  return m;
}

// Frames of the brick quad with the RGB map baked for `height_scale` and with its two-channel copy.
void CheckRgbAgainstRg(const std::string& name, double height_scale, Technique technique, float max_bound,
                       float mean_bound) {
  const Scene rgb = QuadScene(Bricks(height_scale));
  Scene rg = rgb;
  Material& m = rg.objects.front().material;
  m.normal = std::make_shared<Texture>(ToRg8(*m.normal));
  m.params.normal_two_channel = true;
  RenderSettings settings;
  settings.technique = technique;
  const auto a = test::RenderScene(rgb, settings, 160, 120);
  const auto b = test::RenderScene(rg, settings, 160, 120);
  const test::FrameDiff d = test::CompareFrames(*a, *b);
  const bool write = d.max_abs > max_bound || d.mean_abs > mean_bound || std::getenv("KNURL_WRITE_TEST_IMAGES");
  const std::string where = write ? test::WriteComparison("two-channel-" + name, *a, *b) : "not written";
  INFO(name << ": max " << d.max_abs << ", mean " << d.mean_abs << " over " << d.compared << " pixels (images "
            << where << ")");
  CHECK(d.compared > 8000);
  CHECK(d.coverage_differs == 0);
  CHECK(d.max_abs <= max_bound);
  CHECK(d.mean_abs <= mean_bound);
}

TEST_CASE("a two-channel map rebuilt from an RGB one renders the RGB map's image", "[two_channel][image]") {
  // Both images differ by the RGB map's own 8-bit z against z rebuilt from 8-bit x and y, and, where
  // trilinear filtering averages texels, by renormalising an averaged (x, y, z) against rebuilding z
  // from an averaged (x, y). On gentle bricks (height scale 0.01: normals within 40 degrees of the
  // surface's) both are small: measured max 0.038 (normal), 0.045 (relief), mean 0.0024 (linear
  // colour), the max where mip levels average differently tilted normals.
  for (const Technique technique : {Technique::kNormal, Technique::kRelief}) {
    CheckRgbAgainstRg(std::string("gentle-") + InfoOf(technique).name, 0.01, technique, 0.05f, 0.003f);
  }
  // The steep default bricks (0.08: bevel normals 80 degrees off, z about 0.15): the mean stays small,
  // the bevels differ most, since z = sqrt(1 - x^2 - y^2) is ill-conditioned near the rim (a half
  // step of x moves z by 0.004 x / z). Measured max 0.21, mean 0.022.
  CheckRgbAgainstRg("steep-normal", 0.08, Technique::kNormal, 0.25f, 0.03f);
}

TEST_CASE("hostile two-channel texels render finite colours", "[two_channel][image]") {
  Material m = Bricks();
  // R = G = 255 and R = G = 0 lie far off the unit disc (x^2 + y^2 = 2): z = 0, normal in the plane.
  TextureLevel hostile{2, 2, {PackRgba8(255, 255, 0, 0), PackRgba8(0, 0, 0, 0), PackRgba8(255, 0, 0, 0),
                              PackRgba8(0, 255, 0, 0)}};
  m.normal = std::make_shared<Texture>(
      ToRg8(MakeMipmappedTexture(std::move(hostile), 2, ColorSpace::kLinear, WrapMode::kRepeat, "hostile")));
  const auto frame = test::RenderScene(QuadScene(std::move(m)), RenderSettings{}, 64, 64);
  int covered = 0;
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const glm::vec4 c = frame->ColorAt(x, y);
      REQUIRE(std::isfinite(c.r));
      REQUIRE(std::isfinite(c.g));
      REQUIRE(std::isfinite(c.b));
      covered += frame->DepthAt(x, y) < 1.0f;
    }
  }
  CHECK(covered > 1000);
}

TEST_CASE("two-channel normals are refused in object and world space, naming the object", "[two_channel]") {
  for (const NormalSpace space : {NormalSpace::kObject, NormalSpace::kWorld}) {
    Scene s = QuadScene(Bricks());
    s.objects.front().material.params.normal_two_channel = true;
    s.objects.front().material.params.normal_space = space;
    CHECK_THROWS_WITH(SceneRenderer(s, RenderSettings{}),
                      Catch::Contains("'quad'") && Catch::Contains("tangent-space") && Catch::Contains("z < 0"));
  }
}

}  // namespace
}  // namespace knurl
