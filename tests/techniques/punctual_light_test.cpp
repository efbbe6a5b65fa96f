// Point and spot lights (techniques/punctual_light.h): the rendered irradiance of a plane equals the
// scalar formulas at every pixel's world point, the formulas equal their closed forms, and a spot
// light's shadow map casts a shadow of the projective (similar-triangles) size.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/renderer.h"
#include "scenes/scene_renderer.h"
#include "scenes/shapes.h"
#include "techniques/punctual_light.h"

namespace knurl::test {
namespace {

constexpr int kSize = 96;

// A white 4 x 4 quad in the plane z = 0 facing a camera on +z; no ambient, so a pixel's colour is
// falloff * max(N.L, 0) of the texture technique.
Scene LitQuad(const Lighting& light) {
  Scene scene;
  scene.light = light;
  scene.light.ambient = 0.0f;
  scene.camera.eye = {0.0f, 0.0f, 4.0f};
  scene.camera.fov_y_degrees = 50.0f;
  scene.width = scene.height = kSize;
  SceneObject quad;
  quad.name = "quad";
  quad.mesh = std::make_shared<Mesh>(MakeQuad(4.0f));
  scene.objects = {quad};
  return scene;
}

// Where the centre of pixel (x, y) sees the plane z = 0.
glm::vec3 PlanePointAt(const glm::mat4& view_projection, int x, int y) {
  const glm::mat4 inverse = glm::inverse(view_projection);
  const float nx = 2.0f * (x + 0.5f) / kSize - 1.0f, ny = 1.0f - 2.0f * (y + 0.5f) / kSize;
  glm::vec4 a = inverse * glm::vec4(nx, ny, -1.0f, 1.0f), b = inverse * glm::vec4(nx, ny, 1.0f, 1.0f);
  const glm::vec3 p = glm::vec3(a) / a.w, q = glm::vec3(b) / b.w;
  return p + (q - p) * (p.z / (p.z - q.z));
}

struct Irradiance {
  double max_error = 0.0, max_value = 0.0;
  int lit = 0, dark = 0;
};

Irradiance CompareWithFormula(const Lighting& light) {
  const Scene scene = LitQuad(light);
  RenderSettings settings;
  settings.technique = Technique::kTexture;
  SceneRenderer scene_renderer(scene, settings);
  FrameBuffer frame(kSize, kSize);
  Renderer renderer(2);
  scene_renderer.Render(renderer, frame);
  const glm::mat4 view_projection = scene_renderer.ViewProjection(0);
  Irradiance r;
  for (int y = 8; y < kSize - 8; ++y) {
    for (int x = 8; x < kSize - 8; ++x) {
      const glm::vec3 p = PlanePointAt(view_projection, x, y);
      const double expected =
          LightFalloff(light, p) * std::max(0.0f, glm::dot(glm::vec3(0, 0, 1), DirectionToLight(light, p)));
      const double got = frame.ColorAt(x, y).r;
      r.max_error = std::max(r.max_error, std::abs(got - expected));
      r.max_value = std::max(r.max_value, expected);
      (got > 1e-4 ? r.lit : r.dark) += 1;
    }
  }
  return r;
}

}  // namespace

TEST_CASE("the point and spot formulas equal their closed forms", "[lights]") {
  Lighting point;
  point.type = LightType::kPoint;
  point.position = {1.0f, 2.0f, 3.0f};
  point.intensity = 5.0f;
  const glm::vec3 p(1.0f, 2.0f, 1.0f);  // 2 below the light
  CHECK(LightFalloff(point, p) == Approx(5.0 / 4.0));
  CHECK(DirectionToLight(point, p).z == Approx(1.0));
  point.range = 4.0f;  // glTF window: (1 - (2/4)^4)^2
  CHECK(LightFalloff(point, p) == Approx(5.0 / 4.0 * std::pow(1.0 - 1.0 / 16.0, 2.0)));
  CHECK(LightFalloff(point, glm::vec3(1.0f, 2.0f, -2.0f)) == 0.0f);  // beyond the range

  Lighting spot = point;
  spot.type = LightType::kSpot;
  spot.range = 0.0f;
  spot.spot_axis = {0.0f, 0.0f, -1.0f};
  spot.inner_cone_degrees = 10.0f;
  spot.outer_cone_degrees = 30.0f;
  CHECK(LightFalloff(spot, p) == Approx(5.0 / 4.0));  // on the axis
  // 20 degrees off the axis: glTF's falloff is the square of a ramp linear in the cosine.
  const double angle = glm::radians(20.0);
  const glm::vec3 off = spot.position + glm::vec3(std::sin(angle), 0.0, -std::cos(angle)) * 2.0f;
  const double t = (std::cos(angle) - std::cos(glm::radians(30.0))) /
                   (std::cos(glm::radians(10.0)) - std::cos(glm::radians(30.0)));
  CHECK(LightFalloff(spot, off) == Approx(5.0 / 4.0 * t * t).epsilon(1e-4));
  const double outside = glm::radians(31.0);
  CHECK(LightFalloff(spot, spot.position + glm::vec3(std::sin(outside), 0.0, -std::cos(outside))) == 0.0f);
}

TEST_CASE("a point light shades every pixel with intensity cos / d^2 at its world point", "[lights]") {
  Lighting light;
  light.type = LightType::kPoint;
  light.position = {0.7f, -0.4f, 1.2f};
  light.intensity = 1.5f;
  const Irradiance r = CompareWithFormula(light);
  INFO("max error " << r.max_error << " of max " << r.max_value);
  CHECK(r.max_value > 0.8);
  // Interpolated world positions are perspective-correct to ~1e-5 of the quad's size.
  CHECK(r.max_error < 1e-3 * r.max_value);
  CHECK(r.dark == 0);
}

TEST_CASE("a spot light lights its cone only with glTF's falloff between the cones", "[lights]") {
  Lighting light;
  light.type = LightType::kSpot;
  light.position = {0.3f, 0.2f, 1.5f};
  light.spot_axis = glm::normalize(glm::vec3(0.2f, 0.1f, -1.0f));
  light.intensity = 2.0f;
  light.inner_cone_degrees = 15.0f;
  light.outer_cone_degrees = 35.0f;
  const Irradiance r = CompareWithFormula(light);
  INFO("max error " << r.max_error << " of max " << r.max_value << "; lit " << r.lit << ", dark " << r.dark);
  CHECK(r.max_error < 1e-3 * r.max_value);
  // The cone's footprint (radius about 1.5 tan 35 = 1.05) is well inside the 3.5-wide view.
  CHECK(r.lit > 500);
  CHECK(r.dark > 2000);
}

TEST_CASE("a spot light's shadow map casts the projective shadow of a square", "[lights][shadows]") {
  // A 1 x 1 square 1 above the plane y = 0, the spot 3 above its centre pointing down: its shadow
  // is a square of side 3 / (3 - 1) = 1.5. The camera looks down from far away (narrow field), so
  // it sees the shadow minus the square's own footprint, 1 * 60 / (60 - 1) wide.
  Scene scene;
  scene.light.type = LightType::kSpot;
  scene.light.position = {0.0f, 3.0f, 0.0f};
  scene.light.spot_axis = {0.0f, -1.0f, 0.0f};
  scene.light.intensity = 9.0f;
  scene.light.inner_cone_degrees = 40.0f;
  scene.light.outer_cone_degrees = 50.0f;
  scene.light.specular = 0.0f;
  scene.light.ambient = 0.0f;
  scene.camera.eye = {0.0f, 60.0f, 0.001f};
  scene.camera.fov_y_degrees = 4.0f;
  constexpr int kImage = 300;
  scene.width = scene.height = kImage;
  SceneObject plane;
  plane.name = "plane";
  plane.mesh = std::make_shared<Mesh>(MakeQuad(6.0f));
  plane.model = glm::rotate(glm::mat4(1.0f), glm::radians(-90.0f), glm::vec3(1, 0, 0));
  SceneObject square = plane;
  square.name = "square";
  square.mesh = std::make_shared<Mesh>(MakeQuad(1.0f));
  square.model = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 1.0f, 0.0f)) * plane.model;
  scene.objects = {plane, square};
  auto render = [&](bool shadows) {
    RenderSettings settings;
    settings.technique = Technique::kTexture;
    settings.shadows = shadows;
    settings.shadow_map_size = 1024;
    SceneRenderer scene_renderer(scene, settings);
    auto frame = std::make_unique<FrameBuffer>(kImage, kImage);
    Renderer renderer(2);
    scene_renderer.Render(renderer, *frame);
    return frame;
  };
  const auto lit = render(false), shadowed = render(true);
  int dark = 0;
  for (int y = 0; y < kImage; ++y) {
    for (int x = 0; x < kImage; ++x) dark += shadowed->ColorAt(x, y).r < 0.5f * lit->ColorAt(x, y).r;
  }
  const double per_unit = kImage / (2.0 * 60.0 * std::tan(glm::radians(2.0)));
  const double footprint = 60.0 / 59.0;
  const double expected = per_unit * per_unit * (1.5 * 1.5 - footprint * footprint);
  INFO("dark pixels " << dark << ", expected " << expected);
  // Measured 3.9 % over: about one shadow-map texel (0.54 image pixels here) around the edge.
  CHECK(std::abs(dark - expected) < 0.06 * expected);
}

TEST_CASE("a point light with shadow maps on or an invalid spot is refused with a clear message", "[lights]") {
  Lighting point;
  point.type = LightType::kPoint;
  Scene scene = LitQuad(point);
  RenderSettings settings;
  settings.shadows = true;
  CHECK_THROWS_WITH(SceneRenderer(scene, settings), Catch::Contains("directional or spot light"));
  scene.light.type = LightType::kSpot;
  scene.light.inner_cone_degrees = 40.0f;
  scene.light.outer_cone_degrees = 30.0f;
  CHECK_THROWS_WITH(SceneRenderer(scene, RenderSettings{}), Catch::Contains("0 <= inner <= outer"));
}

}  // namespace knurl::test
