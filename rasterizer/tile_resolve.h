// Tile resolve: one tile's swizzled colour (float planes, or RGBA8 words already quantised) to RGBA8
// rows of the output image, in SIMD. Called right after a tile's last draw, while it is in cache.
#pragma once

#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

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
// On AVX-512 and AVX2, whole-width tiles whose rows start on 64-byte lines are written a line at a
// time (AVX2: with streaming stores, no read of the image's lines first): give the image that
// alignment (Rgba8Image).
void ResolveTileRgba8(const float* tile_color, const TileRect& rect, int image_width, Encoding8 encoding,
                      uint8_t* rgba, bool uniform_rows = false);

// A finished tile as Renderer::RenderFrame hands it to its tile_done: the colour either as the four
// float planes (`color`) or as linear RGBA8 words, R in the low byte (`rgba8`, when the caller asked
// for them and the frame rendered in scratch tiles), both swizzled (frame_buffer.h); the depth; and
// `untouched`: no triangle reached the tile, so it holds the frame's clear (each row one colour).
struct FinishedTile {
  const float* color = nullptr;
  const uint32_t* rgba8 = nullptr;
  const float* depth = nullptr;
  bool untouched = false;
};

// ResolveTileRgba8 of whichever colour the tile holds. RGBA8 words are linear already: `encoding`
// must then be kLinear (std::invalid_argument otherwise).
void ResolveFinishedTile(const FinishedTile& tile, const TileRect& rect, int image_width, Encoding8 encoding,
                         uint8_t* rgba);

// An RGBA8 image on 64-byte lines: every tile row starts on a line when the width is a multiple
// of 16 pixels (1920 is).
template <class T>
struct CacheLineAllocator {
  using value_type = T;
  CacheLineAllocator() = default;
  template <class U>
  explicit CacheLineAllocator(const CacheLineAllocator<U>&) {}
  T* allocate(size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t{64})); }
  void deallocate(T* p, size_t) { ::operator delete(p, std::align_val_t{64}); }
  bool operator==(const CacheLineAllocator&) const = default;
};
using Rgba8Image = std::vector<uint8_t, CacheLineAllocator<uint8_t>>;

}  // namespace knurl
