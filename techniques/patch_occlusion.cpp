#include "techniques/patch_occlusion.h"

#include <algorithm>
#include <cmath>

#include "techniques/displacement_stage.h"

namespace knurl {

OccluderDepth::OccluderDepth(int width, int height)
    : width_(width),
      height_(height),
      columns_((width + kBlock - 1) / kBlock),
      rows_((height + kBlock - 1) / kBlock),
      farthest_(static_cast<size_t>(columns_) * rows_, 1.0f) {}

void OccluderDepth::AddTile(const TileRect& rect, const FinishedTile& tile) {
  // A 4x4 block is 16 consecutive depths of the swizzled tile (frame_buffer.h).
  static_assert(kBlock == 4 && kTileSize % kBlock == 0);
  const float* depth = tile.depth;
  for (int y = 0; y < rect.height; y += kBlock) {
    if (tile.untouched) {  // the clear's depth
      float* row = farthest_.data() + static_cast<size_t>((rect.y0 + y) / kBlock) * columns_ + rect.x0 / kBlock;
      std::fill_n(row, (rect.width + kBlock - 1) / kBlock, 1.0f);
      continue;
    }
    for (int x = 0; x < rect.width; x += kBlock) {
      const float* block = depth + SwizzledPixelOffset(x, y);
      float farthest = 0.0f;
      if (x + kBlock <= rect.width && y + kBlock <= rect.height) {
        for (int i = 0; i < kBlock * kBlock; ++i) farthest = std::max(farthest, block[i]);
      } else {  // the frame's last column or row of blocks: only its pixels in the frame
        for (int dy = 0; dy < kBlock && y + dy < rect.height; ++dy) {
          for (int dx = 0; dx < kBlock && x + dx < rect.width; ++dx) {
            farthest = std::max(farthest, depth[SwizzledPixelOffset(x + dx, y + dy)]);
          }
        }
      }
      farthest_[static_cast<size_t>((rect.y0 + y) / kBlock) * columns_ + (rect.x0 + x) / kBlock] = farthest;
    }
  }
}

bool OccluderDepth::Hides(float x0, float y0, float x1, float y1, float nearest) const {
  if (farthest_.empty() || !(x0 <= x1) || !(y0 <= y1) || !std::isfinite(nearest)) return false;
  // Pixel i's centre i + 0.5 within half a pixel of [x0, x1]: i from floor(x0 - 1) to floor(x1), in blocks.
  const auto block = [](float pixel, int count) {
    return static_cast<int>(std::clamp(std::floor(pixel / kBlock), 0.0f, static_cast<float>(count - 1)));
  };
  const int bx0 = block(x0 - 1.0f, columns_), bx1 = block(x1, columns_);
  const int by0 = block(y0 - 1.0f, rows_), by1 = block(y1, rows_);
  const float limit = nearest - kMargin;
  for (int by = by0; by <= by1; ++by) {
    const float* row = farthest_.data() + static_cast<size_t>(by) * columns_;
    for (int bx = bx0; bx <= bx1; ++bx) {
      if (!(row[bx] < limit)) return false;
    }
  }
  return true;
}

FrameStats RenderInOcclusionPasses(Renderer& renderer, FrameBuffer& target, const ClearColor& clear,
                                   std::span<const DrawCommand> draws, std::span<DisplacedSurfaceSource* const> displaced,
                                   OutputChannel output, const Renderer::TileDone& tile_done,
                                   Renderer::TileColor tile_color, OccluderDepth& depth_so_far) {
  if (depth_so_far.Width() != target.Width() || depth_so_far.Height() != target.Height()) {
    depth_so_far = OccluderDepth(target.Width(), target.Height());
  }
  // Every tile finishes once per pass, so every block is written afresh.
  const auto reduce = [&](int tile, const FinishedTile& finished) { depth_so_far.AddTile(target.TileRectOf(tile), finished); };
  // Every pass's tiles have the last one's colour form: what tile_done asks for, else float planes.
  const Renderer::TileColor form = tile_done ? tile_color : Renderer::TileColor::kFloatPlanes;
  int passes = 1;
  for (const DisplacedSurfaceSource* source : displaced) passes = std::max(passes, source->Passes());
  // The first pass after `pass` some source has patches in (known once the first pass has planned
  // them), or `passes`: a pass with nothing to draw takes no frame.
  const auto next_pass = [&](int pass) {
    for (int next = pass + 1; next < passes; ++next) {
      for (const DisplacedSurfaceSource* source : displaced) {
        if (source->DrawsInPass(next)) return next;
      }
    }
    return passes;
  };
  FrameStats stats;
  const auto render = [&](std::span<const DrawCommand> pass_draws, bool first, bool last) {
    const FrameStats more = renderer.RenderFrame(target, clear, pass_draws, output, last ? tile_done : reduce,
                                                 last ? tile_color : form, {.load = !first, .keep = !last});
    stats.submitted_triangles += more.submitted_triangles;
    stats.set_up_triangles += more.set_up_triangles;
    stats.waves += more.waves;
    stats.peak_binned_bytes = std::max(stats.peak_binned_bytes, more.peak_binned_bytes);
  };
  // From the first pass, also for a source drawn before.
  for (DisplacedSurfaceSource* source : displaced) source->BeginPass(0, depth_so_far);
  render(draws, true, passes == 1);
  if (passes == 1) return stats;
  int pass = next_pass(0);
  // Only the first pass had patches: its kept tiles go to tile_done through a frame of no draws.
  if (pass == passes) render({}, false, true);
  std::vector<DrawCommand> pass_draws;
  for (; pass < passes; pass = next_pass(pass)) {
    pass_draws.clear();
    for (const DrawCommand& draw : draws) {
      const auto source = std::find(displaced.begin(), displaced.end(), draw.geometry);
      // Not displaced (drawn in full in the first pass), or nothing of it in this pass.
      if (source == displaced.end() || !(*source)->DrawsInPass(pass)) continue;
      (*source)->BeginPass(pass, depth_so_far);
      pass_draws.push_back(draw);
    }
    render(pass_draws, false, next_pass(pass) == passes);
  }
  return stats;
}

}  // namespace knurl
