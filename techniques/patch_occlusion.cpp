#include "techniques/patch_occlusion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "rasterizer/depth_only.h"
#include "rasterizer/vertex_stage.h"
#include "techniques/surface_params.h"

namespace knurl {

namespace {

// Per vertex, the index of the first vertex within `tolerance` of it in every coordinate (a UV
// sphere's seam and south pole repeat vertices a rounding error apart): a grid of cells as large as
// the tolerance, each point looked up in its own and the 26 neighbouring cells.
std::vector<uint32_t> WeldedIds(std::span<const glm::vec3> positions, float tolerance) {
  struct CellHash {
    size_t operator()(const glm::ivec3& c) const {
      return (static_cast<size_t>(c.x) * 73856093u) ^ (static_cast<size_t>(c.y) * 19349663u) ^
             (static_cast<size_t>(c.z) * 83492791u);
    }
  };
  std::unordered_multimap<glm::ivec3, uint32_t, CellHash> cells;
  cells.reserve(positions.size());
  std::vector<uint32_t> id(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) {
    const glm::vec3 p = positions[i];
    const glm::ivec3 cell(glm::floor(p / tolerance));
    id[i] = static_cast<uint32_t>(i);
    for (int dz = -1; dz <= 1 && id[i] == i; ++dz) {
      for (int dy = -1; dy <= 1 && id[i] == i; ++dy) {
        for (int dx = -1; dx <= 1 && id[i] == i; ++dx) {
          const auto [first, last] = cells.equal_range(cell + glm::ivec3(dx, dy, dz));
          for (auto it = first; it != last; ++it) {
            const glm::vec3 d = glm::abs(positions[it->second] - p);
            if (std::max({d.x, d.y, d.z}) <= tolerance) {
              id[i] = it->second;
              break;
            }
          }
        }
      }
    }
    if (id[i] == i) cells.emplace(cell, static_cast<uint32_t>(i));
  }
  return id;
}

uint32_t Root(std::vector<uint32_t>& parent, uint32_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

glm::vec3 CornerNormal(const SurfaceVertices& vertices, uint32_t index) {
  const float* v = vertices.varyings.data() + static_cast<size_t>(index) * kSurfaceVaryingCount;
  return {v[kVaryingNormal], v[kVaryingNormal + 1], v[kVaryingNormal + 2]};
}

// A mesh's faces over welded vertices. A face with two corners welded together (a UV sphere's
// pole rows) is collapsed: no plane and no edges of its own.
struct WeldedFaces {
  std::vector<uint32_t> id;                     // per vertex, its welded representative
  std::vector<std::array<uint32_t, 3>> corner;  // per face, welded
  std::vector<bool> collapsed;
  std::vector<glm::vec3> normal;                // unit, of faces not collapsed
  std::vector<std::array<uint32_t, 3>> edges;   // (from, to, face) of faces not collapsed, sorted

  // The edges leaving `from` (towards `to`, or any if to == kAny).
  static constexpr uint32_t kAny = UINT32_MAX;
  std::span<const std::array<uint32_t, 3>> EdgesFrom(uint32_t from, uint32_t to = kAny) const {
    const auto first = std::lower_bound(edges.begin(), edges.end(), std::array<uint32_t, 3>{from, to == kAny ? 0 : to, 0});
    auto last = first;
    while (last != edges.end() && (*last)[0] == from && (to == kAny || (*last)[1] == to)) ++last;
    return {first, last};
  }
};

// False where a face has a corner index out of range or three distinct corners without area, or
// where vertices welded together have different normals: displaced apart, they would open a crack.
bool Weld(const SurfaceVertices& vertices, std::span<const uint32_t> triangles, float tolerance, WeldedFaces& w) {
  constexpr float kNormalTolerance = 1e-5f;  // a few float roundings of unit vectors
  const std::span<const glm::vec3> p = vertices.positions;
  w.id = WeldedIds(p, tolerance);
  for (size_t i = 0; i < p.size(); ++i) {
    const glm::vec3 d = glm::abs(CornerNormal(vertices, static_cast<uint32_t>(i)) - CornerNormal(vertices, w.id[i]));
    if (!(std::max({d.x, d.y, d.z}) <= kNormalTolerance)) return false;
  }
  const size_t face_count = triangles.size() / 3;
  w.corner.resize(face_count);
  w.collapsed.assign(face_count, false);
  w.normal.assign(face_count, glm::vec3(0.0f));
  for (size_t f = 0; f < face_count; ++f) {
    std::array<uint32_t, 3>& c = w.corner[f];
    for (int k = 0; k < 3; ++k) {
      if (triangles[3 * f + k] >= p.size()) return false;
      c[k] = w.id[triangles[3 * f + k]];
    }
    if (c[0] == c[1] || c[1] == c[2] || c[2] == c[0]) {
      w.collapsed[f] = true;
      continue;
    }
    const glm::vec3 m = glm::cross(p[c[1]] - p[c[0]], p[c[2]] - p[c[0]]);
    const float length = glm::length(m);
    if (!(length > 0.0f) || !std::isfinite(length)) return false;
    w.normal[f] = m / length;
    for (int k = 0; k < 3; ++k) w.edges.push_back({c[k], c[(k + 1) % 3], static_cast<uint32_t>(f)});
  }
  std::sort(w.edges.begin(), w.edges.end());
  return true;
}

// Whether every displacement of face f points out of the solid: its corner normals into the outer
// half-space of its plane or, collapsed, of a neighbour's plane through the point or segment it
// collapsed to.
bool DisplacedOutwards(const SurfaceVertices& vertices, std::span<const uint32_t> triangles, const WeldedFaces& w,
                       size_t f) {
  size_t plane = f;
  if (w.collapsed[f]) {
    const std::array<uint32_t, 3>& c = w.corner[f];
    const uint32_t a = c[0], b = c[0] != c[1] ? c[1] : c[2];
    auto through = a != b ? w.EdgesFrom(a, b) : w.EdgesFrom(a);
    if (through.empty() && a != b) through = w.EdgesFrom(b, a);
    if (through.empty()) return false;
    plane = through.front()[2];
  }
  for (int k = 0; k < 3; ++k) {
    if (!(glm::dot(CornerNormal(vertices, triangles[3 * f + k]), w.normal[plane]) > 0.0f)) return false;
  }
  return true;
}

}  // namespace

bool IsConvexDisplacementBase(const SurfaceVertices& vertices, std::span<const uint32_t> triangles) {
  const std::span<const glm::vec3> p = vertices.positions;
  if (triangles.size() < 12 || triangles.size() % 3 != 0) return false;  // a tetrahedron at least
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (const glm::vec3& q : p) {
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) return false;
    lo = glm::min(lo, q), hi = glm::max(hi, q);
  }
  // Coplanar neighbours may put the opposite corner a rounding error in front of the plane, and
  // repeated vertices may differ by one.
  const float tolerance = 1e-6f * glm::length(hi - lo);
  WeldedFaces w;
  if (!(tolerance > 0.0f) || !Weld(vertices, triangles, tolerance, w) || w.edges.empty()) return false;
  const size_t face_count = w.corner.size();
  for (size_t f = 0; f < face_count; ++f) {
    if (!DisplacedOutwards(vertices, triangles, w, f)) return false;
  }
  // Each directed edge once, its reverse once (closed, consistently wound), and convex there.
  std::vector<uint32_t> parent(face_count);
  std::iota(parent.begin(), parent.end(), 0u);
  for (size_t e = 0; e < w.edges.size(); ++e) {
    const auto [from, to, face] = w.edges[e];
    if (e + 1 < w.edges.size() && w.edges[e + 1][0] == from && w.edges[e + 1][1] == to) return false;
    const auto twin = w.EdgesFrom(to, from);
    if (twin.empty()) return false;  // open, or a neighbour wound the other way
    const uint32_t other = twin.front()[2];
    const std::array<uint32_t, 3>& oc = w.corner[other];
    const uint32_t opposite = oc[0] != from && oc[0] != to ? oc[0] : oc[1] != from && oc[1] != to ? oc[1] : oc[2];
    if (glm::dot(w.normal[face], p[opposite] - p[from]) > tolerance) return false;  // a reflex edge
    parent[Root(parent, face)] = Root(parent, other);
  }
  // One piece (collapsed faces aside), of a sphere's Euler characteristic V - E + F = 2 over the
  // faces with a plane, E = 3F / 2, V the welded vertices they use.
  std::vector<bool> used(p.size(), false);
  size_t faces = 0, vertex_count = 0;
  long root = -1;
  for (size_t f = 0; f < face_count; ++f) {
    if (w.collapsed[f]) continue;
    ++faces;
    const long r = Root(parent, static_cast<uint32_t>(f));
    if (root >= 0 && r != root) return false;
    root = r;
    for (uint32_t c : w.corner[f]) vertex_count += !used[c], used[c] = true;
  }
  return static_cast<long>(vertex_count) - static_cast<long>(w.edges.size() / 2) + static_cast<long>(faces) == 2;
}

OccluderDepth::OccluderDepth(int width, int height)
    : width_(width),
      height_(height),
      columns_((width + kBlock - 1) / kBlock),
      rows_((height + kBlock - 1) / kBlock),
      farthest_(static_cast<size_t>(columns_) * rows_, 1.0f) {}

void OccluderDepth::AddTile(const TileRect& rect, const float* depth) {
  // A 4x4 block is 16 consecutive depths of the swizzled tile (frame_buffer.h).
  static_assert(kBlock == 4 && kTileSize % kBlock == 0);
  for (int y = 0; y < rect.height; y += kBlock) {
    for (int x = 0; x < rect.width; x += kBlock) {
      const float* block = depth + SwizzledPixelOffset(x, y);
      float farthest = 0.0f;
      if (x + kBlock <= rect.width && y + kBlock <= rect.height) {
        for (int i = 0; i < kBlock * kBlock; ++i) farthest = std::max(farthest, block[i]);
      } else {  // the frame's last column or row of blocks: only its pixels in the frame
        for (int dy = 0; dy < kBlock && y + dy < rect.height; ++dy) {
          for (int dx = 0; dx < kBlock && x + dx < rect.width; ++dx) {
            farthest = std::max(farthest, depth[SwizzledPixelOffset(x + dx, y + dy)]);
          }
        }
      }
      farthest_[static_cast<size_t>((rect.y0 + y) / kBlock) * columns_ + (rect.x0 + x) / kBlock] = farthest;
    }
  }
}

bool OccluderDepth::Hides(float x0, float y0, float x1, float y1, float nearest) const {
  if (farthest_.empty() || !(x0 <= x1) || !(y0 <= y1) || !std::isfinite(nearest)) return false;
  // Pixels whose centres the box holds, and their neighbours (see the header): from pixel
  // floor(x0 - 1.5) to floor(x1 + 0.5), in blocks; and one more pixel for the vertices' snapping.
  const auto block = [](float pixel, int count) {
    return static_cast<int>(std::clamp(std::floor(pixel / kBlock), 0.0f, static_cast<float>(count - 1)));
  };
  const int bx0 = block(x0 - 2.5f, columns_), bx1 = block(x1 + 1.5f, columns_);
  const int by0 = block(y0 - 2.5f, rows_), by1 = block(y1 + 1.5f, rows_);
  const float limit = nearest - kMargin;
  for (int by = by0; by <= by1; ++by) {
    const float* row = farthest_.data() + static_cast<size_t>(by) * columns_;
    for (int bx = bx0; bx <= bx1; ++bx) {
      if (!(row[bx] < limit)) return false;
    }
  }
  return true;
}

OccluderDepth RenderOccluderDepth(Renderer& renderer, FrameBuffer& scratch, std::span<const glm::vec3> positions,
                                  std::span<const uint32_t> triangles, const glm::mat4& view_projection) {
  IndexedMeshSource base(positions, {}, 0, triangles, view_projection);
  DrawCommand command{&base, DepthOnlyShader(), nullptr, {}};
  // From outside a convex closed surface wound counter-clockwise (IsConvexDisplacementBase), the
  // nearest triangle on any ray faces the eye: back faces are culled as in the scenes' draws.
  command.state.cull = CullMode::kBack;
  command.state.color_write = false;
  OccluderDepth occluder(scratch.Width(), scratch.Height());
  renderer.RenderFrame(scratch, glm::vec4(0.0f), std::span<const DrawCommand>(&command, 1), OutputChannel::kColor,
                       [&](int tile, const FinishedTile& finished) {
                         if (!finished.untouched) occluder.AddTile(scratch.TileRectOf(tile), finished.depth);
                       },
                       Renderer::TileColor::kLinearRgba8);
  return occluder;
}

}  // namespace knurl
