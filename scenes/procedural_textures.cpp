// Procedural textures: brick walls (bench-spec.md section 3 generalised), cobblestones (periodic
// Voronoi), normal-map baking and the green-channel flip. Computation is in double precision and
// quantised once with the spec's q8 at the end; no state, no threads.
#include "scenes/procedural_textures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenes/bench_spec.h"

namespace knurl {
namespace {

using bench_spec::Quantize8;

uint32_t Channel(uint32_t texel, int channel) { return (texel >> (8 * channel)) & 0xFFu; }

double SmoothStep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

double Lerp(double a, double b, double t) { return a + (b - a) * t; }

// bench-spec.md 3.2's hash2 (uint32 arithmetic wraps); the seed term is 0 for the spec's noise.
uint32_t Hash2(uint32_t ix, uint32_t iy, uint32_t seed) {
  uint32_t h = ix * 374761393u + iy * 668265263u + seed * 2246822519u;
  h = (h ^ (h >> 13)) * 1274126177u;
  return h ^ (h >> 16);
}

// A uniform number in [0, 1) for lattice cell (ix, iy), one independent stream per `stream`.
double UnitRandom(uint32_t ix, uint32_t iy, uint32_t seed, uint32_t stream) {
  return (Hash2(Hash2(ix, iy, seed), stream, seed) & 0xFFFFFFu) / 16777216.0;
}

TextureLevel EmptyLevel(int width, int height) {
  TextureLevel level;
  level.width = width;
  level.height = height;
  level.texels.resize(static_cast<size_t>(width) * height);
  return level;
}

void CheckBrickParams(const BrickParams& p) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("brick texture: " + what);
  };
  if (p.size < 1) fail("size " + std::to_string(p.size) + " must be at least 1");
  if (p.bricks_per_row < 1 || p.size % p.bricks_per_row != 0)
    fail("bricks_per_row " + std::to_string(p.bricks_per_row) + " must divide size");
  if (p.rows < 1 || p.size % p.rows != 0)
    fail("rows " + std::to_string(p.rows) + " must divide size");
  if (p.noise_cell < 1 || p.size % p.noise_cell != 0)
    fail("noise_cell " + std::to_string(p.noise_cell) + " must divide size");
  if (!(p.bevel > 0.0)) fail("bevel must be positive");
  const double smallest_cell = std::min(p.size / p.bricks_per_row, p.size / p.rows);
  if (!(p.mortar >= 0.0 && p.mortar < smallest_cell))
    fail("mortar must be in [0, brick cell size)");
}

// 3.1 with the cell, mortar and bevel as parameters: signed distance into the brick, smoothstepped.
double BrickMask(const BrickParams& p, int x, int y) {
  const double cell_width = p.size / p.bricks_per_row;
  const double cell_height = p.size / p.rows;
  const double mortar_half = p.mortar / 2.0;
  const double px = x + 0.5;  // texel centre
  const double py = y + 0.5;
  const double row = std::floor(py / cell_height);
  const double shift = static_cast<int>(row) % 2 == 1 ? cell_width / 2 : 0.0;  // running bond
  const double lx = std::fmod(px + shift, cell_width);
  const double ly = py - cell_height * row;
  const double d = std::min({lx - mortar_half, (cell_width - mortar_half) - lx, ly - mortar_half,
                             (cell_height - mortar_half) - ly});
  return SmoothStep(0.0, p.bevel, d);
}

// 3.2 with the lattice spacing as a parameter; the lattice period size / noise_cell makes it tile.
double ValueNoise(const BrickParams& p, int x, int y) {
  const uint32_t period = static_cast<uint32_t>(p.size / p.noise_cell);
  const auto lattice = [&](int ix, int iy) {
    const uint32_t hash =
        Hash2(static_cast<uint32_t>(ix) % period, static_cast<uint32_t>(iy) % period, p.seed);
    return (hash & 0xFFFFFFu) / 16777215.0 * 2.0 - 1.0;
  };
  const int ix = x / p.noise_cell;  // texel index, not centre: lattice points sit on texels
  const int iy = y / p.noise_cell;
  const double tx = (x % p.noise_cell) / static_cast<double>(p.noise_cell);
  const double ty = (y % p.noise_cell) / static_cast<double>(p.noise_cell);
  const double sx = tx * tx * (3.0 - 2.0 * tx);
  const double sy = ty * ty * (3.0 - 2.0 * ty);
  return Lerp(Lerp(lattice(ix, iy), lattice(ix + 1, iy), sx),
              Lerp(lattice(ix, iy + 1), lattice(ix + 1, iy + 1), sx), sy);
}

// Cobblestone shape, in units of the Voronoi cell size.
constexpr double kJitterMin = 0.2;       // feature points stay in the middle 60% of their cell, so
constexpr double kJitterRange = 0.6;     // the nearest one is always among the 3x3 cells around
constexpr double kMortarWidth = 0.05;    // gap between neighbouring stones
constexpr double kShoulder = 0.2;        // radius of the rounded edge
constexpr double kDomeFalloff = 0.6;     // height lost from the stone's centre to one cell away
constexpr double kMinStoneHeight = 0.7;  // stone heights are uniform in [0.7, 1]

struct Stone {
  glm::dvec2 jitter;  // feature point inside its cell, in cells
  double height;
  glm::dvec3 color;  // linear
};

}  // namespace

TextureLevel BrickHeight(const BrickParams& params) {
  CheckBrickParams(params);
  TextureLevel level = EmptyLevel(params.size, params.size);
  for (int y = 0; y < params.size; ++y) {
    for (int x = 0; x < params.size; ++x) {
      const double h = std::clamp(
          BrickMask(params, x, y) + params.noise_amplitude * ValueNoise(params, x, y), 0.0, 1.0);
      level.texels[static_cast<size_t>(y) * params.size + x] = PackRgba8(Quantize8(h), 0, 0, 255);
    }
  }
  return level;
}

TextureLevel BrickAlbedo(const BrickParams& params) {
  CheckBrickParams(params);
  TextureLevel level = EmptyLevel(params.size, params.size);
  for (int y = 0; y < params.size; ++y) {
    for (int x = 0; x < params.size; ++x) {
      const double b = BrickMask(params, x, y);
      const double noise = 1.0 + 2.0 * params.noise_amplitude * ValueNoise(params, x, y);
      uint8_t rgb[3];
      for (int c = 0; c < 3; ++c) {
        rgb[c] = Quantize8(
            (params.mortar_color[c] + (params.brick_color[c] - params.mortar_color[c]) * b) *
            noise);
      }
      level.texels[static_cast<size_t>(y) * params.size + x] =
          PackRgba8(rgb[0], rgb[1], rgb[2], 255);
    }
  }
  return level;
}

HeightAndAlbedo Cobblestones(int size, uint32_t seed, int stones_per_side) {
  if (size < 1 || stones_per_side < 1 || stones_per_side > size) {
    throw std::invalid_argument("cobblestones: size " + std::to_string(size) +
                                " and stones_per_side " + std::to_string(stones_per_side) +
                                " must satisfy 1 <= stones_per_side <= size");
  }
  const int n = stones_per_side;
  const double cell = static_cast<double>(size) / n;
  const glm::dvec3 kMortarColor{0.32, 0.30, 0.27};
  const glm::dvec3 kStoneColor{0.42, 0.40, 0.37};

  std::vector<Stone> stones(static_cast<size_t>(n) * n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const auto random = [&](uint32_t stream) { return UnitRandom(i, j, seed, stream); };
      const double brightness = 0.7 + 0.5 * random(3);
      const double warmth = 0.15 * (random(4) - 0.5);  // shifts red against blue
      stones[static_cast<size_t>(j) * n + i] = {
          {kJitterMin + kJitterRange * random(0), kJitterMin + kJitterRange * random(1)},
          kMinStoneHeight + (1.0 - kMinStoneHeight) * random(2),
          kStoneColor * brightness * glm::dvec3(1.0 + warmth, 1.0, 1.0 - warmth)};
    }
  }
  // Cell (i, j) of the infinite periodic plane: its stone is the one of (i mod n, j mod n), so
  // every texel sees the same neighbours across the texture's borders and the pattern tiles.
  const auto stone_at = [&](int i, int j) -> const Stone& {
    return stones[static_cast<size_t>((j % n + n) % n) * n + (i % n + n) % n];
  };
  const auto centre_of = [&](int i, int j) {
    return (glm::dvec2(i, j) + stone_at(i, j).jitter) * cell;
  };

  HeightAndAlbedo maps{EmptyLevel(size, size), EmptyLevel(size, size)};
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const glm::dvec2 p(x + 0.5, y + 0.5);  // texel centre
      const int ci = static_cast<int>(std::floor(p.x / cell));
      const int cj = static_cast<int>(std::floor(p.y / cell));
      // Nearest feature point a.
      int ai = ci, aj = cj;
      double nearest = std::numeric_limits<double>::infinity();
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          const glm::dvec2 d = p - centre_of(ci + di, cj + dj);
          if (glm::dot(d, d) < nearest) {
            nearest = glm::dot(d, d);
            ai = ci + di;
            aj = cj + dj;
          }
        }
      }
      const glm::dvec2 a = centre_of(ai, aj);
      // Exact distance to a's Voronoi border: to the bisector of a and each neighbour b,
      // (|p-b|^2 - |p-a|^2) / (2|b-a|); the neighbours that matter lie within two cells.
      double border = std::numeric_limits<double>::infinity();
      for (int dj = -2; dj <= 2; ++dj) {
        for (int di = -2; di <= 2; ++di) {
          if (di == 0 && dj == 0) continue;
          const glm::dvec2 b = centre_of(ai + di, aj + dj);
          const glm::dvec2 pb = p - b;
          border = std::min(border, (glm::dot(pb, pb) - nearest) / (2.0 * glm::length(b - a)));
        }
      }
      const Stone& stone = stone_at(ai, aj);
      const double inside = border - 0.5 * kMortarWidth * cell;  // texels from the stone's edge
      const double t = std::clamp(inside / (kShoulder * cell), 0.0, 1.0);
      const double shoulder = std::sqrt(t * (2.0 - t));  // quarter circle: 0 at the edge, 1 inside
      const double dome = 1.0 - kDomeFalloff * std::min(nearest / (cell * cell), 1.0);
      const double height = stone.height * shoulder * dome;
      // Albedo: the stone darkens towards its edge; one texel of coverage blends it into mortar.
      const double coverage = std::clamp(inside + 0.5, 0.0, 1.0);
      const glm::dvec3 color =
          kMortarColor + (stone.color * (0.7 + 0.3 * shoulder) - kMortarColor) * coverage;
      const size_t index = static_cast<size_t>(y) * size + x;
      maps.height.texels[index] = PackRgba8(Quantize8(height), 0, 0, 255);
      maps.albedo.texels[index] =
          PackRgba8(Quantize8(color.r), Quantize8(color.g), Quantize8(color.b), 255);
    }
  }
  return maps;
}

TextureLevel BakeNormalMap(const TextureLevel& height, double strength, bool wrap) {
  const int w = height.width;
  const int h = height.height;
  if (w < 1 || h < 1 || height.texels.size() != static_cast<size_t>(w) * h) {
    throw std::invalid_argument("BakeNormalMap: height level is " + std::to_string(w) + "x" +
                                std::to_string(h) + " with " +
                                std::to_string(height.texels.size()) + " texels");
  }
  std::vector<double> heights(height.texels.size());
  for (size_t i = 0; i < heights.size(); ++i) heights[i] = Channel(height.texels[i], 0) / 255.0;
  return BakeNormalMap(heights, w, h, strength, wrap);
}

TextureLevel BakeNormalMap(std::span<const double> heights, int w, int h, double strength, bool wrap) {
  if (w < 1 || h < 1 || heights.size() != static_cast<size_t>(w) * h) {
    throw std::invalid_argument("BakeNormalMap: height field is " + std::to_string(w) + "x" +
                                std::to_string(h) + " with " + std::to_string(heights.size()) +
                                " values");
  }
  if (!std::isfinite(strength)) throw std::invalid_argument("BakeNormalMap: strength not finite");
  const auto at = [&](int x, int y) { return heights[static_cast<size_t>(y) * w + x]; };
  // dh per texel along one axis at index i of `size`: central difference (i+1, i-1), wrapped, or
  // with the neighbours clamped, which makes it one-sided at the borders (0 when size is 1).
  const auto slope = [wrap](int i, int size, const auto& sample) {
    if (wrap) return (sample((i + 1) % size) - sample((i - 1 + size) % size)) / 2.0;
    const int lo = std::max(i - 1, 0);
    const int hi = std::min(i + 1, size - 1);
    return hi == lo ? 0.0 : (sample(hi) - sample(lo)) / (hi - lo);
  };
  TextureLevel normal = EmptyLevel(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double dhdx = slope(x, w, [&](int i) { return at(i, y); });
      const double dhdy = slope(y, h, [&](int j) { return at(x, j); });
      const double nx = -strength * dhdx;
      const double ny = -strength * dhdy;
      const double length = std::sqrt(nx * nx + ny * ny + 1.0);
      normal.texels[static_cast<size_t>(y) * w + x] =
          PackRgba8(Quantize8(nx / length * 0.5 + 0.5), Quantize8(ny / length * 0.5 + 0.5),
                    Quantize8(1.0 / length * 0.5 + 0.5), 255);
    }
  }
  return normal;
}

void FlipGreen(TextureLevel& normal_map) {
  for (uint32_t& texel : normal_map.texels) {
    texel = PackRgba8(Channel(texel, 0), 255u - Channel(texel, 1), Channel(texel, 2),
                      Channel(texel, 3));
  }
}

}  // namespace knurl
