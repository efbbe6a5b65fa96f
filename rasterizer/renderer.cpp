#include "rasterizer/renderer.h"

#include <algorithm>
#include <stdexcept>
#include <thread>

#include <hwy/aligned_allocator.h>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "rasterizer/clipper.h"
#include "rasterizer/parallel_loop.h"
#include "rasterizer/tile_clear.h"
#include "rasterizer/thread_sanitizer.h"

namespace knurl {
namespace {

// Chunks binned before the tiles are drained. Every wave ends at a barrier where a thread waits for
// the other's last chunk or tile, so waves of many chunks lose less; but binned memory grows with
// them (two waves' worth). 64 per thread up to 128 chunks a wave, at least 8 per thread: on
// bench-sphere D (6.2 million micro-triangles, 2 threads) 32 per thread took 0.935x the frame of 8
// per thread, for 67 MB of binned triangles instead of 17.5, and 64 per thread 0.955x the frame of
// 32, for 110 MB (Zen 5, alternated, 4 and 10 rounds).
constexpr size_t kMinChunksPerWavePerThread = 8;
constexpr size_t kChunksPerWavePerThread = 64;
constexpr size_t kChunksPerWaveCap = 128;

size_t ChunksPerWave(int threads) {
  const size_t t = static_cast<size_t>(threads);
  return std::max(kMinChunksPerWavePerThread * t, std::min(kChunksPerWavePerThread * t, kChunksPerWaveCap));
}

struct ChunkRef {
  size_t draw;
  size_t chunk;
};

}  // namespace

// A tile's colour (float planes, or RGBA8 words) and depth, for frames resolved tile by tile: stays
// in the core's L2. It remembers the clear it holds while no triangle has touched it since, so the
// empty tiles of a frame (most of them, around a small object) are not cleared again.
struct ScratchTile {
  ScratchTile()
      : color(hwy::AllocateAligned<float>(4 * kPixelsPerTile)),
        rgba8(hwy::AllocateAligned<uint32_t>(kPixelsPerTile)),
        depth(hwy::AllocateAligned<float>(kPixelsPerTile)) {}
  // A flat clear is the same in every tile; a gradient only in tiles of the same rows and frame.
  bool Holds(const ClearColor& clear, Renderer::TileColor format, int tile_y0, int frame_height) const {
    return holds_clear && format == held_format && clear.top == held.top && clear.bottom == held.bottom &&
           (clear.top == clear.bottom || (tile_y0 == held_y0 && frame_height == held_height));
  }
  void Remember(const ClearColor& clear, Renderer::TileColor format, int tile_y0, int frame_height) {
    holds_clear = true, held = clear, held_format = format, held_y0 = tile_y0, held_height = frame_height;
  }
  hwy::AlignedFreeUniquePtr<float[]> color;
  hwy::AlignedFreeUniquePtr<uint32_t[]> rgba8;
  hwy::AlignedFreeUniquePtr<float[]> depth;
  bool holds_clear = false;
  ClearColor held{glm::vec4(0.0f)};
  Renderer::TileColor held_format = Renderer::TileColor::kFloatPlanes;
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
  std::vector<std::unique_ptr<Binner>> binners;  // two banks of one per chunk of a wave, reused
  std::vector<uint8_t> pending_clears;  // per storage tile: not cleared yet, holds the clear in name
  const FrameBuffer* kept_target = nullptr;  // whose tiles the last frame kept (TileContinuity)
  TileColor kept_form = TileColor::kFloatPlanes;
};

Renderer::Renderer(int threads)
    : threads_(threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))),
      impl_(std::make_unique<Impl>(threads_)) {}

Renderer::~Renderer() = default;

FrameStats Renderer::RenderFrame(FrameBuffer& target, const ClearColor& clear,
                                 std::span<const DrawCommand> draws, OutputChannel output,
                                 const TileDone& tile_done, TileColor tile_color, TileContinuity continuity) {
  FrameStats stats;
  for (const DrawCommand& draw : draws) {
    if (draw.geometry->VaryingCount() > kMaxVaryings) {
      throw std::invalid_argument("draw has more than kMaxVaryings varyings");
    }
  }
  const size_t wave_size = ChunksPerWave(threads_);
  const float guard_band = GuardBandNdc(target.Width(), target.Height());
  const int tile_count = target.TileCount();
  // Tiles handed to tile_done hold the colour form asked for; tiles read from `target` afterwards, float planes.
  const TileColor color_form = tile_done ? tile_color : TileColor::kFloatPlanes;
  if (continuity.load && (impl_->kept_target != &target || impl_->kept_form != color_form)) {
    throw std::logic_error("RenderFrame: loads tiles that no frame of this size and colour form kept");
  }
  impl_->kept_target = nullptr;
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
    const size_t wave_count = std::max<size_t>(1, (chunks.size() + wave_size - 1) / wave_size);
    // Two banks of binners once there is more than one wave: the next wave bins into one while
    // the tiles drain the other.
    const size_t binner_count = std::min(wave_count, size_t{2}) * wave_size;
    while (impl_->binners.size() < binner_count) impl_->binners.push_back(std::make_unique<Binner>());
    const bool use_scratch = tile_done && wave_count == 1 && !continuity.load && !continuity.keep;
    const bool rgba8_storage = !use_scratch && color_form == TileColor::kLinearRgba8;
    if (!use_scratch) rgba8_storage ? target.EnsureRgba8Storage() : target.EnsureStorage();
    // Storage tiles are cleared when a triangle first reaches them: most tiles around a small
    // object never are. A tile_done gets such a tile as a scratch tile holding the clear.
    std::vector<uint8_t>& pending = impl_->pending_clears;
    if (!continuity.load) pending.assign(static_cast<size_t>(tile_count), 1);
    // The colour in the frame's form: RGBA8 words, or float planes.
    auto clear_tile = [&](float* color, uint32_t* rgba8, float* depth, int tile_y0) {
      if (color_form == TileColor::kLinearRgba8) {
        ClearTileRgba8(rgba8, depth, clear.top, clear.bottom, tile_y0, target.Height());
      } else {
        ClearTileBuffers(color, depth, clear.top, clear.bottom, tile_y0, target.Height());
      }
    };
    auto clear_storage = [&](int tile, int tile_y0) {
      clear_tile(rgba8_storage ? nullptr : target.TileColor(tile), rgba8_storage ? target.TileRgba8(tile) : nullptr,
                 target.TileDepth(tile), tile_y0);
      pending[tile] = 0;
    };
    auto scratch_holding_clear = [&](int tile_y0) -> ScratchTile& {
      ScratchTile& scratch = impl_->scratch.local();
      if (!scratch.Holds(clear, color_form, tile_y0, target.Height())) {
        clear_tile(scratch.color.get(), scratch.rgba8.get(), scratch.depth.get(), tile_y0);
      }
      scratch.Remember(clear, color_form, tile_y0, target.Height());
      return scratch;
    };

    auto binner_of = [&](size_t wave, size_t i) -> Binner& {
      return *impl_->binners[(wave % 2) * wave_size + (i - wave * wave_size)];
    };
    auto wave_end = [&](size_t wave) { return std::min(chunks.size(), (wave + 1) * wave_size); };

    // Front end: one chunk into its own binner.
    auto bin_chunk = [&](size_t wave, size_t i) {
      const DrawCommand& draw = draws[chunks[i].draw];
      Binner& binner = binner_of(wave, i);
      BinnerConfig config;
      config.viewport = {target.Width(), target.Height()};
      config.tiles_x = target.TilesX();
      config.tiles_y = target.TilesY();
      config.varying_count = draw.geometry->VaryingCount();
      config.cull = draw.state.cull;
      config.guard_band = guard_band;
      binner.Reset(config);
      draw.geometry->EmitChunk(chunks[i].chunk, binner);
    };

    // Back end: one tile replays the wave's chunks in order.
    auto shade_tile = [&](size_t wave, int tile) {
      const size_t first = wave * wave_size, last = wave_end(wave);
      TileShadeJob job;
      const int tile_y0 = (tile / target.TilesX()) * kTileSize;
      ScratchTile* scratch = use_scratch ? &scratch_holding_clear(tile_y0) : nullptr;
      if (scratch) {
        job.color = scratch->color.get();
        job.depth = scratch->depth.get();
        if (color_form == TileColor::kLinearRgba8) job.rgba8 = scratch->rgba8.get();
      } else {
        job.depth = target.TileDepth(tile);
        job.color = rgba8_storage ? nullptr : target.TileColor(tile);
        job.rgba8 = rgba8_storage ? target.TileRgba8(tile) : nullptr;
      }
      job.tile_x0 = (tile % target.TilesX()) * kTileSize;
      job.tile_y0 = tile_y0;
      job.tile_w = std::min(kTileSize, target.Width() - job.tile_x0);
      job.tile_h = std::min(kTileSize, target.Height() - job.tile_y0);
      job.output = output;
      for (size_t i = first; i < last; ++i) {
        const Binner& binner = binner_of(wave, i);
        if (!binner.Touches(tile)) continue;
        const auto& list = binner.TileList(tile);
        if (scratch) scratch->holds_clear = false;  // shaded from here on
        if (!scratch && pending[tile]) clear_storage(tile, tile_y0);
        const DrawCommand& draw = draws[chunks[i].draw];
        job.params = draw.params;
        job.arena = binner.Arena();
        job.triangles = list.data();
        job.triangle_count = list.size();
        job.state = draw.state;
        draw.shade(job);
      }
      if (last != chunks.size()) return;
      const bool never_reached = !scratch && pending[tile];
      if (never_reached && !tile_done) clear_storage(tile, tile_y0);  // read from `target` afterwards
      if (!tile_done) return;
      if (never_reached) scratch = &scratch_holding_clear(tile_y0);
      FinishedTile finished;
      if (scratch) {
        if (color_form == TileColor::kLinearRgba8) {
          finished.rgba8 = scratch->rgba8.get();
        } else {
          finished.color = scratch->color.get();
        }
        finished.depth = scratch->depth.get();
        finished.untouched = scratch->holds_clear;
      } else {
        finished.color = job.color;
        finished.rgba8 = job.rgba8;
        finished.depth = job.depth;
      }
      tile_done(tile, finished);
    };

    // Step s bins wave s while the tiles shade wave s - 1: one parallel loop over both, so a
    // thread that runs out of tiles bins instead of waiting at a barrier between the two.
    size_t shaded_wave_bytes = 0;  // binned memory of the wave the step shades
    for (size_t step = 0; step <= wave_count; ++step) {
      const bool binning = step < wave_count, shading = step > 0;
      const size_t bin_first = step * wave_size;
      const size_t bin_items = binning ? wave_end(step) - bin_first : 0;
      const size_t items = bin_items + (shading ? static_cast<size_t>(tile_count) : 0);
      ParallelForRanges(
          tbb::blocked_range<size_t>(0, items, 1),
          [&](const tbb::blocked_range<size_t>& range) {
            for (size_t item = range.begin(); item != range.end(); ++item) {
              if (item < bin_items) {
                bin_chunk(step, bin_first + item);
              } else {
                shade_tile(step - 1, static_cast<int>(item - bin_items));
              }
            }
          },
          tbb::simple_partitioner());
      if (!binning) break;
      size_t binned_bytes = 0;
      for (size_t i = bin_first; i < wave_end(step); ++i) {
        const Binner& binner = binner_of(step, i);
        stats.submitted_triangles += binner.SubmittedTriangles();
        stats.set_up_triangles += binner.SetUpTriangles();
        binned_bytes += binner.ArenaBytes();
      }
      ++stats.waves;
      stats.peak_binned_bytes = std::max(stats.peak_binned_bytes, binned_bytes + shaded_wave_bytes);
      shaded_wave_bytes = binned_bytes;
    }
    if (continuity.keep) impl_->kept_target = &target, impl_->kept_form = color_form;
    frame_edges.LeaveBody();
  });
  frame_edges.Join();
  return stats;
}

}  // namespace knurl
