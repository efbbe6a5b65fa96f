#include "rasterizer/renderer.h"

#include <algorithm>
#include <stdexcept>
#include <thread>

#include <hwy/aligned_allocator.h>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "rasterizer/clipper.h"
#include "rasterizer/tile_clear.h"
#include "rasterizer/thread_sanitizer.h"

namespace knurl {
namespace {

// Chunks binned before the tiles are drained: 8 per thread keeps both threads busy with uneven
// chunks while bounding binned memory to a few dozen chunks.
constexpr size_t kChunksPerWavePerThread = 8;

struct ChunkRef {
  size_t draw;
  size_t chunk;
};

}  // namespace

// A tile's colour and depth, for frames resolved tile by tile: stays in the core's L2. It remembers
// the clear it holds while no triangle has touched it since, so the empty tiles of a frame (most of
// them, around a small object) are not cleared again.
struct ScratchTile {
  ScratchTile()
      : color(hwy::AllocateAligned<float>(4 * kPixelsPerTile)), depth(hwy::AllocateAligned<float>(kPixelsPerTile)) {}
  // A flat clear is the same in every tile; a gradient only in tiles of the same rows and frame.
  bool Holds(const ClearColor& clear, int tile_y0, int frame_height) const {
    return holds_clear && clear.top == held.top && clear.bottom == held.bottom &&
           (clear.top == clear.bottom || (tile_y0 == held_y0 && frame_height == held_height));
  }
  void Remember(const ClearColor& clear, int tile_y0, int frame_height) {
    holds_clear = true, held = clear, held_y0 = tile_y0, held_height = frame_height;
  }
  hwy::AlignedFreeUniquePtr<float[]> color, depth;
  bool holds_clear = false;
  ClearColor held{glm::vec4(0.0f)};
  int held_y0 = 0, held_height = 0;
};

struct Renderer::Impl {
  explicit Impl(int threads) : arena(threads) {
    // TBB's worker pool defaults to the core count; asking for more threads (tests of determinism
    // use 8 on 2 cores) must raise that limit, or the arena silently gets fewer.
    if (threads > static_cast<int>(std::thread::hardware_concurrency())) {
      more_workers = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                           static_cast<size_t>(threads));
    }
  }
  std::unique_ptr<tbb::global_control> more_workers;
  tbb::task_arena arena;
  tbb::enumerable_thread_specific<ScratchTile> scratch;
  std::vector<std::unique_ptr<Binner>> binners;  // one per chunk slot of a wave, reused
};

Renderer::Renderer(int threads)
    : threads_(threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))),
      impl_(std::make_unique<Impl>(threads_)) {}

Renderer::~Renderer() = default;

FrameStats Renderer::RenderFrame(FrameBuffer& target, const ClearColor& clear,
                                 std::span<const DrawCommand> draws, OutputChannel output,
                                 const TileDone& tile_done) {
  FrameStats stats;
  for (const DrawCommand& draw : draws) {
    if (draw.geometry->VaryingCount() > kMaxVaryings) {
      throw std::invalid_argument("draw has more than kMaxVaryings varyings");
    }
  }
  const size_t wave_size = kChunksPerWavePerThread * static_cast<size_t>(threads_);
  const float guard_band = GuardBandNdc(target.Width(), target.Height());
  const int tile_count = target.TileCount();
  // The arena may run the frame on one of its own threads.
  ForkJoinEdges frame_edges;
  frame_edges.Fork();
  impl_->arena.execute([&] {
    frame_edges.EnterBody();
    std::vector<ChunkRef> chunks;
    for (size_t d = 0; d < draws.size(); ++d) {
      draws[d].geometry->Prepare();
      const size_t count = draws[d].geometry->ChunkCount();
      for (size_t c = 0; c < count; ++c) chunks.push_back({d, c});
    }
    while (impl_->binners.size() < std::min(wave_size, std::max<size_t>(chunks.size(), 1))) {
      impl_->binners.push_back(std::make_unique<Binner>());
    }
    const bool use_scratch = tile_done && chunks.size() <= wave_size;
    if (!use_scratch) target.EnsureStorage();
    size_t first = 0;
    bool cleared = false;
    do {
      const size_t last = std::min(chunks.size(), first + wave_size);
      // Front end: each chunk into its own binner.
      ForkJoinEdges front_end;
      front_end.Fork();
      tbb::parallel_for(
          tbb::blocked_range<size_t>(first, last, 1),
          [&](const tbb::blocked_range<size_t>& range) {
            front_end.EnterBody();
            for (size_t i = range.begin(); i != range.end(); ++i) {
              const DrawCommand& draw = draws[chunks[i].draw];
              Binner& binner = *impl_->binners[i - first];
              BinnerConfig config;
              config.viewport = {target.Width(), target.Height()};
              config.tiles_x = target.TilesX();
              config.tiles_y = target.TilesY();
              config.varying_count = draw.geometry->VaryingCount();
              config.cull = draw.state.cull;
              config.guard_band = guard_band;
              binner.Reset(config);
              draw.geometry->EmitChunk(chunks[i].chunk, binner);
            }
            front_end.LeaveBody();
          },
          tbb::simple_partitioner());
      front_end.Join();
      size_t wave_bytes = 0;
      for (size_t i = first; i < last; ++i) {
        const Binner& binner = *impl_->binners[i - first];
        stats.submitted_triangles += binner.SubmittedTriangles();
        stats.set_up_triangles += binner.SetUpTriangles();
        wave_bytes += binner.ArenaBytes();
      }
      stats.peak_binned_bytes = std::max(stats.peak_binned_bytes, wave_bytes);
      ++stats.waves;
      // Back end: every tile replays this wave's chunks in order.
      ForkJoinEdges back_end;
      back_end.Fork();
      tbb::parallel_for(
          tbb::blocked_range<int>(0, tile_count, 1),
          [&](const tbb::blocked_range<int>& range) {
            back_end.EnterBody();
            for (int tile = range.begin(); tile != range.end(); ++tile) {
              TileShadeJob job;
              const int tile_y0 = (tile / target.TilesX()) * kTileSize;
              ScratchTile* scratch = use_scratch ? &impl_->scratch.local() : nullptr;
              if (scratch) {
                job.color = scratch->color.get();
                job.depth = scratch->depth.get();
                if (!scratch->Holds(clear, tile_y0, target.Height())) {
                  ClearTileBuffers(job.color, job.depth, clear.top, clear.bottom, tile_y0, target.Height());
                }
                scratch->Remember(clear, tile_y0, target.Height());
              } else {
                job.color = target.TileColor(tile);
                job.depth = target.TileDepth(tile);
                if (!cleared) ClearTileBuffers(job.color, job.depth, clear.top, clear.bottom, tile_y0, target.Height());
              }
              job.tile_x0 = (tile % target.TilesX()) * kTileSize;
              job.tile_y0 = tile_y0;
              job.tile_w = std::min(kTileSize, target.Width() - job.tile_x0);
              job.tile_h = std::min(kTileSize, target.Height() - job.tile_y0);
              job.output = output;
              for (size_t i = first; i < last; ++i) {
                const Binner& binner = *impl_->binners[i - first];
                const auto& list = binner.TileList(tile);
                if (list.empty()) continue;
                if (scratch) scratch->holds_clear = false;  // shaded from here on
                const DrawCommand& draw = draws[chunks[i].draw];
                job.params = draw.params;
                job.arena = binner.Arena();
                job.triangles = list.data();
                job.triangle_count = list.size();
                job.state = draw.state;
                draw.shade(job);
              }
              if (last == chunks.size() && tile_done) {
                tile_done(tile, job.color, job.depth, scratch && scratch->holds_clear);
              }
            }
            back_end.LeaveBody();
          },
          tbb::simple_partitioner());
      back_end.Join();
      cleared = true;
      first = last;
    } while (first < chunks.size());
    frame_edges.LeaveBody();
  });
  frame_edges.Join();
  return stats;
}

}  // namespace knurl
