// Depth out: relief and relief-exact with --depth-out write the depth of the intersection they found,
// so a relief surface meets other geometry where the true displaced surface would.
#include <catch2/catch.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/renderer.h"
#include "scenes/scene_renderer.h"
#include "scenes/shapes.h"

namespace knurl::test {

TEST_CASE("relief with depth out writes the depth of the surface it found", "[parallax][depth]") {
  const Technique technique = GENERATE(Technique::kRelief, Technique::kReliefExact);
  INFO("technique " << InfoOf(technique).name);
  constexpr int kSize = 128;
  constexpr float kScale = 0.1f;
  // Height 0 everywhere: the relief's surface is the plane kScale below the polygon.
  auto zero_height = std::make_shared<Texture>(
      MakeMipmappedTexture({1, 1, {PackRgba8(0, 0, 0, 255)}}, 1, ColorSpace::kLinear, WrapMode::kRepeat, "zero"));
  auto depth_of = [&](Technique technique, float z, bool depth_out) {
    Scene scene;
    scene.camera.eye = {0.3f, 0.2f, 2.0f};
    scene.width = scene.height = kSize;
    SceneObject quad;
    quad.name = "quad";
    quad.mesh = std::make_shared<Mesh>(MakeQuad(2.0f));
    quad.model = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, z));
    quad.material.height = zero_height;
    quad.material.params.height_scale = kScale;
    quad.material.params.write_depth = depth_out;
    scene.objects = {quad};
    RenderSettings settings;
    settings.technique = technique;
    SceneRenderer scene_renderer(scene, settings);
    FrameBuffer frame(kSize, kSize);
    Renderer renderer(2);
    scene_renderer.Render(renderer, frame);
    std::vector<float> depth(kSize * kSize);
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) depth[y * kSize + x] = frame.DepthAt(x, y);
    }
    return depth;
  };
  const auto relief = depth_of(technique, 0.0f, true);
  const auto flat_relief = depth_of(technique, 0.0f, false);
  const auto sunk_plane = depth_of(Technique::kTexture, -kScale, false);
  int compared = 0, worst_pixel = -1;
  float worst = 0.0f, moved = 0.0f;
  for (int i = 0; i < kSize * kSize; ++i) {
    if (relief[i] >= 1.0f || sunk_plane[i] >= 1.0f) continue;
    ++compared;
    if (std::abs(relief[i] - sunk_plane[i]) > worst) worst = std::abs(relief[i] - sunk_plane[i]), worst_pixel = i;
    moved = std::max(moved, relief[i] - flat_relief[i]);
  }
  INFO(compared << " pixels, worst depth difference " << worst << " at pixel " << worst_pixel
                << "; without depth out the depth moves by " << moved);
  CHECK(compared > 8000);
  CHECK(worst < 2e-5f);
  CHECK(moved > 1e-3f);  // depth out really changed the depth
}

}  // namespace knurl::test
