// Tile clear: a scratch or frame tile's colour (float planes or RGBA8 words) and depth set to the
// clear before its first draw, with the widest stores the CPU has (Highway dynamic dispatch): every
// touched tile of a frame is cleared, 80 KB each (32 KB with RGBA8 words).
#pragma once

#include <cstdint>

#include <glm/vec4.hpp>

namespace knurl {

// Depth to 1 and colour to `top`, or, where `bottom` differs, to the vertical gradient from `top`
// at the frame's first row to `bottom` at its last (pixel centres), for the tile whose top row is
// frame row `tile_y0` of a frame `frame_height` rows high. `color`: 4 planes of kPixelsPerTile
// floats, `depth`: one; both vector-aligned.
void ClearTileBuffers(float* color, float* depth, const glm::vec4& top, const glm::vec4& bottom, int tile_y0,
                      int frame_height);
// The same for a tile whose colour is kPixelsPerTile linear RGBA8 words (vector-aligned): each clear
// colour quantised as the resolve of the float tile would.
void ClearTileRgba8(uint32_t* words, float* depth, const glm::vec4& top, const glm::vec4& bottom, int tile_y0,
                    int frame_height);

}  // namespace knurl
