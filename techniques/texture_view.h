// TextureView: a Texture's whole mip chain in one vector-aligned buffer with per-level tables, the
// layout the SIMD samplers gather from (a lane's level is just another index). Built once per
// texture and kept beside it; also builds the packed 2x2-footprint form of a height field and the
// two-byte RG8 form of a two-channel normal map.
#pragma once

#include <cstdint>

#include <hwy/aligned_allocator.h>

#include "techniques/texture.h"

namespace knurl {

constexpr int kMaxMipLevels = 16;  // 32768^2 at most; knurl refuses textures above 16384

struct TextureView {
  const uint32_t* texels = nullptr;  // kRgba8 / kHeightFootprint: all levels, level k at texels + level_offset[k]
  // kRg8: texel i (level offsets included) is bytes 2i (R) and 2i + 1 (G); `texels` is null.
  const uint8_t* rg8 = nullptr;
  TexelFormat format = TexelFormat::kRgba8;
  int level_count = 0;
  ColorSpace color_space = ColorSpace::kLinear;
  WrapMode wrap = WrapMode::kRepeat;
  // Repeat wrap on power-of-two sizes (every level then is one): the wrap is an AND of the texel
  // index, no division.
  bool power_of_two_repeat = false;
  alignas(64) int32_t level_offset[kMaxMipLevels] = {};
  alignas(64) int32_t level_width[kMaxMipLevels] = {};
  alignas(64) int32_t level_height[kMaxMipLevels] = {};
  alignas(64) float level_widthf[kMaxMipLevels] = {};
  alignas(64) float level_heightf[kMaxMipLevels] = {};
};

// Owns the buffer a TextureView points into.
class PackedTexture {
 public:
  enum class Layout {
    kRgba8,            // the texels as they are
    kHeightFootprint,  // byte j of texel (x, y) = R of (x, y), (x+1, y), (x, y+1), (x+1, y+1)
    kRg8,              // R and G only, 2 bytes per texel (B and A of an RGBA8 texture are dropped)
    // Two words per texel: word 2i texel (x, y), word 2i + 1 the texel below it, (x, y + 1) wrapped,
    // so one 128-bit load at texel i's pair fetches its whole bilinear footprint (SampleTrilinearVerticalPairs;
    // no other sampler reads this layout). Only for CanPairVertically textures (throws otherwise).
    kRgba8VerticalPairs,
  };
  PackedTexture() = default;
  PackedTexture(const Texture& texture, Layout layout);
  // Two linear RGBA8 textures of the same size, levels and wrap (a material's albedo and normal
  // maps, fetched at the same coordinate): texel i of `first` at word 2i of the view's `texels`,
  // of `second` at 2i + 1, so one 64-bit gather element fetches both (SampleTrilinearPair; no
  // other sampler reads this layout). Throws if the two do not match.
  PackedTexture(const Texture& first, const Texture& second);
  static bool CanPair(const Texture& first, const Texture& second);
  // Linear RGBA8 repeating on power-of-two sizes: only there is a footprint's bottom row always its
  // top row + 1 wrapped, the texel a vertical pair holds below (the sampler wraps by AND).
  static bool CanPairVertically(const Texture& texture);
  const TextureView& View() const { return view_; }
  bool Empty() const { return view_.level_count == 0; }
  // The size of the buffer the view points into: texels of every level plus the gather padding.
  size_t AllocatedBytes() const { return allocated_bytes_; }

 private:
  // The view's level tables for `texture` (throws on no or too many levels); returns its texels.
  size_t LayOutLevels(const Texture& texture);
  void Allocate(size_t words);  // zeroed
  hwy::AlignedFreeUniquePtr<uint32_t[]> storage_;
  TextureView view_;
  size_t allocated_bytes_ = 0;
};

}  // namespace knurl
