// Perspective-correct interpolation, near-plane clipping, depth invariance under draw order and
// thread-count determinism of the whole pipeline.
#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>
#include <random>

#include <glm/gtc/matrix_transform.hpp>
#include <hwy/targets.h>

#include "rasterizer/triangle_setup.h"
#include "rasterizer/vertex_stage.h"
#include "scenes/builtin_scenes.h"
#include "scenes/scene_renderer.h"
#include "tests/rasterizer/raster_test_util.h"
#include "tests/rasterizer/test_functors.h"

namespace knurl::test {

TEST_CASE("varyings on a slanted floor quad are perspective-correct", "[interpolation]") {
  const int w = 320, h = 240;
  const glm::mat4 projection = glm::perspective(glm::radians(60.0f), static_cast<float>(w) / h, 0.1f, 100.0f);
  // Floor y = -1 from z = -1 to z = -20; varyings are the world x and z.
  const std::vector<glm::vec3> positions = {{-2, -1, -1}, {2, -1, -1}, {2, -1, -20}, {-2, -1, -20}};
  std::vector<float> varyings;
  for (const glm::vec3& p : positions) varyings.insert(varyings.end(), {p.x, p.z, 0.0f, 1.0f});
  const std::vector<uint32_t> indices = {0, 1, 2, 0, 2, 3};
  IndexedMeshSource source(positions, varyings, 4, indices, projection);
  const FrameBuffer frame = RenderVaryings(source, w, h);
  const float tan_half = std::tan(glm::radians(30.0f));
  double worst = 0;
  int checked = 0;
  for (int y = h / 2 + 2; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const glm::vec4 c = frame.ColorAt(x, y);
      if (c.a < 0.0f) continue;  // not covered
      // The pixel centre's ray from the eye, hit with the plane y = -1.
      const double ndc_x = (x + 0.5) / w * 2 - 1, ndc_y = 1 - (y + 0.5) / h * 2;
      const double dx = ndc_x * tan_half * w / h, dy = ndc_y * tan_half;
      const double t = -1.0 / dy;
      const double exact_x = dx * t, exact_z = -t;
      worst = std::max({worst, std::abs(c.r - exact_x) / (1 + std::abs(exact_x)), std::abs(c.g - exact_z) / (1 + std::abs(exact_z))});
      ++checked;
    }
  }
  INFO("worst relative error " << worst << " over " << checked << " pixels");
  CHECK(checked > 20000);
  CHECK(worst < 2e-3);
}

TEST_CASE("SIMD interpolation equals a scalar evaluation of the planes on every target", "[interpolation][simd]") {
  const int w = 160, h = 120;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coord(-20.0, 180.0), wd(0.5, 4.0), val(-3.0, 3.0);
  for (int64_t target : RunnableTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    for (int t = 0; t < 40; ++t) {
      std::vector<ClipVertex> v;
      for (int k = 0; k < 3; ++k) {
        v.push_back(ScreenVertex(coord(rng), coord(rng) * 0.75, w, h, 0.5f, static_cast<float>(wd(rng)),
                                 {static_cast<float>(val(rng)), static_cast<float>(val(rng)), 0.0f, 1.0f}));
      }
      TriangleListSource source(v, 4);
      const FrameBuffer frame = RenderVaryings(source, w, h);
      alignas(8) std::byte storage[TriangleSetupBytes(4)];
      auto& setup = *reinterpret_cast<TriangleSetup*>(storage);
      if (!SetupTriangle(v[0], v[1], v[2], 4, {w, h}, CullMode::kNone, setup)) continue;
      double worst = 0;
      for (int y = setup.min_y; y <= setup.max_y; ++y) {
        for (int x = setup.min_x; x <= setup.max_x; ++x) {
          bool covered = true;
          for (int e = 0; e < 3; ++e) covered = covered && EvaluateEdge(setup.edges[e], x, y) >= 0;
          if (!covered) continue;
          const float rx = static_cast<float>(x - setup.min_x), ry = static_cast<float>(y - setup.min_y);
          // The same float formula as the SIMD code (fused or not, depending on the target), so the
          // bound is a few ulp of the largest term, scaled by w.
          auto plane = [&](const Plane& p) { return std::fma(p.dy, ry, std::fma(p.dx, rx, p.c)); };
          auto magnitude = [&](const Plane& p) { return std::abs(p.c) + std::abs(p.dx * rx) + std::abs(p.dy * ry); };
          const float pixel_w = 1.0f / plane(setup.inv_w);
          const glm::vec4 c = frame.ColorAt(x, y);
          for (int k = 0; k < 2; ++k) {
            const Plane& p = setup.VaryingPlanes()[k];
            const float expected = plane(p) * pixel_w;
            const float ulp_bound = 8 * FLT_EPSILON * (magnitude(p) * std::abs(pixel_w) + std::abs(expected)) +
                                    8 * FLT_EPSILON * magnitude(setup.inv_w) * std::abs(pixel_w) * std::abs(expected);
            worst = std::max(worst, static_cast<double>(std::abs(c[k] - expected) / ulp_bound));
          }
        }
      }
      INFO("target " << TargetName(target) << " triangle " << t << " worst error in units of the 8-ulp bound " << worst);
      CHECK(worst <= 1.0);
    }
  }
  hwy::SetSupportedTargetsForTest(0);
}

TEST_CASE("a triangle crossing the near plane covers what the analytically clipped one covers", "[clipping]") {
  const int w = 200, h = 150;
  const glm::mat4 projection = glm::perspective(glm::radians(70.0f), static_cast<float>(w) / h, 0.5f, 50.0f);
  // One vertex behind the eye, two in front.
  const std::vector<glm::vec3> world = {{-1.0f, -0.5f, -3.0f}, {1.5f, -0.3f, -2.0f}, {0.2f, 0.8f, 2.0f}};
  std::vector<float> varyings(world.size() * 4, 0.0f);
  for (size_t i = 0; i < world.size(); ++i) varyings[i * 4 + 3] = 1.0f;
  const std::vector<uint32_t> indices = {0, 1, 2};
  IndexedMeshSource source(world, varyings, 4, indices, projection);
  const FrameBuffer frame = RenderVaryings(source, w, h);
  // Reference: clip against z = -w in double precision, project, test pixel centres.
  std::vector<glm::dvec4> clip;
  for (const glm::vec3& p : world) clip.push_back(glm::dmat4(projection) * glm::dvec4(p, 1.0));
  std::vector<glm::dvec2> polygon;
  for (size_t i = 0; i < clip.size(); ++i) {
    const glm::dvec4 a = clip[i], b = clip[(i + 1) % clip.size()];
    const double da = a.z + a.w, db = b.z + b.w;
    auto screen = [&](const glm::dvec4& c) {
      return glm::dvec2((c.x / c.w * 0.5 + 0.5) * w, (0.5 - c.y / c.w * 0.5) * h);
    };
    if (da >= 0) polygon.push_back(screen(a));
    if ((da >= 0) != (db >= 0)) polygon.push_back(screen(a + (b - a) * (da / (da - db))));
  }
  REQUIRE(polygon.size() == 4);
  int mismatches = 0, inside_count = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const glm::dvec2 p(x + 0.5, y + 0.5);
      double min_distance = 1e9;
      int sign = 0;
      bool inside = true;
      for (size_t i = 0; i < polygon.size(); ++i) {
        const glm::dvec2 a = polygon[i], b = polygon[(i + 1) % polygon.size()];
        const double cross = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
        min_distance = std::min(min_distance, std::abs(cross) / glm::length(b - a));
        const int s = cross > 0 ? 1 : -1;
        if (sign == 0) sign = s;
        inside = inside && s == sign;
      }
      if (min_distance < 0.01) continue;  // on an edge: snapping decides, not clipping
      const bool covered = frame.ColorAt(x, y).a >= 0.0f;
      inside_count += inside;
      mismatches += covered != inside;
    }
  }
  INFO(mismatches << " mismatching pixels; " << inside_count << " inside");
  CHECK(inside_count > 1000);
  CHECK(mismatches == 0);
}

TEST_CASE("opaque geometry gives the same image in any draw order", "[depth]") {
  const int w = 128, h = 96;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> coord(-10.0, 140.0), depth(0.1, 0.9), colour(0.0, 1.0);
  std::vector<ClipVertex> triangles;
  for (int t = 0; t < 200; ++t) {
    const float r = static_cast<float>(colour(rng)), g = static_cast<float>(colour(rng));
    for (int k = 0; k < 3; ++k) {
      triangles.push_back(ScreenVertex(coord(rng), coord(rng), w, h, static_cast<float>(depth(rng)), 1.0f, {r, g, 0.0f, 1.0f}));
    }
  }
  std::vector<ClipVertex> reversed;
  for (size_t t = triangles.size() / 3; t-- > 0;) reversed.insert(reversed.end(), triangles.begin() + 3 * t, triangles.begin() + 3 * t + 3);
  TriangleListSource forward_source(triangles, 4, 16), backward_source(reversed, 4, 16);
  const FrameBuffer a = RenderVaryings(forward_source, w, h), b = RenderVaryings(backward_source, w, h);
  int differing = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) differing += a.ColorAt(x, y) != b.ColorAt(x, y) || a.DepthAt(x, y) != b.DepthAt(x, y);
  }
  CHECK(differing == 0);
}

TEST_CASE("every thread count renders the same image bit for bit", "[determinism]") {
  for (const char* name : {"bench-sphere", "brick-wall"}) {
    const Scene scene = MakeBuiltinScene(name);
    for (Technique technique : {Technique::kNormal, Technique::kPom, Technique::kDisplacement}) {
      RenderSettings settings;
      settings.technique = technique;
      settings.width = 320;
      settings.height = 180;
      if (technique == Technique::kDisplacement) settings.dice_rate = 2.0f;
      std::vector<std::vector<float>> images;
      for (int threads : {1, 2, 8}) {
        SceneRenderer scene_renderer(scene, settings);
        FrameBuffer frame(320, 180);
        Renderer renderer(threads);
        scene_renderer.Render(renderer, frame);
        std::vector<float> pixels;
        for (int y = 0; y < 180; ++y) {
          for (int x = 0; x < 320; ++x) {
            const glm::vec4 c = frame.ColorAt(x, y);
            pixels.insert(pixels.end(), {c.r, c.g, c.b, frame.DepthAt(x, y)});
          }
        }
        images.push_back(std::move(pixels));
      }
      INFO(name << " " << InfoOf(technique).name);
      CHECK(images[0] == images[1]);
      CHECK(images[0] == images[2]);
    }
  }
}

}  // namespace knurl::test
