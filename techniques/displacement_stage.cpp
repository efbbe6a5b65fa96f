#include "techniques/displacement_stage.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "techniques/patch_tessellation.h"

namespace knurl {
namespace {

// Micro-triangles per front-end chunk: keeps a wave of chunks (8 per thread) within ~30 MB of
// binned triangles while giving each thread many chunks to balance.
constexpr size_t kMicroTrianglesPerChunk = 16384;

float TexelHeight(const TextureLevel& level, WrapMode wrap, int x, int y) {
  const bool power_of_two = (level.width & (level.width - 1)) == 0 && (level.height & (level.height - 1)) == 0;
  if (wrap == WrapMode::kRepeat && power_of_two) {  // the common case: masks, no division
    return static_cast<float>(level.texels[static_cast<size_t>(y & (level.height - 1)) * level.width +
                                           (x & (level.width - 1))] & 0xFFu) * (1.0f / 255.0f);
  }
  auto wrap_index = [wrap](int i, int n) {
    switch (wrap) {
      case WrapMode::kRepeat: return ((i % n) + n) % n;
      case WrapMode::kMirror: {
        const int m = ((i % (2 * n)) + 2 * n) % (2 * n);
        return m < n ? m : 2 * n - 1 - m;
      }
      case WrapMode::kClamp: break;
    }
    return std::clamp(i, 0, n - 1);
  };
  const uint32_t texel = level.texels[static_cast<size_t>(wrap_index(y, level.height)) * level.width +
                                      wrap_index(x, level.width)];
  return static_cast<float>(texel & 0xFFu) * (1.0f / 255.0f);
}

float BilinearHeight(const TextureLevel& level, WrapMode wrap, glm::vec2 uv) {
  if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) return 0.0f;
  const float x = uv.x * level.width - 0.5f, y = uv.y * level.height - 0.5f;
  const float fx0 = std::floor(x), fy0 = std::floor(y);
  const int x0 = static_cast<int>(fx0), y0 = static_cast<int>(fy0);
  const float fx = x - fx0, fy = y - fy0;
  const float top = TexelHeight(level, wrap, x0, y0) * (1 - fx) + TexelHeight(level, wrap, x0 + 1, y0) * fx;
  const float bottom = TexelHeight(level, wrap, x0, y0 + 1) * (1 - fx) + TexelHeight(level, wrap, x0 + 1, y0 + 1) * fx;
  return top * (1 - fy) + bottom * fy;
}

// Lexicographic order of positions: both triangles sharing an edge (even across a UV seam, where
// the vertices are duplicated) walk it from the same end, so its points are computed identically.
bool PositionLess(const glm::vec3& a, const glm::vec3& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

}  // namespace

DisplacedSurfaceSource::DisplacedSurfaceSource(const SurfaceVertices& vertices, std::span<const uint32_t> triangles,
                                               std::span<const uint32_t> quads, const Texture& height,
                                               const DisplacementSettings& settings,
                                               const glm::mat4& view_projection, int viewport_width,
                                               int viewport_height)
    : vertices_(vertices),
      triangles_(triangles),
      quads_(quads),
      height_(height),
      settings_(settings),
      view_projection_(view_projection),
      viewport_(viewport_width, viewport_height) {
  if (height.levels.empty()) throw std::invalid_argument("displacement: the height map has no levels");
  if (height.format != TexelFormat::kRgba8) {
    throw std::invalid_argument("displacement: height map '" + height.name + "' is two-channel, needs R of RGBA8");
  }
  if (settings.uniform_level < 1 || settings.uniform_level > 64 || settings.max_level < 1 || settings.max_level > 64) {
    throw std::invalid_argument("displacement: tessellation levels must be in 1..64");
  }
  if (!(settings.dice_rate >= 0.25f)) throw std::invalid_argument("displacement: dice rate below 0.25 px");
  for (uint32_t i : triangles) {
    if (i >= vertices.positions.size()) throw std::invalid_argument("displacement: index out of range");
  }
  for (uint32_t i : quads) {
    if (i >= vertices.positions.size()) throw std::invalid_argument("displacement: index out of range");
  }
  max_displacement_ = std::max(std::fabs(settings.bias), std::fabs(settings.scale + settings.bias));
  const int level = settings.uniform ? settings.uniform_level : settings.max_level;
  const size_t per_patch = static_cast<size_t>(level) * level * 3 / 2 + 1;
  patches_per_chunk_ = std::max<size_t>(1, kMicroTrianglesPerChunk / (settings.uniform ? per_patch : 64));
}

size_t DisplacedSurfaceSource::ChunkCount() const {
  const size_t patches = triangles_.size() / 3 + quads_.size() / 4;
  return (patches + patches_per_chunk_ - 1) / patches_per_chunk_;
}

float DisplacedSurfaceSource::HeightAt(glm::vec2 uv, float lod) const {
  const int last = static_cast<int>(height_.levels.size()) - 1;
  const float l = std::clamp(std::isfinite(lod) ? lod : 0.0f, 0.0f, static_cast<float>(last));
  const int l0 = static_cast<int>(l), l1 = std::min(l0 + 1, last);
  const float t = l - l0;
  float h = BilinearHeight(height_.levels[l0], height_.wrap, uv);
  if (t > 0.0f) h += (BilinearHeight(height_.levels[l1], height_.wrap, uv) - h) * t;
  return settings_.convention == HeightConvention::kDepth ? 1.0f - h : h;
}

int DisplacedSurfaceSource::EdgeLevel(uint32_t a, uint32_t b) const {
  if (settings_.uniform) return settings_.uniform_level;
  // Depends on the edge's endpoints alone (order-free), so both neighbours pick the same level.
  const glm::vec4 ca = view_projection_ * glm::vec4(vertices_.positions[a], 1.0f);
  const glm::vec4 cb = view_projection_ * glm::vec4(vertices_.positions[b], 1.0f);
  if (ca.w <= 1e-4f || cb.w <= 1e-4f) return settings_.max_level;  // crosses the eye plane: finest
  const glm::vec2 sa = glm::vec2(ca) / ca.w * 0.5f * viewport_, sb = glm::vec2(cb) / cb.w * 0.5f * viewport_;
  const float pixels = glm::length(sa - sb);
  if (!std::isfinite(pixels)) return settings_.max_level;
  return std::clamp(static_cast<int>(std::ceil(pixels / settings_.dice_rate)), 1, settings_.max_level);
}

bool DisplacedSurfaceSource::CulledByFrustum(std::span<const uint32_t> corners) const {
  // A displaced point is p + h normalize(sum w_i n_i) = sum w_i (p_i + (h / L) n_i) with
  // L = |sum w_i n_i| >= sqrt(c), c the smallest pairwise dot of the corner normals. So it lies in
  // the hull of p_i +- n_i d / sqrt(c): if all those points are outside one clip plane, no
  // displaced point of the patch can be visible.
  glm::vec3 normals[4];
  for (size_t i = 0; i < corners.size(); ++i) {
    const float* v = vertices_.varyings.data() + static_cast<size_t>(corners[i]) * kSurfaceVaryingCount;
    normals[i] = glm::vec3(v[kVaryingNormal], v[kVaryingNormal + 1], v[kVaryingNormal + 2]);
  }
  float min_dot = 1.0f;
  for (size_t i = 0; i < corners.size(); ++i) {
    for (size_t j = i + 1; j < corners.size(); ++j) min_dot = std::min(min_dot, glm::dot(normals[i], normals[j]));
  }
  if (!(min_dot > 1e-4f)) return false;  // normals too far apart for a useful bound: keep the patch
  const float reach = max_displacement_ / std::sqrt(min_dot);
  uint32_t outside_all = 0x3F;
  for (size_t i = 0; i < corners.size(); ++i) {
    const glm::vec3 p = vertices_.positions[corners[i]];
    for (float s : {-reach, reach}) {
      const glm::vec4 c = view_projection_ * glm::vec4(p + normals[i] * s, 1.0f);
      uint32_t outside = 0;
      outside |= (c.x < -c.w) << 0 | (c.x > c.w) << 1 | (c.y < -c.w) << 2 | (c.y > c.w) << 3;
      outside |= (c.z < -c.w) << 4 | (c.z > c.w) << 5;
      outside_all &= outside;
    }
  }
  return outside_all != 0;
}

void DisplacedSurfaceSource::EmitChunk(size_t chunk, Binner& sink) const {
  const size_t triangle_patches = triangles_.size() / 3;
  const size_t total = triangle_patches + quads_.size() / 4;
  const size_t end = std::min(total, (chunk + 1) * patches_per_chunk_);
  for (size_t patch = chunk * patches_per_chunk_; patch < end; ++patch) {
    if (patch < triangle_patches) {
      EmitTriangle(patch, sink);
    } else {
      EmitQuad(patch - triangle_patches, sink);
    }
  }
}

namespace {

// Interpolated varyings of a micro-vertex, then displaced: position += n (h scale + bias).
struct MicroVertexBuilder {
  const SurfaceVertices& vertices;
  const glm::mat4& view_projection;

  const float* Varyings(uint32_t index) const {
    return vertices.varyings.data() + static_cast<size_t>(index) * kSurfaceVaryingCount;
  }
  template <int kCount>
  void Blend(const uint32_t (&corners)[kCount], const float (&weights)[kCount], ClipVertex& out) const {
    for (int k = 0; k < kSurfaceVaryingCount; ++k) {
      float sum = 0.0f;
      for (int c = 0; c < kCount; ++c) sum += Varyings(corners[c])[k] * weights[c];
      out.varyings[k] = sum;
    }
  }
  void Displace(float offset, ClipVertex& v) const {
    glm::vec3 n(v.varyings[kVaryingNormal], v.varyings[kVaryingNormal + 1], v.varyings[kVaryingNormal + 2]);
    const float len = glm::length(n);
    n = len > 0.0f ? n / len : glm::vec3(0.0f);
    glm::vec3 p(v.varyings[kVaryingPosition], v.varyings[kVaryingPosition + 1], v.varyings[kVaryingPosition + 2]);
    p += n * offset;
    v.varyings[kVaryingPosition] = p.x, v.varyings[kVaryingPosition + 1] = p.y, v.varyings[kVaryingPosition + 2] = p.z;
    v.clip = view_projection * glm::vec4(p, 1.0f);
  }
};

thread_local PatchTessellation tls_pattern;
thread_local std::vector<ClipVertex> tls_vertices;

}  // namespace

void DisplacedSurfaceSource::EmitTriangle(size_t patch, Binner& sink) const {
  const uint32_t c[3] = {triangles_[3 * patch], triangles_[3 * patch + 1], triangles_[3 * patch + 2]};
  if (CulledByFrustum(c)) return;
  const std::array<int, 3> outer = {EdgeLevel(c[0], c[1]), EdgeLevel(c[1], c[2]), EdgeLevel(c[2], c[0])};
  const int inner = std::max({outer[0], outer[1], outer[2]});
  TessellateTriangle(outer, inner, tls_pattern);
  const MicroVertexBuilder builder{vertices_, view_projection_};
  // Height mip: the bench's fixed level, or the level whose texel matches the micro-edge. Every
  // shared point must be displaced the same from both sides, so the level comes from what the
  // neighbours share: an edge's own uv length and level for its points, level 0 for corners, the
  // patch's longest micro-edge for interior points.
  const bool fixed_lod = settings_.height_lod >= 0.0f;
  const glm::vec2 uvs[3] = {UvOf(c[0]), UvOf(c[1]), UvOf(c[2])};
  float edge_lod[3];
  float interior_lod = settings_.height_lod;
  if (!fixed_lod) {
    float longest = 0.0f;
    for (int e = 0; e < 3; ++e) {
      const float uv_step = glm::length(uvs[e] - uvs[(e + 1) % 3]) / outer[e];
      edge_lod[e] = MicroEdgeLod(uv_step);
      longest = std::max(longest, glm::length(uvs[e] - uvs[(e + 1) % 3]));
    }
    interior_lod = MicroEdgeLod(longest / inner);
  } else {
    edge_lod[0] = edge_lod[1] = edge_lod[2] = settings_.height_lod;
  }
  tls_vertices.resize(tls_pattern.points.size());
  for (size_t i = 0; i < tls_pattern.points.size(); ++i) {
    const PatchPoint& p = tls_pattern.points[i];
    ClipVertex& v = tls_vertices[i];
    if (p.corner >= 0) {
      const float* src = builder.Varyings(c[p.corner]);
      for (int k = 0; k < kSurfaceVaryingCount; ++k) v.varyings[k] = src[k];
    } else if (p.edge >= 0) {
      // Shared edge: computed from the canonical end, so both neighbours get the same bits.
      uint32_t e0 = c[p.edge], e1 = c[(p.edge + 1) % 3];
      float t = p.edge_t;
      if (PositionLess(vertices_.positions[e1], vertices_.positions[e0])) {
        std::swap(e0, e1);
        t = 1.0f - t;
      }
      const uint32_t ends[2] = {e0, e1};
      const float weights[2] = {1.0f - t, t};
      builder.Blend(ends, weights, v);
    } else {
      const float weights[3] = {p.barycentric.x, p.barycentric.y, p.barycentric.z};
      builder.Blend(c, weights, v);
    }
    const float lod = p.corner >= 0 ? (fixed_lod ? settings_.height_lod : 0.0f)
                      : p.edge >= 0  ? edge_lod[p.edge]
                                     : interior_lod;
    const float h = HeightAt({v.varyings[kVaryingUv], v.varyings[kVaryingUv + 1]}, lod);
    builder.Displace(h * settings_.scale + settings_.bias, v);
  }
  sink.AddIndexed(tls_vertices, tls_pattern.triangles);
}

glm::vec2 DisplacedSurfaceSource::UvOf(uint32_t index) const {
  const float* v = vertices_.varyings.data() + static_cast<size_t>(index) * kSurfaceVaryingCount;
  return {v[kVaryingUv], v[kVaryingUv + 1]};
}

float DisplacedSurfaceSource::MicroEdgeLod(float uv_step) const {
  return std::log2(std::max(uv_step * static_cast<float>(height_.Width()), 1.0f));
}

void DisplacedSurfaceSource::EmitQuad(size_t patch, Binner& sink) const {
  const uint32_t c[4] = {quads_[4 * patch], quads_[4 * patch + 1], quads_[4 * patch + 2], quads_[4 * patch + 3]};
  if (CulledByFrustum(c)) return;
  const int level = settings_.uniform ? settings_.uniform_level : std::max({EdgeLevel(c[0], c[1]), EdgeLevel(c[1], c[2]), EdgeLevel(c[2], c[3]), EdgeLevel(c[3], c[0])});
  TessellateQuad(level, tls_pattern);
  const MicroVertexBuilder builder{vertices_, view_projection_};
  const float lod = settings_.height_lod >= 0.0f ? settings_.height_lod : 0.0f;
  tls_vertices.resize(tls_pattern.points.size());
  for (size_t i = 0; i < tls_pattern.points.size(); ++i) {
    const float u = tls_pattern.points[i].barycentric.x, v = tls_pattern.points[i].barycentric.y;
    // bench-spec TES: mix(mix(a0, a1, u), mix(a3, a2, u), v).
    const float weights[4] = {(1 - u) * (1 - v), u * (1 - v), u * v, (1 - u) * v};
    ClipVertex& vertex = tls_vertices[i];
    builder.Blend(c, weights, vertex);
    const float h = HeightAt({vertex.varyings[kVaryingUv], vertex.varyings[kVaryingUv + 1]}, lod);
    builder.Displace(h * settings_.scale + settings_.bias, vertex);
  }
  sink.AddIndexed(tls_vertices, tls_pattern.triangles);
}

}  // namespace knurl
