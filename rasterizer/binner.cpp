#include "rasterizer/binner.h"

#include <algorithm>
#include <stdexcept>

#include "rasterizer/clipper.h"
#include "rasterizer/triangle_filter.h"
#include "rasterizer/triangle_setup_batch.h"
#include "rasterizer/vertex_projection.h"

namespace knurl {

// Arena offsets are 32-bit: a chunk may hold at most 4 GiB of set-up triangles.
constexpr size_t kMaxArenaBytes = size_t{1} << 32;

void Binner::Reset(const BinnerConfig& config) {
  for (size_t word = 0; word < touched_bits_.size(); ++word) {
    for (uint64_t bits = touched_bits_[word]; bits != 0; bits &= bits - 1) {
      tile_lists_[word * 64 + static_cast<size_t>(__builtin_ctzll(bits))].clear();
    }
    touched_bits_[word] = 0;
  }
  config_ = config;
  tile_lists_.resize(static_cast<size_t>(config.tiles_x) * config.tiles_y);
  touched_bits_.resize((tile_lists_.size() + 63) / 64);
  // Rounded to 8 bytes so every record's int64 edge constants stay aligned.
  record_bytes_ = (TriangleSetupBytes(config.varying_count) + 7) & ~size_t{7};
  arena_used_ = 0;  // the storage stays: records are written over, never zeroed
  submitted_ = 0;
  set_up_ = 0;
}

void Binner::Add(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c) {
  ++submitted_;
  if (TriviallyOutside(a, b, c, config_.guard_band)) return;
  if (!NeedsClipping(a, b, c, config_.guard_band)) {
    SetupAndBin(a, b, c);
    return;
  }
  ClippedPolygon polygon;
  ClipTriangle(a, b, c, config_.varying_count, config_.guard_band, polygon);
  for (int i = 1; i + 1 < polygon.count; ++i) {
    SetupAndBin(polygon.vertices[0], polygon.vertices[i], polygon.vertices[i + 1]);
  }
}

void Binner::ReserveRecords(size_t count) {
  const size_t needed = arena_used_ + count * record_bytes_ + kArenaReadPadding;
  if (needed <= arena_.size()) return;
  if (needed > kMaxArenaBytes) throw std::length_error("binner: a chunk exceeded 4 GiB of triangles");
  // Grown geometrically: a resize per triangle would zero every record first.
  arena_.resize(std::min(std::max({2 * arena_.size(), arena_used_ + 64 * record_bytes_, needed}), kMaxArenaBytes));
}

void Binner::SetupAndBin(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c) {
  ReserveRecords(1);
  // Set up in place; a rejected triangle leaves the space to the next one.
  auto* record = reinterpret_cast<TriangleSetup*>(arena_.data() + arena_used_);
  if (!SetupTriangle(a, b, c, config_.varying_count, config_.viewport, config_.cull, *record)) return;
  Bin(arena_used_);
  arena_used_ += record_bytes_;
}

void Binner::SetupAndBinUnclipped(std::span<const uint32_t> corners) {
  ReserveRecords(corners.size() / 3);
  const size_t written = SetupProjectedTriangles(projected_, corners, config_.varying_count, config_.viewport,
                                                 config_.cull, arena_.data() + arena_used_, record_bytes_);
  for (size_t i = 0; i < written; ++i, arena_used_ += record_bytes_) Bin(arena_used_);
}

void Binner::Bin(size_t offset) {
  const auto* setup = reinterpret_cast<const TriangleSetup*>(arena_.data() + offset);
  ++set_up_;
  const int tx0 = setup->min_x / kTileSize, tx1 = setup->max_x / kTileSize;
  const int ty0 = setup->min_y / kTileSize, ty1 = setup->max_y / kTileSize;
  for (int ty = ty0; ty <= ty1; ++ty) {
    for (int tx = tx0; tx <= tx1; ++tx) {
      const int tile = ty * config_.tiles_x + tx;
      auto& list = tile_lists_[tile];
      touched_bits_[tile / 64] |= uint64_t{1} << (tile % 64);
      list.push_back(static_cast<uint32_t>(offset));
    }
  }
}

void Binner::AddIndexed(std::span<const ClipVertex> vertices, std::span<const uint32_t> triangles) {
  constexpr uint32_t kNotProjectable = 0x80;
  outcodes_.resize(vertices.size());
  projected_.resize(vertices.size());
  fixed_xy_.resize(2 * vertices.size());
  ProjectVertices(vertices, config_.viewport, config_.guard_band, kNotProjectable,
                  {outcodes_.data(), projected_.data(), fixed_xy_.data()});
  const size_t triangle_count = triangles.size() / 3;
  submitted_ += triangle_count;
  kept_corners_.resize(triangles.size());
  TriangleFilterOutput filtered{nullptr, kept_corners_.data()};
  const size_t kept =
      FilterTriangles({fixed_xy_.data(), triangles.data(), triangle_count, config_.viewport, config_.cull}, filtered);
  if (!filtered.unprojected) {  // no plane cuts any: a diced patch in view, the common case
    SetupAndBinUnclipped(std::span(kept_corners_).first(3 * kept));
    return;
  }
  // The triangles no plane cuts are set up together, those before a clipped one first, so the
  // tile lists keep the submission order.
  size_t unclipped_first = 0;  // of the kept triangles in kept_corners_ not yet set up
  for (size_t k = 0; k < kept; ++k) {
    const uint32_t* corner = &kept_corners_[3 * k];
    const uint32_t a = outcodes_[corner[0]], b = outcodes_[corner[1]], c = outcodes_[corner[2]];
    if ((a | b | c) == 0) continue;  // set up with its unclipped neighbours
    SetupAndBinUnclipped(std::span(kept_corners_).subspan(3 * unclipped_first, 3 * (k - unclipped_first)));
    unclipped_first = k + 1;
    if ((a & b & c & ~kNotProjectable) != 0) continue;  // outside one plane entirely
    --submitted_;  // Add counts it again
    Add(vertices[corner[0]], vertices[corner[1]], vertices[corner[2]]);
  }
  SetupAndBinUnclipped(std::span(kept_corners_).subspan(3 * unclipped_first, 3 * (kept - unclipped_first)));
}

}  // namespace knurl
