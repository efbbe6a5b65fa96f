// Procedural texture sets — albedo, height and the normal map baked from that height — ready to put
// in a Material: bench-spec's brick wall, other brick walls, cobblestones. Used by the built-in
// scenes and by scene files ("procedural": "brick" | "cobblestone"); fractal terrain for the
// built-in landscape. No file is read.
#pragma once

#include <cstdint>
#include <memory>

#include "scenes/fractal_terrain.h"
#include "techniques/texture.h"

namespace knurl {

struct ProceduralMaps {
  std::shared_ptr<const Texture> albedo;  // linear RGB
  std::shared_ptr<const Texture> height;  // 1 channel, bright = high
  std::shared_ptr<const Texture> normal;  // tangent space, OpenGL convention (green up)
};

// bench-spec.md section 3 exactly (1024², built once per process and shared).
ProceduralMaps BenchBrickMaps();

// A running-bond brick wall of size² texels (size a multiple of 8, see BrickParams) with noise
// `seed`; seed 0 at size 1024 is bench-spec's wall. The normal map is baked for `height_scale`
// (UV units of white): strength height_scale * size texels, as bench-spec 3.5 bakes 0.08 * 1024.
ProceduralMaps BrickMaps(int size, uint32_t seed, float height_scale);

// Cobblestones (procedural_textures.h) of size² texels, stones_per_side² stones per tile, the
// normal map baked for `height_scale` like BrickMaps.
ProceduralMaps CobblestoneMaps(int size, uint32_t seed, int stones_per_side, float height_scale);

// Musgrave's ridged multifractal terrain (fractal_terrain.h): height R = q8(h), albedo by height and
// slope, normals baked from the unquantised heights for `height_scale` (UV units of white).
ProceduralMaps FractalTerrainMaps(const FractalTerrainParams& params, float height_scale);

}  // namespace knurl
