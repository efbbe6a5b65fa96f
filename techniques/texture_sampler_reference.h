// Scalar reference texture sampler: OpenGL 4.5 core semantics (section 8.14), written for clarity,
// not speed, in double precision. The SIMD sampler (techniques/texture_sampler-inl.h) is tested
// against it; the exact reference (reference/) shades with its level-0 bilinear fetch.
//
// Conventions (OpenGL's): texel (i, j) of a level of size w x h has its centre at
// ((i + 0.5) / w, (j + 0.5) / h); row j = 0 is v near 0. The wrap mode of the texture is applied to
// the integer texel indices (after floor), in both directions:
//   kRepeat: i mod size;  kClamp (CLAMP_TO_EDGE): clamp(i, 0, size - 1);
//   kMirror (MIRRORED_REPEAT): (size - 1) - mirror((i mod 2 size) - size),
//                              mirror(a) = a >= 0 ? a : -(1 + a).
// Values are bytes / 255. For ColorSpace::kSrgb, R, G and B of every texel are decoded to linear
// before any filtering (EXT_texture_sRGB: c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055)^2.4);
// alpha is always linear. Unused channels read as stored (0, alpha 1); an RG8 texture
// (TexelFormat::kRg8) reads B = 0, A = 1.
// Filters: MAG_FILTER = LINEAR, MIN_FILTER = LINEAR_MIPMAP_LINEAR, base level 0, max level
// levels - 1, LOD bias 0; the LOD is not quantised (GPUs round its fraction to a few bits).
// Preconditions, checked with std::invalid_argument / std::out_of_range naming the texture: it
// has levels, `level` exists, |uv * size| < 2^30 (texel indices fit in int), max_aniso is >= 1.
#pragma once

#include <glm/glm.hpp>

#include "techniques/texture.h"

namespace knurl {

// EXT_texture_sRGB's decode of one channel value in [0, 1].
double SrgbToLinear(double encoded);

// The wrap mode applied to texel index i of a level `size` texels wide (see above).
int WrapTexelIndex(int i, int size, WrapMode wrap);

// Texel (x, y) of `level` after wrapping, decoded (sRGB) and divided by 255: texelFetch plus wrap.
glm::vec4 FetchTexel(const Texture& texture, int level, int x, int y);

// GL_LINEAR on one level: the four texels around uv * size - 0.5, weighted by the fractions.
glm::vec4 SampleBilinear(const Texture& texture, int level, glm::vec2 uv);

// GL's lambda without bias or clamping: log2(rho), rho = max(|ddx_uv * size|, |ddy_uv * size|)
// with size = (width, height) of level 0 and |.| the Euclidean length (GL 4.5 equation 8.7).
// -infinity for zero derivatives.
float TextureLod(const Texture& texture, glm::vec2 ddx_uv, glm::vec2 ddy_uv);

// textureLod: lod <= 0 (or NaN) is magnification, bilinear on level 0; otherwise lod is clamped to
// levels - 1 and the bilinear samples of levels floor(lod) and floor(lod) + 1 are blended by the
// fraction of lod.
glm::vec4 SampleAtLod(const Texture& texture, glm::vec2 uv, float lod);

// texture() / textureGrad(): SampleAtLod at TextureLod(ddx_uv, ddy_uv).
glm::vec4 SampleTrilinear(const Texture& texture, glm::vec2 uv, glm::vec2 ddx_uv, glm::vec2 ddy_uv);

// EXT_texture_filter_anisotropic: with Px = |ddx_uv * size|, Py = |ddy_uv * size|,
// N = min(ceil(Pmax / Pmin), max_aniso) samples (max_aniso when Pmin = 0 < Pmax, 1 when both are
// 0) at uv + major * (i / (N + 1) - 1/2), i = 1..N, where major is the derivative with the larger
// footprint; each is SampleAtLod at log2(Pmax / N), and the result is their average.
// max_aniso = 1 is SampleTrilinear.
glm::vec4 SampleAnisotropic(const Texture& texture, glm::vec2 uv, glm::vec2 ddx_uv,
                            glm::vec2 ddy_uv, int max_aniso);

}  // namespace knurl
