#include "rasterizer/tile_resolve.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "rasterizer/tile_resolve.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/unorm8_words-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// A tile's RGBA8 words, Lanes(d) at a time from swizzled offset `offset`: converted from its four float
// planes, or loaded from a tile that holds words already.
struct PlaneWords {
  const float* HWY_RESTRICT color;
  template <class D>
  HWY_INLINE hn::Vec<hn::RebindToUnsigned<D>> operator()(D d, size_t offset) const {
    return Rgba8Words(d, hn::Load(d, color + offset), hn::Load(d, color + kPixelsPerTile + offset),
                      hn::Load(d, color + 2 * kPixelsPerTile + offset), hn::Load(d, color + 3 * kPixelsPerTile + offset));
  }
};
// sRGB: red, green and blue through LinearToSrgb8's table (SrgbTable: 32-bit entries, which the
// gathers read), alpha as PlaneWords converts it. clamp * 2^12 is exact, so the multiply-add rounds
// once, as LinearToSrgb8's multiply and add do.
struct SrgbWords {
  const float* HWY_RESTRICT color;
  const int32_t* HWY_RESTRICT table;
  template <class D>
  HWY_INLINE hn::Vec<hn::RebindToUnsigned<D>> operator()(D d, size_t offset) const {
    const hn::RebindToSigned<D> di;
    const hn::RebindToUnsigned<D> du;
    const auto encode = [&](const float* plane) {
      const auto clamped = ClampToUnit(d, hn::Load(d, plane + offset));
      const auto entry = TruncateInRange(d, hn::MulAdd(clamped, hn::Set(d, static_cast<float>(1 << kSrgbTableBits)), hn::Set(d, 0.5f)));
      return hn::BitCast(du, hn::GatherIndex(di, table, entry));
    };
    return hn::Or(hn::Or(encode(color), hn::ShiftLeft<8>(encode(color + kPixelsPerTile))),
                  hn::Or(hn::ShiftLeft<16>(encode(color + 2 * kPixelsPerTile)),
                         hn::ShiftLeft<24>(ToUnorm8(d, hn::Load(d, color + 3 * kPixelsPerTile + offset)))));
  }
};
struct StoredWords {
  const uint32_t* HWY_RESTRICT words;
  template <class D>
  HWY_INLINE hn::Vec<hn::RebindToUnsigned<D>> operator()(D, size_t offset) const {
    return hn::Load(hn::RebindToUnsigned<D>(), words + offset);
  }
};

// Where pixel (x, y) of the tile lies in the image, for the whole-row resolves below.
HWY_INLINE uint8_t* ImageAt(uint8_t* HWY_RESTRICT rgba, const TileRect& rect, size_t row_bytes, int x, int y) {
  return rgba + static_cast<size_t>(rect.y0 + y) * row_bytes + static_cast<size_t>(rect.x0 + x) * 4;
}

#if HWY_TARGET <= HWY_AVX3
// The 16 pixels of 4x4 block (bx, by) as RGBA8 words, row by row (lanes 4y .. 4y + 3: row y).
template <class Words>
HWY_INLINE __m512i BlockRows(const Words& words, int bx, int by) {
  const auto word = words(hn::Full512<float>(), static_cast<size_t>(SwizzledPixelOffset(bx, by)));
  const __m512i quad_to_row = _mm512_setr_epi32(0, 1, 4, 5, 2, 3, 6, 7, 8, 9, 12, 13, 10, 11, 14, 15);
  return _mm512_permutexvar_epi32(quad_to_row, word.raw);
}

// A whole-width tile on AVX-512 whose rows start on cache lines: 16x4 pixels at a time (4 blocks),
// the four blocks' rows transposed into 64-byte image rows, or, for uniform rows, each row's first
// pixel repeated over its four lines, one aligned store per line. Ordinary stores, not streaming
// ones: streamed lines had to reach memory at the end of every tile's task (TBB's atomic there
// waited for them, perf on Zen 5), and bench-sphere T, mostly untouched tiles, took 0.92x the
// frame at 1 thread and 0.93x at 2 with the lines going through the cache, bench-wall T 0.96x and
// 0.97x (December 24, RGBA8 tiles).
template <class Words>
void ResolveWholeTileRows(const Words& words, const TileRect& rect, size_t row_bytes, uint8_t* HWY_RESTRICT rgba,
                          bool uniform_rows) {
  const auto store = [&](int y, int x, __m512i pixels) {
    _mm512_store_si512(reinterpret_cast<__m512i*>(ImageAt(rgba, rect, row_bytes, x, y)), pixels);
  };
  for (int by = 0; by < rect.height; by += 4) {
    if (uniform_rows) {
      const __m512i rows = BlockRows(words, 0, by);
      for (int y = 0; y < 4 && by + y < rect.height; ++y) {
        const __m512i row = _mm512_permutexvar_epi32(_mm512_set1_epi32(4 * y), rows);
        for (int x = 0; x < kTileSize; x += 16) store(by + y, x, row);
      }
      continue;
    }
    for (int bx = 0; bx < kTileSize; bx += 16) {
      const __m512i rows[4] = {BlockRows(words, bx, by), BlockRows(words, bx + 4, by), BlockRows(words, bx + 8, by),
                               BlockRows(words, bx + 12, by)};
      // Image row y of these 16 pixels: the y-th 128-bit row of blocks 0, 1, 2, 3.
      const __m512i low01 = _mm512_shuffle_i32x4(rows[0], rows[1], _MM_SHUFFLE(1, 0, 1, 0));
      const __m512i low23 = _mm512_shuffle_i32x4(rows[2], rows[3], _MM_SHUFFLE(1, 0, 1, 0));
      const __m512i high01 = _mm512_shuffle_i32x4(rows[0], rows[1], _MM_SHUFFLE(3, 2, 3, 2));
      const __m512i high23 = _mm512_shuffle_i32x4(rows[2], rows[3], _MM_SHUFFLE(3, 2, 3, 2));
      const __m512i image_rows[4] = {_mm512_shuffle_i32x4(low01, low23, _MM_SHUFFLE(2, 0, 2, 0)),
                                     _mm512_shuffle_i32x4(low01, low23, _MM_SHUFFLE(3, 1, 3, 1)),
                                     _mm512_shuffle_i32x4(high01, high23, _MM_SHUFFLE(2, 0, 2, 0)),
                                     _mm512_shuffle_i32x4(high01, high23, _MM_SHUFFLE(3, 1, 3, 1))};
      for (int y = 0; y < 4 && by + y < rect.height; ++y) store(by + y, bx, image_rows[y]);
    }
  }
}
#elif HWY_TARGET == HWY_AVX2
// Rows 2h and 2h + 1 of 4x4 block (bx, by) as RGBA8 words: the first row in the low 128 bits.
template <class Words>
HWY_INLINE __m256i BlockRowPair(const Words& words, int bx, int by, int h) {
  const auto word = words(hn::Full256<float>(), static_cast<size_t>(SwizzledPixelOffset(bx, by) + 8 * h));
  return _mm256_permutevar8x32_epi32(word.raw, _mm256_setr_epi32(0, 1, 4, 5, 2, 3, 6, 7));
}

// The AVX2 form of the above, but with streaming stores, as measured on Zen 3 before the RGBA8 tiles
// (not since): a 64-byte image line is two 32-byte streaming stores (the core's write-combining
// buffer joins them, so the line is not read first).
template <class Words>
void ResolveWholeTileRows(const Words& words, const TileRect& rect, size_t row_bytes, uint8_t* HWY_RESTRICT rgba,
                          bool uniform_rows) {
  const auto stream = [&](int y, int x, __m256i pixels) {
    _mm256_stream_si256(reinterpret_cast<__m256i*>(ImageAt(rgba, rect, row_bytes, x, y)), pixels);
  };
  for (int by = 0; by < rect.height; by += 4) {
    if (uniform_rows) {
      for (int y = 0; y < 4 && by + y < rect.height; ++y) {
        const __m256i pair = BlockRowPair(words, 0, by, y / 2);
        const __m256i row = _mm256_permutevar8x32_epi32(pair, _mm256_set1_epi32(4 * (y % 2)));
        for (int x = 0; x < kTileSize; x += 8) stream(by + y, x, row);
      }
      continue;
    }
    for (int bx = 0; bx < kTileSize; bx += 16) {
      for (int h = 0; h < 2; ++h) {
        const __m256i pairs[4] = {BlockRowPair(words, bx, by, h), BlockRowPair(words, bx + 4, by, h),
                                  BlockRowPair(words, bx + 8, by, h), BlockRowPair(words, bx + 12, by, h)};
        // The first row of each block's pair in its low 128 bits, the second in its high.
        const int y = by + 2 * h;
        if (y < rect.height) {
          stream(y, bx, _mm256_permute2x128_si256(pairs[0], pairs[1], 0x20));
          stream(y, bx + 8, _mm256_permute2x128_si256(pairs[2], pairs[3], 0x20));
        }
        if (y + 1 < rect.height) {
          stream(y + 1, bx, _mm256_permute2x128_si256(pairs[0], pairs[1], 0x31));
          stream(y + 1, bx + 8, _mm256_permute2x128_si256(pairs[2], pairs[3], 0x31));
        }
      }
    }
  }
  _mm_sfence();  // streamed lines reach memory before the tile is reported done
}
#endif

// `uniform_rows`: only the first column of 4x4 blocks is converted, the rows' first pixels repeated.
template <class Words>
void ResolveTileWords(const Words& words, const TileRect& rect, int image_width, uint8_t* HWY_RESTRICT rgba,
                      bool uniform_rows) {
  const hn::CappedTag<float, 16> d;
  const hn::RebindToUnsigned<decltype(d)> du;
  const size_t n = hn::Lanes(d);
  const size_t row_bytes = static_cast<size_t>(image_width) * 4;
#if HWY_TARGET <= HWY_AVX3 || HWY_TARGET == HWY_AVX2
  const uintptr_t first_row = reinterpret_cast<uintptr_t>(rgba + static_cast<size_t>(rect.y0) * row_bytes) + rect.x0 * 4u;
  if (rect.width == kTileSize && first_row % 64 == 0 && row_bytes % 64 == 0) {
    ResolveWholeTileRows(words, rect, row_bytes, rgba, uniform_rows);
    return;
  }
#endif
  alignas(64) uint32_t packed[16];
  const int converted_width = uniform_rows ? std::min(rect.width, 4) : rect.width;
  for (int by = 0; by < rect.height; by += 4) {
    for (int bx = 0; bx < converted_width; bx += 4) {
      const int offset = SwizzledPixelOffset(bx, by);
      for (size_t i = 0; i < 16; i += n) hn::Store(words(d, offset + i), du, packed + i);
      // Quad-major lanes to rows: row y of the block holds lanes of quads (0|1) or (2|3).
      for (int y = 0; y < 4 && by + y < rect.height; ++y) {
        uint8_t* row = rgba + static_cast<size_t>(rect.y0 + by + y) * row_bytes + static_cast<size_t>(rect.x0 + bx) * 4;
        const uint32_t* left = packed + (y / 2) * 8 + (y % 2) * 2;  // quad 0 or 2, its row y % 2
        if (bx + 4 <= converted_width) {
          std::memcpy(row, left, 8);
          std::memcpy(row + 8, left + 4, 8);
        } else {
          for (int x = 0; x < 4 && bx + x < converted_width; ++x) std::memcpy(row + 4 * x, left + (x / 2) * 4 + x % 2, 4);
        }
      }
    }
  }
  if (!uniform_rows) return;
  for (int y = 0; y < rect.height; ++y) {
    uint8_t* row = rgba + static_cast<size_t>(rect.y0 + y) * row_bytes + static_cast<size_t>(rect.x0) * 4;
    for (int x = converted_width; x < rect.width; ++x) std::memcpy(row + 4 * x, row, 4);
  }
}

void ResolveTileLinear(const float* HWY_RESTRICT color, const TileRect& rect, int image_width,
                       uint8_t* HWY_RESTRICT rgba, bool uniform_rows) {
  ResolveTileWords(PlaneWords{color}, rect, image_width, rgba, uniform_rows);
}
void ResolveTileSrgb(const float* HWY_RESTRICT color, const int32_t* HWY_RESTRICT table, const TileRect& rect,
                     int image_width, uint8_t* HWY_RESTRICT rgba, bool uniform_rows) {
  ResolveTileWords(SrgbWords{color, table}, rect, image_width, rgba, uniform_rows);
}
void ResolveTileStoredWords(const uint32_t* HWY_RESTRICT words, const TileRect& rect, int image_width,
                            uint8_t* HWY_RESTRICT rgba, bool uniform_rows) {
  ResolveTileWords(StoredWords{words}, rect, image_width, rgba, uniform_rows);
}

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace knurl {
HWY_EXPORT(ResolveTileLinear);
HWY_EXPORT(ResolveTileStoredWords);
HWY_EXPORT(ResolveTileSrgb);

void ResolveTileRgba8(const float* tile_color, const TileRect& rect, int image_width, Encoding8 encoding,
                      uint8_t* rgba, bool uniform_rows) {
  if (encoding == Encoding8::kLinear) {
    HWY_DYNAMIC_DISPATCH(ResolveTileLinear)(tile_color, rect, image_width, rgba, uniform_rows);
    return;
  }
  HWY_DYNAMIC_DISPATCH(ResolveTileSrgb)(tile_color, SrgbTable(), rect, image_width, rgba, uniform_rows);
}

void ResolveFinishedTile(const FinishedTile& tile, const TileRect& rect, int image_width, Encoding8 encoding,
                         uint8_t* rgba) {
  if (!tile.rgba8) {
    ResolveTileRgba8(tile.color, rect, image_width, encoding, rgba, tile.untouched);
    return;
  }
  if (encoding != Encoding8::kLinear) throw std::invalid_argument("an RGBA8 tile holds linear colour only");
  HWY_DYNAMIC_DISPATCH(ResolveTileStoredWords)(tile.rgba8, rect, image_width, rgba, tile.untouched);
}

}  // namespace knurl
#endif
