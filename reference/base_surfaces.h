// The base surfaces the reference displaces, fitted to a scene object's world-space mesh: planar
// patches, each with an affine uv map over a uv rectangle (one: quad, bench-wall, brick-wall,
// cobblestone-floor; several: cube, mirrored-quad); a sphere with the UV-sphere map of
// scenes/shapes.h and bench-spec 4.3 (u = r_u phi / 2pi, v = r_v (1 - theta / pi); sphere,
// bench-sphere, stone-sphere); and a torus with the map of MakeTorus (u = r_u phi / 2pi around the
// axis, v = r_v theta / 2pi around the tube; torus). Each answers what the ray marcher asks: which
// stretch of a ray lies in the displacement shell over the domain, a point's height above the base
// and the uv below it, how fast uv moves along the ray, the longest step the base's bend allows,
// and the base point and normal at a uv. The sphere and the torus are the exact shapes the mesh
// approximates (the mesh's chords sag by < 0.1% of the radius on the built-in spheres). Every
// height that Locate returns is a distance bound — it changes by at most the distance moved
// (1-Lipschitz) — so the march may skip the part of a ray that is farther from the shell than that.
#pragma once

#include <glm/glm.hpp>
#include <limits>
#include <optional>
#include <span>
#include <vector>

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
  // The patches of a mesh made of flat pieces (a quad: one; the cube: its 6 faces; mirrored-quad:
  // its two mirrored halves): triangles grouped by their affine map from uv to position, each
  // group fitted as above; nullopt when a group is no patch or there are more than kMaxPieces.
  static constexpr size_t kMaxPieces = 64;  // 10x the cube's faces; stops early on curved meshes
  static std::optional<std::vector<PlanarPatch>> FitPieces(const SurfaceVertices& vertices,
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
  // The longest march step the shape allows: flat, so the texel bound is enough.
  float MaxStep() const { return std::numeric_limits<float>::infinity(); }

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
  // A step bounded only by texels (few on a small map) could cut through the curved shell and
  // out again: steps of r / 64 miss only a cut shallower than (r / 128)^2 / 2r = r / 32768 (chord
  // 2 sqrt(2 r depth)), a grazing ray.
  float MaxStep() const { return radius_ / 64.0f; }

 private:
  glm::vec3 centre_;
  float radius_;
  glm::mat3 rotation_;  // object axes in world space (columns)
  glm::vec2 repeats_;   // r_u, r_v
};

class UvTorus {
 public:
  // Centre, axis, radii and repeats of a mesh whose vertices lie on a torus around its object's +y
  // axis through the object's origin, with the tube's normals and MakeTorus's map (phi = 0 on
  // object +z, growing towards +x; theta = 0 on the outer equator, growing towards +y), placed by
  // `model` (rotation, uniform scale, translation); nullopt otherwise.
  static std::optional<UvTorus> Fit(const SurfaceVertices& vertices, const glm::mat4& model);

  // A conservative stretch: the slab |y| <= r + high and the sphere of radius R + r + high; the
  // march skips what lies outside the shell by the distance bound.
  RayInterval Clip(const glm::vec3& o, const glm::vec3& d, RayInterval t, float low,
                   float high) const;
  HeightAndUv Locate(const glm::vec3& p) const;
  float TexelsPerUnit(const glm::vec3& p, const glm::vec3& d, glm::vec2 texels) const;
  glm::vec3 BasePoint(glm::vec2 uv) const;
  glm::vec3 BaseNormal(glm::vec2 uv) const;
  // As the sphere's, with the tube's radius r (Clip is wider than the shell, too).
  float MaxStep() const { return minor_ / 64.0f; }

 private:
  glm::vec3 centre_;
  float major_, minor_;  // R (centre to core circle) and r (core circle to surface), world units
  glm::mat3 rotation_;   // object axes in world space (columns)
  glm::vec2 repeats_;    // r_u, r_v
};

}  // namespace knurl
