// Renderer: runs one frame. Front end (vertex, clip, setup, bin) in parallel over chunks of every
// draw; back end in parallel over tiles, one thread owning a tile at a time (no locks on pixels),
// each tile replaying its chunks in submission order so the image is the same for any thread count.
// Work is done in waves of chunks, so binned memory stays bounded however many triangles a draw emits;
// the next wave is binned beside the tiles that shade the current one.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "rasterizer/binner.h"
#include "rasterizer/frame_buffer.h"
#include "rasterizer/geometry_source.h"

namespace knurl {

// What the tile loop stores in the colour buffer: the functor's colour, or one of its debug views.
enum class OutputChannel : uint8_t { kColor, kDepth, kNormal, kUv };

struct RasterState {
  CullMode cull = CullMode::kBack;
  bool depth_test = true;   // GL_LESS
  bool depth_write = true;
  bool color_write = true;
};

// Everything one tile-draw needs: the triangles of one chunk binned to this tile, and the tile.
struct TileShadeJob {
  const void* params;          // the technique's parameter block
  const std::byte* arena;      // set-up triangles
  const uint32_t* triangles;   // offsets into arena, in submission order
  size_t triangle_count;
  float* color;                // 4 planes of kPixelsPerTile floats, swizzled (frame_buffer.h); null
                               // where the frame buffer's RGBA8 tiles hold the colour
  uint32_t* rgba8 = nullptr;   // set: the colour is kept here instead, as linear RGBA8 words (same order)
  float* depth;
  int tile_x0, tile_y0;        // pixel origin of the tile
  int tile_w, tile_h;          // pixels of the tile inside the viewport
  RasterState state;
  OutputChannel output;
};

// A tile rasterizer instantiated for one functor (rasterizer/tile_raster-inl.h).
using TileShadeFn = void (*)(const TileShadeJob& job);

struct DrawCommand {
  GeometrySource* geometry;
  TileShadeFn shade;
  const void* params;
  RasterState state;
};

struct FrameStats {
  size_t submitted_triangles = 0;
  size_t set_up_triangles = 0;
  size_t waves = 0;
  size_t peak_binned_bytes = 0;
};

// What a frame is cleared to: one colour, or a vertical gradient from `top` (pixel row 0, the top of
// the image) to `bottom` (the last row), linear in the row's centre — a sky behind the draws.
struct ClearColor {
  glm::vec4 top, bottom;
  ClearColor(const glm::vec4& color) : top(color), bottom(color) {}  // implicit: a flat clear is a colour
  ClearColor(const glm::vec4& top_color, const glm::vec4& bottom_color) : top(top_color), bottom(bottom_color) {}
};

// How a frame meets the tiles of the frame before it: a depth barrier between draws of one image,
// as a Vulkan render pass ends with storeOp STORE and the next begins with loadOp LOAD. `keep`:
// the tiles stay in `target`'s storage after the frame. `load`: the frame starts from the tiles a
// frame with `keep` left there, same size and same tile_color, instead of the clear.
struct TileContinuity {
  bool load = false;
  bool keep = false;
};

class Renderer {
 public:
  // threads == 0: all cores.
  explicit Renderer(int threads = 0);
  ~Renderer();

  int Threads() const { return threads_; }

  // Called for each tile right after its last draw, on the thread that rendered it, with the
  // tile's colour and depth (tile_resolve.h): to resolve it while it is in cache. `untouched` is
  // false whenever that is not known.
  using TileDone = std::function<void(int tile, const FinishedTile& finished)>;

  // How tiles keep their colour while a frame with tile_done renders. kLinearRgba8: as linear
  // UNORM8 words, each batch quantised as it is written (what ResolveTileRgba8 gives the float tile
  // with Encoding8::kLinear, byte for byte, as nothing blends): a quarter of the bytes to clear,
  // write and resolve. Only frames in scratch tiles (one wave) do so; others hand float planes over.
  enum class TileColor { kFloatPlanes, kLinearRgba8 };
  // The tile colour for 8-bit output in `encoding`: RGBA8 for linear, float planes for sRGB (encoded
  // per channel at the resolve).
  static TileColor TileColorFor(Encoding8 encoding) {
    return encoding == Encoding8::kLinear ? TileColor::kLinearRgba8 : TileColor::kFloatPlanes;
  }

  // Clears `target` to `clear` / depth 1 and renders `draws` in order. With `tile_done`, a
  // frame that fits one wave renders each tile in a per-thread scratch tile and hands it over
  // without touching the frame buffer's storage (the fast path for 8-bit output); otherwise the
  // tiles live in `target`, as RGBA8 words for tile_color kLinearRgba8 with `tile_done`, else as
  // float planes (which resolve.h reads). Those are cleared only when a triangle reaches them (or,
  // without tile_done, at the end): tile_done gets the others as scratch tiles holding the clear,
  // `untouched`, and their storage stays as it was. A frame that loads passes the kept frame's
  // `clear`: its unreached tiles hold it in name only.
  FrameStats RenderFrame(FrameBuffer& target, const ClearColor& clear,
                         std::span<const DrawCommand> draws,
                         OutputChannel output = OutputChannel::kColor, const TileDone& tile_done = {},
                         TileColor tile_color = TileColor::kFloatPlanes, TileContinuity continuity = {});

 private:
  struct Impl;
  int threads_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace knurl
