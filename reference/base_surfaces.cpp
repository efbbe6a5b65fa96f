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

// The rotation of a model matrix that only rotates, scales uniformly and translates (the maps of
// the sphere and the torus are defined in the object's axes); nullopt for any other matrix.
std::optional<glm::mat3> RotationOf(const glm::mat4& model) {
  const glm::mat3 linear(model);
  const float scale = glm::length(linear[0]);
  if (!(scale > 0.0f)) return std::nullopt;
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(glm::length(linear[a]) - scale) > kShapeTolerance * scale) return std::nullopt;
    if (std::fabs(glm::dot(linear[a], linear[(a + 1) % 3])) > kShapeTolerance * scale * scale)
      return std::nullopt;
  }
  return linear / scale;
}

// |a - b| on a circle of circumference `period` (the uv seams: 0 and r_u are the same point).
float WrappedGap(float a, float b, float period) {
  const float d = std::fabs(a - b);
  return std::min(d, std::fabs(d - period));
}

}  // namespace

std::optional<PlanarPatch> PlanarPatch::Fit(const SurfaceVertices& vertices,
                                            std::span<const uint32_t> indices) {
  if (vertices.positions.size() < 3 || indices.size() < 3) return std::nullopt;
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
  for (const uint32_t i : indices) {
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

std::optional<std::vector<PlanarPatch>> PlanarPatch::FitPieces(
    const SurfaceVertices& vertices, std::span<const uint32_t> indices) {
  if (vertices.positions.empty()) return std::nullopt;
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const glm::vec3& p : vertices.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const float size = glm::length(hi - lo);
  // A triangle's affine map position(uv) = origin + u Tu + v Tv; triangles of one piece share it.
  struct Piece {
    glm::vec3 origin, tangent_u, tangent_v;
    std::vector<uint32_t> indices;
  };
  std::vector<Piece> pieces;
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    const uint32_t i0 = indices[t], i1 = indices[t + 1], i2 = indices[t + 2];
    const glm::vec2 d1 = UvOf(vertices, i1) - UvOf(vertices, i0),
                    d2 = UvOf(vertices, i2) - UvOf(vertices, i0);
    const float uv_det = d1.x * d2.y - d2.x * d1.y;
    if (uv_det == 0.0f) return std::nullopt;  // no affine map from a degenerate uv triangle
    const glm::vec3 e1 = vertices.positions[i1] - vertices.positions[i0],
                    e2 = vertices.positions[i2] - vertices.positions[i0];
    const glm::mat2 inverse = glm::inverse(glm::mat2(d1, d2));
    const glm::vec3 tu = e1 * inverse[0][0] + e2 * inverse[0][1],
                    tv = e1 * inverse[1][0] + e2 * inverse[1][1];
    const glm::vec2 uv0 = UvOf(vertices, i0);
    const glm::vec3 origin = vertices.positions[i0] - uv0.x * tu - uv0.y * tv;
    const auto same = [&](const Piece& p) {
      return glm::length(p.origin - origin) + glm::length(p.tangent_u - tu) +
                 glm::length(p.tangent_v - tv) <=
             kShapeTolerance * size;
    };
    auto piece = std::find_if(pieces.begin(), pieces.end(), same);
    if (piece == pieces.end()) {
      if (pieces.size() == kMaxPieces) return std::nullopt;
      piece = pieces.insert(pieces.end(), Piece{origin, tu, tv, {}});
    }
    piece->indices.insert(piece->indices.end(), {i0, i1, i2});
  }
  std::vector<PlanarPatch> patches;
  for (const Piece& piece : pieces) {
    auto patch = Fit(vertices, piece.indices);
    if (!patch) return std::nullopt;
    patches.push_back(*patch);
  }
  if (patches.empty()) return std::nullopt;
  return patches;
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
  const auto rotation = RotationOf(model);
  if (!rotation) return std::nullopt;
  UvSphere s;
  s.rotation_ = *rotation;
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
    if (WrappedGap(uv.x, fitted.x, s.repeats_.x) > kUvTolerance * s.repeats_.x)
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

std::optional<UvTorus> UvTorus::Fit(const SurfaceVertices& vertices, const glm::mat4& model) {
  const size_t n = vertices.positions.size();
  if (n < 9) return std::nullopt;  // 3 x 3, the coarsest grid that spans a torus
  const auto rotation = RotationOf(model);
  if (!rotation) return std::nullopt;
  UvTorus s;
  s.rotation_ = *rotation;
  s.centre_ = glm::vec3(model[3]);
  // Each vertex is centre + R ring + r normal (ring: the unit direction from the axis): R and r by
  // least squares over all vertices (the 2 x 2 normal equations; ring and normal are unit).
  const glm::vec3 axis = s.rotation_[1];
  const auto ring_of = [&](const glm::vec3& p) {
    const glm::vec3 q = p - s.centre_;
    const glm::vec3 radial = q - glm::dot(q, axis) * axis;
    const float length = glm::length(radial);
    return length > 0.0f ? radial / length : glm::vec3(0.0f);
  };
  double cos_sum = 0.0, q_ring = 0.0, q_normal = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const glm::vec3 q = vertices.positions[i] - s.centre_, ring = ring_of(vertices.positions[i]);
    const glm::vec3 normal = glm::normalize(VaryingVec3(vertices, i, kVaryingNormal));
    cos_sum += glm::dot(ring, normal);
    q_ring += glm::dot(q, ring);
    q_normal += glm::dot(q, normal);
  }
  const double count = static_cast<double>(n), det = count * count - cos_sum * cos_sum;
  if (!(det > 1e-6 * count * count)) return std::nullopt;  // all normals the same way: no tube
  s.major_ = static_cast<float>((count * q_ring - cos_sum * q_normal) / det);
  s.minor_ = static_cast<float>((count * q_normal - cos_sum * q_ring) / det);
  if (!(s.minor_ > 0.0f && s.major_ > s.minor_)) return std::nullopt;  // a ring torus only
  // Repeats from one vertex away from both seams, then every vertex must agree.
  UvTorus unit_map = s;
  unit_map.repeats_ = glm::vec2(1.0f);
  s.repeats_ = glm::vec2(0.0f);
  for (size_t i = 0; i < n && (s.repeats_.x == 0.0f || s.repeats_.y == 0.0f); ++i) {
    const glm::vec2 unit = unit_map.Locate(vertices.positions[i]).uv, uv = UvOf(vertices, i);
    if (s.repeats_.x == 0.0f && unit.x > 0.1f && unit.x < 0.9f) s.repeats_.x = uv.x / unit.x;
    if (s.repeats_.y == 0.0f && unit.y > 0.1f && unit.y < 0.9f) s.repeats_.y = uv.y / unit.y;
  }
  if (!(s.repeats_.x > 0.0f && s.repeats_.y > 0.0f)) return std::nullopt;
  const float size = s.major_ + s.minor_;
  for (size_t i = 0; i < n; ++i) {
    const glm::vec3 p = vertices.positions[i], ring = ring_of(p);
    const glm::vec3 tube = glm::normalize(p - (s.centre_ + s.major_ * ring));
    if (glm::length(p - (s.centre_ + s.major_ * ring + s.minor_ * tube)) > kShapeTolerance * size)
      return std::nullopt;
    if (glm::dot(tube, glm::normalize(VaryingVec3(vertices, i, kVaryingNormal))) <
        1.0f - kShapeTolerance) {
      return std::nullopt;
    }
    const glm::vec2 uv = UvOf(vertices, i), fitted = s.Locate(p).uv;
    if (WrappedGap(uv.x, fitted.x, s.repeats_.x) > kUvTolerance * s.repeats_.x ||
        WrappedGap(uv.y, fitted.y, s.repeats_.y) > kUvTolerance * s.repeats_.y) {
      return std::nullopt;
    }
  }
  return s;
}

RayInterval UvTorus::Clip(const glm::vec3& o, const glm::vec3& d, RayInterval t, float,
                          float high) const {
  const float outer = minor_ + high;
  if (!(outer > 0.0f)) return {1.0f, 0.0f};
  const auto ball = SphereRoots(o, d, centre_, major_ + outer);
  if (!ball) return {1.0f, 0.0f};
  t = {std::max(t.t0, ball->t0), std::min(t.t1, ball->t1)};
  const glm::vec3 axis = rotation_[1];
  return ClipLinear(glm::dot(o - centre_, axis), glm::dot(d, axis), -outer, outer, t);
}

HeightAndUv UvTorus::Locate(const glm::vec3& p) const {
  const glm::vec3 q = glm::transpose(rotation_) * (p - centre_);
  const float ring = std::sqrt(q.x * q.x + q.z * q.z), across = ring - major_;
  float phi = std::atan2(q.x, q.z);
  if (phi < 0.0f) phi += kTwoPi;
  float theta = std::atan2(q.y, across);
  if (theta < 0.0f) theta += kTwoPi;
  return {std::sqrt(across * across + q.y * q.y) - minor_,
          {repeats_.x * phi / kTwoPi, repeats_.y * theta / kTwoPi}};
}

float UvTorus::TexelsPerUnit(const glm::vec3& p, const glm::vec3& d, glm::vec2 texels) const {
  const glm::vec3 q = glm::transpose(rotation_) * (p - centre_), e = glm::transpose(rotation_) * d;
  // Squared distances to the axis and to the core circle, floored so that on either (where phi or
  // theta is undefined) the rate stays finite; there the march skips by the distance bound anyway.
  const float floor2 = 1e-6f * major_ * major_;
  const float ring2 = std::max(q.x * q.x + q.z * q.z, floor2), ring = std::sqrt(ring2);
  const float across = ring - major_;
  const float tube2 = std::max(across * across + q.y * q.y, floor2);
  const float dphi = (q.z * e.x - q.x * e.z) / ring2;
  const float dacross = (q.x * e.x + q.z * e.z) / ring;
  const float dtheta = (across * e.y - q.y * dacross) / tube2;
  return std::max(std::fabs(dphi) * repeats_.x / kTwoPi * texels.x,
                  std::fabs(dtheta) * repeats_.y / kTwoPi * texels.y);
}

glm::vec3 UvTorus::BasePoint(glm::vec2 uv) const {
  const float phi = kTwoPi * uv.x / repeats_.x;
  return centre_ + rotation_ * (major_ * glm::vec3(std::sin(phi), 0.0f, std::cos(phi))) +
         minor_ * BaseNormal(uv);
}

glm::vec3 UvTorus::BaseNormal(glm::vec2 uv) const {
  const float phi = kTwoPi * uv.x / repeats_.x, theta = kTwoPi * uv.y / repeats_.y;
  const glm::vec3 ring(std::sin(phi), 0.0f, std::cos(phi));
  return rotation_ * (ring * std::cos(theta) + glm::vec3(0.0f, std::sin(theta), 0.0f));
}

}  // namespace knurl
