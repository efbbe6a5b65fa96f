// Silhouettes on non-tiling surfaces: with discard_outside_uv, no fragment keeps an offset uv
// outside [0, 1], so a relief quad's edge shows its cut profile.
#include <catch2/catch.hpp>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/renderer.h"
#include "scenes/builtin_scenes.h"
#include "scenes/scene_renderer.h"

namespace knurl::test {

TEST_CASE("discard outside uv cuts the relief quad's edge", "[parallax][silhouette]") {
  const Technique technique = GENERATE(Technique::kPom, Technique::kReliefExact);
  INFO("technique " << InfoOf(technique).name);
  auto render = [technique](bool discard) {
    Scene scene = MakeBuiltinScene("quad");
    scene.camera.eye = {1.4f, 0.9f, 1.2f};  // grazing enough that the search leaves [0,1] near edges
    scene.width = scene.height = 160;
    scene.clear_color = glm::vec4(0.0f);
    scene.objects[0].material.params.discard_outside_uv = discard;
    RenderSettings settings;
    settings.technique = technique;
    settings.output = OutputChannel::kUv;
    SceneRenderer scene_renderer(scene, settings);
    auto frame = std::make_unique<FrameBuffer>(160, 160);
    Renderer renderer(2);
    scene_renderer.Render(renderer, *frame);
    return frame;
  };
  const auto kept = render(false), cut = render(true);
  int outside_kept = 0, outside_cut = 0, covered_kept = 0, covered_cut = 0;
  for (int y = 0; y < 160; ++y) {
    for (int x = 0; x < 160; ++x) {
      const glm::vec4 a = kept->ColorAt(x, y), b = cut->ColorAt(x, y);
      auto outside = [](const glm::vec4& c) { return c.r < 0 || c.r > 1 || c.g < 0 || c.g > 1; };
      if (a.a > 0.5f) ++covered_kept, outside_kept += outside(a);
      if (b.a > 0.5f) ++covered_cut, outside_cut += outside(b);
    }
  }
  INFO("without discard " << outside_kept << " of " << covered_kept << " fragments outside [0,1]; with discard "
                          << outside_cut << " of " << covered_cut);
  CHECK(outside_kept > 50);
  CHECK(outside_cut == 0);
  CHECK(covered_cut == covered_kept - outside_kept);
}

}  // namespace knurl::test
