#include "techniques/patch_tessellation.h"

#include <algorithm>

namespace knurl {
namespace {

// Corners of ring k at level n: (1 - 2s, s, s) and rotations, s = 2k / (3n) (equal spacing puts
// ring k one segment in from ring k-1 along the perpendiculars, which in barycentric terms of an
// equilateral triangle is 2/(3n) along each median).
std::array<glm::vec3, 3> RingCorners(int k, int n) {
  const float s = 2.0f * static_cast<float>(k) / (3.0f * static_cast<float>(n));
  return {glm::vec3(1 - 2 * s, s, s), glm::vec3(s, 1 - 2 * s, s), glm::vec3(s, s, 1 - 2 * s)};
}

// Appends the points of side `side` (corner side -> corner side+1) of a ring with `segments`
// segments, without its last corner, and returns the index of the first one.
uint32_t AppendSide(const std::array<glm::vec3, 3>& corners, int side, int segments, bool outer,
                    std::vector<PatchPoint>& points) {
  const uint32_t first = static_cast<uint32_t>(points.size());
  const glm::vec3 a = corners[side], b = corners[(side + 1) % 3];
  for (int i = 0; i < segments; ++i) {
    PatchPoint p;
    const float t = static_cast<float>(i) / segments;
    p.barycentric = a + (b - a) * t;
    if (outer) {
      p.edge = static_cast<int8_t>(side);
      p.edge_step = static_cast<int16_t>(i);
      if (i == 0) p.corner = static_cast<int8_t>(side);
    }
    points.push_back(p);
  }
  return first;
}

// Triangles between polyline a (na + 1 points: a_first..., wrapping to a_last) and polyline b
// (nb + 1 points), both running the same way; walks whichever next point is nearer in parameter.
// a is the outer one: triangles (a_i, a_i+1, b_j) and (a_i, b_j+1, b_j) keep the patch's winding.
void Stitch(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b, std::vector<uint32_t>& tris) {
  const int na = static_cast<int>(a.size()) - 1, nb = static_cast<int>(b.size()) - 1;
  int i = 0, j = 0;
  while (i < na || j < nb) {
    // Compare (i+1)/na with (j+1)/nb without division.
    const bool advance_a = j >= nb || (i < na && (i + 1) * std::max(nb, 1) <= (j + 1) * na);
    if (advance_a) {
      tris.insert(tris.end(), {a[i], a[i + 1], b[j]});
      ++i;
    } else {
      tris.insert(tris.end(), {a[i], b[j + 1], b[j]});
      ++j;
    }
  }
}

}  // namespace

void TessellateTriangle(const std::array<int, 3>& outer, int inner, PatchTessellation& out) {
  out.points.clear();
  out.triangles.clear();
  // Inner level 1 with a subdivided outer edge has no inner ring to stitch to: GL rounds it up.
  const bool all_outer_one = outer[0] == 1 && outer[1] == 1 && outer[2] == 1;
  const int n = std::max(inner, all_outer_one ? 1 : 2);
  if (n == 1) {
    for (int c = 0; c < 3; ++c) {
      PatchPoint p;
      p.barycentric = glm::vec3(c == 0, c == 1, c == 2);
      p.edge = static_cast<int8_t>(c), p.corner = static_cast<int8_t>(c);
      out.points.push_back(p);
    }
    out.triangles = {0, 1, 2};
    return;
  }
  // Ring 0 uses the outer levels; rings k >= 1 the inner level, n - 2k segments per side.
  std::array<std::vector<uint32_t>, 3> previous_sides;
  const auto outer_corners = RingCorners(0, n);
  std::array<uint32_t, 3> firsts;
  for (int side = 0; side < 3; ++side) firsts[side] = AppendSide(outer_corners, side, outer[side], true, out.points);
  for (int side = 0; side < 3; ++side) {
    for (int i = 0; i <= outer[side]; ++i) {
      previous_sides[side].push_back(i < outer[side] ? firsts[side] + i : firsts[(side + 1) % 3]);
    }
  }
  for (int k = 1;; ++k) {
    const int segments = n - 2 * k;
    std::array<std::vector<uint32_t>, 3> sides;
    if (segments <= 0) {
      // Centre: a point (even n) where the previous ring closes as a fan.
      PatchPoint centre;
      centre.barycentric = glm::vec3(1.0f / 3.0f);
      const uint32_t c = static_cast<uint32_t>(out.points.size());
      if (segments == 0) {
        out.points.push_back(centre);
        for (int side = 0; side < 3; ++side) Stitch(previous_sides[side], {c}, out.triangles);
      } else {
        // Odd n: the last ring has one segment per side, a triangle of its three corners.
        out.triangles.insert(out.triangles.end(),
                             {previous_sides[0][0], previous_sides[1][0], previous_sides[2][0]});
      }
      break;
    }
    const auto corners = RingCorners(k, n);
    std::array<uint32_t, 3> ring_firsts;
    for (int side = 0; side < 3; ++side) ring_firsts[side] = AppendSide(corners, side, segments, false, out.points);
    for (int side = 0; side < 3; ++side) {
      for (int i = 0; i <= segments; ++i) {
        sides[side].push_back(i < segments ? ring_firsts[side] + i : ring_firsts[(side + 1) % 3]);
      }
      Stitch(previous_sides[side], sides[side], out.triangles);
    }
    previous_sides = std::move(sides);
  }
}

void TessellateQuad(int n, PatchTessellation& out) {
  out.points.clear();
  out.triangles.clear();
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      PatchPoint p;
      p.barycentric = glm::vec3(static_cast<float>(i) / n, static_cast<float>(j) / n, 0.0f);
      out.points.push_back(p);
    }
  }
  // GL's tessellator (Mesa's port of the D3D11 reference tessellator, DIAGONALS_MIRRORED) mirrors
  // each ring side's diagonals about its middle: every cell's diagonal points along the line from
  // the patch centre to the nearest patch corner, an X over the whole patch. The diagonal decides
  // which height samples a displaced cell interpolates, so it must match for the same frames.
  // Exact for even n (bench-spec's 64); for odd n the middle row and column are not checked
  // against GL's.
  const int half = n / 2;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const uint32_t a = j * (n + 1) + i, b = a + 1, c = a + (n + 1), d = c + 1;
      if ((i < half) == (j < half)) {
        out.triangles.insert(out.triangles.end(), {a, b, d, a, d, c});  // diagonal a-d
      } else {
        out.triangles.insert(out.triangles.end(), {a, b, c, b, d, c});  // diagonal b-c
      }
    }
  }
}

}  // namespace knurl
