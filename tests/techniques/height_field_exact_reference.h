// The exact ray / height-field hit of the plane case, scalar and in double precision, for tests:
// a fine ray-march (1/16 texel of travel per step by default) plus bisection against level 0 of the height
// texture, bilinear (or texel-flat) with repeat wrap, along the parallax family's ray
// uv(s) = uv - s scale v.xy / max(v.z, 0.05) at depth s = 0..1 (d = 1 - height). Independent of the
// SIMD code it checks: no chain, no hierarchy, no float.
#pragma once

#include <glm/glm.hpp>

#include "techniques/max_mip_chain.h"
#include "techniques/texture.h"

namespace knurl::test {

struct ReferenceHeightField {
  const TextureLevel* level0 = nullptr;
  bool depth_convention = false;  // R is depth already (bright = deep)
  ExactSurface surface = ExactSurface::kBilinear;
  double scale = 0.08;  // UV units per unit of depth
  // March steps per texel of the ray's travel: a crossing shorter than one step (a ray clipping a
  // texel's corner) can be missed, so finer is stricter and slower.
  double steps_per_texel = 16.0;

  double Depth(glm::dvec2 uv) const;  // d(uv) in [0, 1]
};

struct ReferenceHit {
  glm::dvec2 uv;
  double depth;
};

// First hit of the view ray entering at uv, tangent-space view direction view_t (towards the eye).
ReferenceHit ReferenceViewHit(const ReferenceHeightField& field, glm::dvec2 uv, glm::dvec3 view_t);

// Whether the ray from `hit` towards the tangent-space light meets the surface before it rises to
// the polygon, starting `start_offset` above the hit (as the SIMD search does).
bool ReferenceShadowed(const ReferenceHeightField& field, const ReferenceHit& hit, glm::dvec3 light_t,
                       double start_offset);

}  // namespace knurl::test
