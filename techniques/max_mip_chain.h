// MaxMipChain: the maximum-mipmap (quadtree) of a height field that relief-exact traverses (Tevs,
// Ihrke & Seidel 2008; Drobot 2009), kept in depth (d = 1 - height, the parallax family's
// convention) so a cell's bound is its minimum depth. Built once per height texture, surface model
// and convention, and cached beside the texture's other packed forms (scene_renderer.h).
//
// Cells live in "level-0 cell" coordinates X = u W - 0.5 for the bilinear surface (cell i spans the
// texel centres i and i + 1, so the bilinear patch inside it has exactly four corners) or X = u W
// for the texel-flat surface (cell i is texel i). Each cell is one uint32 of four depth bytes:
//   level 0, bilinear:   d of texels (x, y), (x+1, y), (x, y+1), (x+1, y+1), repeat-wrapped;
//   level 0, texel-flat: d of texel (x, y) four times;
//   level k > 0:         the minimum depth of its (up to) 2x2 children, four times.
// A coarser cell of level k covers level-0 cells [i 2^k, min((i+1) 2^k, W)) (odd sizes: the last
// cell is partial). Needs a repeat-wrapped texture: the traversal lets rays cross texture borders.
#pragma once

#include <cstdint>

#include <hwy/aligned_allocator.h>

#include "techniques/texture.h"
#include "techniques/texture_view.h"

namespace knurl {

enum class ExactSurface { kBilinear, kTexelFlat };

struct MaxMipView {
  const uint32_t* cells = nullptr;  // all levels, level k at cells + level_offset[k]
  int level_count = 0;
  ExactSurface surface = ExactSurface::kBilinear;
  float width = 1.0f, height = 1.0f;  // level-0 cells per texture tile (= texels)
  bool power_of_two = false;          // both sizes are powers of two
  alignas(64) int32_t level_offset[kMaxMipLevels] = {};
  alignas(64) int32_t level_width[kMaxMipLevels] = {};
  alignas(64) int32_t level_height[kMaxMipLevels] = {};
};

class MaxMipChain {
 public:
  // `depth_convention`: true if the texture's R channel already is depth (bright = deep).
  MaxMipChain(const Texture& height, bool depth_convention, ExactSurface surface);
  const MaxMipView& View() const { return view_; }

 private:
  hwy::AlignedFreeUniquePtr<uint32_t[]> storage_;
  MaxMipView view_;
};

}  // namespace knurl
