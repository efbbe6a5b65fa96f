#include "techniques/texture_view.h"

#include <cstring>
#include <stdexcept>

namespace knurl {
namespace {

constexpr size_t kSpareTexels = 16;

int WrapIndex(int i, int size, WrapMode wrap) {
  switch (wrap) {
    case WrapMode::kRepeat: return ((i % size) + size) % size;
    case WrapMode::kClamp: return i < 0 ? 0 : (i >= size ? size - 1 : i);
    case WrapMode::kMirror: {
      const int period = 2 * size;
      const int m = ((i % period) + period) % period;
      return m < size ? m : period - 1 - m;
    }
  }
  return 0;
}

bool PowerOfTwoRepeat(const Texture& texture) {
  const auto power_of_two = [](int n) { return n > 0 && (n & (n - 1)) == 0; };
  return texture.wrap == WrapMode::kRepeat && !texture.levels.empty() && power_of_two(texture.levels[0].width) &&
         power_of_two(texture.levels[0].height);
}

}  // namespace

size_t PackedTexture::LayOutLevels(const Texture& texture) {
  if (texture.levels.empty() || texture.levels.size() > kMaxMipLevels) {
    throw std::invalid_argument("texture '" + texture.name + "': no mip levels or too many");
  }
  view_.level_count = static_cast<int>(texture.levels.size());
  view_.color_space = texture.color_space;
  view_.wrap = texture.wrap;
  view_.power_of_two_repeat = PowerOfTwoRepeat(texture);
  size_t offset = 0;
  for (int k = 0; k < view_.level_count; ++k) {
    const TextureLevel& level = texture.levels[k];
    view_.level_offset[k] = static_cast<int32_t>(offset);
    view_.level_width[k] = level.width;
    view_.level_height[k] = level.height;
    view_.level_widthf[k] = static_cast<float>(level.width);
    view_.level_heightf[k] = static_cast<float>(level.height);
    offset += static_cast<size_t>(level.width) * level.height;
  }
  for (int k = view_.level_count; k < kMaxMipLevels; ++k) {
    view_.level_offset[k] = view_.level_offset[view_.level_count - 1];
    view_.level_width[k] = view_.level_width[view_.level_count - 1];
    view_.level_height[k] = view_.level_height[view_.level_count - 1];
    view_.level_widthf[k] = view_.level_widthf[view_.level_count - 1];
    view_.level_heightf[k] = view_.level_heightf[view_.level_count - 1];
  }
  return offset;
}

void PackedTexture::Allocate(size_t words) {
  allocated_bytes_ = words * sizeof(uint32_t);
  storage_ = hwy::AllocateAligned<uint32_t>(words);
  std::memset(storage_.get(), 0, allocated_bytes_);
}

PackedTexture::PackedTexture(const Texture& texture, Layout layout) {
  const size_t total = LayOutLevels(texture);
  if (layout == Layout::kRgba8VerticalPairs && !CanPairVertically(texture)) {
    throw std::invalid_argument("texture '" + texture.name +
                                "': vertical texel pairs need linear RGBA8 repeating on power-of-two sizes");
  }
  // 16 spare texels: a gather never reads past the end even for a garbage lane index (RG8 gathers
  // read 4 bytes at a texel's 2, so the last texel needs 2 bytes after it too).
  const size_t bytes_per_texel = layout == Layout::kRg8 ? 2 : layout == Layout::kRgba8VerticalPairs ? 8 : 4;
  Allocate(((total + kSpareTexels) * bytes_per_texel + sizeof(uint32_t) - 1) / sizeof(uint32_t));
  uint8_t* const bytes = reinterpret_cast<uint8_t*>(storage_.get());
  view_.format = layout == Layout::kRg8 ? TexelFormat::kRg8 : TexelFormat::kRgba8;
  for (int k = 0; k < view_.level_count; ++k) {
    const TextureLevel& level = texture.levels[k];
    const size_t offset = static_cast<size_t>(view_.level_offset[k]);
    uint32_t* dst = storage_.get() + offset;
    for (int y = 0; y < level.height; ++y) {
      for (int x = 0; x < level.width; ++x) {
        const size_t i = static_cast<size_t>(y) * level.width + x;
        switch (layout) {
          case Layout::kRgba8:
            dst[i] = level.Rgba(i);
            break;
          case Layout::kRg8: {
            const uint32_t texel = level.Rgba(i);
            bytes[2 * (offset + i)] = static_cast<uint8_t>(texel & 0xFFu);
            bytes[2 * (offset + i) + 1] = static_cast<uint8_t>((texel >> 8) & 0xFFu);
            break;
          }
          case Layout::kRgba8VerticalPairs: {
            const int y1 = WrapIndex(y + 1, level.height, texture.wrap);
            uint32_t* pair = storage_.get() + 2 * (offset + i);
            pair[0] = level.Rgba(i);
            pair[1] = level.Rgba(static_cast<size_t>(y1) * level.width + x);
            break;
          }
          case Layout::kHeightFootprint: {
            const int x1 = WrapIndex(x + 1, level.width, texture.wrap);
            const int y1 = WrapIndex(y + 1, level.height, texture.wrap);
            auto r = [&](int tx, int ty) { return level.Rgba(static_cast<size_t>(ty) * level.width + tx) & 0xFFu; };
            dst[i] = PackRgba8(r(x, y), r(x1, y), r(x, y1), r(x1, y1));
            break;
          }
        }
      }
    }
  }
  if (layout == Layout::kRg8) {
    view_.rg8 = bytes;
  } else {
    view_.texels = storage_.get();
  }
}

bool PackedTexture::CanPairVertically(const Texture& texture) {
  return texture.format == TexelFormat::kRgba8 && texture.color_space == ColorSpace::kLinear && PowerOfTwoRepeat(texture);
}

bool PackedTexture::CanPair(const Texture& first, const Texture& second) {
  if (first.levels.size() != second.levels.size() || first.wrap != second.wrap) return false;
  if (first.color_space != ColorSpace::kLinear || second.color_space != ColorSpace::kLinear) return false;
  if (first.format != TexelFormat::kRgba8 || second.format != TexelFormat::kRgba8) return false;
  for (size_t k = 0; k < first.levels.size(); ++k) {
    if (first.levels[k].width != second.levels[k].width || first.levels[k].height != second.levels[k].height) {
      return false;
    }
  }
  return true;
}

PackedTexture::PackedTexture(const Texture& first, const Texture& second) {
  if (!CanPair(first, second)) {
    throw std::invalid_argument("textures '" + first.name + "' and '" + second.name +
                                "' cannot be paired: they differ in size, levels, wrap, format or colour space");
  }
  // Both have first's level tables; they index pairs.
  const size_t total = LayOutLevels(first);
  Allocate(2 * (total + kSpareTexels));
  view_.format = TexelFormat::kRgba8;
  for (int k = 0; k < view_.level_count; ++k) {
    const TextureLevel& a = first.levels[k];
    const TextureLevel& b = second.levels[k];
    uint32_t* dst = storage_.get() + 2 * static_cast<size_t>(view_.level_offset[k]);
    for (size_t i = 0; i < static_cast<size_t>(a.width) * a.height; ++i) dst[2 * i] = a.Rgba(i), dst[2 * i + 1] = b.Rgba(i);
  }
  view_.texels = storage_.get();
}

}  // namespace knurl
