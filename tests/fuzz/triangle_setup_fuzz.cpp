// Fuzz entry for the rasterizer front and back end: one triangle with arbitrary clip coordinates
// (NaN, Inf, 1e30, w ~ 0 or negative, all reachable from raw float bits) and bounded varyings, on
// a viewport of 1 to 96 pixels a side. Checks, against the contracts of clipper.h and
// triangle_setup.h: clipped vertices have w > 0 and finite coordinates; every set-up triangle's
// bounding box lies inside the viewport; its 1/w is finite and positive at every covered pixel;
// the tile rasterizer (SIMD, every path) shades exactly the pixels a scalar evaluation of the same
// edge functions covers; no shaded colour (the perspective-correct varyings) is NaN or infinite;
// and the depth the rasterizer writes is within [0, 1] (GL's clamp of window z).
#include <cmath>
#include <cstring>
#include <vector>

#include "rasterizer/clipper.h"
#include "rasterizer/renderer.h"
#include "rasterizer/triangle_setup.h"
#include "tests/fuzz/fuzz_entries.h"
#include "tests/rasterizer/raster_test_util.h"
#include "tests/rasterizer/test_functors.h"

namespace knurl::fuzz {
namespace {

constexpr int kMaxSide = 96;        // several 64-pixel tiles, yet cheap per input
constexpr int kVaryings = 4;
constexpr float kVaryingScale = 1.0f / 256.0f;  // int16 -> [-128, 128): meshes' varyings are bounded

struct Input {
  int width = 1, height = 1;
  CullMode cull = CullMode::kNone;
  std::vector<ClipVertex> vertices;
};

Input Decode(std::span<const uint8_t> data) {
  std::vector<uint8_t> bytes(data.begin(), data.end());
  const size_t vertex_bytes = 4 * sizeof(float) + kVaryings * sizeof(int16_t);
  bytes.resize(3 + 3 * vertex_bytes, 0);
  Input in;
  in.width = 1 + bytes[0] % kMaxSide;
  in.height = 1 + bytes[1] % kMaxSide;
  in.cull = static_cast<CullMode>(bytes[2] % 3);
  for (int k = 0; k < 3; ++k) {
    const uint8_t* p = bytes.data() + 3 + k * vertex_bytes;
    ClipVertex v{};
    std::memcpy(&v.clip, p, 4 * sizeof(float));
    for (int i = 0; i < kVaryings; ++i) {
      int16_t raw;
      std::memcpy(&raw, p + 4 * sizeof(float) + i * sizeof(int16_t), sizeof raw);
      v.varyings[i] = raw * kVaryingScale;
    }
    in.vertices.push_back(v);
  }
  return in;
}

void CheckClipped(const ClipVertex& v) {
  if (!(v.clip.w > 0.0f) || !std::isfinite(v.clip.x) || !std::isfinite(v.clip.y) ||
      !std::isfinite(v.clip.z) || !std::isfinite(v.clip.w)) {
    throw FuzzFinding("clipper produced a vertex with w <= 0 or a non-finite coordinate");
  }
}

float At(const Plane& plane, const TriangleSetup& t, int x, int y) {
  return plane.c + plane.dx * (x + 0.5f - t.ref_x) + plane.dy * (y + 0.5f - t.ref_y);
}

// The triangles the Binner sets up for this input (its documented path: trivial reject, clip only
// when needed, fan the polygon), with their pixels counted by scalar edge evaluation.
std::vector<uint32_t> ScalarCoverage(const Input& in) {
  std::vector<uint32_t> counts(static_cast<size_t>(in.width) * in.height, 0);
  const Viewport viewport{in.width, in.height};
  const float guard_band = GuardBandNdc(in.width, in.height);
  const ClipVertex &a = in.vertices[0], &b = in.vertices[1], &c = in.vertices[2];
  if (TriviallyOutside(a, b, c, guard_band)) return counts;
  std::vector<ClipVertex> triangles;
  if (!NeedsClipping(a, b, c, guard_band)) {
    triangles = in.vertices;
  } else {
    ClippedPolygon polygon;
    ClipTriangle(a, b, c, kVaryings, guard_band, polygon);
    for (int i = 0; i < polygon.count; ++i) CheckClipped(polygon.vertices[i]);
    for (int i = 1; i + 1 < polygon.count; ++i) {
      triangles.insert(triangles.end(), {polygon.vertices[0], polygon.vertices[i], polygon.vertices[i + 1]});
    }
  }
  alignas(TriangleSetup) std::byte storage[TriangleSetupBytes(kVaryings)];
  auto& setup = *reinterpret_cast<TriangleSetup*>(storage);
  for (size_t t = 0; t < triangles.size(); t += 3) {
    if (!SetupTriangle(triangles[t], triangles[t + 1], triangles[t + 2], kVaryings, viewport, in.cull, setup)) {
      continue;
    }
    if (setup.min_x < 0 || setup.min_y < 0 || setup.max_x >= in.width || setup.max_y >= in.height) {
      throw FuzzFinding("bounding box outside the viewport");
    }
    for (int y = setup.min_y; y <= setup.max_y; ++y) {
      for (int x = setup.min_x; x <= setup.max_x; ++x) {
        bool inside = true;
        for (const EdgeFunction& e : setup.edges) inside = inside && EvaluateEdge(e, x, y) >= 0;
        if (!inside) continue;
        ++counts[static_cast<size_t>(y) * in.width + x];
        const float inv_w = At(setup.inv_w, setup, x, y);
        if (!(inv_w > 0.0f) || !std::isfinite(inv_w)) {
          throw FuzzFinding("1/w " + std::to_string(inv_w) + " not finite and positive at a covered pixel");
        }
      }
    }
  }
  return counts;
}

}  // namespace

void FuzzTriangleSetup(std::span<const uint8_t> data) {
  const Input in = Decode(data);
  const std::vector<uint32_t> expected = ScalarCoverage(in);

  static Renderer renderer(1);
  test::TriangleListSource source(in.vertices, kVaryings);
  std::vector<uint32_t> counts(expected.size(), 0);
  test::CountWritesParams count_params{in.width, &counts};
  DrawCommand draws[2] = {{&source, test::CountWritesShader(), &count_params, {}},
                          {&source, test::VaryingsShader(), nullptr, {}}};
  for (DrawCommand& draw : draws) {
    draw.state.cull = in.cull;
    draw.state.depth_test = false;
  }
  FrameBuffer frame(in.width, in.height);
  renderer.RenderFrame(frame, glm::vec4(0.0f), draws);
  if (counts != expected) throw FuzzFinding("tile rasterizer coverage differs from scalar edge evaluation");
  for (int y = 0; y < in.height; ++y) {
    for (int x = 0; x < in.width; ++x) {
      const glm::vec4 c = frame.ColorAt(x, y);
      const float depth = frame.DepthAt(x, y);
      if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b) || !std::isfinite(c.a) ||
          !std::isfinite(depth)) {
        throw FuzzFinding("non-finite pixel at (" + std::to_string(x) + ", " + std::to_string(y) + ")");
      }
      // The depth the rasterizer tests and writes is GL's clamped window z.
      if (!(depth >= 0.0f && depth <= 1.0f)) {
        throw FuzzFinding("depth " + std::to_string(depth) + " outside [0, 1] at (" + std::to_string(x) + ", " +
                          std::to_string(y) + ")");
      }
    }
  }
}

}  // namespace knurl::fuzz
