#include "rasterizer/triangle_setup.h"

#include <algorithm>
#include <cmath>

#include "rasterizer/varying_planes.h"

namespace knurl {
namespace {

// TriangleSetup::covered_centres of a box of up to kCentreTestSide pixels each way.
uint16_t CoveredCentres(const EdgeFunction (&edges)[3], int64_t min_x, int64_t min_y, int64_t max_x, int64_t max_y) {
  uint16_t covered = 0;
  for (int64_t y = min_y; y <= max_y; ++y) {
    for (int64_t x = min_x; x <= max_x; ++x) {
      const int px = static_cast<int>(x), py = static_cast<int>(y);
      if (EvaluateEdge(edges[0], px, py) >= 0 && EvaluateEdge(edges[1], px, py) >= 0 &&
          EvaluateEdge(edges[2], px, py) >= 0) {
        covered |= static_cast<uint16_t>(1u << (4 * (y - min_y) + (x - min_x)));
      }
    }
  }
  return covered;
}

}  // namespace

bool ProjectVertex(const ClipVertex& v, const Viewport& vp, ScreenVertex& out) {
  const float w = v.clip.w;
  if (!(w > 0.0f) || !std::isfinite(w)) return false;
  const double inv_w = 1.0 / w;
  if (!(inv_w <= kMaxInverseW)) return false;
  const double ndc_x = v.clip.x * inv_w, ndc_y = v.clip.y * inv_w, ndc_z = v.clip.z * inv_w;
  // OpenGL viewport transform; screen rows grow downwards (row 0 = top), hence 1 - y.
  const double sx = (ndc_x * 0.5 + 0.5) * vp.width * kSubpixelOne;
  const double sy = (0.5 - ndc_y * 0.5) * vp.height * kSubpixelOne;
  const double limit = static_cast<double>(kMaxFixedCoordinate);
  if (!(std::fabs(sx) < limit) || !(std::fabs(sy) < limit) || !std::isfinite(ndc_z)) return false;
  // Round to nearest sub-pixel (truncation after a signed half; exact for |s| < 2^23).
  out.x = static_cast<int64_t>(sx + (sx >= 0 ? 0.5 : -0.5));
  out.y = static_cast<int64_t>(sy + (sy >= 0 ? 0.5 : -0.5));
  out.z = ndc_z * 0.5 + 0.5;
  out.inv_w = inv_w;
  out.varyings = v.varyings.data();
  return true;
}

bool SetupTriangle(const ClipVertex& cv0, const ClipVertex& cv1, const ClipVertex& cv2,
                   int varying_count, const Viewport& viewport, CullMode cull, TriangleSetup& out) {
  ScreenVertex v[3];
  if (!ProjectVertex(cv0, viewport, v[0]) || !ProjectVertex(cv1, viewport, v[1]) ||
      !ProjectVertex(cv2, viewport, v[2])) {
    return false;
  }
  return SetupProjectedTriangle(v[0], v[1], v[2], varying_count, viewport, cull, out);
}

bool SetupProjectedTriangle(const ScreenVertex& p0, const ScreenVertex& p1, const ScreenVertex& p2,
                            int varying_count, const Viewport& viewport, CullMode cull, TriangleSetup& out) {
  ScreenVertex v[3] = {p0, p1, p2};
  const int64_t area2 = DoubleArea(v[0], v[1], v[2]);
  if (area2 == 0) return false;
  const bool front_facing = area2 < 0;
  if ((cull == CullMode::kBack && !front_facing) || (cull == CullMode::kFront && front_facing)) {
    return false;
  }
  if (area2 < 0) std::swap(v[1], v[2]);

  const PixelBox box = PixelBoxOf(v[0], v[1], v[2], viewport);
  const int64_t min_x = box.min_x, min_y = box.min_y, max_x = box.max_x, max_y = box.max_y;
  if (min_x > max_x || min_y > max_y) return false;

  out.int32_edges = 0;
  for (int i = 0; i < 3; ++i) {
    out.edges[i] = EdgeFrom(v[i], v[(i + 1) % 3]);
    if (std::abs(out.edges[i].a) + std::abs(out.edges[i].b) < kInt32EdgeStepLimit) out.int32_edges |= 1 << i;
  }
  // Micro-triangles (a displaced surface diced finer than its pixels) mostly cover no pixel centre
  // although their box holds one: test the few candidates before building the planes and binning.
  const bool small = max_x - min_x < kCentreTestSide && max_y - min_y < kCentreTestSide;
  out.covered_centres = small ? CoveredCentres(out.edges, min_x, min_y, max_x, max_y) : 0;
  if (small && out.covered_centres == 0) return false;
  out.min_x = static_cast<int16_t>(min_x);
  out.min_y = static_cast<int16_t>(min_y);
  out.max_x = static_cast<int16_t>(max_x);
  out.max_y = static_cast<int16_t>(max_y);
  out.ref_x = static_cast<float>(min_x) + 0.5f;
  out.ref_y = static_cast<float>(min_y) + 0.5f;
  out.front_facing = front_facing;
  out.varying_count = static_cast<uint16_t>(varying_count);

  const double scale = 1.0 / kSubpixelOne;
  PlaneFrame frame;
  frame.x0 = v[0].x * scale;
  frame.y0 = v[0].y * scale;
  frame.e1x = (v[1].x - v[0].x) * scale;
  frame.e1y = (v[1].y - v[0].y) * scale;
  frame.e2x = (v[2].x - v[0].x) * scale;
  frame.e2y = (v[2].y - v[0].y) * scale;
  frame.inv_area = 1.0 / (frame.e1x * frame.e2y - frame.e2x * frame.e1y);
  frame.ref_x = out.ref_x;
  frame.ref_y = out.ref_y;
  out.depth = PlaneOf(frame, v[0].z, v[1].z, v[2].z);
  out.inv_w = PlaneOf(frame, v[0].inv_w, v[1].inv_w, v[2].inv_w);
  BuildVaryingPlanes(frame, v[0], v[1], v[2], varying_count, out.VaryingPlanes());
  return true;
}

}  // namespace knurl
