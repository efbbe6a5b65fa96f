// Procedural texture generators: height fields and albedo for brick walls and cobblestones, a
// tangent-space normal-map baker, and the OpenGL <-> DirectX normal-map convention switch.
// Every generator returns level 0 as a TextureLevel (wrap it with MakeMipmappedTexture); all of
// them tile seamlessly (GL_REPEAT) and are deterministic for a given set of parameters and seed.
//
// Encodings: heights are R = q8(h) with G = B = 0, A = 255 (bright = high, 1 channel); albedo is
// linear RGB (tag it ColorSpace::kLinear) with A = 255; normal maps are RGB = q8(n * 0.5 + 0.5)
// with A = 255, +x = +u, +y = +v (OpenGL convention, green up), +z = out of the surface.
//
// q8(v) = floor(clamp(v, 0, 1) * 255 + 0.5), as in bench-spec.md section 3.
#pragma once

#include <cstdint>
#include <span>
#include <glm/glm.hpp>

#include "techniques/texture.h"

namespace knurl {

// A running-bond brick wall. The defaults are bench-spec.md section 3 (3.1 bricks, 3.2 noise, 3.3
// height, 3.4 albedo): BrickHeight({}) and BrickAlbedo({}) equal bench_spec::MakeHeightLevel0() and
// MakeAlbedoLevel0() byte for byte. Odd rows shift by half a brick; with an odd row count the first
// and last rows line up across the seam (the texture still tiles).
struct BrickParams {
  int size = 1024;                // the texture is size x size texels
  int bricks_per_row = 4;         // brick cell width = size / bricks_per_row (must divide size)
  int rows = 8;                   // brick cell height = size / rows (must divide size)
  double mortar = 16.0;           // gap between neighbouring bricks, texels (half on each side)
  double bevel = 6.0;             // width of the smoothstep rise from mortar (0) to brick top (1)
  double noise_amplitude = 0.05;  // value noise n in [-1, 1]: height += a*n, albedo *= 1 + 2*a*n
  int noise_cell = 8;             // value-noise lattice spacing, texels (must divide size)
  uint32_t seed = 0;              // 0 is the spec's noise
  glm::dvec3 brick_color{0.60, 0.22, 0.14};  // linear albedo on top of a brick
  glm::dvec3 mortar_color{0.50, 0.50, 0.50};
};

TextureLevel BrickHeight(const BrickParams& params);
TextureLevel BrickAlbedo(const BrickParams& params);

// Cobblestones: a periodic Voronoi pattern of stones_per_side^2 jittered cells (stones_per_side
// need not divide size). Each stone is a rounded dome: a quarter-circle shoulder rising from the
// cell border (radius a fifth of the cell) times a parabolic fall-off from the stone's centre, with
// its own height in [0.7, 1] and colour; the mortar between stones is flat at height 0.
struct HeightAndAlbedo {
  TextureLevel height;
  TextureLevel albedo;
};
HeightAndAlbedo Cobblestones(int size, uint32_t seed, int stones_per_side = 8);

// Tangent-space normal map of a height map (its R channel, h = R / 255, i.e. on the quantised
// heights). Central differences as bench-spec.md 3.5: dhdx = (h(x+1) - h(x-1)) / 2, likewise y;
// n = normalize(-s*dhdx, -s*dhdy, 1) with s = strength, the height of h = 1 in texels. wrap:
// indices wrap around (for tiling textures); otherwise the border texels use one-sided differences.
TextureLevel BakeNormalMap(const TextureLevel& height, double strength, bool wrap);
// The same bake from unquantised heights (row-major, width x height, in units of white): for height
// fields whose slopes 8-bit steps would terrace (e.g. fractal_terrain.h).
TextureLevel BakeNormalMap(std::span<const double> heights, int width, int height, double strength, bool wrap);

// Switches a normal map between the OpenGL (+y = +v, green up) and DirectX (+y = -v) conventions:
// G = 255 - G. Its own inverse.
void FlipGreen(TextureLevel& normal_map);

}  // namespace knurl
