#include "techniques/texture_view.h"

#include <stdexcept>

namespace knurl {
namespace {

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

}  // namespace

PackedTexture::PackedTexture(const Texture& texture, Layout layout) {
  if (texture.levels.empty() || texture.levels.size() > kMaxMipLevels) {
    throw std::invalid_argument("texture '" + texture.name + "': no mip levels or too many");
  }
  size_t total = 0;
  for (const TextureLevel& level : texture.levels) total += level.texels.size();
  // 16 spare texels: a gather never reads past the end even for a garbage lane index.
  storage_ = hwy::AllocateAligned<uint32_t>(total + 16);
  view_.level_count = static_cast<int>(texture.levels.size());
  view_.color_space = texture.color_space;
  view_.wrap = texture.wrap;
  const auto power_of_two = [](int n) { return n > 0 && (n & (n - 1)) == 0; };
  view_.power_of_two_repeat = texture.wrap == WrapMode::kRepeat && power_of_two(texture.levels[0].width) &&
                              power_of_two(texture.levels[0].height);
  size_t offset = 0;
  for (int k = 0; k < view_.level_count; ++k) {
    const TextureLevel& level = texture.levels[k];
    view_.level_offset[k] = static_cast<int32_t>(offset);
    view_.level_width[k] = level.width;
    view_.level_height[k] = level.height;
    view_.level_widthf[k] = static_cast<float>(level.width);
    view_.level_heightf[k] = static_cast<float>(level.height);
    uint32_t* dst = storage_.get() + offset;
    for (int y = 0; y < level.height; ++y) {
      for (int x = 0; x < level.width; ++x) {
        if (layout == Layout::kRgba8) {
          dst[y * level.width + x] = level.texels[y * level.width + x];
          continue;
        }
        const int x1 = WrapIndex(x + 1, level.width, texture.wrap);
        const int y1 = WrapIndex(y + 1, level.height, texture.wrap);
        auto r = [&](int tx, int ty) { return level.texels[ty * level.width + tx] & 0xFFu; };
        dst[y * level.width + x] = PackRgba8(r(x, y), r(x1, y), r(x, y1), r(x1, y1));
      }
    }
    offset += level.texels.size();
  }
  for (int i = 0; i < 16; ++i) storage_[total + i] = 0;
  for (int k = view_.level_count; k < kMaxMipLevels; ++k) {
    view_.level_offset[k] = view_.level_offset[view_.level_count - 1];
    view_.level_width[k] = view_.level_width[view_.level_count - 1];
    view_.level_height[k] = view_.level_height[view_.level_count - 1];
    view_.level_widthf[k] = view_.level_widthf[view_.level_count - 1];
    view_.level_heightf[k] = view_.level_heightf[view_.level_count - 1];
  }
  view_.texels = storage_.get();
}

}  // namespace knurl
