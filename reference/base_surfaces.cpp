#include "reference/base_surfaces.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "techniques/surface_params.h"

namespace knurl {
namespace {

constexpr float kTwoPi = 2.0f * std::numbers::pi_v<float>;
// Fit tolerances: vertices are float, so a true plane or sphere fits to ~1e-6 of its size; 1e-4
// separates "this shape, rounded" from "another shape" with a wide margin.
constexpr float kShapeTolerance = 1e-4f;
// uv tolerance of the sphere map fit: far below one texel of any repeat of a 1024 map.
constexpr float kUvTolerance = 1e-4f;

glm::vec3 VaryingVec3(const SurfaceVertices& v, size_t i, int first) {
  const float* f = v.varyings.data() + i * kSurfaceVaryingCount + first;
  return {f[0], f[1], f[2]};
}
glm::vec2 UvOf(const SurfaceVertices& v, size_t i) {
  const float* f = v.varyings.data() + i * kSurfaceVaryingCount + kVaryingUv;
  return {f[0], f[1]};
}

// Narrows `t` to where a + t b lies in [lo, hi].
RayInterval ClipLinear(float a, float b, float lo, float hi, RayInterval t) {
  if (b == 0.0f) return (a >= lo && a <= hi) ? t : RayInterval{1.0f, 0.0f};
  float ta = (lo - a) / b, tb = (hi - a) / b;
  if (ta > tb) std::swap(ta, tb);
  return {std::max(t.t0, ta), std::min(t.t1, tb)};
}

// The roots of |o + t d - c|^2 = r^2, or nullopt when the ray misses.
std::optional<RayInterval> SphereRoots(const glm::vec3& o, const glm::vec3& d, const glm::vec3& c,
                                       float r) {
  const glm::vec3 oc = o - c;
  const float a = glm::dot(d, d), half_b = glm::dot(oc, d), cc = glm::dot(oc, oc) - r * r;
  const float disc = half_b * half_b - a * cc;
  if (!(disc > 0.0f)) return std::nullopt;
  const float root = std::sqrt(disc);
  return RayInterval{(-half_b - root) / a, (-half_b + root) / a};
}

}  // namespace

std::optional<PlanarPatch> PlanarPatch::Fit(const SurfaceVertices& vertices,
                                            std::span<const uint32_t> indices) {
  const size_t n = vertices.positions.size();
  if (n < 3 || indices.size() < 3) return std::nullopt;
  // The affine map from the triangle of largest uv area: [Tu Tv] = [e1 e2] [duv1 duv2]^-1.
  size_t best = 0;
  float best_area = 0.0f;
  glm::vec2 uv_min(1e30f), uv_max(-1e30f);
  float uv_area_sum = 0.0f;
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    const glm::vec2 a = UvOf(vertices, indices[t]), b = UvOf(vertices, indices[t + 1]),
                    c = UvOf(vertices, indices[t + 2]);
    const float area = 0.5f * std::fabs((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y));
    uv_area_sum += area;
    for (const glm::vec2& uv : {a, b, c})
      uv_min = glm::min(uv_min, uv), uv_max = glm::max(uv_max, uv);
    if (area > best_area) best_area = area, best = t;
  }
  if (!(best_area > 0.0f)) return std::nullopt;
  // Triangles that cover their uv rectangle once, no more (overlaps, mirrors) and no less.
  const float rect_area = (uv_max.x - uv_min.x) * (uv_max.y - uv_min.y);
  if (std::fabs(uv_area_sum - rect_area) > kShapeTolerance * rect_area) return std::nullopt;
  const uint32_t i0 = indices[best], i1 = indices[best + 1], i2 = indices[best + 2];
  const glm::vec3 e1 = vertices.positions[i1] - vertices.positions[i0],
                  e2 = vertices.positions[i2] - vertices.positions[i0];
  const glm::vec2 d1 = UvOf(vertices, i1) - UvOf(vertices, i0),
                  d2 = UvOf(vertices, i2) - UvOf(vertices, i0);
  const glm::mat2 inverse = glm::inverse(glm::mat2(d1, d2));
  PlanarPatch p;
  p.tangent_u_ = e1 * inverse[0][0] + e2 * inverse[0][1];
  p.tangent_v_ = e1 * inverse[1][0] + e2 * inverse[1][1];
  const glm::vec2 uv0 = UvOf(vertices, i0);
  p.origin_ = vertices.positions[i0] - uv0.x * p.tangent_u_ - uv0.y * p.tangent_v_;
  p.normal_ = glm::normalize(VaryingVec3(vertices, i0, kVaryingNormal));
  p.uv_min_ = uv_min, p.uv_max_ = uv_max;
  // Dual basis in the plane: dual_u . Tu = 1, dual_u . Tv = 0 (and the same for v).
  const glm::mat2 gram(glm::dot(p.tangent_u_, p.tangent_u_), glm::dot(p.tangent_u_, p.tangent_v_),
                       glm::dot(p.tangent_v_, p.tangent_u_), glm::dot(p.tangent_v_, p.tangent_v_));
  const glm::mat2 g = glm::inverse(gram);
  p.dual_u_ = g[0][0] * p.tangent_u_ + g[1][0] * p.tangent_v_;
  p.dual_v_ = g[0][1] * p.tangent_u_ + g[1][1] * p.tangent_v_;
  const float size = glm::length(p.BasePoint(uv_max) - p.BasePoint(uv_min));
  for (size_t i = 0; i < n; ++i) {
    const glm::vec3 normal = glm::normalize(VaryingVec3(vertices, i, kVaryingNormal));
    if (glm::dot(normal, p.normal_) < 1.0f - kShapeTolerance)
      return std::nullopt;  // curved shading normals
    if (glm::length(p.BasePoint(UvOf(vertices, i)) - vertices.positions[i]) >
        kShapeTolerance * size)
      return std::nullopt;
  }
  if (glm::dot(glm::cross(p.tangent_u_, p.tangent_v_), p.normal_) == 0.0f) return std::nullopt;
  return p;
}

RayInterval PlanarPatch::Clip(const glm::vec3& o, const glm::vec3& d, RayInterval t, float low,
                              float high) const {
  const glm::vec3 q = o - origin_;
  t = ClipLinear(glm::dot(q, normal_), glm::dot(d, normal_), low, high, t);
  t = ClipLinear(glm::dot(q, dual_u_), glm::dot(d, dual_u_), uv_min_.x, uv_max_.x, t);
  return ClipLinear(glm::dot(q, dual_v_), glm::dot(d, dual_v_), uv_min_.y, uv_max_.y, t);
}

HeightAndUv PlanarPatch::Locate(const glm::vec3& p) const {
  const glm::vec3 q = p - origin_;
  return {glm::dot(q, normal_), {glm::dot(q, dual_u_), glm::dot(q, dual_v_)}};
}

float PlanarPatch::TexelsPerUnit(const glm::vec3&, const glm::vec3& d, glm::vec2 texels) const {
  return std::max(std::fabs(glm::dot(d, dual_u_)) * texels.x,
                  std::fabs(glm::dot(d, dual_v_)) * texels.y);
}

std::optional<UvSphere> UvSphere::Fit(const SurfaceVertices& vertices, const glm::mat4& model) {
  const size_t n = vertices.positions.size();
  if (n < 4) return std::nullopt;
  // Rotation and uniform scale only: the map is defined in the object's axes.
  const glm::mat3 linear(model);
  const float scale = glm::length(linear[0]);
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(glm::length(linear[a]) - scale) > kShapeTolerance * scale) return std::nullopt;
    if (std::fabs(glm::dot(linear[a], linear[(a + 1) % 3])) > kShapeTolerance * scale * scale)
      return std::nullopt;
  }
  UvSphere s;
  s.rotation_ = linear / scale;
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const glm::vec3& p : vertices.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  s.centre_ = 0.5f * (lo + hi);
  s.radius_ = 0.5f * (hi.x - lo.x);
  if (!(s.radius_ > 0.0f)) return std::nullopt;
  // Repeats from one vertex away from the seam and the poles, then every vertex must agree.
  UvSphere unit_map = s;  // uv of one repeat: phi / 2pi and 1 - theta / pi
  unit_map.repeats_ = glm::vec2(1.0f);
  s.repeats_ = glm::vec2(0.0f);
  for (size_t i = 0; i < n && (s.repeats_.x == 0.0f || s.repeats_.y == 0.0f); ++i) {
    const HeightAndUv unit = unit_map.Locate(vertices.positions[i]);
    const glm::vec2 uv = UvOf(vertices, i);
    if (s.repeats_.x == 0.0f && unit.uv.x > 0.1f && unit.uv.x < 0.9f && unit.uv.y > 0.1f &&
        unit.uv.y < 0.9f) {
      s.repeats_.x = uv.x / unit.uv.x;
    }
    if (s.repeats_.y == 0.0f && unit.uv.y > 0.1f && unit.uv.y < 0.9f)
      s.repeats_.y = uv.y / unit.uv.y;
  }
  if (!(s.repeats_.x > 0.0f && s.repeats_.y > 0.0f)) return std::nullopt;
  for (size_t i = 0; i < n; ++i) {
    const glm::vec3 p = vertices.positions[i];
    if (std::fabs(glm::length(p - s.centre_) - s.radius_) > kShapeTolerance * s.radius_)
      return std::nullopt;
    const glm::vec3 radial = glm::normalize(p - s.centre_);
    if (glm::dot(radial, glm::normalize(VaryingVec3(vertices, i, kVaryingNormal))) <
        1.0f - kShapeTolerance) {
      return std::nullopt;
    }
    const glm::vec2 uv = UvOf(vertices, i), fitted = s.Locate(p).uv;
    if (std::fabs(uv.y - fitted.y) > kUvTolerance * s.repeats_.y) return std::nullopt;
    const glm::vec3 axial = glm::transpose(s.rotation_) * radial;
    if (axial.x * axial.x + axial.z * axial.z < kShapeTolerance)
      continue;  // a pole: every u is right
    // On the seam the mesh may say 0 or r_u for the same point.
    const float du = std::fabs(uv.x - fitted.x);
    if (std::min(du, std::fabs(du - s.repeats_.x)) > kUvTolerance * s.repeats_.x)
      return std::nullopt;
  }
  return s;
}

RayInterval UvSphere::Clip(const glm::vec3& o, const glm::vec3& d, RayInterval t, float low,
                           float high) const {
  const auto outer = SphereRoots(o, d, centre_, radius_ + high);
  if (!outer) return {1.0f, 0.0f};
  t = {std::max(t.t0, outer->t0), std::min(t.t1, outer->t1)};
  // Inside the lowest displaced surface everything is solid: a ray reaching it has hit before.
  if (radius_ + low > 0.0f) {
    if (const auto inner = SphereRoots(o, d, centre_, radius_ + low); inner && inner->t0 > t.t0) {
      t.t1 = std::min(t.t1, inner->t0);
    }
  }
  return t;
}

HeightAndUv UvSphere::Locate(const glm::vec3& p) const {
  const glm::vec3 q = p - centre_;
  const float r = glm::length(q);
  const glm::vec3 a = glm::transpose(rotation_) * (q / r);
  // n = (sin theta sin phi, cos theta, sin theta cos phi), theta from the north pole.
  float phi = std::atan2(a.x, a.z);
  if (phi < 0.0f) phi += kTwoPi;
  const float theta = std::acos(std::clamp(a.y, -1.0f, 1.0f));
  return {r - radius_,
          {repeats_.x * phi / kTwoPi, repeats_.y * (1.0f - theta / std::numbers::pi_v<float>)}};
}

float UvSphere::TexelsPerUnit(const glm::vec3& p, const glm::vec3& d, glm::vec2 texels) const {
  const glm::vec3 q = glm::transpose(rotation_) * (p - centre_), e = glm::transpose(rotation_) * d;
  const float r2 = glm::dot(q, q), r = std::sqrt(r2);
  // sin(theta) r, floored so the poles (where u is undefined) get a finite, very fine step.
  const float ring2 = std::max(q.x * q.x + q.z * q.z, 1e-6f * r2), ring = std::sqrt(ring2);
  const float dphi = (q.z * e.x - q.x * e.z) / ring2;
  // d(cos theta)/dt = d(y / r)/dt; dtheta = -d(cos theta) / sin theta.
  const float dcos = (e.y * r - q.y * glm::dot(q, e) / r) / r2;
  const float dtheta = -dcos * r / ring;
  return std::max(std::fabs(dphi) * repeats_.x / kTwoPi * texels.x,
                  std::fabs(dtheta) * repeats_.y / std::numbers::pi_v<float> * texels.y);
}

glm::vec3 UvSphere::BaseNormal(glm::vec2 uv) const {
  const float theta = std::numbers::pi_v<float> * (1.0f - uv.y / repeats_.y),
              phi = kTwoPi * uv.x / repeats_.x;
  return rotation_ * glm::vec3(std::sin(theta) * std::sin(phi), std::cos(theta),
                               std::sin(theta) * std::cos(phi));
}

}  // namespace knurl
