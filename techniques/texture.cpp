// Mip chain construction: consumes a full-resolution RGBA8 level, produces every level down to 1x1
// by the 2x2 rounding box filter of bench-spec.md 3.6. Works on the packed 8-bit values only (no
// colour-space conversion, no renormalisation), so every renderer that applies the same rule gets
// the same bytes.
#include "techniques/texture.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace knurl {
namespace {

uint32_t Channel(uint32_t texel, int channel) { return (texel >> (8 * channel)) & 0xFFu; }

// (a + b + c + d + 2) >> 2 per channel: the average rounded half up, never more than 255.
uint32_t BoxFilter(uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
  uint32_t result = 0;
  for (int channel = 0; channel < 4; ++channel) {
    const uint32_t sum =
        Channel(a, channel) + Channel(b, channel) + Channel(c, channel) + Channel(d, channel);
    result |= ((sum + 2) >> 2) << (8 * channel);
  }
  return result;
}

// Next level: each size halves (rounding down, at least 1). An odd size drops its last row/column;
// a size of 1 has no second row/column, so the filter clamps to the one that exists.
TextureLevel Downsample(const TextureLevel& src) {
  TextureLevel dst;
  dst.width = std::max(1, src.width / 2);
  dst.height = std::max(1, src.height / 2);
  dst.texels.resize(static_cast<size_t>(dst.width) * dst.height);
  for (int y = 0; y < dst.height; ++y) {
    const int y0 = std::min(2 * y, src.height - 1);
    const int y1 = std::min(2 * y + 1, src.height - 1);
    const uint32_t* row0 = &src.texels[static_cast<size_t>(y0) * src.width];
    const uint32_t* row1 = &src.texels[static_cast<size_t>(y1) * src.width];
    for (int x = 0; x < dst.width; ++x) {
      const int x0 = std::min(2 * x, src.width - 1);
      const int x1 = std::min(2 * x + 1, src.width - 1);
      dst.texels[static_cast<size_t>(y) * dst.width + x] =
          BoxFilter(row0[x0], row0[x1], row1[x0], row1[x1]);
    }
  }
  return dst;
}

}  // namespace

Texture MakeMipmappedTexture(TextureLevel level0, int channels, ColorSpace color_space,
                             WrapMode wrap, std::string name) {
  if (level0.width < 1 || level0.height < 1) {
    throw std::invalid_argument("texture '" + name + "': level 0 is " +
                                std::to_string(level0.width) + "x" + std::to_string(level0.height) +
                                ", needs at least 1x1");
  }
  if (level0.texels.size() != static_cast<size_t>(level0.width) * level0.height) {
    throw std::invalid_argument("texture '" + name + "': level 0 has " +
                                std::to_string(level0.texels.size()) + " texels, expected " +
                                std::to_string(level0.width) + "x" + std::to_string(level0.height));
  }
  if (channels < 1 || channels > 4) {
    throw std::invalid_argument("texture '" + name + "': " + std::to_string(channels) +
                                " channels, expected 1 to 4");
  }
  Texture texture;
  texture.name = std::move(name);
  texture.channels = channels;
  texture.color_space = color_space;
  texture.wrap = wrap;
  texture.levels.push_back(std::move(level0));
  while (texture.levels.back().width > 1 || texture.levels.back().height > 1) {
    texture.levels.push_back(Downsample(texture.levels.back()));
  }
  return texture;
}

size_t Texture::TexelBytes() const {
  size_t bytes = 0;
  for (const TextureLevel& level : levels) {
    bytes += level.texels.capacity() * sizeof(uint32_t) + level.rg.capacity() * sizeof(uint16_t);
  }
  return bytes;
}

Texture ToRg8(const Texture& rgba) {
  if (rgba.format != TexelFormat::kRgba8) {
    throw std::invalid_argument("texture '" + rgba.name + "': already two-channel");
  }
  if (rgba.color_space != ColorSpace::kLinear) {
    throw std::invalid_argument("texture '" + rgba.name + "': a two-channel normal map must be linear, not sRGB");
  }
  Texture rg;
  rg.name = rgba.name;
  rg.channels = std::min(rgba.channels, 2);
  rg.format = TexelFormat::kRg8;
  rg.color_space = rgba.color_space;
  rg.wrap = rgba.wrap;
  for (const TextureLevel& level : rgba.levels) {
    TextureLevel out{level.width, level.height, {}};
    out.rg.reserve(level.texels.size());  // exactly width * height: the memory test measures capacity
    for (const uint32_t texel : level.texels) out.rg.push_back(static_cast<uint16_t>(texel & 0xFFFFu));
    rg.levels.push_back(std::move(out));
  }
  return rg;
}

}  // namespace knurl
