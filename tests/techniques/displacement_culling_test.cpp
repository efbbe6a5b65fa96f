// Back-face culling before dicing (DisplacedSurfaceSource::CulledAsBackFacing): a patch is skipped
// only when the rasterizer would drop every micro-triangle it makes, checked triangle by triangle
// with the rasterizer's own setup and image by image (with and without the cull, bit for bit), and
// it skips a measurable share of a gently displaced sphere. The occlusion passes (patch_occlusion.h),
// image by image, on convex and other surfaces. Also the micro-triangle cap.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <numbers>
#include <span>
#include <stdexcept>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/renderer.h"
#include "rasterizer/resolve.h"
#include "rasterizer/tile_resolve.h"
#include "rasterizer/triangle_setup.h"
#include "rasterizer/vertex_stage.h"
#include "scenes/shapes.h"
#include "techniques/displacement_stage.h"
#include "techniques/patch_occlusion.h"
#include "tests/rasterizer/test_functors.h"

namespace knurl::test {
namespace {

constexpr int kSize = 192;

// Smooth periodic bumps (slopes about 4 height units per UV unit): gentle enough for the
// conservative bound to leave room for culling.
Texture GentleBumps() {
  TextureLevel level{64, 64, std::vector<uint32_t>(64 * 64)};
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const double h = 0.5 + 0.25 * std::sin(2 * std::numbers::pi * 2 * x / 64.0) +
                       0.2 * std::cos(2 * std::numbers::pi * 3 * y / 64.0);
      level.texels[y * 64 + x] = PackRgba8(static_cast<uint32_t>(std::lround(h * 255)), 0, 0, 255);
    }
  }
  return MakeMipmappedTexture(level, 1, ColorSpace::kLinear, WrapMode::kRepeat, "gentle bumps");
}

glm::mat4 View(glm::vec3 eye, glm::vec3 target, float fov_degrees) {
  return glm::perspective(glm::radians(fov_degrees), 1.0f, 0.05f, 50.0f) *
         glm::lookAt(eye, target, glm::vec3(0, 1, 0));
}

// Varyings 0..3 (world position, normal x) of the visible surface, per pixel.
std::vector<glm::vec4> RenderPositions(GeometrySource& source) {
  FrameBuffer frame(kSize, kSize);
  DrawCommand draw{&source, VaryingsShader(), nullptr, {}};  // CullMode::kBack, as the scenes draw
  Renderer renderer(2);
  renderer.RenderFrame(frame, glm::vec4(0.0f), {&draw, 1});
  std::vector<glm::vec4> out(kSize * kSize);
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) out[y * kSize + x] = frame.ColorAt(x, y);
  }
  return out;
}

// Pixels `reference` covers, and pixels where `culled` renders differently.
struct RenderDifference {
  int covered, differ;
};
RenderDifference Compare(const std::vector<glm::vec4>& reference, const std::vector<glm::vec4>& culled) {
  RenderDifference d{0, 0};
  for (size_t i = 0; i < reference.size(); ++i) {
    d.covered += reference[i] != glm::vec4(0.0f), d.differ += reference[i] != culled[i];
  }
  return d;
}
RenderDifference CompareRenders(GeometrySource& reference, GeometrySource& culled) {
  return Compare(RenderPositions(reference), RenderPositions(culled));
}

struct CullCase {
  const char* name;
  Mesh mesh;
  glm::mat4 view_projection;
  float scale;
  int uniform_level;        // 0: adaptive dicing at 2 px
  double min_culled_share;  // of all patches
  int min_covered;          // pixels
};

DisplacementSettings SettingsOf(const CullCase& c) {
  DisplacementSettings settings;
  settings.scale = c.scale;
  settings.dice_rate = 2.0f;
  settings.uniform = c.uniform_level > 0;
  settings.uniform_level = std::max(c.uniform_level, 1);
  settings.height_lod = 0.0f;  // back-face culling needs one fixed height mip
  return settings;
}

// Every patch the cull skips, diced anyway: the rasterizer's setup (the same snapping and
// orientation test) must reject each of its micro-triangles as back-facing.
void CheckCulledPatchesHaveNoFrontFaces(const CullCase& c, const Texture& height, size_t& culled,
                                        size_t& patches) {
  const SurfaceVertices vertices = BuildSurfaceVertices(c.mesh, glm::mat4(1.0f));
  DisplacementSettings settings = SettingsOf(c);
  settings.cull_back_faces = true;
  DisplacedSurfaceSource source(vertices, c.mesh.indices, {}, height, settings, c.view_projection,
                                kSize, kSize);
  source.Prepare();
  std::vector<ClipVertex> micro;
  std::vector<uint32_t> scratch;
  size_t front_facing = 0, checked = 0;
  for (size_t patch = 0; patch < source.PatchCount(); ++patch) {
    if (!source.PatchCulled(patch)) continue;
    const std::span<const uint32_t> triangles = source.DicePatch(patch, micro, scratch);
    for (size_t t = 0; t < triangles.size(); t += 3) {
      TriangleSetup setup;
      const ClipVertex &a = micro[triangles[t]], &b = micro[triangles[t + 1]],
                       &d = micro[triangles[t + 2]];
      if (a.clip.w <= 0.0f || b.clip.w <= 0.0f || d.clip.w <= 0.0f)
        continue;  // would be clipped first
      ++checked;
      front_facing +=
          SetupTriangle(a, b, d, kSurfaceVaryingCount, {kSize, kSize}, CullMode::kBack, setup);
    }
  }
  INFO(c.name << ": " << front_facing << " front-facing micro-triangles among " << checked
              << " of culled patches");
  CHECK(front_facing == 0);
  // The cones worked out once for many frames (the scene renderer's) cull the same patches.
  settings.height_slope = HeightSlopeBound(height);
  const std::vector<PatchCone> cones = PatchCones(vertices, c.mesh.indices, settings);
  settings.patch_cones = cones;
  DisplacedSurfaceSource kept_cones(vertices, c.mesh.indices, {}, height, settings, c.view_projection, kSize, kSize);
  kept_cones.Prepare();
  size_t differing = 0;
  for (size_t patch = 0; patch < source.PatchCount(); ++patch) differing += kept_cones.PatchCulled(patch) != source.PatchCulled(patch);
  CHECK(differing == 0);
  settings.patch_cones = std::span(cones).first(cones.size() - 1);  // not one per patch: refused
  CHECK_THROWS_AS(DisplacedSurfaceSource(vertices, c.mesh.indices, {}, height, settings, c.view_projection, kSize, kSize),
                  std::invalid_argument);
  culled = source.BackFaceCulledPatches();
  patches = source.PatchCount();
}

// The draw of `source` in its occlusion passes (patch_occlusion.h), as RenderPositions renders it;
// the frames' statistics summed in `stats`.
std::vector<glm::vec4> RenderPositionsInPasses(DisplacedSurfaceSource& source, FrameStats* stats = nullptr) {
  FrameBuffer frame(kSize, kSize);
  const DrawCommand draw{&source, VaryingsShader(), nullptr, {}};
  DisplacedSurfaceSource* const displaced[] = {&source};
  Renderer renderer(2);
  OccluderDepth depth_so_far;
  const FrameStats drawn = RenderInOcclusionPasses(renderer, frame, glm::vec4(0.0f), {&draw, 1}, displaced,
                                                   OutputChannel::kColor, {}, Renderer::TileColor::kFloatPlanes,
                                                   depth_so_far);
  if (stats) *stats = drawn;
  std::vector<glm::vec4> out(kSize * kSize);
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) out[y * kSize + x] = frame.ColorAt(x, y);
  }
  return out;
}

// The draw of `source` as 8-bit linear colour resolved tile by tile as each finishes (TileDone), in
// its occlusion passes or in one frame.
std::vector<uint8_t> RenderResolved(DisplacedSurfaceSource& source, bool in_passes) {
  FrameBuffer frame(kSize, kSize);
  const DrawCommand draw{&source, VaryingsShader(), nullptr, {}};
  DisplacedSurfaceSource* const displaced[] = {&source};
  std::vector<uint8_t> image(size_t{4} * kSize * kSize);
  const Renderer::TileDone resolve = [&](int tile, const FinishedTile& finished) {
    ResolveFinishedTile(finished, frame.TileRectOf(tile), kSize, Encoding8::kLinear, image.data());
  };
  Renderer renderer(2);
  OccluderDepth depth_so_far;
  if (in_passes) {
    RenderInOcclusionPasses(renderer, frame, glm::vec4(0.0f), {&draw, 1}, displaced, OutputChannel::kColor, resolve,
                            Renderer::TileColor::kLinearRgba8, depth_so_far);
  } else {
    renderer.RenderFrame(frame, glm::vec4(0.0f), {&draw, 1}, OutputChannel::kColor, resolve,
                         Renderer::TileColor::kLinearRgba8);
  }
  return image;
}

// The frame's depth with every patch drawn.
std::vector<float> RenderDepth(GeometrySource& source) {
  FrameBuffer frame(kSize, kSize);
  const DrawCommand draw{&source, VaryingsShader(), nullptr, {}};
  Renderer(2).RenderFrame(frame, glm::vec4(0.0f), {&draw, 1});
  return ResolveDepth(frame);
}

// Every micro-vertex of the patches `culling` skipped and `plain` dices lies behind `depth` (the
// frame's, every patch drawn) at its pixel, or off screen. Returns the vertices checked.
size_t CheckOccludedPatchesLieBehind(const DisplacedSurfaceSource& plain, const DisplacedSurfaceSource& culling,
                                     const std::vector<float>& depth) {
  std::vector<ClipVertex> micro;
  std::vector<uint32_t> micro_triangles;
  size_t checked = 0, in_front = 0;
  for (size_t patch = 0; patch < culling.PatchCount(); ++patch) {
    if (plain.PatchCulled(patch) || !culling.PatchCulled(patch)) continue;
    culling.DicePatch(patch, micro, micro_triangles);
    for (const ClipVertex& v : micro) {
      const glm::vec3 ndc = glm::vec3(v.clip) / v.clip.w;
      const int x = static_cast<int>(std::floor((ndc.x * 0.5f + 0.5f) * kSize));
      const int y = static_cast<int>(std::floor((0.5f - ndc.y * 0.5f) * kSize));
      if (v.clip.w <= 0.0f || x < 0 || y < 0 || x >= kSize || y >= kSize) continue;
      ++checked;
      in_front += !(ndc.z * 0.5f + 0.5f > depth[static_cast<size_t>(y) * kSize + x]);
    }
  }
  CHECK(in_front == 0);
  return checked;
}

}  // namespace

TEST_CASE("back-face culling before dicing never drops a micro-triangle the rasterizer would keep",
          "[displacement][culling]") {
  const Texture bumps = GentleBumps();
  // A closed sphere from outside, and an open 16 x 16 sheet seen from below (behind): right above
  // the eye patches face away steeply and are culled; further out the view grazes the sheet and
  // the bumps' slopes turn towards the eye, so culling every patch whose flat triangle faces away
  // would lose those pixels.
  const CullCase cases[] = {
      {"sphere", MakeUvSphere(1.0f, 48, 24, {2, 1}),
       View({0.3f, 0.4f, 3.0f}, glm::vec3(0.0f), 50.0f), 0.03f, 0, 0.10, 2000},
      {"sheet from below", MakeQuad(16.0f, 8.0f, 96),
       View({0.0f, 0.0f, -0.3f}, {0.616f, 0.0f, 0.488f}, 100.0f), 0.05f, 6, 1e-4, 100},
  };
  for (const CullCase& c : cases) {
    size_t culled = 0, patches = 0;
    CheckCulledPatchesHaveNoFrontFaces(c, bumps, culled, patches);
    INFO(c.name << ": " << culled << " of " << patches << " patches culled as back-facing");
    // Measured: sphere 422 of 2304 (18%); sheet 2 of 18432 — only right above the eye does the
    // bound (about 8 times the true slope there) leave a cone to cull in.
    CHECK(static_cast<double>(culled) >= c.min_culled_share * static_cast<double>(patches));
  }
}

TEST_CASE(
    "a displaced sphere and a sheet seen from behind render identically with and without patch "
    "culling",
    "[displacement][culling]") {
  const Texture bumps = GentleBumps();
  const CullCase cases[] = {
      {"sphere", MakeUvSphere(1.0f, 48, 24, {2, 1}),
       View({0.3f, 0.4f, 3.0f}, glm::vec3(0.0f), 50.0f), 0.03f, 0, 0.10, 2000},
      {"sheet from below", MakeQuad(16.0f, 8.0f, 96),
       View({0.0f, 0.0f, -0.3f}, {0.616f, 0.0f, 0.488f}, 100.0f), 0.05f, 6, 1e-4, 100},
  };
  for (const CullCase& c : cases) {
    const SurfaceVertices vertices = BuildSurfaceVertices(c.mesh, glm::mat4(1.0f));
    DisplacementSettings settings = SettingsOf(c);
    DisplacedSurfaceSource all(vertices, c.mesh.indices, {}, bumps, settings, c.view_projection,
                               kSize, kSize);
    settings.cull_back_faces = true;
    DisplacedSurfaceSource culling(vertices, c.mesh.indices, {}, bumps, settings, c.view_projection,
                                   kSize, kSize);
    const auto [covered, differ] = CompareRenders(all, culling);
    INFO(c.name << ": " << differ << " pixels differ among " << covered << " covered; "
                << culling.BackFaceCulledPatches() << " of " << culling.PatchCount()
                << " patches culled");
    CHECK(covered >
          c.min_covered);  // the sheet: every covered pixel is one naive patch culling loses
    CHECK(culling.BackFaceCulledPatches() > 0);
    CHECK(differ == 0);
  }
}

TEST_CASE("patches the occlusion passes skip lie behind what the passes before drew, and the image is the same "
          "bit for bit",
          "[displacement][culling][occlusion]") {
  const Texture bumps = GentleBumps();
  const Mesh sphere = MakeUvSphere(1.0f, 48, 24, {2, 1});
  const Mesh torus = MakeTorus(1.0f, 0.4f, 48, 24, {4, 1});
  struct OcclusionCase {
    const char* name;
    const Mesh& mesh;
    glm::mat4 view_projection;
    float scale;
    double min_occluded_share;  // of all patches
  };
  const glm::mat4 wide_near = glm::perspective(glm::radians(60.0f), 1.0f, 0.36f, 50.0f);
  // Measured: outside 865 of 2304 patches occluded, close up 1327, the eye inside the shell 31, the
  // near plane cutting it 1106, the torus 680.
  const OcclusionCase cases[] = {
      {"outside", sphere, View({0.3f, 0.4f, 3.0f}, glm::vec3(0.0f), 50.0f), 0.08f, 0.2},
      // Bumps tall enough to rise beyond the silhouette from patches well behind it.
      {"close up, tall bumps", sphere, View({0.0f, 0.6f, 2.2f}, {0.0f, 0.2f, 0.0f}, 60.0f), 0.4f, 0.2},
      // The eye within reach of the bumps, and the near plane cutting the shell open: no convexity
      // is assumed, so these may cull too.
      {"the eye inside the shell", sphere, View({0.0f, 0.0f, 1.05f}, {1.0f, 0.0f, 0.6f}, 100.0f), 0.08f, 0.0},
      {"the near plane cuts the shell", sphere,
       wide_near * glm::lookAt(glm::vec3(0.0f, 0.0f, 1.4f), glm::vec3(0.0f), glm::vec3(0, 1, 0)), 0.08f, 0.0},
      // Not convex: the ring's near side hides parts of its far side.
      {"a torus from above", torus, View({0.0f, 2.2f, 2.2f}, glm::vec3(0.0f), 55.0f), 0.08f, 0.2},
  };
  for (const OcclusionCase& c : cases) {
    const SurfaceVertices vertices = BuildSurfaceVertices(c.mesh, glm::mat4(1.0f));
    DisplacementSettings settings;
    settings.scale = c.scale;
    settings.dice_rate = 1.5f;
    settings.cull_back_faces = true;
    DisplacedSurfaceSource plain(vertices, c.mesh.indices, {}, bumps, settings, c.view_projection, kSize, kSize);
    settings.occlusion_passes = true;
    DisplacedSurfaceSource culling(vertices, c.mesh.indices, {}, bumps, settings, c.view_projection, kSize, kSize);
    const auto [covered, differ] = Compare(RenderPositions(plain), RenderPositionsInPasses(culling));
    INFO(c.name << ": " << differ << " pixels differ among " << covered << " covered; " << culling.OccludedPatches()
                << " of " << culling.PatchCount() << " patches occluded, " << culling.BackFaceCulledPatches()
                << " back-facing");
    CHECK(culling.Passes() == DisplacedSurfaceSource::kOcclusionPasses);
    CHECK(differ == 0);
    CHECK(covered > 2000);
    const size_t checked = CheckOccludedPatchesLieBehind(plain, culling, RenderDepth(plain));
    CHECK(static_cast<double>(culling.OccludedPatches()) >= c.min_occluded_share * culling.PatchCount());
    if (c.min_occluded_share > 0.0) CHECK(checked > 5000);
  }
}

TEST_CASE("an occlusion pass no patch falls in takes no frame, and the image is the same bit for bit",
          "[displacement][culling][occlusion]") {
  const Texture bumps = GentleBumps();
  const Mesh sphere = MakeUvSphere(1.0f, 48, 24, {2, 1});
  const Mesh sheet = MakeQuad(2.0f, 2.0f, 16);  // in the z = 0 plane, facing +z
  const Mesh square = MakeQuad(2.0f, 2.0f, 1);  // two patches, both within the median distance
  struct PassCase {
    const char* name;
    const Mesh& mesh;
    bool draws_in[DisplacedSurfaceSource::kOcclusionPasses];
    size_t frames;  // one wave each
  };
  const PassCase cases[] = {
      {"a sphere: all three", sphere, {true, true, true}, 3},
      {"a sheet facing the eye: nothing faces away", sheet, {true, true, false}, 2},
      // The first pass's tiles reach tile_done through a frame of no draws.
      {"two patches: the first pass alone", square, {true, false, false}, 2},
  };
  const glm::mat4 view = View({0.3f, 0.4f, 3.0f}, glm::vec3(0.0f), 50.0f);
  for (const PassCase& c : cases) {
    const SurfaceVertices vertices = BuildSurfaceVertices(c.mesh, glm::mat4(1.0f));
    DisplacementSettings settings;
    settings.scale = 0.08f;
    settings.dice_rate = 1.5f;
    settings.cull_back_faces = true;
    DisplacedSurfaceSource plain(vertices, c.mesh.indices, {}, bumps, settings, view, kSize, kSize);
    DisplacementSettings in_passes = settings;
    in_passes.occlusion_passes = true;
    DisplacedSurfaceSource culling(vertices, c.mesh.indices, {}, bumps, in_passes, view, kSize, kSize);
    FrameStats stats;
    const auto [covered, differ] = Compare(RenderPositions(plain), RenderPositionsInPasses(culling, &stats));
    INFO(c.name << ": " << stats.waves << " frames, " << differ << " pixels differ among " << covered << " covered");
    for (int pass = 0; pass < DisplacedSurfaceSource::kOcclusionPasses; ++pass) {
      CHECK(culling.DrawsInPass(pass) == c.draws_in[pass]);
    }
    CHECK(stats.waves == c.frames);
    CHECK(differ == 0);
    CHECK(covered > 2000);
    // Drawn again, the source starts over from the first pass.
    CHECK(Compare(RenderPositions(plain), RenderPositionsInPasses(culling)).differ == 0);
    // Handed over tile by tile, as knurl's images are (a source plans once: new ones).
    DisplacedSurfaceSource plain_again(vertices, c.mesh.indices, {}, bumps, settings, view, kSize, kSize);
    DisplacedSurfaceSource culling_again(vertices, c.mesh.indices, {}, bumps, in_passes, view, kSize, kSize);
    CHECK(RenderResolved(plain_again, false) == RenderResolved(culling_again, true));
  }
}

TEST_CASE("mirrored and orthographic views get no back-face culling", "[displacement][culling]") {
  // The cull trusts the orientation convention of glm::perspective * glm::lookAt (det of the x, y,
  // w rows < 0); a mirrored view flips which side the rasterizer keeps and an orthographic one has
  // no centre of projection, so both must keep every patch.
  const Texture bumps = GentleBumps();
  const Mesh sphere = MakeUvSphere(1.0f, 48, 24, {2, 1});
  const SurfaceVertices vertices = BuildSurfaceVertices(sphere, glm::mat4(1.0f));
  DisplacementSettings settings;
  settings.scale = 0.03f;
  settings.height_lod = 0.0f;
  settings.cull_back_faces = true;
  const glm::mat4 view = View({0.3f, 0.4f, 3.0f}, glm::vec3(0.0f), 50.0f);
  const glm::mat4 mirrored = glm::scale(glm::mat4(1.0f), glm::vec3(-1.0f, 1.0f, 1.0f)) * view;
  const glm::mat4 orthographic =
      glm::ortho(-1.5f, 1.5f, -1.5f, 1.5f, 0.1f, 10.0f) *
      glm::lookAt(glm::vec3(0.3f, 0.4f, 3.0f), glm::vec3(0.0f), glm::vec3(0, 1, 0));
  size_t culled[3];
  int i = 0;
  for (const glm::mat4& vp : {view, mirrored, orthographic}) {
    DisplacedSurfaceSource source(vertices, sphere.indices, {}, bumps, settings, vp, kSize, kSize);
    source.Prepare();
    culled[i++] = source.BackFaceCulledPatches();
  }
  CHECK(culled[0] > 0);
  CHECK(culled[1] == 0);
  CHECK(culled[2] == 0);
}

TEST_CASE("a steep height field leaves patches seen from behind at a slant uncut",
          "[displacement][culling]") {
  // Brick-like steps (slope 255 height units per UV unit at level 0): a micro-facet may face any
  // way, so only a bound as loose as the truth is sound — nothing may be culled here.
  TextureLevel level{64, 64, std::vector<uint32_t>(64 * 64)};
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x)
      level.texels[y * 64 + x] = PackRgba8(((x / 8) % 2) ? 255 : 0, 0, 0, 255);
  }
  const Texture steps =
      MakeMipmappedTexture(level, 1, ColorSpace::kLinear, WrapMode::kRepeat, "steps");
  const Mesh sheet = MakeQuad(8.0f, 4.0f, 24);
  const SurfaceVertices vertices = BuildSurfaceVertices(sheet, glm::mat4(1.0f));
  DisplacementSettings settings;
  settings.scale = 0.08f;
  settings.height_lod = 0.0f;
  settings.cull_back_faces = true;
  DisplacedSurfaceSource source(vertices, sheet.indices, {}, steps, settings,
                                View({0.0f, 0.0f, -0.4f}, {2.5f, 0.0f, 0.0f}, 100.0f), kSize,
                                kSize);
  source.Prepare();
  CHECK(source.BackFaceCulledPatches() == 0);
  CHECK(source.FrustumCulledPatches() > 0);
}

TEST_CASE("a draw above the micro-triangle cap fails in Prepare, before any dicing",
          "[displacement]") {
  const Mesh sphere = MakeUvSphere(1.0f, 32, 16);
  const SurfaceVertices vertices = BuildSurfaceVertices(sphere, glm::mat4(1.0f));
  const Texture bumps = GentleBumps();
  DisplacementSettings settings;
  settings.dice_rate = 1.0f;
  const glm::mat4 view = View({0.3f, 0.4f, 3.0f}, glm::vec3(0.0f), 50.0f);
  DisplacedSurfaceSource measure(vertices, sphere.indices, {}, bumps, settings, view, kSize, kSize);
  measure.Prepare();
  const size_t count = measure.MicroTriangleCount();
  // Prepare's count is what the binner receives.
  FrameBuffer frame(kSize, kSize);
  ConstantColorParams white{glm::vec4(1.0f)};
  DrawCommand draw{&measure, ConstantColorShader(), &white, {}};
  Renderer renderer(2);
  CHECK(renderer.RenderFrame(frame, glm::vec4(0.0f), {&draw, 1}).submitted_triangles == count);
  settings.max_micro_triangles = count;  // exactly at the cap: allowed
  DisplacedSurfaceSource at_cap(vertices, sphere.indices, {}, bumps, settings, view, kSize, kSize);
  CHECK_NOTHROW(at_cap.Prepare());
  settings.max_micro_triangles = count - 1;
  DisplacedSurfaceSource above(vertices, sphere.indices, {}, bumps, settings, view, kSize, kSize);
  CHECK_THROWS_WITH(above.Prepare(),
                    Catch::Contains("more than " + std::to_string(count - 1) + " micro-triangles"));
}

}  // namespace knurl::test
