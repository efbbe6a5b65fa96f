// Fractal terrain: Musgrave's ridged multifractal (Ebert, Musgrave, Peachey, Perlin, Worley,
// "Texturing & Modeling: A Procedural Approach", 3rd ed., ch. 16, RidgedMultifractal) summed over
// octaves of periodic Perlin gradient noise, as a height field that tiles (GL_REPEAT), and the
// albedo that colours it by height and slope. Deterministic for a given set of parameters and seed.
//
// Octave i (i = 0 .. octaves-1) has frequency 2^i (lacunarity 2, so every octave's lattice period,
// base_period * 2^i cells, divides the tile: the field tiles) and, as Musgrave writes it,
//   signal_0 = (offset - |noise_0|)^2,                         result = signal_0
//   weight_i = clamp(signal_{i-1} * gain, 0, 1)
//   signal_i = (offset - |noise_i|)^2 * weight_i,              result += signal_i * 2^(-i H)
// so ridges (where the noise crosses 0) are sharp and valleys smooth: the later octaves only add
// detail where the earlier ones are high. The result is rescaled to [0, 1] over the tile (its
// minimum to 0, its maximum to 1) and raised to `exponent`, Musgrave's redistribution of heights:
// the ridged sum is high nearly everywhere (|noise| is mostly small), the power lowers the
// valleys into broad floors and keeps the peaks sharp.
#pragma once

#include <cstdint>
#include <vector>

#include "techniques/texture.h"

namespace knurl {

struct FractalTerrainParams {
  int size = 2048;       // size x size texels per tile
  int base_period = 3;   // lattice cells per tile of octave 0: about three mountain ranges across
  int octaves = 9;       // octave 8 has 768 cells per tile: 2.7 texels per cell at size 2048
  double h = 1.0;        // fractal increment H: octave i weighs 2^(-i H) (Musgrave: 1)
  double offset = 1.0;   // ridge offset (Musgrave: 1)
  double gain = 2.0;     // how strongly each octave's signal gates the next (Musgrave: 2)
  double exponent = 2.0; // height redistribution: the median height 0.55 becomes 0.3
  uint32_t seed = 1986;  // hashes the lattice gradients; the year of Musgrave's first landscapes
};

// size^2 heights in [0, 1], row-major, row 0 = v near 0. Throws std::invalid_argument naming the
// parameter when size < 8, base_period < 1, octaves outside 1..16, or the finest octave would have
// fewer than 2 texels per lattice cell (it would alias).
std::vector<double> RidgedMultifractal(const FractalTerrainParams& params);

// Linear albedo of the terrain (A = 255): grass and soil in the valleys, rock on steep slopes and
// heights, snow on the flattish parts of the highest ridges. `strength` is the height of h = 1 in
// texels (as BakeNormalMap's), which makes the slope.
TextureLevel TerrainAlbedo(const std::vector<double>& heights, int size, double strength);

}  // namespace knurl
