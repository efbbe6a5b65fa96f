// The exact reference: analytic hits on constant height fields (a plane lifted by the scale, a
// sphere and a torus grown by it, the cube's faces and mirrored-quad's halves lifted by it), equality with the rasterized render on a flat field, convergence in the
// march step, and clear errors for what it does not support.
#include "reference/reference_renderer.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <numbers>
#include <optional>
#include <span>
#include <vector>

#include "rasterizer/resolve.h"
#include "reference/image_metrics.h"
#include "scenes/builtin_scenes.h"
#include "scenes/scene_camera.h"
#include "scenes/scene_renderer.h"

namespace knurl {
namespace {

using Catch::Matchers::Contains;

std::shared_ptr<const Texture> ConstantHeight(uint8_t value) {
  TextureLevel level{1, 1, {PackRgba8(value, 0, 0, 255)}};
  return std::make_shared<Texture>(
      MakeMipmappedTexture(level, 1, ColorSpace::kLinear, WrapMode::kRepeat, "constant"));
}

// The camera ray through pixel (x, y)'s centre, in double precision, as the test's own reference.
struct Ray {
  glm::dvec3 origin, direction;
};
Ray PixelRay(const Scene& scene, int width, int height, int x, int y) {
  const glm::dmat4 inverse =
      glm::inverse(glm::dmat4(ViewProjectionAtFrame(scene, width, height, 0)));
  const double nx = 2.0 * (x + 0.5) / width - 1.0, ny = 1.0 - 2.0 * (y + 0.5) / height;
  const glm::dvec4 a = inverse * glm::dvec4(nx, ny, -1, 1), b = inverse * glm::dvec4(nx, ny, 1, 1);
  const glm::dvec3 o = glm::dvec3(a) / a.w;
  return {o, glm::normalize(glm::dvec3(b) / b.w - o)};
}

double WindowDepth(const Scene& scene, int width, int height, const glm::dvec3& p) {
  const glm::dvec4 clip =
      glm::dmat4(ViewProjectionAtFrame(scene, width, height, 0)) * glm::dvec4(p, 1.0);
  return clip.z / clip.w * 0.5 + 0.5;
}

double WrappedDistance(double a, double b) {
  const double d = std::fabs(a - b);
  return std::fabs(d - std::round(d));
}

}  // namespace

TEST_CASE("reference hits a constant height field exactly where the lifted plane is",
          "[reference]") {
  Scene scene = MakeBuiltinScene("quad");  // 2 x 2 world units, uv [0, 1], facing +z
  scene.camera.eye = {0.4f, -0.3f, 1.6f};
  SceneObject& quad = scene.objects.front();
  quad.material.height = ConstantHeight(255);
  quad.displacement.scale = 0.1f, quad.displacement.bias = 0.05f;  // surface at z = 0.15
  ReferenceSettings settings;
  settings.width = 48, settings.height = 32, settings.samples = 1;
  const ReferenceImage image = RenderReference(scene, settings);
  int checked = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const Ray ray = PixelRay(scene, image.width, image.height, x, y);
      const glm::dvec3 p = ray.origin + ray.direction * ((0.15 - ray.origin.z) / ray.direction.z);
      const glm::dvec2 uv(p.x / 2.0 + 0.5, p.y / 2.0 + 0.5);
      const size_t i = static_cast<size_t>(y) * image.width + x;
      const bool inside = uv.x > 0.0 && uv.x < 1.0 && uv.y > 0.0 && uv.y < 1.0;
      // Pixels within 1e-3 of the patch's edge may go either way.
      if (std::min({uv.x, uv.y, 1.0 - uv.x, 1.0 - uv.y}) < 1e-3) continue;
      INFO("pixel " << x << ", " << y);
      REQUIRE((image.object[i] == 0) == inside);
      if (!inside) continue;
      CHECK(std::fabs(image.uv[i].x - uv.x) < 1e-5);  // 1e-5 uv: 1% of a 1024 texel
      CHECK(std::fabs(image.uv[i].y - uv.y) < 1e-5);
      CHECK(std::fabs(image.depth[i] - WindowDepth(scene, image.width, image.height, p)) < 1e-6);
      ++checked;
    }
  }
  CHECK(checked > 500);
}

TEST_CASE("reference hits a constant height field on a sphere where the grown sphere is",
          "[reference]") {
  Scene scene = MakeBuiltinScene("sphere");  // radius 1, uv repeats 4 x 2
  SceneObject& sphere = scene.objects.front();
  sphere.material.height = ConstantHeight(255);
  sphere.displacement.scale = 0.05f, sphere.displacement.bias = 0.0f;  // radius 1.05
  ReferenceSettings settings;
  settings.width = 48, settings.height = 36, settings.samples = 1;
  const ReferenceImage image = RenderReference(scene, settings);
  int checked = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const Ray ray = PixelRay(scene, image.width, image.height, x, y);
      const double b = glm::dot(ray.origin, ray.direction),
                   c = glm::dot(ray.origin, ray.origin) - 1.05 * 1.05;
      const double disc = b * b - c;
      const size_t i = static_cast<size_t>(y) * image.width + x;
      if (std::fabs(disc) < 1e-3) continue;  // grazing the silhouette: either way
      INFO("pixel " << x << ", " << y);
      REQUIRE((image.object[i] == 0) == (disc > 0.0));
      if (disc <= 0.0) continue;
      const glm::dvec3 p = ray.origin + ray.direction * (-b - std::sqrt(disc));
      const glm::dvec3 n = p / 1.05;
      double phi = std::atan2(n.x, n.z);
      if (phi < 0.0) phi += 2.0 * std::numbers::pi;
      const glm::dvec2 uv(4.0 * phi / (2.0 * std::numbers::pi),
                          2.0 * (1.0 - std::acos(n.y) / std::numbers::pi));
      CHECK(WrappedDistance(image.uv[i].x, uv.x) < 1e-4);
      CHECK(std::fabs(image.uv[i].y - uv.y) < 1e-4);
      CHECK(std::fabs(image.depth[i] - WindowDepth(scene, image.width, image.height, p)) < 1e-6);
      ++checked;
    }
  }
  CHECK(checked > 300);
}

namespace {

// A rectangle of a displaced plane: origin + u tangent_u + v tangent_v for uv in [0, 1]^2, seen
// from the side `normal` points to.
struct Face {
  glm::dvec3 origin, tangent_u, tangent_v, normal;
};

// Checks every pixel of a reference of `scene` (object 0 displaced by a constant) against the
// nearest front-facing hit of `faces`: coverage, uv within 1e-5 (1% of a 1024 texel), depth.
void CheckHitsOnFaces(const Scene& scene, std::span<const Face> faces, int min_checked) {
  ReferenceSettings settings;
  settings.width = 48, settings.height = 36, settings.samples = 1;
  const ReferenceImage image = RenderReference(scene, settings);
  int checked = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const Ray ray = PixelRay(scene, image.width, image.height, x, y);
      std::optional<glm::dvec3> nearest;  // u, v, t
      bool near_edge = false;
      for (const Face& face : faces) {
        if (glm::dot(ray.direction, face.normal) >= 0.0) continue;  // back face
        // o + t d = origin + u Tu + v Tv.
        const glm::dvec3 uvt = glm::inverse(glm::dmat3(face.tangent_u, face.tangent_v,
                                                       -ray.direction)) *
                               (ray.origin - face.origin);
        if (uvt.z <= 0.0) continue;
        const double edge = std::min({uvt.x, uvt.y, 1.0 - uvt.x, 1.0 - uvt.y});
        near_edge |= std::fabs(edge) < 1e-3;  // within 1e-3 of an edge: either way
        if (edge > 0.0 && (!nearest || uvt.z < nearest->z)) nearest = uvt;
      }
      if (near_edge) continue;
      const size_t i = static_cast<size_t>(y) * image.width + x;
      INFO("pixel " << x << ", " << y);
      REQUIRE((image.object[i] == 0) == nearest.has_value());
      if (!nearest) continue;
      CHECK(std::fabs(image.uv[i].x - nearest->x) < 1e-5);
      CHECK(std::fabs(image.uv[i].y - nearest->y) < 1e-5);
      const glm::dvec3 p = ray.origin + ray.direction * nearest->z;
      CHECK(std::fabs(image.depth[i] - WindowDepth(scene, image.width, image.height, p)) < 1e-6);
      ++checked;
    }
  }
  CHECK(checked > min_checked);
}

// The first t >= 0 where the ray meets the torus of radii (R, r) around +y through the origin, by
// sphere tracing its exact distance function (Hart 1996) in double precision; nullopt past t_far.
std::optional<double> TorusHit(const Ray& ray, double major, double minor, double t_far) {
  constexpr int kMaxIterations = 100000;  // grazing rays creep: each step is the distance left
  double t = 0.0;
  for (int i = 0; i < kMaxIterations && t < t_far; ++i) {
    const glm::dvec3 p = ray.origin + t * ray.direction;
    const double across = std::hypot(p.x, p.z) - major;
    const double distance = std::hypot(across, p.y) - minor;
    if (distance < 1e-12) return t;
    t += distance;
  }
  return std::nullopt;
}

}  // namespace

TEST_CASE("reference hits a constant height field on a torus where the grown torus is",
          "[reference]") {
  Scene scene = MakeBuiltinScene("torus");  // R 1, r 0.35, uv repeats 4 x 1
  SceneObject& torus = scene.objects.front();
  torus.material.height = ConstantHeight(255);
  torus.displacement.scale = 0.05f, torus.displacement.bias = 0.0f;  // minor radius 0.4
  ReferenceSettings settings;
  settings.width = 48, settings.height = 36, settings.samples = 1;
  const ReferenceImage image = RenderReference(scene, settings);
  constexpr double kMajor = 1.0, kMinor = 0.4, kFar = 100.0;
  // A pixel whose ray grazes the torus (it hits a torus 1e-3 thinner or thicker either not at all
  // or far from this hit) may go either way.
  constexpr double kGraze = 1e-3;
  int checked = 0, grazing = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const Ray ray = PixelRay(scene, image.width, image.height, x, y);
      const auto hit = TorusHit(ray, kMajor, kMinor, kFar);
      const auto thin = TorusHit(ray, kMajor, kMinor - kGraze, kFar),
                 thick = TorusHit(ray, kMajor, kMinor + kGraze, kFar);
      if (thin.has_value() != thick.has_value() || (thin && *thin - *thick > 0.05)) {
        ++grazing;
        continue;
      }
      const size_t i = static_cast<size_t>(y) * image.width + x;
      INFO("pixel " << x << ", " << y << ": exact hit at t = " << (hit ? *hit : -1.0));
      REQUIRE((image.object[i] == 0) == hit.has_value());
      if (!hit) continue;
      const glm::dvec3 p = ray.origin + ray.direction * *hit;
      double phi = std::atan2(p.x, p.z), theta = std::atan2(p.y, std::hypot(p.x, p.z) - kMajor);
      if (phi < 0.0) phi += 2.0 * std::numbers::pi;
      if (theta < 0.0) theta += 2.0 * std::numbers::pi;
      const glm::dvec2 uv(4.0 * phi / (2.0 * std::numbers::pi), theta / (2.0 * std::numbers::pi));
      CHECK(WrappedDistance(image.uv[i].x, uv.x) < 1e-4);
      CHECK(WrappedDistance(image.uv[i].y, uv.y) < 1e-4);
      CHECK(std::fabs(image.depth[i] - WindowDepth(scene, image.width, image.height, p)) < 1e-6);
      ++checked;
    }
  }
  INFO(grazing << " grazing pixels skipped");
  CHECK(checked > 300);
  CHECK(grazing * 10 < checked);
}

TEST_CASE("reference hits a constant height field on the cube where the lifted faces are",
          "[reference]") {
  Scene scene = MakeBuiltinScene("cube");  // side 1.4, each face uv [0, 1]
  SceneObject& cube = scene.objects.front();
  cube.material.height = ConstantHeight(255);
  cube.displacement.scale = 0.04f, cube.displacement.bias = 0.01f;  // each face 0.05 out
  // MakeCube's faces: normal, u axis, v axis; the uv square keeps its size, lifted along n.
  const glm::dvec3 axes[6][3] = {{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
                                 {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
                                 {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}}};
  std::vector<Face> faces;
  for (const auto& [n, u, v] : axes)
    faces.push_back({(n * 0.5 - u * 0.5 - v * 0.5) * 1.4 + n * 0.05, u * 1.4, v * 1.4, n});
  CheckHitsOnFaces(scene, faces, 300);
}

TEST_CASE("reference hits a constant height field on both mirrored halves of mirrored-quad",
          "[reference]") {
  Scene scene = MakeBuiltinScene("mirrored-quad");  // 2 x 1, u = 0 -> 1 -> 0 across, v up
  scene.camera.eye = {0.3f, -0.2f, 1.8f};
  SceneObject& quad = scene.objects.front();
  quad.material.height = ConstantHeight(255);
  quad.displacement.scale = 0.1f, quad.displacement.bias = 0.05f;  // surface at z = 0.15
  const Face halves[] = {{{-1.0, -0.5, 0.15}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                         {{1.0, -0.5, 0.15}, {-1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  CheckHitsOnFaces(scene, halves, 500);
}

TEST_CASE("on a flat height field the reference equals the rasterized render", "[reference]") {
  // Close to the quad and tilted: every pixel magnifies the textures (LOD < 0), so the
  // rasterizer's trilinear fetch is level 0 bilinear, as the reference's.
  Scene scene = MakeBuiltinScene("quad");
  scene.camera.eye = {0.1f, 0.05f, 0.08f};  // a pixel: under 0.8 texel of the 2-unit, 1024-texel quad
  scene.camera.target = {0.12f, 0.07f, 0.0f};
  SceneObject& quad = scene.objects.front();
  // The plain textured render: no normal map (the renderer's flat texel), albedo lit by the light.
  quad.material.normal.reset();
  // The flat texel (128, 128, 255) decodes 0.2 degrees off the geometric normal, which the
  // reference uses; a 32nd-power highlight turns that into up to 0.04 of colour, so the test
  // compares ambient + diffuse, where it is at most 0.004 of the albedo (0.0005 measured).
  scene.light.specular = 0.0f;
  quad.displacement.scale = 0.0f, quad.displacement.bias = 0.0f;
  constexpr int kWidth = 128, kHeight = 96;
  RenderSettings raster;
  raster.technique = Technique::kNormal;
  raster.width = kWidth, raster.height = kHeight;
  SceneRenderer scene_renderer(scene, raster);
  Renderer renderer(1);
  FrameBuffer frame(kWidth, kHeight);
  scene_renderer.Render(renderer, frame);
  const std::vector<float> rasterized = ResolveRgbaFloat(frame);
  ReferenceSettings settings;
  settings.width = kWidth, settings.height = kHeight, settings.samples = 1;
  const ReferenceImage image = RenderReference(scene, settings);
  float worst = 0.0f;
  size_t worst_at = 0;
  for (size_t i = 0; i < rasterized.size(); ++i) {
    const float d = std::fabs(rasterized[i] - image.rgba[i]);
    if (d > worst) worst = d, worst_at = i;
  }
  INFO("largest difference in linear colour: " << worst << " at pixel " << worst_at / 4 % kWidth << ", "
                                               << worst_at / 4 / kWidth << " channel " << worst_at % 4 << ": "
                                               << rasterized[worst_at] << " rasterized, " << image.rgba[worst_at]
                                               << " reference");
  CHECK(worst < 0.002f);

  settings.output = OutputChannel::kUv;
  raster.output = OutputChannel::kUv;
  SceneRenderer uv_renderer(scene, raster);
  uv_renderer.Render(renderer, frame);
  const std::vector<float> raster_uv = ResolveRgbaFloat(frame);
  const ReferenceImage uv_image = RenderReference(scene, settings);
  float worst_uv = 0.0f;
  for (size_t i = 0; i < raster_uv.size(); i += 4) {
    worst_uv = std::max({worst_uv, std::fabs(raster_uv[i] - uv_image.rgba[i]),
                         std::fabs(raster_uv[i + 1] - uv_image.rgba[i + 1])});
  }
  INFO("largest uv difference: " << worst_uv);
  CHECK(worst_uv < 1e-5f);  // 1% of a texel
}

TEST_CASE("reference converges: halving the march step changes the bench scenes by little",
          "[reference]") {
  for (const char* name : {"bench-wall", "bench-sphere"}) {  // one texture set: generated once
    INFO(name);
    Scene scene = MakeBuiltinScene(name);
    ReferenceSettings coarse;
    coarse.width = 192, coarse.height = 108, coarse.samples = 1;
    ReferenceSettings fine = coarse;
    fine.step_texels = coarse.step_texels / 2;  // twice the steps
    const ReferenceImage a = RenderReference(scene, coarse), b = RenderReference(scene, fine);
    const std::vector<uint8_t> pa = ReferenceRgba8(a, Encoding8::kLinear),
                               pb = ReferenceRgba8(b, Encoding8::kLinear);
    const double psnr = Psnr(pa, pb);
    size_t moved = 0, covered = 0;
    for (size_t i = 0; i < a.uv.size(); ++i) {
      if (a.object[i] < 0 && b.object[i] < 0) continue;
      ++covered;
      moved += a.object[i] != b.object[i] || glm::length(a.uv[i] - b.uv[i]) * 1024.0f > 1.0f;
    }
    INFO("PSNR " << psnr << " dB; " << moved << " of " << covered
                 << " pixels' uv moved by more than a texel");
    CHECK(psnr > 50.0);
    CHECK(moved * 200 < covered);  // under 0.5%
  }
}

TEST_CASE("reference refuses shapes it cannot displace exactly, naming the object", "[reference]") {
  // An ellipsoid (the sphere stretched along y) and a torus squashed the same way: curved, and no
  // sphere or torus.
  for (const char* name : {"sphere", "torus"}) {
    INFO(name);
    Scene scene = MakeBuiltinScene(name);
    scene.objects.front().model = glm::scale(glm::mat4(1.0f), glm::vec3(1.0f, 1.5f, 1.0f));
    ReferenceSettings settings;
    settings.width = 16, settings.height = 16;
    CHECK_THROWS_WITH(RenderReference(scene, settings),
                      Contains("object '" + std::string(name) + "'") &&
                          Contains("neither planar patches"));
  }
  Scene scene = MakeBuiltinScene("quad");
  scene.objects.front().material.height.reset();
  CHECK_THROWS_WITH(RenderReference(scene, {}), Contains("object 'quad' has no height map"));
}

}  // namespace knurl
