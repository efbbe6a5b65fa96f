// Heights (the R channel of an RGBA8 height map, in [0, 1]) at arbitrary points, for the
// displacement stage's micro-vertices: bilinear on one level and trilinear between two, one point
// at a time (the reference), and many points at once with SIMD gathers (Highway dynamic dispatch),
// bit for bit the same values. The source file is compiled without floating-point contraction so
// the two stay equal on every target.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include <glm/vec2.hpp>

#include "techniques/surface_params.h"
#include "techniques/texture.h"
#include "techniques/texture_view.h"

namespace knurl {

// Repeat wrap on power-of-two sizes (every bench texture): texel indices wrap by masks, and
// BilinearHeights runs in SIMD; other levels go one point at a time.
inline bool RepeatsPowerOfTwo(const TextureLevel& level, WrapMode wrap) {
  return wrap == WrapMode::kRepeat && (level.width & (level.width - 1)) == 0 &&
         (level.height & (level.height - 1)) == 0;
}

// Bilinear between the four texel centres around uv, wrapped by `wrap`; 0 at a non-finite uv.
float BilinearHeight(const TextureLevel& level, WrapMode wrap, glm::vec2 uv);

// out[i] = BilinearHeight(level, wrap, (u[i], v[i])) for i < count. `footprint`, if not null: the
// level in PackedTexture's kHeightFootprint layout (level.width x level.height words), from which a
// point's four texels are one 32-bit fetch instead of two 64-bit ones (the same values).
void BilinearHeights(const TextureLevel& level, WrapMode wrap, const float* u, const float* v, size_t count,
                     float* out, const uint32_t* footprint = nullptr);

// A height map as the displacement stage reads it: between the two mips around a LOD (clamped to
// the chain, NaN read as 0), as a height whatever the map's convention (depth maps are flipped).
// `footprint`, if the caller has one: the texture's kHeightFootprint packing (the same levels),
// for BilinearHeights.
struct HeightMap {
  const Texture& texture;
  HeightConvention convention;
  const TextureView* footprint = nullptr;
};
float HeightAt(const HeightMap& map, glm::vec2 uv, float lod);

// out[i] = HeightAt(map, (u[i], v[i]), lod) for i < count.
void HeightsAt(const HeightMap& map, const float* u, const float* v, size_t count, float lod, float* out);

// out[i] = HeightAt(map, (u[i], v[i]), group_lod[group[i]]) for i < count: the points of each
// group are sampled together (adaptive dicing gives a patch's corners, each of its edges and its
// interior a LOD of their own). Every group[i] must be < group_lod.size().
void HeightsInGroups(const HeightMap& map, const float* u, const float* v, const uint8_t* group, size_t count,
                     std::span<const float> group_lod, float* out);

}  // namespace knurl
