// The base surfaces the reference displaces, fitted to a scene object's world-space mesh: a planar
// patch with an affine uv map over a uv rectangle (quad, bench-wall, brick-wall,
// cobblestone-floor), and a sphere with the UV-sphere map of scenes/shapes.h and bench-spec 4.3 (u
// = r_u phi / 2pi, v = r_v (1 - theta / pi); sphere, bench-sphere, stone-sphere). Each answers what
// the ray marcher asks: which stretch of a ray lies in the displacement shell over the domain, a
// point's height above the base and the uv below it, how fast uv moves along the ray, and the base
// point and normal at a uv. The sphere is the exact sphere the mesh approximates (the mesh's chords
// sag by < 0.1% of the radius on the built-in spheres).
#pragma once

#include <glm/glm.hpp>
#include <optional>
#include <span>

#include "techniques/surface_geometry.h"

namespace knurl {

struct RayInterval {
  float t0, t1;  // empty when t0 >= t1
};

struct HeightAndUv {
  float height;  // signed distance above the base surface along its normal
  glm::vec2 uv;
};

class PlanarPatch {
 public:
  // The plane and affine uv map of a flat mesh whose triangles cover their uv bounding rectangle
  // exactly once; nullopt when the mesh is not such a patch (curved, mirrored or partial uvs).
  static std::optional<PlanarPatch> Fit(const SurfaceVertices& vertices,
                                        std::span<const uint32_t> indices);

  // The part of the ray o + t d, t in [t0, t1], whose height lies in [low, high] and whose uv lies
  // in the patch.
  RayInterval Clip(const glm::vec3& o, const glm::vec3& d, RayInterval t, float low,
                   float high) const;
  HeightAndUv Locate(const glm::vec3& p) const;
  // Largest of |du/dt| * texels_u and |dv/dt| * texels_v along direction d at p.
  float TexelsPerUnit(const glm::vec3& p, const glm::vec3& d, glm::vec2 texels) const;
  glm::vec3 BasePoint(glm::vec2 uv) const {
    return origin_ + uv.x * tangent_u_ + uv.y * tangent_v_;
  }
  glm::vec3 BaseNormal(glm::vec2) const { return normal_; }

 private:
  glm::vec3 origin_, tangent_u_, tangent_v_, normal_;
  glm::vec3 dual_u_, dual_v_;  // u = dual_u . (p - origin) on the plane
  glm::vec2 uv_min_, uv_max_;
};

class UvSphere {
 public:
  // Centre, radius and repeats of a mesh whose vertices lie on a sphere with radial normals and the
  // UV-sphere map above, placed by `model` (rotation, uniform scale, translation); nullopt
  // otherwise.
  static std::optional<UvSphere> Fit(const SurfaceVertices& vertices, const glm::mat4& model);

  RayInterval Clip(const glm::vec3& o, const glm::vec3& d, RayInterval t, float low,
                   float high) const;
  HeightAndUv Locate(const glm::vec3& p) const;
  float TexelsPerUnit(const glm::vec3& p, const glm::vec3& d, glm::vec2 texels) const;
  glm::vec3 BasePoint(glm::vec2 uv) const { return centre_ + radius_ * BaseNormal(uv); }
  glm::vec3 BaseNormal(glm::vec2 uv) const;

 private:
  glm::vec3 centre_;
  float radius_;
  glm::mat3 rotation_;  // object axes in world space (columns)
  glm::vec2 repeats_;   // r_u, r_v
};

}  // namespace knurl
