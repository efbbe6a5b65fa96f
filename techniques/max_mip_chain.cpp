// Builds the max-mip chain of max_mip_chain.h from level 0 of a height texture: depth bytes per
// level-0 cell, then each coarser level as the minimum of its 2x2 children.
#include "techniques/max_mip_chain.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace knurl {
namespace {

uint32_t Replicated(uint32_t depth) { return PackRgba8(depth, depth, depth, depth); }

uint32_t MinByte(uint32_t cell) {
  return std::min({cell & 0xFFu, (cell >> 8) & 0xFFu, (cell >> 16) & 0xFFu, cell >> 24});
}

}  // namespace

MaxMipChain::MaxMipChain(const Texture& height, bool depth_convention, ExactSurface surface) {
  if (height.levels.empty()) throw std::invalid_argument("height map '" + height.name + "': no texels");
  if (height.wrap != WrapMode::kRepeat) {
    throw std::invalid_argument("height map '" + height.name +
                                "': relief-exact needs repeat wrap (its rays cross texture borders)");
  }
  const TextureLevel& level0 = height.levels[0];
  const int w0 = level0.width, h0 = level0.height;
  std::vector<int> widths{w0}, heights{h0};
  while (widths.back() > 1 || heights.back() > 1) {
    widths.push_back((widths.back() + 1) / 2);  // a partial last cell keeps the odd texel
    heights.push_back((heights.back() + 1) / 2);
  }
  if (widths.size() > static_cast<size_t>(kMaxMipLevels)) {
    throw std::invalid_argument("height map '" + height.name + "': too large for the max-mip chain");
  }
  size_t total = 0;
  view_.level_count = static_cast<int>(widths.size());
  for (int k = 0; k < view_.level_count; ++k) {
    view_.level_offset[k] = static_cast<int32_t>(total);
    view_.level_width[k] = widths[k];
    view_.level_height[k] = heights[k];
    total += static_cast<size_t>(widths[k]) * heights[k];
  }
  storage_ = hwy::AllocateAligned<uint32_t>(total);
  uint32_t* cells = storage_.get();

  const auto depth = [&](int x, int y) {
    const uint32_t r = level0.texels[static_cast<size_t>(y % h0) * w0 + x % w0] & 0xFFu;
    return depth_convention ? r : 255u - r;
  };
  for (int y = 0; y < h0; ++y) {
    for (int x = 0; x < w0; ++x) {
      cells[static_cast<size_t>(y) * w0 + x] = surface == ExactSurface::kBilinear
                                                   ? PackRgba8(depth(x, y), depth(x + 1, y), depth(x, y + 1), depth(x + 1, y + 1))
                                                   : Replicated(depth(x, y));
    }
  }
  for (int k = 1; k < view_.level_count; ++k) {
    const uint32_t* child = cells + view_.level_offset[k - 1];
    uint32_t* parent = cells + view_.level_offset[k];
    const int cw = widths[k - 1], ch = heights[k - 1];
    for (int y = 0; y < heights[k]; ++y) {
      for (int x = 0; x < widths[k]; ++x) {
        uint32_t bound = 255;
        for (int dy = 0; dy < 2 && 2 * y + dy < ch; ++dy) {
          for (int dx = 0; dx < 2 && 2 * x + dx < cw; ++dx) {
            bound = std::min(bound, MinByte(child[static_cast<size_t>(2 * y + dy) * cw + 2 * x + dx]));
          }
        }
        parent[static_cast<size_t>(y) * widths[k] + x] = Replicated(bound);
      }
    }
  }
  for (int k = view_.level_count; k < kMaxMipLevels; ++k) {
    view_.level_offset[k] = view_.level_offset[view_.level_count - 1];
    view_.level_width[k] = 1;
    view_.level_height[k] = 1;
  }
  view_.cells = cells;
  view_.surface = surface;
  view_.width = static_cast<float>(w0);
  view_.height = static_cast<float>(h0);
  view_.power_of_two = (w0 & (w0 - 1)) == 0 && (h0 & (h0 - 1)) == 0;
}

}  // namespace knurl
