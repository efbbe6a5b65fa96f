#include "techniques/displacement_stage.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "rasterizer/parallel_loop.h"
#include "techniques/height_points.h"
#include "techniques/micro_vertex_displacement.h"
#include "techniques/patch_interpolation.h"
#include "techniques/patch_occlusion.h"
#include "techniques/patch_tessellation.h"

namespace knurl {
namespace {

// Micro-triangles per front-end chunk: keeps a wave of chunks (8 per thread) within ~30 MB of
// binned triangles while giving each thread many chunks to balance.
constexpr size_t kMicroTrianglesPerChunk = 16384;
// Patches planned per TBB task: a plan costs well under a microsecond.
constexpr size_t kPatchesPlannedPerTask = 512;
constexpr size_t kVerticesProjectedPerTask = 4096;

// Lexicographic order of positions: both triangles sharing an edge (even across a UV seam, where
// the vertices are duplicated) walk it from the same end, so its points are computed identically.
bool PositionLess(const glm::vec3& a, const glm::vec3& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

glm::vec2 UvAt(const SurfaceVertices& vertices, uint32_t index) {
  const float* v = vertices.varyings.data() + static_cast<size_t>(index) * kSurfaceVaryingCount;
  return {v[kVaryingUv], v[kVaryingUv + 1]};
}

float MaxDisplacementOf(const DisplacementSettings& settings) {
  return std::max(std::fabs(settings.bias), std::fabs(settings.scale + settings.bias));
}

// The view-independent half of CulledAsBackFacing (defined beside it).
PatchCone ConeOf(const SurfaceVertices& vertices, const uint32_t (&c)[3], float max_displacement, float scale,
                 float height_slope);

}  // namespace

float HeightSlopeBound(const Texture& height) {
  float bound = 0.0f;
  for (const TextureLevel& level : height.levels) {
    const bool repeat = height.wrap == WrapMode::kRepeat;  // clamp and mirror add no step at the border
    int max_dx = 0, max_dy = 0;
    auto red = [&](int x, int y) {
      return static_cast<int>(level.texels[static_cast<size_t>(y) * level.width + x] & 0xFFu);
    };
    for (int y = 0; y < level.height; ++y) {
      for (int x = 0; x < level.width; ++x) {
        if (x + 1 < level.width || (repeat && level.width > 1)) {
          max_dx = std::max(max_dx, std::abs(red((x + 1) % level.width, y) - red(x, y)));
        }
        if (y + 1 < level.height || (repeat && level.height > 1)) {
          max_dy = std::max(max_dy, std::abs(red(x, (y + 1) % level.height) - red(x, y)));
        }
      }
    }
    const float sx = max_dx / 255.0f * level.width, sy = max_dy / 255.0f * level.height;
    bound = std::max(bound, std::sqrt(sx * sx + sy * sy));
  }
  return bound;
}

size_t PatternTriangleCount(const std::array<int, 3>& outer, int inner) {
  // Mirrors TessellateTriangle: stitching polylines of na and nb segments makes na + nb triangles.
  const bool all_outer_one = outer[0] == 1 && outer[1] == 1 && outer[2] == 1;
  const int n = std::max(inner, all_outer_one ? 1 : 2);
  if (n == 1) return 1;
  size_t count = 0;
  size_t previous = static_cast<size_t>(outer[0]) + outer[1] + outer[2];
  for (int k = 1;; ++k) {
    const int segments = n - 2 * k;
    if (segments < 0) return count + 1;            // odd n: the last ring is one triangle
    if (segments == 0) return count + previous;    // even n: a fan to the centre
    count += previous + 3 * static_cast<size_t>(segments);
    previous = 3 * static_cast<size_t>(segments);
  }
}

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
  if (!settings.patch_cones.empty() && settings.patch_cones.size() != triangles.size() / 3) {
    throw std::invalid_argument("displacement: patch cones do not match the triangle patches");
  }
  for (uint32_t i : triangles) {
    if (i >= vertices.positions.size()) throw std::invalid_argument("displacement: index out of range");
  }
  for (uint32_t i : quads) {
    if (i >= vertices.positions.size()) throw std::invalid_argument("displacement: index out of range");
  }
  max_displacement_ = MaxDisplacementOf(settings);
  const int level = settings.uniform ? settings.uniform_level : settings.max_level;
  const size_t per_patch = static_cast<size_t>(level) * level * 3 / 2 + 1;
  patches_per_chunk_ = std::max<size_t>(1, kMicroTrianglesPerChunk / (settings.uniform ? per_patch : 64));
  // The centre of projection E solves A E + b = 0 for the rows x, y, w of the view-projection
  // [A | b]. Then a triangle's clip-space orientation det[A(q0 - E), A(q1 - E), A(q2 - E)] is
  // -det(A) m . (E - q0), m its normal: for det(A) < 0 (every glm::perspective * glm::lookAt) the
  // rasterizer keeps exactly the triangles with m . (E - q0) > 0. Orthographic (det A = 0) and
  // mirrored views get no back-face culling here.
  const glm::mat3 a(glm::vec3(view_projection[0][0], view_projection[0][1], view_projection[0][3]),
                    glm::vec3(view_projection[1][0], view_projection[1][1], view_projection[1][3]),
                    glm::vec3(view_projection[2][0], view_projection[2][1], view_projection[2][3]));
  const glm::vec3 b(view_projection[3][0], view_projection[3][1], view_projection[3][3]);
  const float det = glm::determinant(a);
  if (det < 0.0f && std::isfinite(det)) {
    eye_ = -(glm::inverse(a) * b);
    eye_known_ = std::isfinite(eye_.x) && std::isfinite(eye_.y) && std::isfinite(eye_.z);
  }
  if (settings_.cull_back_faces && settings_.height_lod >= 0.0f && settings_.height_slope < 0.0f) {
    settings_.height_slope = HeightSlopeBound(height);
  }
  if (settings_.normals == DisplacementNormals::kSurface) ComputeUvGradients();
  if (settings_.occlusion_passes && eye_known_ && quads_.empty()) passes_ = kOcclusionPasses;
}

void DisplacedSurfaceSource::ComputeUvGradients() {
  // Per triangle, grad u and grad v are the in-plane vectors g with g . e1 = du1, g . e2 = du2:
  // g = a e1 + b e2 with the Gram matrix [e1.e1 e1.e2; e1.e2 e2.e2] (a, b) = (du1, du2). Per vertex,
  // the area-weighted mean over its triangles, projected into its tangent plane.
  const size_t count = vertices_.positions.size();
  grad_u_.assign(count, glm::vec3(0.0f));
  grad_v_.assign(count, glm::vec3(0.0f));
  std::vector<float> weight(count, 0.0f);
  auto add = [&](uint32_t i0, uint32_t i1, uint32_t i2) {
    const glm::vec3 e1 = vertices_.positions[i1] - vertices_.positions[i0];
    const glm::vec3 e2 = vertices_.positions[i2] - vertices_.positions[i0];
    const glm::vec2 d1 = UvOf(i1) - UvOf(i0), d2 = UvOf(i2) - UvOf(i0);
    const float g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2);
    const float det = g11 * g22 - g12 * g12;
    if (!(det > 1e-12f * g11 * g22) || !std::isfinite(det)) return;  // degenerate: contributes nothing
    const float area = 0.5f * std::sqrt(det);
    auto gradient = [&](float x1, float x2) {
      const float a = (g22 * x1 - g12 * x2) / det, b = (g11 * x2 - g12 * x1) / det;
      return a * e1 + b * e2;
    };
    const glm::vec3 gu = gradient(d1.x, d2.x), gv = gradient(d1.y, d2.y);
    for (uint32_t i : {i0, i1, i2}) grad_u_[i] += area * gu, grad_v_[i] += area * gv, weight[i] += area;
  };
  for (size_t t = 0; t + 2 < triangles_.size(); t += 3) add(triangles_[t], triangles_[t + 1], triangles_[t + 2]);
  for (size_t q = 0; q + 3 < quads_.size(); q += 4) {
    add(quads_[q], quads_[q + 1], quads_[q + 2]);
    add(quads_[q], quads_[q + 2], quads_[q + 3]);
  }
  for (size_t i = 0; i < count; ++i) {
    if (weight[i] <= 0.0f) continue;
    const float* v = vertices_.varyings.data() + i * kSurfaceVaryingCount;
    glm::vec3 n(v[kVaryingNormal], v[kVaryingNormal + 1], v[kVaryingNormal + 2]);
    const float len = glm::length(n);
    n = len > 0.0f ? n / len : glm::vec3(0.0f);
    grad_u_[i] /= weight[i], grad_v_[i] /= weight[i];
    grad_u_[i] -= n * glm::dot(n, grad_u_[i]);
    grad_v_[i] -= n * glm::dot(n, grad_v_[i]);
  }
}

void DisplacedSurfaceSource::Prepare() {
  if (planned_) {
    if (pass_depth_) CullHiddenPatches(*pass_depth_);
    pass_depth_ = nullptr;
    return;
  }
  planned_ = true;
  const size_t triangle_patches = triangles_.size() / 3;
  plans_.resize(PatchCount());
  if (!settings_.uniform) ProjectCorners();
  // Plans are independent of each other: planned in parallel (serial, planning was 2 % of
  // bench-sphere D's frame at 2 threads, all of it on one thread), counted after.
  ParallelForRanges(tbb::blocked_range<size_t>(0, plans_.size(), kPatchesPlannedPerTask),
                    [&](const tbb::blocked_range<size_t>& range) {
                      for (size_t patch = range.begin(); patch != range.end(); ++patch) {
                        plans_[patch] = patch < triangle_patches ? PlanTriangle(patch)
                                                                 : PlanQuad(patch - triangle_patches);
                      }
                    });
  micro_triangles_ = frustum_culled_ = back_face_culled_ = 0;
  for (size_t patch = 0; patch < plans_.size(); ++patch) {
    const PatchPlan& plan = plans_[patch];
    frustum_culled_ += plan.cull == Cull::kFrustum;
    back_face_culled_ += plan.cull == Cull::kBackFace;
    if (plan.cull != Cull::kKept) continue;
    micro_triangles_ += patch < triangle_patches
                            ? PatternTriangleCount({plan.outer[0], plan.outer[1], plan.outer[2]}, plan.inner)
                            : 2 * static_cast<size_t>(plan.inner) * plan.inner;
    if (micro_triangles_ > settings_.max_micro_triangles) {
      throw std::runtime_error("displacement: this view dices into more than " +
                               std::to_string(settings_.max_micro_triangles) +
                               " micro-triangles in one draw (the cap, --max-micro-triangles); use a coarser "
                               "--dice-rate or a smaller image");
    }
  }
  if (passes_ > 1) SplitPasses();
}

// Each pass should hold what hides the later ones: first the near half of what faces the eye (a
// terrain's near hills), then the rest of it (its far hills, the far side of what the first pass
// has drawn of a closed surface), then what faces away (a closed surface's far side). "Faces": the
// flat triangle; "near": its centre at most the median distance of those in view (those the
// frustum and back-face culls left) away.
void DisplacedSurfaceSource::SplitPasses() {
  std::vector<float> distance(plans_.size(), 0.0f);
  std::vector<uint8_t> faces_eye(plans_.size(), 0);
  std::vector<float> facing;
  for (size_t patch = 0; patch < plans_.size(); ++patch) {
    if (plans_[patch].cull == Cull::kFrustum || plans_[patch].cull == Cull::kBackFace) continue;
    const glm::vec3 p0 = vertices_.positions[triangles_[3 * patch]];
    const glm::vec3 p1 = vertices_.positions[triangles_[3 * patch + 1]];
    const glm::vec3 p2 = vertices_.positions[triangles_[3 * patch + 2]];
    faces_eye[patch] = glm::dot(glm::cross(p1 - p0, p2 - p0), eye_ - p0) > 0.0f;
    distance[patch] = glm::length((p0 + p1 + p2) / 3.0f - eye_);
    if (faces_eye[patch]) facing.push_back(distance[patch]);
  }
  float median = INFINITY;
  if (!facing.empty()) {
    const auto middle = facing.begin() + facing.size() / 2;
    std::nth_element(facing.begin(), middle, facing.end());
    median = *middle;
  }
  pass_patches_.fill(0);
  for (size_t patch = 0; patch < plans_.size(); ++patch) {
    plans_[patch].pass = !faces_eye[patch] ? 2 : distance[patch] <= median ? 0 : 1;
    pass_patches_[plans_[patch].pass] += plans_[patch].cull == Cull::kKept;
  }
}

// After the passes before, the depth buffer holds, at every pixel, a depth no later fragment passes
// GL_LESS at unless it is nearer (depth only decreases; every draw of the sequence tests and writes
// it). A patch whose prism (BoundOf: it holds every micro-vertex, so every micro-triangle, and its
// nearest window depth is at a corner of it, z / w being linear-fractional) lies behind the
// farthest depth of every block its pixels touch, by more than the rasterizer's rounding, draws
// nothing, whatever the surface's shape.
void DisplacedSurfaceSource::BeginPass(int pass, const OccluderDepth& depth) {
  emitted_pass_ = pass;
  const bool fits = depth.Width() == static_cast<int>(viewport_.x) && depth.Height() == static_cast<int>(viewport_.y);
  pass_depth_ = pass > 0 && pass < passes_ && fits ? &depth : nullptr;
}

void DisplacedSurfaceSource::CullHiddenPatches(const OccluderDepth& depth) {
  const int pass = emitted_pass_;
  std::vector<uint8_t> hidden(plans_.size(), 0);
  ParallelForRanges(tbb::blocked_range<size_t>(0, plans_.size(), kPatchesPlannedPerTask),
                    [&](const tbb::blocked_range<size_t>& range) {
                      for (size_t patch = range.begin(); patch != range.end(); ++patch) {
                        if (plans_[patch].cull != Cull::kKept || plans_[patch].pass != pass) continue;
                        const uint32_t c[3] = {triangles_[3 * patch], triangles_[3 * patch + 1],
                                               triangles_[3 * patch + 2]};
                        hidden[patch] = HiddenBehind(c, BoundOf(c), depth);
                      }
                    });
  for (size_t patch = 0; patch < plans_.size(); ++patch) {
    if (!hidden[patch]) continue;
    PatchPlan& plan = plans_[patch];
    plan.cull = Cull::kOccluded;
    ++occluded_;
    micro_triangles_ -= PatternTriangleCount({plan.outer[0], plan.outer[1], plan.outer[2]}, plan.inner);
  }
}

DisplacedSurfaceSource::PatchPlan DisplacedSurfaceSource::PlanTriangle(size_t patch) const {
  const uint32_t c[3] = {triangles_[3 * patch], triangles_[3 * patch + 1], triangles_[3 * patch + 2]};
  const std::array<int, 3> outer = {EdgeLevel(c[0], c[1]), EdgeLevel(c[1], c[2]), EdgeLevel(c[2], c[0])};
  const int inner = InnerLevel(c, outer);
  PatchPlan plan{{static_cast<uint8_t>(outer[0]), static_cast<uint8_t>(outer[1]), static_cast<uint8_t>(outer[2])},
                 static_cast<uint8_t>(inner), Cull::kKept};
  const PatchBound bound = BoundOf(c);
  if (CulledByFrustum(c, bound)) {
    plan.cull = Cull::kFrustum;
  } else if (settings_.cull_back_faces &&
             CulledAsBackFacing(c,
                                settings_.patch_cones.empty()
                                    ? ConeOf(vertices_, c, max_displacement_, settings_.scale, settings_.height_slope)
                                    : settings_.patch_cones[patch],
                                outer, inner)) {
    plan.cull = Cull::kBackFace;
  }
  return plan;
}

DisplacedSurfaceSource::PatchPlan DisplacedSurfaceSource::PlanQuad(size_t patch) const {
  const uint32_t c[4] = {quads_[4 * patch], quads_[4 * patch + 1], quads_[4 * patch + 2], quads_[4 * patch + 3]};
  const int level =
      std::max({EdgeLevel(c[0], c[1]), EdgeLevel(c[1], c[2]), EdgeLevel(c[2], c[3]), EdgeLevel(c[3], c[0])});
  PatchPlan plan{{static_cast<uint8_t>(level), 0, 0}, static_cast<uint8_t>(level), Cull::kKept};
  if (CulledByFrustum(c, BoundOf(c))) plan.cull = Cull::kFrustum;
  return plan;
}

size_t DisplacedSurfaceSource::ChunkCount() const {
  return (PatchCount() + patches_per_chunk_ - 1) / patches_per_chunk_;
}

// Each vertex is a corner of about six patches, whose edge and inner levels read it nine times:
// projected once per frame instead (the projections were 2 % of bench-sphere's adaptive frame).
void DisplacedSurfaceSource::ProjectCorners() {
  pixel_positions_.resize(vertices_.positions.size());
  ParallelForRanges(tbb::blocked_range<size_t>(0, pixel_positions_.size(), kVerticesProjectedPerTask),
                    [&](const tbb::blocked_range<size_t>& range) {
                      for (size_t i = range.begin(); i != range.end(); ++i) {
                        const glm::vec4 clip = view_projection_ * glm::vec4(vertices_.positions[i], 1.0f);
                        const glm::vec2 pixels = glm::vec2(clip) / clip.w * 0.5f * viewport_;
                        const bool valid = clip.w > 1e-4f && std::isfinite(pixels.x) && std::isfinite(pixels.y);
                        pixel_positions_[i] = valid ? pixels : glm::vec2(NAN);  // invalid: at or behind the eye plane
                      }
                    });
}

bool DisplacedSurfaceSource::PixelPosition(uint32_t index, glm::vec2& pixels) const {
  pixels = pixel_positions_[index];
  return !std::isnan(pixels.x);
}

int DisplacedSurfaceSource::EdgeLevel(uint32_t a, uint32_t b) const {
  if (settings_.uniform) return settings_.uniform_level;
  // Depends on the edge's endpoints alone (order-free), so both neighbours pick the same level.
  glm::vec2 sa, sb;
  if (!PixelPosition(a, sa) || !PixelPosition(b, sb)) return settings_.max_level;  // crosses the eye plane: finest
  const float pixels = glm::length(sa - sb);
  if (!std::isfinite(pixels)) return settings_.max_level;
  return std::clamp(static_cast<int>(std::ceil(pixels / settings_.dice_rate)), 1, settings_.max_level);
}

int DisplacedSurfaceSource::InnerLevel(const uint32_t (&corners)[3], const std::array<int, 3>& outer) const {
  const int longest_edge = std::max({outer[0], outer[1], outer[2]});
  if (settings_.uniform) return longest_edge;
  // GL's pattern at inner level n has 1.5 n^2 triangles: n = sqrt(4 A / 3) / rate makes them
  // average rate^2 / 2 px^2 over the patch's projected area A, a rate x rate pixel square per two.
  // The longest edge's level instead (what neighbours need only on the edges) packs a patch with
  // 14 px legs, 20 segments on its diagonal, three times as densely: bench-sphere at 1 px diced
  // 4.6 million micro-triangles for 0.26 million covered pixels.
  glm::vec2 p[3];
  for (int i = 0; i < 3; ++i) {
    if (!PixelPosition(corners[i], p[i])) return longest_edge;
  }
  const glm::vec2 e1 = p[1] - p[0], e2 = p[2] - p[0];
  const float area = 0.5f * std::fabs(e1.x * e2.y - e1.y * e2.x);
  const float level = std::ceil(std::sqrt(area * (4.0f / 3.0f)) / settings_.dice_rate);
  if (!(level < static_cast<float>(longest_edge))) return longest_edge;
  return std::max(1, static_cast<int>(level));
}

// A displaced point is p + h normalize(sum w_i n_i) = sum w_i (p_i + (h / L) n_i) with
// L = |sum w_i n_i| >= sqrt(c), c the smallest pairwise dot of the (unit) corner normals, so it lies
// in the hull of p_i + t n_i for |t| <= d / sqrt(c), d the largest |displacement|.
DisplacedSurfaceSource::PatchBound DisplacedSurfaceSource::BoundOf(std::span<const uint32_t> corners) const {
  PatchBound bound;
  for (size_t i = 0; i < corners.size(); ++i) {
    const float* v = vertices_.varyings.data() + static_cast<size_t>(corners[i]) * kSurfaceVaryingCount;
    bound.normals[i] = glm::vec3(v[kVaryingNormal], v[kVaryingNormal + 1], v[kVaryingNormal + 2]);
  }
  float min_dot = 1.0f;
  for (size_t i = 0; i < corners.size(); ++i) {
    for (size_t j = i + 1; j < corners.size(); ++j) {
      min_dot = std::min(min_dot, glm::dot(bound.normals[i], bound.normals[j]));
    }
  }
  bound.valid = min_dot > 1e-4f;
  if (bound.valid) bound.reach = max_displacement_ / std::sqrt(min_dot);
  return bound;
}

bool DisplacedSurfaceSource::CulledByFrustum(std::span<const uint32_t> corners, const PatchBound& bound) const {
  // If all the hull's points (BoundOf) are outside one clip plane, no displaced point of the patch
  // can be visible.
  if (!bound.valid) return false;  // keep the patch
  const float reach = bound.reach;
  uint32_t outside_all = 0x3F;
  for (size_t i = 0; i < corners.size(); ++i) {
    const glm::vec3 p = vertices_.positions[corners[i]];
    for (float s : {-reach, reach}) {
      const glm::vec4 c = view_projection_ * glm::vec4(p + bound.normals[i] * s, 1.0f);
      uint32_t outside = 0;
      outside |= (c.x < -c.w) << 0 | (c.x > c.w) << 1 | (c.y < -c.w) << 2 | (c.y > c.w) << 3;
      outside |= (c.z < -c.w) << 4 | (c.z > c.w) << 5;
      outside_all &= outside;
    }
  }
  return outside_all != 0;
}

// The prism's projection (all its points are beyond the eye plane, so it is the hull of its corners'
// projections) bounds the pixels its micro-triangles may cover.
bool DisplacedSurfaceSource::HiddenBehind(const uint32_t (&c)[3], const PatchBound& bound,
                                          const OccluderDepth& depth) const {
  if (!bound.valid) return false;
  float x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY, nearest = INFINITY;
  for (int i = 0; i < 3; ++i) {
    for (float t : {0.0f, bound.reach}) {
      const glm::vec4 clip = view_projection_ * glm::vec4(vertices_.positions[c[i]] + bound.normals[i] * t, 1.0f);
      if (!(clip.w > 0.0f)) return false;
      // The rasterizer's viewport transform (triangle_setup.cpp): rows grow downwards.
      const float x = (clip.x / clip.w * 0.5f + 0.5f) * viewport_.x, y = (0.5f - clip.y / clip.w * 0.5f) * viewport_.y;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      nearest = std::min(nearest, clip.z / clip.w * 0.5f + 0.5f);
    }
  }
  return depth.Hides(x0, y0, x1, y1, nearest);
}

namespace {

// Interpolated varyings of a micro-vertex (and, for surface normals, of the uv gradients); the
// displacement itself is DisplaceAlongNormals's.
struct MicroVertexBuilder {
  const SurfaceVertices& vertices;
  const std::vector<glm::vec3>& grad_u;  // empty: no surface normals
  const std::vector<glm::vec3>& grad_v;

  const float* Varyings(uint32_t index) const {
    return vertices.varyings.data() + static_cast<size_t>(index) * kSurfaceVaryingCount;
  }
  // The same weights, in the same order, for varyings and gradients: shared points get equal bits.
  // The corners' rows are looked up once and the sums kept in a local array: as far as GCC knew,
  // each store to `out` could change the vertices' storage, so it reloaded the rows at every
  // varying and kept the loop scalar (half of DiceTriangle's samples on bench-sphere's adaptive
  // frame, perf).
  template <int kCount>
  void Blend(const uint32_t (&corners)[kCount], const float (&weights)[kCount], ClipVertex& out, glm::vec3& gu,
             glm::vec3& gv) const {
    const float* rows[kCount];
    for (int c = 0; c < kCount; ++c) rows[c] = Varyings(corners[c]);
    float sums[kSurfaceVaryingCount];
    for (int k = 0; k < kSurfaceVaryingCount; ++k) {
      float sum = 0.0f;
      for (int c = 0; c < kCount; ++c) sum += rows[c][k] * weights[c];
      sums[k] = sum;
    }
    std::copy(sums, sums + kSurfaceVaryingCount, out.varyings.begin());
    if (grad_u.empty()) return;
    gu = gv = glm::vec3(0.0f);
    for (int c = 0; c < kCount; ++c) gu += grad_u[corners[c]] * weights[c], gv += grad_v[corners[c]] * weights[c];
  }
  static glm::vec3 UnitNormal(const ClipVertex& v) {
    const glm::vec3 n(v.varyings[kVaryingNormal], v.varyings[kVaryingNormal + 1], v.varyings[kVaryingNormal + 2]);
    const float len = glm::length(n);
    return len > 0.0f ? n / len : glm::vec3(0.0f);
  }
  static void SetNormal(const glm::vec3& n, ClipVertex& v) {
    v.varyings[kVaryingNormal] = n.x, v.varyings[kVaryingNormal + 1] = n.y, v.varyings[kVaryingNormal + 2] = n.z;
  }
};

// Shape factor of a triangle pattern laid on the equilateral reference triangle: the largest,
// over its micro-triangles, of 2 / sin(theta), theta the micro-triangle's angle whose sine is
// largest. It bounds the gradient of a linear interpolant of an L-Lipschitz function: with edges
// e1, e2 from that vertex and their dual basis e1*, e2* (|ei*| = 1 / (|ei| sin theta)),
// g = (f1 - f0) e1* + (f2 - f0) e2*, so |g| <= L (|e1||e1*| + |e2||e2*|) = 2 L / sin(theta).
float ShapeFactorOf(const PatchTessellation& pattern) {
  const glm::vec2 r1(1.0f, 0.0f), r2(0.5f, 0.8660254f);  // reference corner 0 at the origin
  auto at = [&](uint32_t i) { return pattern.points[i].barycentric.y * r1 + pattern.points[i].barycentric.z * r2; };
  float factor = 0.0f;
  for (size_t t = 0; t < pattern.triangles.size(); t += 3) {
    const glm::vec2 p[3] = {at(pattern.triangles[t]), at(pattern.triangles[t + 1]), at(pattern.triangles[t + 2])};
    float best_sin = 0.0f;
    for (int v = 0; v < 3; ++v) {
      const glm::vec2 e1 = p[(v + 1) % 3] - p[v], e2 = p[(v + 2) % 3] - p[v];
      best_sin = std::max(best_sin, std::fabs(e1.x * e2.y - e1.y * e2.x) / (glm::length(e1) * glm::length(e2)));
    }
    factor = std::max(factor, 2.0f / best_sin);
  }
  return factor;
}

// A tessellation pattern and what dicing reads of its points: each one's LOD group (corners 0,
// edge e 1 + e, interior 4: MicroVertexHeights) and which are on the patch's boundary (corners and
// edges, computed from the corners' own data) or inside it (interpolated in SIMD); for a triangle
// pattern its shape factor, which back-face culling reads.
struct DicePattern {
  PatchTessellation tessellation;
  std::vector<uint8_t> group;
  std::vector<uint32_t> boundary, interior;
  float shape_factor = 0.0f;
};

// Tessellation patterns by levels, per thread. Uniform dicing uses one; adaptive dicing thousands
// (neighbouring patches share edge levels), each built once instead of for every patch.
// Bounded: past kMaxIndices triangle indices held, the cache starts again.
class PatternCache {
 public:
  const DicePattern& Triangle(const std::array<int, 3>& outer, int inner) {
    return Find(Key(false, outer, inner), [&](DicePattern& p) {
      TessellateTriangle(outer, inner, p.tessellation);
      p.shape_factor = ShapeFactorOf(p.tessellation);
    });
  }
  const DicePattern& Quad(int level) {
    return Find(Key(true, {level, level, level}, level), [&](DicePattern& p) { TessellateQuad(level, p.tessellation); });
  }

 private:
  static constexpr size_t kMaxIndices = size_t{1} << 22;  // 16 MB of indices
  static uint64_t Key(bool quad, const std::array<int, 3>& outer, int inner) {
    const auto level = [](int l) { return static_cast<uint64_t>(static_cast<uint16_t>(l)); };
    return uint64_t{quad} << 63 | level(outer[0]) | level(outer[1]) << 16 | level(outer[2]) << 32 | level(inner) << 48;
  }
  template <class Build>
  const DicePattern& Find(uint64_t key, Build&& build) {
    if (last_ != nullptr && key == last_key_) return *last_;
    auto found = patterns_.find(key);
    if (found == patterns_.end()) {
      if (indices_ > kMaxIndices) patterns_.clear(), indices_ = 0;
      found = patterns_.try_emplace(key).first;
      DicePattern& pattern = found->second;
      build(pattern);
      for (size_t i = 0; i < pattern.tessellation.points.size(); ++i) {
        const PatchPoint& p = pattern.tessellation.points[i];
        pattern.group.push_back(static_cast<uint8_t>(p.corner >= 0 ? 0 : p.edge >= 0 ? 1 + p.edge : 4));
        (p.corner >= 0 || p.edge >= 0 ? pattern.boundary : pattern.interior).push_back(static_cast<uint32_t>(i));
      }
      indices_ += pattern.tessellation.triangles.size();
    }
    last_key_ = key, last_ = &found->second;
    return *last_;
  }
  std::unordered_map<uint64_t, DicePattern> patterns_;
  size_t indices_ = 0;
  uint64_t last_key_ = 0;
  const DicePattern* last_ = nullptr;
};
thread_local PatternCache tls_patterns;
thread_local std::vector<ClipVertex> tls_vertices;
thread_local std::vector<uint32_t> tls_triangles;

// Condition number of the in-plane affine map from the equilateral reference triangle (unit sides)
// to triangle p0 p1 p2 (the ratio of its singular values); infinite when degenerate.
float ReferenceMapCondition(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2) {
  const glm::vec3 e1 = p1 - p0, e2 = p2 - p0;
  const float l1 = glm::length(e1);
  if (!(l1 > 0.0f)) return INFINITY;
  const glm::vec3 x = e1 / l1;
  const glm::vec3 y = glm::normalize(glm::cross(glm::cross(e1, e2), e1));
  // Columns: images of the reference edges (1, 0) and (1/2, sqrt 3 / 2); M = W R^-1.
  const glm::mat2 w(glm::vec2(l1, 0.0f), glm::vec2(glm::dot(e2, x), glm::dot(e2, y)));
  const glm::mat2 r(glm::vec2(1.0f, 0.0f), glm::vec2(0.5f, 0.8660254f));
  const glm::mat2 m = w * glm::inverse(r);
  const float frob2 = glm::dot(m[0], m[0]) + glm::dot(m[1], m[1]);
  const float det = std::fabs(glm::determinant(m));
  const float root = std::sqrt(std::max(frob2 * frob2 - 4.0f * det * det, 0.0f));
  const float smax2 = 0.5f * (frob2 + root), smin2 = 0.5f * (frob2 - root);
  if (!(smin2 > 0.0f) || !std::isfinite(smax2)) return INFINITY;
  return std::sqrt(smax2 / smin2);
}

}  // namespace

void DisplacedSurfaceSource::EmitChunk(size_t chunk, Binner& sink) const {
  const size_t end = std::min(PatchCount(), (chunk + 1) * patches_per_chunk_);
  for (size_t patch = chunk * patches_per_chunk_; patch < end; ++patch) {
    if (plans_[patch].cull != Cull::kKept || plans_[patch].pass != emitted_pass_) continue;
    // Diced before the vertices' span is taken: dicing resizes them.
    const std::span<const uint32_t> triangles = DicePatch(patch, tls_vertices, tls_triangles);
    sink.AddIndexed(tls_vertices, triangles);
  }
}

std::span<const uint32_t> DisplacedSurfaceSource::DicePatch(size_t patch, std::vector<ClipVertex>& vertices,
                                                            std::vector<uint32_t>& scratch) const {
  const size_t triangle_patches = triangles_.size() / 3;
  if (patch < triangle_patches) return DiceTriangle(patch, vertices, scratch);
  return DiceQuad(patch - triangle_patches, vertices, scratch);
}

// Back-face culling before dicing. The rasterizer drops a micro-triangle iff the eye E is behind
// its plane, m . (E - q) <= 0 (normal m, q any point of it; the constructor derives E and this
// convention from the view-projection). Skipping the patch is sound iff that holds for every
// micro-triangle it would produce, so we bound the cone of micro-normals about the face normal n.
// A micro-vertex is q = s + lambda x: s on the flat patch, x = sum b_i nu_i the blended corner
// normal (affine in s, x_b - x_a = X e for e = s_b - s_a), lambda = o / |x|, o = h scale + bias.
//  * o is L-Lipschitz over the plane, L = |scale| S |J| (S = HeightSlopeBound, J the uv Jacobian),
//    only with one fixed height mip: adaptive dicing samples neighbouring points on different mips,
//    whose difference no slope bounds, so it gets no back-face culling.
//  * From a micro-triangle's vertex a, each edge is E = T e + delta + eta n with T = I + lambda_a P X
//    (P projects on the plane; T is one in-plane linear map for both edges, so it only distorts the
//    flat micro-triangle, |lambda| <= D / x_min, D = max |o|, x_min = min nu_i . n <= |x|),
//    delta = (lambda_b - lambda_a) P x_b with |delta| <= Lambda sigma |e| (Lambda = Lip(lambda),
//    sigma = max |P nu_i|), and eta = lambda_a n.X e + (lambda_b - lambda_a) n.x_b, |eta| <= H |e|.
//  * Lambda <= L / x_min + D Lip|x| / x_min^2, Lip|x| <= |n^T X| + mu |X| (mu = max |nu_i - n|).
//  * Without delta the micro-triangle is a graph of heights eta over the distorted flat one T(flat):
//    its normal is det(T) 2A (n - g), A > 0 the flat area (the pattern keeps the patch's winding),
//    |g| <= H |T^-1| F (the dual edges of T(flat) are T^-T those of the flat one; F =
//    ShapeFactorOf(pattern) * ReferenceMapCondition bounds sum |e_k| |e_k*| = 2 / sin(theta) there).
//    delta adds at most 2A (F / 2) rho, rho = 2 Lambda sigma (|T| + H) + (Lambda sigma)^2 (with
//    |e_b| |e_c| = 2A / sin(theta) <= A F). So with d = det T's lower bound,
//    tan(tau) = (d |g| + (F / 2) rho) / (d - (F / 2) rho) bounds the micro-normals' angle from n.
//  * Every micro-vertex lies in the hull of p_i +- nu_i D / sqrt(min nu_i . nu_j) (CulledByFrustum).
//    If E - v makes an angle >= 90 + tau + margin with n for each hull vertex v — a convex cone
//    condition, so it then holds for every point of the hull — each micro-normal is more than
//    90 + margin degrees from every E - q: all micro-triangles face away.
// The margin keeps nearly edge-on micro-triangles away from the orientation flip that snapping to
// 1/256 px could cause. The bound is loose where tightness would need dicing: a height field whose
// slopes reach 1 (45 degree micro-facets) leaves only patches seen nearly from behind.
namespace {

PatchCone ConeOf(const SurfaceVertices& vertices, const uint32_t (&c)[3], float max_displacement, float scale,
                 float height_slope) {
  PatchCone cone;
  const glm::vec3 p[3] = {vertices.positions[c[0]], vertices.positions[c[1]], vertices.positions[c[2]]};
  const glm::vec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
  const glm::vec3 cross = glm::cross(e1, e2);
  const float area2 = glm::length(cross);
  if (!(area2 > 0.0f) || !std::isfinite(area2)) return cone;
  const glm::vec3 n = cross / area2;
  glm::vec3 nu[3];
  float mu = 0.0f, sigma = 0.0f, x_min = 1.0f, min_pair = 1.0f;
  for (int i = 0; i < 3; ++i) {
    const float* v = vertices.varyings.data() + static_cast<size_t>(c[i]) * kSurfaceVaryingCount;
    nu[i] = glm::vec3(v[kVaryingNormal], v[kVaryingNormal + 1], v[kVaryingNormal + 2]);
    const float len = glm::length(nu[i]);
    if (!(len > 0.0f)) return cone;
    nu[i] /= len;
    mu = std::max(mu, glm::length(nu[i] - n));
    sigma = std::max(sigma, glm::length(nu[i] - n * glm::dot(n, nu[i])));
    x_min = std::min(x_min, glm::dot(nu[i], n));
  }
  for (int i = 0; i < 3; ++i) min_pair = std::min(min_pair, glm::dot(nu[i], nu[(i + 1) % 3]));
  if (!(x_min > 0.0f) || !(min_pair > 1e-4f)) return cone;
  // In-plane gradients by the Gram matrix: grad b1, grad b2 (duals of e1, e2), grad u, grad v.
  const float g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2);
  const float gram = g11 * g22 - g12 * g12;
  if (!(gram > 0.0f)) return cone;
  auto gradient = [&](float x1, float x2) { return ((g22 * x1 - g12 * x2) * e1 + (g11 * x2 - g12 * x1) * e2) / gram; };
  const glm::vec3 grad_b1 = gradient(1.0f, 0.0f), grad_b2 = gradient(0.0f, 1.0f);
  const glm::vec2 d1 = UvAt(vertices, c[1]) - UvAt(vertices, c[0]), d2 = UvAt(vertices, c[2]) - UvAt(vertices, c[0]);
  const glm::vec3 grad_u = gradient(d1.x, d2.x), grad_v = gradient(d1.y, d2.y);
  const float l = std::fabs(scale) * height_slope * std::sqrt(glm::dot(grad_u, grad_u) + glm::dot(grad_v, grad_v));
  // X = (nu1 - nu0) grad_b1^T + (nu2 - nu0) grad_b2^T; its normal row and (bounds of) its norms.
  const glm::vec3 dn1 = nu[1] - nu[0], dn2 = nu[2] - nu[0];
  const float lb1 = glm::length(grad_b1), lb2 = glm::length(grad_b2);
  const float x_normal_row = glm::length(glm::dot(n, dn1) * grad_b1 + glm::dot(n, dn2) * grad_b2);
  const float x_norm = glm::length(dn1) * lb1 + glm::length(dn2) * lb2;
  const float x_plane_norm =
      glm::length(dn1 - n * glm::dot(n, dn1)) * lb1 + glm::length(dn2 - n * glm::dot(n, dn2)) * lb2;
  const float d = max_displacement;
  const float lambda_max = d / x_min;
  const float lambda_lip = l / x_min + d * (x_normal_row + mu * x_norm) / (x_min * x_min);
  const float h = lambda_max * x_normal_row + lambda_lip;
  const float stretch = lambda_max * x_plane_norm;  // |T - I|
  if (!(stretch < 0.5f)) return cone;
  const float t_norm = 1.0f + stretch;
  const float ls = lambda_lip * sigma;
  cone.normal = n;
  for (int i = 0; i < 3; ++i) cone.corner_normals[i] = nu[i];
  cone.bend = h;
  cone.inverse_stretch = 1.0f / (1.0f - stretch);
  cone.det_min = (1.0f - stretch) * (1.0f - stretch);
  cone.spread = 2.0f * ls * (t_norm + h) + ls * ls;
  cone.reference_condition = ReferenceMapCondition(p[0], p[1], p[2]);
  cone.reach = d / std::sqrt(min_pair);
  cone.usable = true;
  return cone;
}

}  // namespace

std::vector<PatchCone> PatchCones(const SurfaceVertices& vertices, std::span<const uint32_t> triangles,
                                  const DisplacementSettings& settings) {
  std::vector<PatchCone> cones(triangles.size() / 3);
  const float max_displacement = MaxDisplacementOf(settings);
  ParallelForRanges(tbb::blocked_range<size_t>(0, cones.size(), kPatchesPlannedPerTask),
                    [&](const tbb::blocked_range<size_t>& range) {
                      for (size_t patch = range.begin(); patch != range.end(); ++patch) {
                        const uint32_t c[3] = {triangles[3 * patch], triangles[3 * patch + 1], triangles[3 * patch + 2]};
                        cones[patch] = ConeOf(vertices, c, max_displacement, settings.scale, settings.height_slope);
                      }
                    });
  return cones;
}

bool DisplacedSurfaceSource::CulledAsBackFacing(const uint32_t (&c)[3], const PatchCone& cone,
                                                const std::array<int, 3>& outer, int inner) const {
  // sin(2 degrees): a 1 px micro-triangle then keeps a projected area of ~0.017 px^2, above the
  // ~0.007 px^2 its three vertices can move by when snapped to 1/256 px.
  constexpr float kMarginRadians = 0.035f;
  if (!eye_known_ || settings_.height_lod < 0.0f || !cone.usable) return false;
  const glm::vec3 p[3] = {vertices_.positions[c[0]], vertices_.positions[c[1]], vertices_.positions[c[2]]};
  const glm::vec3& n = cone.normal;
  for (const glm::vec3& corner : p) {
    if (glm::dot(n, eye_ - corner) >= 0.0f) return false;  // the flat patch itself faces the eye somewhere
  }
  const float f = tls_patterns.Triangle(outer, inner).shape_factor * cone.reference_condition;
  const float g = cone.bend * cone.inverse_stretch * f;
  const float perturbation = 0.5f * f * cone.spread;
  const float det_min = cone.det_min;
  if (!(perturbation < det_min)) return false;
  const float tau = std::atan((det_min * g + perturbation) / (det_min - perturbation));
  if (!(tau + kMarginRadians < 1.5707963f)) return false;
  const float sin_limit = std::sin(tau + kMarginRadians);
  for (int i = 0; i < 3; ++i) {
    for (float side : {-cone.reach, cone.reach}) {
      const glm::vec3 to_eye = eye_ - (p[i] + cone.corner_normals[i] * side);
      if (!(glm::dot(n, to_eye) <= -sin_limit * glm::length(to_eye))) return false;
    }
  }
  return true;
}

glm::vec3 DisplacedSurfaceSource::SurfaceNormal(const glm::vec3& normal, const glm::vec3& grad_u,
                                                const glm::vec3& grad_v, float h_u, float h_v) const {
  // P' = P + o N with o = h scale + bias: to first order the displaced surface is the graph of o
  // over the tangent plane, whose normal is N - grad o, grad o = scale (h_u grad u + h_v grad v).
  // Dropped: o dN, which only divides the tilt by 1 + o * curvature (under 7% on bench-sphere).
  const glm::vec3 m = normal - settings_.scale * (h_u * grad_u + h_v * grad_v);
  const float len = glm::length(m);
  return len > 0.0f && std::isfinite(len) ? m / len : normal;
}

std::span<const uint32_t> DisplacedSurfaceSource::DiceTriangle(size_t patch, std::vector<ClipVertex>& vertices,
                                                               std::vector<uint32_t>&) const {
  const uint32_t c[3] = {triangles_[3 * patch], triangles_[3 * patch + 1], triangles_[3 * patch + 2]};
  const PatchPlan& plan = plans_[patch];
  const std::array<int, 3> outer = {plan.outer[0], plan.outer[1], plan.outer[2]};
  const int inner = plan.inner;
  const DicePattern& pattern = tls_patterns.Triangle(outer, inner);
  const std::vector<PatchPoint>& points = pattern.tessellation.points;
  const bool surface_normals = settings_.normals == DisplacementNormals::kSurface;
  const MicroVertexBuilder builder{vertices_, grad_u_, grad_v_};
  // Each LOD group's micro-edge mip, the level whose texel matches its micro-edge. Every shared
  // point must be displaced (and for surface normals differentiated) the same from both sides, so
  // it comes from what the neighbours share: an edge's own uv length and level for its points,
  // the patch's longest micro-edge for interior points; corners, whose patches share nothing else,
  // take the fixed mip, or level 0. Heights are sampled on the fixed mip, or prefiltered on these.
  const bool fixed_lod = settings_.height_lod >= 0.0f;
  const glm::vec2 uvs[3] = {UvOf(c[0]), UvOf(c[1]), UvOf(c[2])};
  float edge_lod[3], longest = 0.0f;
  for (int e = 0; e < 3; ++e) {
    const float uv_step = glm::length(uvs[e] - uvs[(e + 1) % 3]) / outer[e];
    edge_lod[e] = MicroEdgeLod(uv_step);
    longest = std::max(longest, glm::length(uvs[e] - uvs[(e + 1) % 3]));
  }
  const size_t count = points.size();
  vertices.resize(count);
  MicroVertexHeights& heights = ThreadHeights();
  heights.Resize(count);
  heights.group = pattern.group;
  const float corner_lod = fixed_lod ? settings_.height_lod : 0.0f;
  heights.group_step_lod = {corner_lod, edge_lod[0], edge_lod[1], edge_lod[2], MicroEdgeLod(longest / inner)};
  heights.group_lod = heights.group_step_lod;
  if (fixed_lod) heights.group_lod.fill(settings_.height_lod);
  // Shared edges are computed from their canonical end, so both neighbours get the same bits. The
  // parameter is counted from that end in integers: 1 - i/n rounds differently from (n - i)/n.
  uint32_t edge_ends[3][2];
  bool from_second[3];
  for (int e = 0; e < 3; ++e) {
    edge_ends[e][0] = c[e], edge_ends[e][1] = c[(e + 1) % 3];
    from_second[e] = PositionLess(vertices_.positions[edge_ends[e][1]], vertices_.positions[edge_ends[e][0]]);
    if (from_second[e]) std::swap(edge_ends[e][0], edge_ends[e][1]);
  }
  for (const uint32_t i : pattern.boundary) {
    const PatchPoint& p = points[i];
    ClipVertex& v = vertices[i];
    if (p.corner >= 0) {
      const float* src = builder.Varyings(c[p.corner]);
      for (int k = 0; k < kSurfaceVaryingCount; ++k) v.varyings[k] = src[k];
      if (surface_normals) heights.grad_u[i] = grad_u_[c[p.corner]], heights.grad_v[i] = grad_v_[c[p.corner]];
      continue;
    }
    const int segments = outer[p.edge];
    const int step = from_second[p.edge] ? segments - p.edge_step : p.edge_step;
    const float t = static_cast<float>(step) / static_cast<float>(segments);
    const float weights[2] = {1.0f - t, t};
    builder.Blend(edge_ends[p.edge], weights, v, heights.grad_u[i], heights.grad_v[i]);
  }
  const float* const corners[3] = {builder.Varyings(c[0]), builder.Varyings(c[1]), builder.Varyings(c[2])};
  if (surface_normals) {  // the gradients too, one point at a time
    for (const uint32_t i : pattern.interior) {
      const float weights[3] = {points[i].barycentric.x, points[i].barycentric.y, points[i].barycentric.z};
      builder.Blend(c, weights, vertices[i], heights.grad_u[i], heights.grad_v[i]);
    }
  } else {
    InterpolateCorners(corners, kSurfaceVaryingCount, points.data(), pattern.interior.data(), pattern.interior.size(),
                       vertices.data());
  }
  for (size_t i = 0; i < count; ++i) {
    heights.u[i] = vertices[i].varyings[kVaryingUv], heights.v[i] = vertices[i].varyings[kVaryingUv + 1];
  }
  DisplaceMicroVertices(fixed_lod, surface_normals, heights, vertices);
  return pattern.tessellation.triangles;
}

DisplacedSurfaceSource::MicroVertexHeights& DisplacedSurfaceSource::ThreadHeights() {
  thread_local MicroVertexHeights heights;
  return heights;
}

void DisplacedSurfaceSource::MicroVertexHeights::Resize(size_t count) {
  // Gradients are written for every point when surface normals are on, and never read otherwise.
  u.resize(count), v.resize(count), height.resize(count), grad_u.resize(count), grad_v.resize(count);
}

void DisplacedSurfaceSource::SampleHeights(bool one_lod, bool surface_normals, MicroVertexHeights& heights) const {
  const size_t count = heights.u.size();
  const float* su = heights.u.data();
  const float* sv = heights.v.data();
  const uint8_t* groups = heights.group.data();
  float* sh = heights.height.data();
  // For surface normals each point's height gradient comes from central differences one texel of
  // its group's micro-edge mip apart, about one micro-edge (one texel of level 0 would give the
  // normals the texel-scale noise the micro-triangles do not resolve: bench-sphere at 1 px
  // 29.7 dB against the exact image, against 30.7): those four neighbours are sampled with the
  // points, in the same batches, as sets of `count` after them (+u, -u, +v, -v).
  const size_t sets = surface_normals ? 5 : 1;
  if (surface_normals) {
    heights.sample_u.resize(sets * count), heights.sample_v.resize(sets * count);
    heights.sample_h.resize(sets * count), heights.sample_group.resize(sets * count);
    const int last = static_cast<int>(height_.levels.size()) - 1;
    for (size_t g = 0; g < heights.group_step_lod.size(); ++g) {
      const float lod = heights.group_step_lod[g];
      const int level = std::clamp(static_cast<int>(std::isfinite(lod) ? lod : 0.0f), 0, last);
      heights.group_texel[g] = {1.0f / height_.levels[level].width, 1.0f / height_.levels[level].height};
    }
    float* nu = heights.sample_u.data();
    float* nv = heights.sample_v.data();
    for (size_t i = 0; i < count; ++i) {
      const float du = heights.group_texel[heights.group[i]].x, dv = heights.group_texel[heights.group[i]].y;
      const float u = heights.u[i], v = heights.v[i];
      nu[i] = u, nu[count + i] = u + du, nu[2 * count + i] = u - du, nu[3 * count + i] = u, nu[4 * count + i] = u;
      nv[i] = v, nv[count + i] = v, nv[2 * count + i] = v, nv[3 * count + i] = v + dv, nv[4 * count + i] = v - dv;
    }
    for (size_t set = 0; !one_lod && set < sets; ++set) {
      std::copy(heights.group.begin(), heights.group.end(), heights.sample_group.begin() + set * count);
    }
    su = nu, sv = nv, groups = heights.sample_group.data(), sh = heights.sample_h.data();
  }
  if (one_lod) {  // uniform dicing, the bench: one mip for all
    HeightsAt(Map(), su, sv, sets * count, heights.group_lod[0], sh);
  } else {
    HeightsInGroups(Map(), su, sv, groups, sets * count, heights.group_lod, sh);
  }
  if (!surface_normals) return;
  std::copy(sh, sh + count, heights.height.begin());
  heights.slope_u.resize(count), heights.slope_v.resize(count);
  for (size_t i = 0; i < count; ++i) {
    const glm::vec2 texel = heights.group_texel[heights.group[i]];
    heights.slope_u[i] = (sh[count + i] - sh[2 * count + i]) / (2.0f * texel.x);
    heights.slope_v[i] = (sh[3 * count + i] - sh[4 * count + i]) / (2.0f * texel.y);
  }
}

void DisplacedSurfaceSource::DisplaceMicroVertices(bool one_lod, bool surface_normals, MicroVertexHeights& heights,
                                                   std::vector<ClipVertex>& vertices) const {
  SampleHeights(one_lod, surface_normals, heights);
  static_assert(kVaryingNormal == kVaryingPosition + 3, "DisplaceAlongNormals reads the normal after the position");
  DisplaceAlongNormals(heights.height.data(), settings_.scale, settings_.bias, view_projection_, kVaryingPosition,
                       vertices.data(), vertices.size());
  if (!surface_normals) return;
  for (size_t i = 0; i < vertices.size(); ++i) {
    ClipVertex& v = vertices[i];
    MicroVertexBuilder::SetNormal(SurfaceNormal(MicroVertexBuilder::UnitNormal(v), heights.grad_u[i],
                                                heights.grad_v[i], heights.slope_u[i], heights.slope_v[i]),
                                  v);
  }
}

glm::vec2 DisplacedSurfaceSource::UvOf(uint32_t index) const { return UvAt(vertices_, index); }

float DisplacedSurfaceSource::MicroEdgeLod(float uv_step) const {
  return std::log2(std::max(uv_step * static_cast<float>(height_.Width()), 1.0f));
}

std::span<const uint32_t> DisplacedSurfaceSource::DiceQuad(size_t patch, std::vector<ClipVertex>& vertices,
                                                           std::vector<uint32_t>& scratch) const {
  const uint32_t c[4] = {quads_[4 * patch], quads_[4 * patch + 1], quads_[4 * patch + 2], quads_[4 * patch + 3]};
  const int level = plans_[triangles_.size() / 3 + patch].inner;
  const PatchTessellation& pattern = tls_patterns.Quad(level).tessellation;
  const bool surface_normals = settings_.normals == DisplacementNormals::kSurface;
  const MicroVertexBuilder builder{vertices_, grad_u_, grad_v_};
  const float lod = settings_.height_lod >= 0.0f ? settings_.height_lod : 0.0f;
  const size_t count = pattern.points.size();
  vertices.resize(count);
  MicroVertexHeights& heights = ThreadHeights();
  heights.Resize(count);
  if (heights.all_zero.size() < count) heights.all_zero.resize(count);
  heights.group = std::span<const uint8_t>(heights.all_zero).first(count);
  heights.group_lod.fill(lod);  // one LOD for every point
  heights.group_step_lod.fill(lod);
  for (size_t i = 0; i < count; ++i) {
    const float u = pattern.points[i].barycentric.x, v = pattern.points[i].barycentric.y;
    // bench-spec TES: mix(mix(a0, a1, u), mix(a3, a2, u), v).
    const float weights[4] = {(1 - u) * (1 - v), u * (1 - v), u * v, (1 - u) * v};
    ClipVertex& vertex = vertices[i];
    builder.Blend(c, weights, vertex, heights.grad_u[i], heights.grad_v[i]);
    heights.u[i] = vertex.varyings[kVaryingUv], heights.v[i] = vertex.varyings[kVaryingUv + 1];
  }
  DisplaceMicroVertices(true, surface_normals, heights, vertices);
  // The pattern's rows run from v = 0 to v = 1. Rows nearer the eye go first, so early depth
  // rejects what they hide instead of shading it and then shading over it (a quad patch at a
  // grazing view overdraws by rows); the triangles themselves are the same.
  const auto clip_w = [&](uint32_t i) {
    const glm::vec3& q = vertices_.positions[i];
    const glm::mat4& m = view_projection_;
    return m[0][3] * q.x + m[1][3] * q.y + m[2][3] * q.z + m[3][3];
  };
  if (!(clip_w(c[2]) + clip_w(c[3]) < clip_w(c[0]) + clip_w(c[1]))) return pattern.triangles;
  const size_t n = pattern.triangles.size();
  scratch.resize(n);
  for (size_t t = 0; t < n; t += 3) std::copy_n(pattern.triangles.data() + t, 3, scratch.data() + (n - 3 - t));
  return scratch;
}

}  // namespace knurl
