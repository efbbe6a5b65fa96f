// `knurl bench`: frame times of one scene x technique, timed as bench-spec.md section 1 does for
// llvmpipe: one untimed frame, warm-up frames, then timed frames of clear + draw + resolve to RGBA8
// (the whole frame: vertex, clip, setup, binning, raster, shading and the UNORM8 store).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "app/commands.h"
#include "app/scene_options.h"
#include "rasterizer/image_writer.h"
#include "rasterizer/resolve.h"
#include "rasterizer/tile_resolve.h"
#include "scenes/scene_renderer.h"

namespace knurl::cli {

Command AddBenchCommand(CLI::App& app) {
  CLI::App* c = app.add_subcommand("bench", "time frames of a scene (median, min, max ms)");
  auto options = std::make_shared<SceneOptions>();
  auto frames = std::make_shared<int>(30);
  auto warmup = std::make_shared<int>(5);
  auto json = std::make_shared<bool>(false);
  auto output = std::make_shared<std::string>();
  AddSceneOptions(*c, *options, "bench-wall");
  c->add_option("--frames", *frames, "timed frames")->check(CLI::Range(1, 100000))->capture_default_str();
  c->add_option("--warmup", *warmup, "untimed warm-up frames")->check(CLI::Range(0, 100000))->capture_default_str();
  c->add_flag("--json", *json, "print one JSON object");
  c->add_option("-o,--output", *output, "write the last frame to this image");
  return [=] {
    if (!output->empty()) CheckWritableImagePath(*output);
    const Scene scene = BuildScene(*options);
    const RenderSettings settings = ChosenSettings(*options, scene);
    SceneRenderer scene_renderer(scene, settings);
    FrameBuffer frame(scene_renderer.Width(), scene_renderer.Height());
    Renderer renderer(options->threads);
    const Encoding8 encoding = scene.linear_output ? Encoding8::kLinear : Encoding8::kSrgb;
    Rgba8Image pixels(static_cast<size_t>(frame.Width()) * frame.Height() * 4);
    const auto resolve = [&](int tile, const FinishedTile& finished) {
      ResolveFinishedTile(finished, frame.TileRectOf(tile), frame.Width(), encoding, pixels.data());
    };
    // Linear output is kept as RGBA8 in the tiles, as llvmpipe keeps its GL_RGBA8 render target.
    const Renderer::TileColor tile_color = Renderer::TileColorFor(encoding);
    FrameStats stats;
    std::vector<double> times;
    for (int i = 0; i < 1 + *warmup + *frames; ++i) {
      const auto start = std::chrono::steady_clock::now();
      stats = scene_renderer.Render(renderer, frame, 0, resolve, tile_color);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      if (i > *warmup) times.push_back(ms);
    }
    std::vector<double> sorted = times;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted.size() % 2 ? sorted[sorted.size() / 2]
                                            : 0.5 * (sorted[sorted.size() / 2 - 1] + sorted[sorted.size() / 2]);
    size_t covered = 0;
    const uint8_t clear[4] = {ToUnorm8(scene.clear_color.r), ToUnorm8(scene.clear_color.g),
                              ToUnorm8(scene.clear_color.b), ToUnorm8(scene.clear_color.a)};
    for (size_t p = 0; p < pixels.size(); p += 4) {
      covered += !std::equal(clear, clear + 4, pixels.data() + p);
    }
    const double coverage = static_cast<double>(covered) / (pixels.size() / 4);
    if (!output->empty()) WriteImageRgba8(*output, frame.Width(), frame.Height(), pixels);
    const char* technique = InfoOf(settings.technique).name;
    if (*json) {
      std::printf(
          "{\"renderer\":\"knurl\",\"scene\":\"%s\",\"technique\":\"%s\",\"threads\":%d,\"width\":%d,\"height\":%d,"
          "\"median_ms\":%.3f,\"min_ms\":%.3f,\"max_ms\":%.3f,\"frames\":%d,\"triangles\":%zu,\"coverage\":%.4f,"
          "\"peak_binned_bytes\":%zu}\n",
          scene.name.c_str(), technique, renderer.Threads(), frame.Width(), frame.Height(), median, sorted.front(),
          sorted.back(), *frames, stats.set_up_triangles, coverage, stats.peak_binned_bytes);
    } else {
      std::printf("%s %s, %d threads, %dx%d: median %.2f ms (min %.2f, max %.2f) over %d frames, %zu triangles, coverage %.4f\n",
                  scene.name.c_str(), technique, renderer.Threads(), frame.Width(), frame.Height(), median,
                  sorted.front(), sorted.back(), *frames, stats.set_up_triangles, coverage);
    }
    return 0;
  };
}

}  // namespace knurl::cli
