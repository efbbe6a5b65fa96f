// Tile resolve: one tile's swizzled float colour to RGBA8 rows of the output image, in SIMD.
// Called by the renderer right after a tile's last draw, while the tile is in cache.
#pragma once

#include <cstdint>

#include "rasterizer/resolve.h"  // Encoding8

namespace knurl {

struct TileRect {
  int x0, y0;  // pixel origin
  int width, height;  // pixels of the tile inside the image
};

// `tile_color`: 4 planes of kPixelsPerTile floats (frame_buffer.h layout). `rgba`: the whole image,
// `image_width` pixels per row, row 0 = top. `uniform_rows`: every row of the tile is one colour
// (a tile holding only the clear): each row's first pixel is converted and repeated, the same bytes
// at a fraction of the reads.
void ResolveTileRgba8(const float* tile_color, const TileRect& rect, int image_width, Encoding8 encoding,
                      uint8_t* rgba, bool uniform_rows = false);

}  // namespace knurl
