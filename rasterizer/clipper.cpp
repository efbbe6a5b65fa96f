#include "rasterizer/clipper.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace knurl {
namespace {

// A clip plane as the signed distance d(v) = dot(plane, v.clip); inside when d >= 0.
constexpr int kPlaneCount = 6;

glm::vec4 ClipPlane(int index, float guard_band) {
  switch (index) {
    case 0: return {0, 0, 1, 1};            // near: z >= -w
    case 1: return {0, 0, -1, 1};           // far:  z <= w
    case 2: return {1, 0, 0, guard_band};   // x >= -g w
    case 3: return {-1, 0, 0, guard_band};  // x <= g w
    case 4: return {0, 1, 0, guard_band};   // y >= -g w
    default: return {0, -1, 0, guard_band}; // y <= g w
  }
}

// A non-finite distance (a NaN coordinate, or an infinite one, e.g. w = inf) counts as outside
// every plane, so no such vertex is ever passed on: NaN fails both compares, +inf the second.
bool Inside(float distance) {
  return distance >= 0.0f && distance <= std::numeric_limits<float>::max();
}

// The position is interpolated in double: an enormous triangle (NDC ~ 1e10, a vertex far beyond
// the guard band) cut at the guard band needs t to 1e-10, and a float a + (b - a) t would put the
// cut point up to a float ulp of the far vertex (here 2^16 pixels) off the plane.
ClipVertex Lerp(const ClipVertex& a, const ClipVertex& b, double t, int varying_count) {
  ClipVertex r;
  r.clip = glm::vec4(glm::dvec4(a.clip) + (glm::dvec4(b.clip) - glm::dvec4(a.clip)) * t);
  const float tf = static_cast<float>(t);
  for (int i = 0; i < varying_count; ++i) {
    r.varyings[i] = a.varyings[i] + (b.varyings[i] - a.varyings[i]) * tf;
  }
  return r;
}

}  // namespace

float GuardBandNdc(int viewport_width, int viewport_height) {
  const int side = std::max({viewport_width, viewport_height, 1});
  // x_pixel = (x_ndc + 1) / 2 * side, so |x_ndc| <= g keeps |x_pixel| <= (g + 1) / 2 * side.
  return static_cast<float>(2.0 * static_cast<double>(kGuardBandPixels) / side - 1.0) * 0.99f;
}

uint8_t ClipOutcode(const ClipVertex& v, float guard_band) {
  uint8_t code = 0;
  for (int p = 0; p < kPlaneCount; ++p) {
    if (!Inside(glm::dot(ClipPlane(p, guard_band), v.clip))) code |= static_cast<uint8_t>(1u << p);
  }
  return code;
}

bool NeedsClipping(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c,
                   float guard_band) {
  for (int p = 0; p < kPlaneCount; ++p) {
    const glm::vec4 plane = ClipPlane(p, guard_band);
    if (!Inside(glm::dot(plane, a.clip)) || !Inside(glm::dot(plane, b.clip)) ||
        !Inside(glm::dot(plane, c.clip))) {
      return true;
    }
  }
  return false;
}

bool TriviallyOutside(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c,
                      float guard_band) {
  for (int p = 0; p < kPlaneCount; ++p) {
    const glm::vec4 plane = ClipPlane(p, guard_band);
    if (!Inside(glm::dot(plane, a.clip)) && !Inside(glm::dot(plane, b.clip)) &&
        !Inside(glm::dot(plane, c.clip))) {
      return true;
    }
  }
  return false;
}

void ClipTriangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, int varying_count,
                  float guard_band, ClippedPolygon& out) {
  std::array<ClipVertex, kMaxClippedVertices> buffer_a, buffer_b;
  auto* input = &buffer_a;
  auto* output = &buffer_b;
  (*input)[0] = a;
  (*input)[1] = b;
  (*input)[2] = c;
  int count = 3;
  for (int p = 0; p < kPlaneCount && count > 0; ++p) {
    const glm::vec4 plane = ClipPlane(p, guard_band);
    int out_count = 0;
    for (int i = 0; i < count; ++i) {
      const ClipVertex& current = (*input)[i];
      const ClipVertex& next = (*input)[(i + 1) % count];
      const float d_current = glm::dot(plane, current.clip);
      const float d_next = glm::dot(plane, next.clip);
      if (Inside(d_current)) (*output)[out_count++] = current;
      if (Inside(d_current) != Inside(d_next) && std::isfinite(d_current) &&
          std::isfinite(d_next)) {
        // Intersection parameter from the inside vertex, so shared edges clip identically.
        const bool from_current = Inside(d_current);
        const ClipVertex& in_v = from_current ? current : next;
        const ClipVertex& out_v = from_current ? next : current;
        const glm::dvec4 plane_d(plane);
        const double d_in = glm::dot(plane_d, glm::dvec4(in_v.clip));
        const double d_out = glm::dot(plane_d, glm::dvec4(out_v.clip));
        // Float and double distances can disagree in sign by a rounding error: t stays in [0, 1].
        const double span = d_in - d_out;
        const double t = span > 0.0 ? std::clamp(d_in / span, 0.0, 1.0) : 0.0;
        (*output)[out_count++] = Lerp(in_v, out_v, t, varying_count);
      }
    }
    std::swap(input, output);
    count = out_count;
  }
  // A vertex at the eye (z = w = 0 lies on both the near and the far plane) projects nowhere:
  // dropping it keeps the polygon convex and inside the clipped one (found by fuzz_triangle_setup).
  out.count = 0;
  for (int i = 0; i < count; ++i) {
    if ((*input)[i].clip.w > 0.0f) out.vertices[out.count++] = (*input)[i];
  }
}

}  // namespace knurl
