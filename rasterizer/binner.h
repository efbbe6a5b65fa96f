// Binner: the front end's sink. Takes clip-space triangles from a geometry source, clips them,
// sets them up and appends each to the list of every 64x64 tile its bounding box touches. One Binner
// holds one chunk of one draw; chunks are filled in parallel and consumed in order, so the image does
// not depend on the thread count. Storage is reused from frame to frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "rasterizer/clip_vertex.h"
#include "rasterizer/triangle_setup.h"

namespace knurl {

// Readable bytes past the last record of an arena: the visibility pass loads each lane's record
// 64 bytes at a time, and the last load may pass the record's end.
constexpr size_t kArenaReadPadding = 64;

struct BinnerConfig {
  Viewport viewport;
  int tiles_x = 0;
  int tiles_y = 0;
  int varying_count = 0;
  CullMode cull = CullMode::kBack;
  float guard_band = 1.0f;
};

class Binner {
 public:
  void Reset(const BinnerConfig& config);

  void Add(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c);
  // An indexed batch (e.g. one tessellated patch): vertices are classified against the clip
  // planes and projected once each, the triangles filtered in SIMD (triangle_filter.h); only
  // triangles that cross a plane go through the clipper.
  void AddIndexed(std::span<const ClipVertex> vertices, std::span<const uint32_t> triangles);

  // Triangles binned to `tile`, as byte offsets into Arena().
  const std::vector<uint32_t>& TileList(int tile) const { return tile_lists_[tile]; }
  // Whether TileList(tile) is not empty, from a bit per tile: a frame's tiles ask each chunk, and
  // the lists' own headers (24 bytes a tile in every chunk's binner) were a cache miss each.
  bool Touches(int tile) const { return (touched_bits_[tile / 64] >> (tile % 64)) & 1; }
  const std::byte* Arena() const { return arena_.data(); }
  size_t ArenaBytes() const { return arena_used_; }
  size_t SubmittedTriangles() const { return submitted_; }
  size_t SetUpTriangles() const { return set_up_; }

 private:
  void ReserveRecords(size_t count);  // room in the arena for count more records
  void SetupAndBin(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c);
  void SetupAndBinUnclipped(std::span<const uint32_t> corners);  // three per triangle, none clipped
  void Bin(size_t offset);
  std::vector<ScreenVertex> projected_;
  std::vector<int32_t> fixed_xy_;  // projected_ positions as the triangle filter reads them
  std::vector<uint32_t> outcodes_;
  std::vector<uint32_t> kept_corners_;  // of the triangles of an indexed batch past the filter, three each

  BinnerConfig config_;
  size_t record_bytes_ = 0;
  std::vector<std::byte> arena_;  // records in [0, arena_used_)
  size_t arena_used_ = 0;
  std::vector<std::vector<uint32_t>> tile_lists_;
  std::vector<uint64_t> touched_bits_;  // a bit per tile with a non-empty list (Touches; Reset clears those)
  size_t submitted_ = 0;
  size_t set_up_ = 0;
};

}  // namespace knurl
