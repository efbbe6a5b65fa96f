// Shading of displaced geometry (DisplacementNormals): the displaced surface's own normals against
// the normal map of the same height field, both against the undisplaced shading on a flat field,
// and displacement against relief mapping of the same height field seen head-on. Frames through
// SceneRenderer, compared where both are covered (max and mean abs linear channel difference).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>

#include "scenes/procedural_textures.h"
#include "scenes/shapes.h"
#include "tests/techniques/surface_images.h"

namespace knurl::test {
namespace {

constexpr float kHeightScale = 0.04f;  // UV units (= world units here) of white

// Smooth bumps, two and three periods per side, in [0.05, 0.95] (slopes up to ~0.2 at this scale),
// at `size`^2 texels; with `ripple`, plus a texel-scale ripple of +-ripple/255 (a fixed hash per
// texel) that micro-triangles of several texels cannot resolve.
TextureLevel GentleField(int size = 64, int ripple = 0) {
  TextureLevel level{size, size, std::vector<uint32_t>(static_cast<size_t>(size) * size)};
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double h = 0.5 + 0.25 * std::sin(2 * std::numbers::pi * 2 * x / size) +
                       0.2 * std::cos(2 * std::numbers::pi * 3 * y / size);
      const uint32_t hash = (static_cast<uint32_t>(x) * 73856093u) ^ (static_cast<uint32_t>(y) * 19349663u);
      const long offset = ripple == 0 ? 0 : static_cast<long>(hash % (2 * ripple + 1)) - ripple;
      level.texels[static_cast<size_t>(y) * size + x] =
          PackRgba8(static_cast<uint32_t>(std::clamp(std::lround(h * 255) + offset, 0L, 255L)), 0, 0, 255);
    }
  }
  return level;
}

std::shared_ptr<Texture> Linear(const TextureLevel& level, int channels, const char* name) {
  return std::make_shared<Texture>(
      MakeMipmappedTexture(level, channels, ColorSpace::kLinear, WrapMode::kRepeat, name));
}

// A 2 x 2 quad with uv 0..2 (1 UV unit = 1 world unit, as the normal map's strength assumes), grey,
// lit from 45 degrees, seen head-on from 1.2 units so that its border stays out of view.
Scene HeadOnQuad(const TextureLevel& height) {
  Scene s;
  s.name = "head-on";
  s.camera.eye = glm::vec3(0.05f, 0.08f, 1.2f);
  s.camera.target = glm::vec3(0.0f);
  s.camera.fov_y_degrees = 40.0f;
  s.light.direction = glm::normalize(glm::vec3(-0.55f, 0.45f, 0.7f));
  SceneObject object;
  object.name = "quad";
  object.mesh = std::make_shared<Mesh>(MakeQuad(2.0f, 2.0f, 8));
  object.material.height = Linear(height, 1, "height");
  object.material.normal =
      Linear(BakeNormalMap(height, kHeightScale * height.width, true), 4, "normal");
  object.material.albedo = Linear(TextureLevel{1, 1, {PackRgba8(110, 110, 110, 255)}}, 4, "grey");
  object.material.params.height_scale = kHeightScale;
  object.displacement.scale = kHeightScale;
  s.objects.push_back(std::move(object));
  return s;
}

RenderSettings Displacement(DisplacementNormals normals, Scene& scene) {
  scene.objects.front().displacement.normals = normals;
  RenderSettings settings;
  settings.technique = Technique::kDisplacement;
  settings.dice_rate = 1.0f;
  return settings;
}

FrameDiff Compare(const std::string& name, const FrameBuffer& a, const FrameBuffer& b,
                  float max_bound, float mean_bound) {
  const FrameDiff d = CompareFrames(a, b, 2);
  const bool write =
      d.max_abs > max_bound || d.mean_abs > mean_bound || std::getenv("KNURL_WRITE_TEST_IMAGES");
  const std::string where =
      write ? " (images in " + WriteComparison(name, a, b) + ")" : std::string();
  INFO(name << ": max " << d.max_abs << ", mean " << d.mean_abs << " over " << d.compared
            << " pixels" << where);
  CHECK(d.compared > 20000);
  CHECK(d.coverage_differs == 0);
  CHECK(d.max_abs <= max_bound);
  CHECK(d.mean_abs <= mean_bound);
  return d;
}

constexpr int kWidth = 192, kHeight = 144;

}  // namespace

TEST_CASE("surface normals and the normal map of the same gentle height field shade alike",
          "[displacement][normals]") {
  Scene scene = HeadOnQuad(GentleField());
  const auto surface =
      RenderScene(scene, Displacement(DisplacementNormals::kSurface, scene), kWidth, kHeight);
  const auto mapped =
      RenderScene(scene, Displacement(DisplacementNormals::kNormalMap, scene), kWidth, kHeight);
  Compare("surface-vs-normal-map", *surface, *mapped, 0.015f, 0.002f);  // measured 0.0070, 0.00088
}

TEST_CASE("surface normals take the height's slope over a micro-edge, not over a texel",
          "[displacement][normals]") {
  // 512^2 texels seen at about 3 per pixel, diced at 4 px: each micro-edge spans ~12 texels. The
  // ripple's slope over one texel (+-8/255 per texel) would tilt the normals by up to ~0.3; over the
  // micro-edge it nearly vanishes, and the shading stays that of the field without the ripple.
  Scene rippled = HeadOnQuad(GentleField(512, 8)), smooth = HeadOnQuad(GentleField(512));
  RenderSettings settings = Displacement(DisplacementNormals::kSurface, rippled);
  smooth.objects.front().displacement.normals = DisplacementNormals::kSurface;
  settings.dice_rate = 4.0f;
  const auto with_ripple = RenderScene(rippled, settings, kWidth, kHeight);
  const auto without = RenderScene(smooth, settings, kWidth, kHeight);
  // Measured 0.19 (the patches' corners, which share no micro-edge, keep one-texel differences) and
  // 0.0054; with one-texel differences everywhere 0.44 and 0.060.
  Compare("surface-normals-rippled-vs-smooth", *with_ripple, *without, 0.3f, 0.015f);
}

TEST_CASE("on a flat height field both normal sources give the undisplaced shading",
          "[displacement][normals]") {
  const TextureLevel flat{1, 1, {PackRgba8(0, 0, 0, 255)}};
  Scene scene = HeadOnQuad(flat);
  // The undisplaced quad: bump of a constant height is the geometric normal exactly; 'normal' reads
  // the same flat map (128, 128, 255) the normal-map path reads.
  RenderSettings bump, normal;
  bump.technique = Technique::kBump;
  normal.technique = Technique::kNormal;
  const auto geometric = RenderScene(scene, bump, kWidth, kHeight);
  const auto flat_mapped = RenderScene(scene, normal, kWidth, kHeight);
  const auto surface =
      RenderScene(scene, Displacement(DisplacementNormals::kSurface, scene), kWidth, kHeight);
  const auto mapped =
      RenderScene(scene, Displacement(DisplacementNormals::kNormalMap, scene), kWidth, kHeight);
  // Only interpolation over micro-triangles instead of two triangles differs.
  Compare("flat-surface-vs-undisplaced", *surface, *geometric, 1e-4f,
          1e-5f);  // measured 9e-6, 7e-7
  Compare("flat-normal-map-vs-undisplaced", *mapped, *flat_mapped, 1e-4f, 1e-5f);
}

TEST_CASE("head-on, displacement and relief of the same gentle height field agree",
          "[displacement][normals]") {
  // Relief's polygon is the top of the relief (depth 1 - h below it); displacement with bias
  // -scale puts white on the polygon too, so both show the same surface, shaded with the same map.
  Scene scene = HeadOnQuad(GentleField());
  scene.objects.front().displacement.bias = -kHeightScale;
  const auto displaced =
      RenderScene(scene, Displacement(DisplacementNormals::kNormalMap, scene), kWidth, kHeight);
  RenderSettings relief;
  relief.technique = Technique::kRelief;
  const auto searched = RenderScene(scene, relief, kWidth, kHeight);
  Compare("displacement-vs-relief", *displaced, *searched, 0.002f,
          2e-4f);  // measured 1.6e-4, 8.3e-6
}

}  // namespace knurl::test
