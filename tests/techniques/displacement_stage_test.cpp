// The displacement stage: crack-free closed meshes, shared edges diced to the same bits from both
// sides, silhouettes that grow by the displacement, dicing that follows the screen-space rate,
// bounded binned memory, GL's patch pattern and its triangle count.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <span>

#include <glm/gtc/matrix_transform.hpp>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/image_writer.h"
#include "rasterizer/renderer.h"
#include "scenes/bench_spec.h"
#include "scenes/shapes.h"
#include "techniques/displacement_stage.h"
#include "techniques/patch_tessellation.h"
#include "test_support.h"
#include "tests/rasterizer/test_functors.h"

namespace knurl::test {
namespace {

constexpr int kSize = 256;

Texture SolidHeight(uint8_t value) {
  return MakeMipmappedTexture({1, 1, {PackRgba8(value, 0, 0, 255)}}, 1, ColorSpace::kLinear, WrapMode::kRepeat, "solid");
}

// Horizontal stripes: the height depends on v only, so it is continuous across a UV sphere's
// poles, where one position carries many u values.
Texture StripeHeight() {
  TextureLevel level{64, 64, std::vector<uint32_t>(64 * 64)};
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) level.texels[y * 64 + x] = PackRgba8((y / 8) % 2 ? 255 : 0, 0, 0, 255);
  }
  return MakeMipmappedTexture(level, 1, ColorSpace::kLinear, WrapMode::kRepeat, "stripes");
}

glm::mat4 Camera(float distance) {
  return glm::perspective(glm::radians(40.0f), 1.0f, 0.1f, 20.0f) *
         glm::lookAt(glm::vec3(0.3f, 0.4f, distance), glm::vec3(0.0f), glm::vec3(0, 1, 0));
}

// White where the geometry covers a pixel, clear colour elsewhere.
struct Coverage {
  std::vector<bool> covered;
  FrameStats stats;
};

Coverage Render(GeometrySource& source) {
  FrameBuffer frame(kSize, kSize);
  ConstantColorParams white{glm::vec4(1.0f)};
  DrawCommand draw{&source, ConstantColorShader(), &white, {}};
  Renderer renderer(2);
  Coverage result;
  result.stats = renderer.RenderFrame(frame, glm::vec4(0.0f), {&draw, 1});
  result.covered.resize(kSize * kSize);
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) result.covered[y * kSize + x] = frame.ColorAt(x, y).r > 0.5f;
  }
  return result;
}

Coverage RenderDisplaced(const Mesh& mesh, const Texture& height, DisplacementSettings settings, float distance = 3.0f) {
  const SurfaceVertices vertices = BuildSurfaceVertices(mesh, glm::mat4(1.0f));
  DisplacedSurfaceSource source(vertices, mesh.indices, {}, height, settings, Camera(distance), kSize, kSize);
  return Render(source);
}

}  // namespace

TEST_CASE("GL's triangle pattern at level 16 has 384 triangles and 217 vertices", "[displacement]") {
  PatchTessellation t;
  TessellateTriangle({16, 16, 16}, 16, t);
  CHECK(t.triangles.size() / 3 == 384);
  CHECK(t.points.size() == 217);
  TessellateTriangle({3, 5, 1}, 5, t);  // mixed edge levels: every outer edge keeps its own count
  int per_edge[3] = {0, 0, 0};
  for (const PatchPoint& p : t.points) {
    if (p.edge >= 0) ++per_edge[p.edge];
  }
  CHECK(per_edge[0] == 3);
  CHECK(per_edge[1] == 5);
  CHECK(per_edge[2] == 1);
  // Every triangle keeps the patch's orientation (positive barycentric area).
  for (size_t i = 0; i < t.triangles.size(); i += 3) {
    const glm::vec3 a = t.points[t.triangles[i]].barycentric, b = t.points[t.triangles[i + 1]].barycentric,
                    c = t.points[t.triangles[i + 2]].barycentric;
    const float area = (b.y - a.y) * (c.z - a.z) - (c.y - a.y) * (b.z - a.z);
    INFO("triangle " << i / 3);
    CHECK(area > 0.0f);
  }
}

TEST_CASE("displaced closed meshes leave no hole inside their silhouettes", "[displacement]") {
  // Both meshes' UV seams map to equal heights (the torus tiles 4 x 1 times; the stripes depend on
  // v only), which is what crack-free displacement needs from a height field.
  const Texture bricks = bench_spec::SpecTextures().height;
  const Texture stripes = StripeHeight();
  const std::pair<Mesh, const Texture*> cases[] = {{MakeUvSphere(1.0f, 24, 12, {2, 1}), &stripes},
                                                   {MakeTorus(0.8f, 0.35f, 48, 24), &bricks}};
  for (const auto& [mesh, height] : cases) {
    DisplacementSettings settings;
    settings.scale = 0.08f;
    settings.dice_rate = 1.5f;
    const Coverage undisplaced = RenderDisplaced(mesh, SolidHeight(0), settings);
    const Coverage displaced = RenderDisplaced(mesh, *height, settings);
    // Heights >= 0 push the surface outwards: every pixel the undisplaced mesh covers is covered.
    int holes = 0, inside = 0;
    std::string where;
    for (size_t i = 0; i < undisplaced.covered.size(); ++i) {
      if (!undisplaced.covered[i]) continue;
      ++inside;
      if (!displaced.covered[i] && holes++ < 5) {
        where.append(1, ' ').append(std::to_string(i % kSize)).append(1, ',').append(std::to_string(i / kSize));
      }
    }
    INFO(mesh.name << ": " << holes << " background pixels among " << inside << ", first at" << where);
    if (holes > 0) {  // for a human: white = covered by both, red = hole, blue = displaced only
      std::vector<uint8_t> rgba(kSize * kSize * 4, 255);
      for (size_t i = 0; i < displaced.covered.size(); ++i) {
        const bool a = undisplaced.covered[i], b = displaced.covered[i];
        rgba[4 * i] = a || !b ? (a && !b ? 255 : (a ? 255 : 0)) : 0;
        rgba[4 * i + 1] = a && b ? 255 : 0;
        rgba[4 * i + 2] = b ? 255 : 0;
      }
      WriteImageRgba8(OutputDir() + "/displacement_holes_" + mesh.name + ".png", kSize, kSize, rgba);
    }
    CHECK(inside > 5000);
    CHECK(holes == 0);
  }
}

TEST_CASE("displaced closed meshes cover all a four times finer dicing covers, off its silhouette",
          "[displacement]") {
  // The fine reference (0.6 px micro-edges) shows the displaced surface's outline closely; eroded
  // by 4 px — on the outline a mortar groove seen edge-on is a notch whose depth the two dicings
  // resolve differently (measured up to 4 px) — it is inside the coarser one, so a pixel of it left
  // as background at 2.4 px dicing is a hole.
  const Texture bricks = bench_spec::SpecTextures().height;
  const Texture stripes = StripeHeight();
  const std::pair<Mesh, const Texture*> cases[] = {{MakeUvSphere(1.0f, 24, 12, {2, 1}), &stripes},
                                                   {MakeTorus(0.8f, 0.35f, 48, 24), &bricks}};
  for (const auto& [mesh, height] : cases) {
    DisplacementSettings settings;
    settings.scale = 0.08f;
    settings.height_lod = 0.0f;  // the same height function at both rates: only the dicing differs
    settings.dice_rate = 0.6f;
    const Coverage fine = RenderDisplaced(mesh, *height, settings);
    settings.dice_rate = 2.4f;
    const Coverage coarse = RenderDisplaced(mesh, *height, settings);
    int holes = 0, inside = 0;
    std::string where;
    constexpr int kErosion = 4;
    for (int y = kErosion; y < kSize - kErosion; ++y) {
      for (int x = kErosion; x < kSize - kErosion; ++x) {
        bool interior = true;
        for (int dy = -kErosion; dy <= kErosion && interior; ++dy) {
          for (int dx = -kErosion; dx <= kErosion && interior; ++dx) interior = fine.covered[(y + dy) * kSize + x + dx];
        }
        if (!interior) continue;
        ++inside;
        if (!coarse.covered[y * kSize + x]) {
          ++holes;
          if (holes <= 5) where += " (" + std::to_string(x) + ", " + std::to_string(y) + ")";
        }
      }
    }
    INFO(mesh.name << ": " << holes << " holes among " << inside << " interior pixels of the fine reference, first at"
                   << where);
    if (holes > 0) {  // for a human: white = both, green = fine only, blue = coarse only
      std::vector<uint8_t> rgba(kSize * kSize * 4, 255);
      for (size_t i = 0; i < fine.covered.size(); ++i) {
        const bool f = fine.covered[i], c = coarse.covered[i];
        rgba[4 * i] = f && c ? 255 : 0;
        rgba[4 * i + 1] = f ? 255 : 0;
        rgba[4 * i + 2] = c ? 255 : 0;
      }
      WriteImageRgba8(OutputDir() + "/displacement_fine_holes_" + mesh.name + ".png", kSize, kSize, rgba);
    }
    CHECK(inside > 5000);
    CHECK(holes == 0);
  }
}

TEST_CASE("the silhouette of a displaced sphere grows by the displacement", "[displacement]") {
  const Mesh sphere = MakeUvSphere(1.0f, 64, 32);
  DisplacementSettings settings;
  settings.scale = 0.25f;
  settings.dice_rate = 2.0f;
  auto width_of_middle_row = [](const Coverage& c) {
    int count = 0;
    for (int x = 0; x < kSize; ++x) count += c.covered[(kSize / 2) * kSize + x];
    return count;
  };
  const float distance = 4.0f;
  const int flat = width_of_middle_row(RenderDisplaced(sphere, SolidHeight(0), settings, distance));
  const int grown = width_of_middle_row(RenderDisplaced(sphere, SolidHeight(255), settings, distance));
  // A sphere of radius r seen from distance d subtends asin(r / d); the screen width follows from
  // the projection (the middle row passes near the centre).
  const float eye = std::sqrt(0.3f * 0.3f + 0.4f * 0.4f + distance * distance);
  auto projected = [&](float r) {
    return kSize * std::tan(std::asin(r / eye)) / std::tan(glm::radians(20.0f));
  };
  INFO("flat " << flat << " px, displaced " << grown << " px, expected growth "
               << projected(1.25f) - projected(1.0f));
  CHECK(std::abs((grown - flat) - (projected(1.25f) - projected(1.0f))) < 4.0f);
}

TEST_CASE("micro-triangle count follows the dicing rate and binned memory stays bounded", "[displacement]") {
  const Mesh sphere = MakeUvSphere(1.0f, 16, 8);
  const Texture bricks = bench_spec::SpecTextures().height;
  DisplacementSettings settings;
  settings.dice_rate = 4.0f;
  const Coverage coarse = RenderDisplaced(sphere, bricks, settings);
  settings.dice_rate = 2.0f;
  const Coverage fine = RenderDisplaced(sphere, bricks, settings);
  settings.dice_rate = 1.0f;
  const Coverage finest = RenderDisplaced(sphere, bricks, settings);
  const double ratio = static_cast<double>(fine.stats.submitted_triangles) / coarse.stats.submitted_triangles;
  const double ratio2 = static_cast<double>(finest.stats.submitted_triangles) / fine.stats.submitted_triangles;
  INFO("micro-triangles " << coarse.stats.submitted_triangles << " -> " << fine.stats.submitted_triangles << " -> "
                          << finest.stats.submitted_triangles << "; peak binned bytes "
                          << coarse.stats.peak_binned_bytes << " -> " << finest.stats.peak_binned_bytes);
  CHECK(ratio > 3.0);
  CHECK(ratio < 5.0);
  CHECK(ratio2 > 3.0);
  CHECK(ratio2 < 5.0);
  // 16x the micro-triangles, far less than 16x the memory: chunks are binned and drained in waves.
  CHECK(finest.stats.peak_binned_bytes < 4 * coarse.stats.peak_binned_bytes + (size_t{32} << 20));
}

TEST_CASE("adaptive micro-triangles average half a dicing-rate square of the projected area", "[displacement]") {
  // A quad of two triangle patches seen nearly head-on, ~235 px across. Each patch's interior level
  // follows its projected area, its edges their lengths: the micro-triangles then cover about
  // rate^2 / 2 px^2 each (the stitched outer rings only a little less). Interior levels from the
  // longest edge instead, the diagonal, would dice about three times as many.
  const Mesh quad = MakeQuad(2.0f);
  const SurfaceVertices vertices = BuildSurfaceVertices(quad, glm::mat4(1.0f));
  const glm::mat4 camera = Camera(3.0f);
  float area = 0.0f;
  for (size_t t = 0; t + 2 < quad.indices.size(); t += 3) {
    glm::vec2 p[3];
    for (int i = 0; i < 3; ++i) {
      const glm::vec4 c = camera * glm::vec4(quad.positions[quad.indices[t + i]], 1.0f);
      p[i] = glm::vec2(c) / c.w * 0.5f * static_cast<float>(kSize);
    }
    area += 0.5f * std::fabs((p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[1].y - p[0].y) * (p[2].x - p[0].x));
  }
  const Texture flat = SolidHeight(0);
  for (const float rate : {5.0f, 8.0f, 16.0f}) {
    DisplacementSettings settings;
    settings.dice_rate = rate;
    DisplacedSurfaceSource source(vertices, quad.indices, {}, flat, settings, camera, kSize, kSize);
    source.Prepare();
    const double per_triangle = area / static_cast<double>(source.MicroTriangleCount());
    INFO("rate " << rate << " px: " << source.MicroTriangleCount() << " micro-triangles over " << area
                 << " px^2, " << per_triangle << " px^2 each");
    CHECK(per_triangle > 0.75 * rate * rate / 2);
    CHECK(per_triangle < 1.1 * rate * rate / 2);
  }
}

TEST_CASE("PatternTriangleCount equals the triangles TessellateTriangle makes", "[displacement]") {
  PatchTessellation t;
  for (int inner = 1; inner <= 64; inner += 3) {
    for (const std::array<int, 3> outer : {std::array<int, 3>{1, 1, 1}, {inner, inner, inner}, {1, 64, 7}, {2, 3, 5},
                                           {64, 64, 64}, {inner, 1, 2}}) {
      TessellateTriangle(outer, inner, t);
      INFO("outer " << outer[0] << "," << outer[1] << "," << outer[2] << " inner " << inner);
      CHECK(PatternTriangleCount(outer, inner) == t.triangles.size() / 3);
    }
  }
}

TEST_CASE("a shared edge diced from its two triangles gives bit-identical displaced vertices",
          "[displacement]") {
  // Two triangles sharing edge a-b, with unrounded positions, different corner normals and uvs,
  // brick heights: the edge's points are displaced along varying normals by varying heights. The
  // shared edge is taken as each triangle's edge 0, 1 or 2 (both triangles CCW, so it runs a->b in
  // one and b->a in the other), at several edge levels.
  const Texture bricks = bench_spec::SpecTextures().height;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> jitter(-0.05f, 0.05f);
  Mesh mesh;
  mesh.name = "pair";
  mesh.positions = {{-0.31f + jitter(rng), -0.27f + jitter(rng), 0.02f}, {0.29f + jitter(rng), 0.33f + jitter(rng), -0.04f},
                    {-0.41f + jitter(rng), 0.36f + jitter(rng), 0.07f}, {0.38f + jitter(rng), -0.34f + jitter(rng), 0.05f}};
  mesh.normals = {glm::normalize(glm::vec3(0.1f, -0.2f, 1.0f)), glm::normalize(glm::vec3(-0.15f, 0.1f, 1.0f)),
                  glm::normalize(glm::vec3(0.2f, 0.25f, 1.0f)), glm::normalize(glm::vec3(-0.1f, -0.3f, 1.0f))};
  mesh.uvs = {{0.13f, 0.21f}, {0.71f, 0.83f}, {0.09f, 0.88f}, {0.77f, 0.17f}};
  mesh.tangents.assign(4, glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
  const glm::mat4 camera = Camera(2.0f);
  const SurfaceVertices vertices = BuildSurfaceVertices(mesh, glm::mat4(1.0f));
  // The level the stage gives edge a-b: its projected length over the dicing rate, clamped to 1..64.
  auto projected = [&](const glm::vec3& p) {
    const glm::vec4 c = camera * glm::vec4(p, 1.0f);
    return glm::vec2(c) / c.w * 0.5f * static_cast<float>(kSize);
  };
  const float edge_pixels = glm::length(projected(mesh.positions[0]) - projected(mesh.positions[1]));
  const uint32_t a = 0, b = 1, c = 2, d = 3;  // triangle (a, b, c) and (b, a, d): both CCW from +z
  auto rotate = [](std::array<uint32_t, 3> t, int k) {
    std::rotate(t.begin(), t.begin() + k, t.end());
    return t;
  };
  int cases = 0;
  // Height mips: the field itself, and prefiltered per micro-edge (each edge's points on its own mip).
  for (const float height_lod : {0.0f, -1.0f}) {
    for (const float target_level : {1.0f, 2.0f, 5.0f, 16.0f, 37.0f, 64.0f}) {
      for (const DisplacementNormals normals : {DisplacementNormals::kNormalMap, DisplacementNormals::kSurface}) {
        for (int k1 = 0; k1 < 3; ++k1) {
          for (int k2 = 0; k2 < 3; ++k2) {
            const auto t1 = rotate({a, b, c}, k1), t2 = rotate({b, a, d}, k2);
            const std::vector<uint32_t> indices = {t1[0], t1[1], t1[2], t2[0], t2[1], t2[2]};
            DisplacementSettings settings;
            settings.scale = 0.08f;
            settings.bias = -0.01f;
            settings.normals = normals;
            settings.height_lod = height_lod;
            settings.dice_rate = std::max(0.25f, edge_pixels / (target_level - 0.5f));  // level = target
            const int level = std::clamp(static_cast<int>(std::ceil(edge_pixels / settings.dice_rate)), 1, 64);
            DisplacedSurfaceSource source(vertices, indices, {}, bricks, settings, camera, kSize, kSize);
            source.Prepare();
            std::vector<ClipVertex> first, second;
            std::vector<uint32_t> tris;
            source.DicePatch(0, first, tris);
            source.DicePatch(1, second, tris);
            // Exact matches over clip position and every varying (displaced position, normal, ...).
            auto same = [](const ClipVertex& x, const ClipVertex& y) {
              return std::memcmp(&x.clip, &y.clip, sizeof x.clip) == 0 &&
                     std::memcmp(x.varyings.data(), y.varyings.data(), sizeof(float) * kSurfaceVaryingCount) == 0;
            };
            int matches = 0;
            for (const ClipVertex& x : first) {
              for (const ClipVertex& y : second) matches += same(x, y);
            }
            INFO("level " << level << ", shared edge at " << (3 - k1) % 3 << " / " << (3 - k2) % 3
                          << (normals == DisplacementNormals::kSurface ? ", surface normals" : "")
                          << (height_lod < 0.0f ? ", heights per micro-edge" : ""));
            CHECK(level == static_cast<int>(target_level));
            CHECK(matches == level + 1);  // the edge's level + 1 points, corners included, and no others
            ++cases;
          }
        }
      }
    }
  }
  CHECK(cases == 2 * 6 * 2 * 9);
}

TEST_CASE("a quad patch's micro-triangles come nearest row first, the same triangles either way",
          "[displacement]") {
  // bench-spec's wall: one quad patch p0..p3 at level 8, v = 0 along y = -1, v = 1 along y = +1.
  // Seen from above (bench-wall's camera) the v = 1 edge is nearer; seen from below, v = 0.
  const Mesh wall = bench_spec::MakeWallMesh();
  const SurfaceVertices vertices = BuildSurfaceVertices(wall, glm::mat4(1.0f));
  const std::vector<uint32_t> quad = {0, 1, 2, 3};
  const Texture flat = SolidHeight(0);
  DisplacementSettings settings;
  settings.uniform = true;
  settings.uniform_level = 8;
  PatchTessellation pattern;
  TessellateQuad(8, pattern);
  // A triangle as its cyclic rotation starting at its smallest index: winding kept, start ignored.
  const auto canonical = [](const uint32_t* t) {
    std::array<uint32_t, 3> c = {t[0], t[1], t[2]};
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    return c;
  };
  const auto sorted_triangles = [&](std::span<const uint32_t> indices) {
    std::vector<std::array<uint32_t, 3>> out;
    for (size_t t = 0; t < indices.size(); t += 3) out.push_back(canonical(indices.data() + t));
    std::sort(out.begin(), out.end());
    return out;
  };
  for (const float eye_y : {1.5f, -1.5f}) {
    INFO("eye at y = " << eye_y);
    const glm::mat4 camera = glm::perspective(glm::radians(60.0f), 1.0f, 0.05f, 20.0f) *
                             glm::lookAt(glm::vec3(0.0f, eye_y, 0.8f), glm::vec3(0.0f), glm::vec3(0, 0, 1));
    DisplacedSurfaceSource source(vertices, {}, quad, flat, settings, camera, kSize, kSize);
    source.Prepare();
    std::vector<ClipVertex> micro;
    std::vector<uint32_t> scratch;
    const std::span<const uint32_t> triangles = source.DicePatch(0, micro, scratch);
    REQUIRE(triangles.size() == pattern.triangles.size());
    CHECK(sorted_triangles(triangles) == sorted_triangles(pattern.triangles));
    // Mean clip w (distance along the view axis) of the first and the last micro-triangle.
    const auto depth_of = [&](size_t t) {
      return (micro[triangles[t]].clip.w + micro[triangles[t + 1]].clip.w + micro[triangles[t + 2]].clip.w) / 3.0f;
    };
    CHECK(depth_of(0) < depth_of(triangles.size() - 3));
  }
}

}  // namespace knurl::test
