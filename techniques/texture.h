// Texture: a mip-mapped 2D image stored as packed RGBA8 texels, the format every sampler gathers from,
// or as RG8 (two bytes per texel) for two-channel tangent-space normal maps (ToRg8).
// Built by scenes/ (procedural generators, image loading); sampled by the fragment functors through
// techniques/texture_sampler-inl.h (SIMD) and techniques/texture_sampler_reference.h (scalar).
// Level k+1 is the 2x2 box filter of level k on the 8-bit values, (a + b + c + d + 2) >> 2 per channel,
// as bench-spec.md section 3.6 prescribes; odd sizes clamp the missing row/column.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace knurl {

enum class ColorSpace { kLinear, kSrgb };  // kSrgb: texels are decoded to linear before filtering
enum class WrapMode { kRepeat, kClamp, kMirror };

// Texel packing: R in bits 0-7, G in 8-15, B in 16-23, A in 24-31.
inline uint32_t PackRgba8(uint32_t r, uint32_t g, uint32_t b, uint32_t a) {
  return r | (g << 8) | (b << 16) | (a << 24);
}

// RG8 texel packing: R in bits 0-7, G in 8-15 (the low half of the RGBA8 packing).
inline uint16_t PackRg8(uint32_t r, uint32_t g) { return static_cast<uint16_t>(r | (g << 8)); }

enum class TexelFormat {
  kRgba8,  // 4 bytes per texel, in TextureLevel::texels
  kRg8,    // 2 bytes per texel, in TextureLevel::rg (texels stays empty)
};

struct TextureLevel {
  int width = 0;
  int height = 0;
  std::vector<uint32_t> texels;  // kRgba8: row-major, row 0 = t near 0 (v = 0), width * height entries
  std::vector<uint16_t> rg = {}; // kRg8: the same order, width * height entries

  // Texel i (row-major) as RGBA8 whatever the format; RG8 reads B = 0, A = 255.
  uint32_t Rgba(size_t i) const {
    return texels.empty() ? PackRgba8(rg[i] & 0xFFu, rg[i] >> 8, 0, 255) : texels[i];
  }
};

struct Texture {
  std::string name;  // for error messages
  int channels = 4;  // meaningful channels in the source (1-4); unused ones are 0 (alpha 255)
  TexelFormat format = TexelFormat::kRgba8;
  ColorSpace color_space = ColorSpace::kLinear;
  WrapMode wrap = WrapMode::kRepeat;
  std::vector<TextureLevel> levels;  // levels[0] is full resolution, the last one is 1x1

  int Width() const { return levels.empty() ? 0 : levels[0].width; }
  int Height() const { return levels.empty() ? 0 : levels[0].height; }
  // Bytes the texel vectors of every level hold (their capacity), the memory the texture occupies.
  size_t TexelBytes() const;
};

// Builds the full mip chain (down to 1x1) below `level0` with the spec's rounding box filter.
Texture MakeMipmappedTexture(TextureLevel level0, int channels, ColorSpace color_space,
                             WrapMode wrap, std::string name);

// The R and G channels of every level of an RGBA8 texture in RG8 storage (2 bytes per texel): what a
// two-channel tangent-space normal map keeps. The box filter works per channel, so these are the
// levels MakeMipmappedTexture would build from the RG8 level 0. Throws std::invalid_argument naming
// the texture if it is sRGB (a normal map is linear) or not RGBA8.
Texture ToRg8(const Texture& rgba);

}  // namespace knurl
