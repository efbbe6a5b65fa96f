// The accuracy figure, measured: bench-wall at its full 1920x1080, rendered through the `uv`
// debug view with relief-exact, relief and pom; each technique's uv against the exact hit of the
// pixel's ray (height_field_exact_reference.h, level-0 bilinear, double) on a regular subset of the
// covered pixels. Prints the shares within 2 texels; asserts relief-exact's.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/renderer.h"
#include "scenes/bench_spec.h"
#include "scenes/builtin_scenes.h"
#include "scenes/scene_renderer.h"
#include "tests/techniques/height_field_exact_reference.h"

namespace knurl::test {
namespace {

// Every kStride-th pixel in x and y: 82k of bench-wall's 1.31M covered pixels. Measured once on all
// of them (kStride = 1, 34 s): relief-exact 99.99 %, relief 91.64 %, pom 82.52 %; this grid gives
// 99.99 %, 91.86 %, 82.44 % in under 4 s.
constexpr int kStride = 4;
constexpr double kToleranceTexels = 2.0;  // the criterion

struct Share {
  int pixels = 0, within = 0;
  double Fraction() const { return pixels ? static_cast<double>(within) / pixels : 0.0; }
};

}  // namespace

TEST_CASE("relief-exact lands within 2 texels of the exact hit on bench-wall", "[relief-exact][bench-wall]") {
  Scene scene = MakeBuiltinScene("bench-wall");
  scene.clear_color = glm::vec4(0.0f);  // alpha 0 marks the background in the uv view
  const int width = scene.width, height = scene.height;
  REQUIRE(width == bench_spec::kFrameWidth);
  const Texture& texture = *scene.objects[0].material.height;
  const double scale = scene.objects[0].material.params.height_scale;
  const ReferenceHeightField field{&texture.levels[0], false, ExactSurface::kBilinear, scale};

  Renderer renderer(2);
  auto render = [&](Technique technique) {
    RenderSettings settings;
    settings.technique = technique;
    settings.output = OutputChannel::kUv;
    SceneRenderer scene_renderer(scene, settings);
    auto frame = std::make_unique<FrameBuffer>(width, height);
    scene_renderer.Render(renderer, *frame);
    return frame;
  };
  const auto exact = render(Technique::kReliefExact);
  const auto relief = render(Technique::kRelief);
  const auto pom = render(Technique::kPom);

  SceneRenderer geometry(scene, RenderSettings{});
  const glm::mat4 inverse = glm::inverse(geometry.ViewProjection(0));
  const glm::dvec3 eye(scene.camera.eye);
  Share exact_share, relief_share, pom_share;
  for (int y = kStride / 2; y < height; y += kStride) {
    for (int x = kStride / 2; x < width; x += kStride) {
      if (exact->ColorAt(x, y).a < 0.5f) continue;
      // The pixel centre's ray meets the wall z = 0 at uv = xy + 1; the tangent frame is the world axes.
      const glm::vec4 far = inverse * glm::vec4((x + 0.5f) / width * 2 - 1, 1 - (y + 0.5f) / height * 2, 1.0f, 1.0f);
      const glm::dvec3 dir = glm::normalize(glm::dvec3(far) / static_cast<double>(far.w) - eye);
      const glm::dvec3 p = eye + dir * (-eye.z / dir.z);
      const ReferenceHit ref = ReferenceViewHit(field, glm::dvec2(p) + 1.0, -dir);
      auto count = [&](const FrameBuffer& frame, Share& share) {
        const glm::vec4 found = frame.ColorAt(x, y);
        if (found.a < 0.5f) return;
        ++share.pixels;
        const double texels = glm::length(glm::dvec2(found.r, found.g) - ref.uv) * texture.Width();
        share.within += texels <= kToleranceTexels;
      };
      count(*exact, exact_share);
      count(*relief, relief_share);
      count(*pom, pom_share);
    }
  }
  std::printf("bench-wall %dx%d, every %dth pixel: within %.0f texels of the exact hit: relief-exact %.2f %%, relief "
              "%.2f %%, pom %.2f %% (%d pixels)\n",
              width, height, kStride, kToleranceTexels, 100 * exact_share.Fraction(), 100 * relief_share.Fraction(),
              100 * pom_share.Fraction(), exact_share.pixels);
  INFO("relief-exact " << exact_share.within << " of " << exact_share.pixels << ", relief " << relief_share.within
                       << " of " << relief_share.pixels << ", pom " << pom_share.within << " of " << pom_share.pixels);
  REQUIRE(exact_share.pixels > 60000);
  CHECK(exact_share.Fraction() >= 0.995);
  // The comparison the issue draws: the exact traversal beats both fixed-budget searches.
  CHECK(exact_share.Fraction() > relief_share.Fraction());
  CHECK(exact_share.Fraction() > pom_share.Fraction());
}

}  // namespace knurl::test
