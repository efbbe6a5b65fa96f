// The techniques knurl renders, their command-line names, and the tile shader of each (one
// statically bound functor per technique, dispatched to the best SIMD target once per draw).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "rasterizer/renderer.h"

namespace knurl {

enum class Technique {
  kTexture,          // albedo with the geometric normal
  kNormal,           // normal mapping (tangent, object or world space)
  kBump,             // Blinn 1978: normal perturbed from height differences
  kParallax,         // Kaneko et al. 2001
  kParallaxLimited,  // Welsh 2004 offset limiting
  kSteep,            // McGuire & McGuire 2005
  kRelief,           // Policarpo, Oliveira & Comba 2005
  kPom,              // Tatarchuk 2006
  kReliefExact,      // max-mip traversal to the exact first hit (Tevs et al. 2008, Drobot 2009)
  kDisplacement,     // pre-tessellated, displaced geometry shaded with normal mapping
};

// How displaced micro-triangles are shaded: with the normal map of the same height field (the
// default; bench-spec D), or with the displaced surface's own normal, which the displacement stage
// computes per micro-vertex and the rasterizer interpolates.
enum class DisplacementNormals { kNormalMap, kSurface };

struct TechniqueInfo {
  Technique technique;
  const char* name;         // as on the command line
  const char* description;
  bool uses_height;         // needs a height map
};

std::span<const TechniqueInfo> AllTechniques();
std::optional<Technique> ParseTechnique(std::string_view name);
const TechniqueInfo& InfoOf(Technique technique);

// The tile shader for a technique's per-pixel work. `writes_depth`: relief/pom variants that write
// the depth of the found intersection. Displacement shades its micro-triangles with kNormal.
TileShadeFn SurfaceShader(Technique technique, bool writes_depth = false);
// The tile shader of technique displacement for either choice of shading normal.
TileShadeFn DisplacementShader(DisplacementNormals normals);

}  // namespace knurl
