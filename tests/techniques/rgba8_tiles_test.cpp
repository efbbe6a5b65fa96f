// Renderer::TileColor::kLinearRgba8: tiles that keep their colour as RGBA8 words, quantised as each
// batch is written, resolve to the bytes of the float tiles' linear resolve on every raster path:
// large triangles in whole batches, small ones in strips and packed quads, batch groups (relief,
// texture), the visibility-first raster of diced displacement and untouched tiles, at a frame size
// with partial tiles; in scratch tiles, and in the frame buffer's RGBA8 tiles where the frame takes
// several waves (the landscape's diced terrain) or its occlusion passes (adaptive dicing).
#include <catch2/catch.hpp>
#include <atomic>
#include <vector>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/renderer.h"
#include "rasterizer/tile_resolve.h"
#include "scenes/builtin_scenes.h"
#include "scenes/scene_renderer.h"

namespace knurl {
namespace {

struct TiledFrame {
  std::vector<uint8_t> pixels;
  int rgba8_tiles = 0;
};

TiledFrame RenderTiled(SceneRenderer& scene_renderer, Renderer& renderer, FrameBuffer& frame,
                       Renderer::TileColor tile_color) {
  TiledFrame out;
  out.pixels.assign(static_cast<size_t>(frame.Width()) * frame.Height() * 4, 0);
  std::atomic<int> rgba8_tiles = 0;
  const Renderer::TileDone resolve = [&](int tile, const FinishedTile& finished) {
    rgba8_tiles += finished.rgba8 != nullptr;
    ResolveFinishedTile(finished, frame.TileRectOf(tile), frame.Width(), Encoding8::kLinear, out.pixels.data());
  };
  scene_renderer.Render(renderer, frame, 0, resolve, tile_color);
  out.rgba8_tiles = rgba8_tiles;
  return out;
}

TEST_CASE("RGBA8 tiles resolve to the bytes of the float tiles' linear resolve", "[renderer][resolve]") {
  struct Case {
    const char* scene;
    Technique technique;
  };
  const Case c = GENERATE(Case{"bench-wall", Technique::kRelief}, Case{"bench-wall", Technique::kTexture},
                          Case{"bench-sphere", Technique::kTexture}, Case{"bench-sphere", Technique::kPom},
                          Case{"bench-sphere", Technique::kDisplacement}, Case{"landscape", Technique::kDisplacement});
  INFO(c.scene << " technique " << static_cast<int>(c.technique));
  const Scene scene = MakeBuiltinScene(c.scene);
  RenderSettings settings;
  settings.technique = c.technique;
  settings.width = 203, settings.height = 151;
  settings.dice_rate = 1.0f;  // displacement: adaptive micro-triangles (the landscape's in several waves)
  SceneRenderer scene_renderer(scene, settings);
  FrameBuffer frame(settings.width, settings.height);
  Renderer renderer(2);
  const TiledFrame planes = RenderTiled(scene_renderer, renderer, frame, Renderer::TileColor::kFloatPlanes);
  const TiledFrame words = RenderTiled(scene_renderer, renderer, frame, Renderer::TileColor::kLinearRgba8);
  CHECK(planes.rgba8_tiles == 0);
  CHECK(words.rgba8_tiles == frame.TileCount());
  CHECK(words.pixels == planes.pixels);
  // The frame is not the clear alone: at least a tenth of its pixels differ from its first.
  size_t other = 0;
  for (size_t p = 0; p < planes.pixels.size(); p += 4) {
    other += !std::equal(planes.pixels.begin() + p, planes.pixels.begin() + p + 4, planes.pixels.begin());
  }
  CHECK(other * 10 > planes.pixels.size() / 4);
}

}  // namespace
}  // namespace knurl
