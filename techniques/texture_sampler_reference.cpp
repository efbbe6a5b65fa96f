// Scalar reference sampler: the OpenGL filtering formulas one after another, in double precision,
// each step named as in the specs (GL 4.5 core section 8.14, EXT_texture_filter_anisotropic).
#include "techniques/texture_sampler_reference.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace knurl {
namespace {

constexpr double kMaxTexelCoordinate = 1 << 30;  // i0 + 1 still fits in int

const TextureLevel& LevelOf(const Texture& texture, int level) {
  if (level < 0 || level >= static_cast<int>(texture.levels.size())) {
    throw std::out_of_range("texture '" + texture.name + "': level " + std::to_string(level) +
                            " does not exist (" + std::to_string(texture.levels.size()) +
                            " levels)");
  }
  return texture.levels[level];
}

// Non-negative remainder: i mod size for negative i too.
int PositiveMod(int i, int size) {
  const int r = i % size;
  return r < 0 ? r + size : r;
}

glm::dvec4 FetchTexelDouble(const Texture& texture, int level, int x, int y) {
  const TextureLevel& l = LevelOf(texture, level);
  const int wx = WrapTexelIndex(x, l.width, texture.wrap);
  const int wy = WrapTexelIndex(y, l.height, texture.wrap);
  const uint32_t texel = l.Rgba(static_cast<size_t>(wy) * l.width + wx);
  glm::dvec4 value;
  for (int c = 0; c < 4; ++c) value[c] = ((texel >> (8 * c)) & 0xFFu) / 255.0;
  if (texture.color_space == ColorSpace::kSrgb) {
    for (int c = 0; c < 3; ++c) value[c] = SrgbToLinear(value[c]);  // alpha stays linear
  }
  return value;
}

// GL 8.14.2, LINEAR: u' = u * w - 0.5, i0 = floor(u'), alpha = frac(u'), likewise v; the result
// is (1-a)(1-b) T(i0,j0) + a(1-b) T(i1,j0) + (1-a)b T(i0,j1) + ab T(i1,j1), i1 = i0+1, j1 = j0+1.
glm::dvec4 BilinearDouble(const Texture& texture, int level, glm::vec2 uv) {
  const TextureLevel& l = LevelOf(texture, level);
  const double u = static_cast<double>(uv.x) * l.width - 0.5;
  const double v = static_cast<double>(uv.y) * l.height - 0.5;
  if (!(std::abs(u) < kMaxTexelCoordinate && std::abs(v) < kMaxTexelCoordinate)) {
    throw std::invalid_argument("texture '" + texture.name + "': uv (" + std::to_string(uv.x) +
                                ", " + std::to_string(uv.y) + ") is not finite or too large");
  }
  const double fu = std::floor(u);
  const double fv = std::floor(v);
  const int i0 = static_cast<int>(fu);
  const int j0 = static_cast<int>(fv);
  const double a = u - fu;
  const double b = v - fv;
  return (1 - a) * (1 - b) * FetchTexelDouble(texture, level, i0, j0) +
         a * (1 - b) * FetchTexelDouble(texture, level, i0 + 1, j0) +
         (1 - a) * b * FetchTexelDouble(texture, level, i0, j0 + 1) +
         a * b * FetchTexelDouble(texture, level, i0 + 1, j0 + 1);
}

glm::dvec2 Level0Size(const Texture& texture) {
  const TextureLevel& l = LevelOf(texture, 0);
  return glm::dvec2(l.width, l.height);
}

// Footprint of one screen-space derivative in level-0 texels: |d * size|.
double FootprintTexels(const Texture& texture, glm::vec2 d) {
  return glm::length(glm::dvec2(d) * Level0Size(texture));
}

double LodDouble(const Texture& texture, glm::vec2 ddx_uv, glm::vec2 ddy_uv) {
  return std::log2(std::max(FootprintTexels(texture, ddx_uv), FootprintTexels(texture, ddy_uv)));
}

// GL 8.14: lambda <= 0 is magnification (level 0, LINEAR); above, LINEAR_MIPMAP_LINEAR between
// d1 = floor(lambda) and d1 + 1, with lambda clamped to the last level q.
glm::dvec4 AtLodDouble(const Texture& texture, glm::vec2 uv, double lod) {
  if (!(lod > 0.0)) return BilinearDouble(texture, 0, uv);  // NaN lands here too
  const int last = static_cast<int>(texture.levels.size()) - 1;
  const double clamped = std::min(lod, static_cast<double>(last));
  const int d1 = static_cast<int>(std::floor(clamped));
  if (d1 >= last) return BilinearDouble(texture, last, uv);
  const double fraction = clamped - d1;
  return (1.0 - fraction) * BilinearDouble(texture, d1, uv) +
         fraction * BilinearDouble(texture, d1 + 1, uv);
}

}  // namespace

double SrgbToLinear(double encoded) {
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

int WrapTexelIndex(int i, int size, WrapMode wrap) {
  switch (wrap) {
    case WrapMode::kRepeat:
      return PositiveMod(i, size);
    case WrapMode::kClamp:
      return std::clamp(i, 0, size - 1);
    case WrapMode::kMirror: {
      const int a = PositiveMod(i, 2 * size) - size;
      const int mirrored = a >= 0 ? a : -(1 + a);
      return (size - 1) - mirrored;
    }
  }
  return 0;  // unreachable: every WrapMode is handled above
}

glm::vec4 FetchTexel(const Texture& texture, int level, int x, int y) {
  return glm::vec4(FetchTexelDouble(texture, level, x, y));
}

glm::vec4 SampleBilinear(const Texture& texture, int level, glm::vec2 uv) {
  return glm::vec4(BilinearDouble(texture, level, uv));
}

float TextureLod(const Texture& texture, glm::vec2 ddx_uv, glm::vec2 ddy_uv) {
  return static_cast<float>(LodDouble(texture, ddx_uv, ddy_uv));
}

glm::vec4 SampleAtLod(const Texture& texture, glm::vec2 uv, float lod) {
  LevelOf(texture, 0);  // a texture without levels is an error even when lod picks none
  return glm::vec4(AtLodDouble(texture, uv, lod));
}

glm::vec4 SampleTrilinear(const Texture& texture, glm::vec2 uv, glm::vec2 ddx_uv,
                          glm::vec2 ddy_uv) {
  return glm::vec4(AtLodDouble(texture, uv, LodDouble(texture, ddx_uv, ddy_uv)));
}

glm::vec4 SampleAnisotropic(const Texture& texture, glm::vec2 uv, glm::vec2 ddx_uv,
                            glm::vec2 ddy_uv, int max_aniso) {
  if (max_aniso < 1) {
    throw std::invalid_argument("texture '" + texture.name + "': max_aniso " +
                                std::to_string(max_aniso) + " must be at least 1");
  }
  const double px = FootprintTexels(texture, ddx_uv);
  const double py = FootprintTexels(texture, ddy_uv);
  const double p_max = std::max(px, py);
  const double p_min = std::min(px, py);
  const glm::dvec2 major = px >= py ? glm::dvec2(ddx_uv) : glm::dvec2(ddy_uv);
  int n = 1;
  if (p_min > 0.0) {
    n = static_cast<int>(std::min(std::ceil(p_max / p_min), static_cast<double>(max_aniso)));
  } else if (p_max > 0.0) {
    n = max_aniso;  // a line footprint: as many samples as allowed
  }
  const double lod = std::log2(p_max / n);
  glm::dvec4 sum(0.0);
  for (int i = 1; i <= n; ++i) {
    const double offset = static_cast<double>(i) / (n + 1) - 0.5;
    sum += AtLodDouble(texture, glm::vec2(glm::dvec2(uv) + major * offset), lod);
  }
  return glm::vec4(sum / static_cast<double>(n));
}

}  // namespace knurl
