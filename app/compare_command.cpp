// `knurl compare`: one scene rendered with several techniques into a labelled grid — the lecture's
// comparison slide — each cell with its technique name and frame time; the times also go to stdout.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "app/commands.h"
#include "app/progress.h"
#include "app/scene_options.h"
#include "rasterizer/image_writer.h"
#include "scenes/scene_renderer.h"

namespace knurl::cli {
namespace {

constexpr const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
constexpr const char* kDefaultTechniques = "texture,normal,parallax,parallax-limited,steep,relief,relief-exact,pom,displacement";

std::vector<Technique> ParseTechniqueList(const std::string& list) {
  std::vector<Technique> out;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    const auto t = ParseTechnique(name);
    if (!t) throw std::invalid_argument("--techniques: unknown technique '" + name + "' (see `knurl list`)");
    out.push_back(*t);
  }
  if (out.empty()) throw std::invalid_argument("--techniques: empty list");
  return out;
}

}  // namespace

Command AddCompareCommand(CLI::App& app) {
  CLI::App* c = app.add_subcommand("compare", "render a scene with several techniques into a labelled grid");
  auto options = std::make_shared<SceneOptions>();
  auto techniques = std::make_shared<std::string>(kDefaultTechniques);
  auto output = std::make_shared<std::string>("compare.png");
  auto columns = std::make_shared<int>(4);
  auto csv = std::make_shared<bool>(false);
  AddSceneOptions(*c, *options, "brick-wall");
  c->add_option("--techniques", *techniques, "comma-separated techniques")->capture_default_str();
  c->add_option("--columns", *columns, "cells per row")->check(CLI::Range(1, 16))->capture_default_str();
  c->add_option("-o,--output", *output, "grid image")->capture_default_str();
  c->add_flag("--csv", *csv, "print technique,ms,triangles as CSV");
  return [=] {
    CheckWritableImagePath(*output);
    const std::vector<Technique> list = ParseTechniqueList(*techniques);
    SceneOptions cell_options = *options;
    if (!cell_options.width) cell_options.width = 640;
    if (!cell_options.height) cell_options.height = 360;
    const Scene scene = BuildScene(cell_options);
    const int w = scene.width, h = scene.height;
    const int cols = std::min<int>(*columns, static_cast<int>(list.size()));
    const int rows = (static_cast<int>(list.size()) + cols - 1) / cols;
    OIIO::ImageBuf grid(OIIO::ImageSpec(w * cols, h * rows, 4, OIIO::TypeDesc::UINT8));
    const bool have_font = std::filesystem::exists(kFont);
    Renderer renderer(options->threads);
    Progress progress("compare", static_cast<int>(list.size()));
    if (*csv) std::printf("technique,ms,triangles\n");
    for (size_t i = 0; i < list.size(); ++i) {
      RenderSettings settings = ChosenSettings(*options, scene);
      settings.technique = list[i];
      SceneRenderer scene_renderer(scene, settings);
      FrameBuffer frame(w, h);
      scene_renderer.Render(renderer, frame);  // warm-up: caches and first-touch memory
      const auto start = std::chrono::steady_clock::now();
      const FrameStats stats = scene_renderer.Render(renderer, frame);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      const auto pixels = ResolveRgba8(frame, scene.linear_output ? Encoding8::kLinear : Encoding8::kSrgb);
      const int x0 = static_cast<int>(i % cols) * w, y0 = static_cast<int>(i / cols) * h;
      OIIO::ImageBuf cell(OIIO::ImageSpec(w, h, 4, OIIO::TypeDesc::UINT8), const_cast<uint8_t*>(pixels.data()));
      OIIO::ImageBufAlgo::paste(grid, x0, y0, 0, 0, cell);
      const char* name = InfoOf(list[i]).name;
      char label[128];
      std::snprintf(label, sizeof label, "%s  %.1f ms", name, ms);
      if (have_font) {
        const float white[] = {1, 1, 1, 1};
        OIIO::ImageBufAlgo::render_text(grid, x0 + 10, y0 + 26, label, 20, kFont, white);
      }
      if (*csv) {
        std::printf("%s,%.3f,%zu\n", name, ms, stats.set_up_triangles);
      } else {
        std::printf("%-18s %8.2f ms  %zu triangles\n", name, ms, stats.set_up_triangles);
      }
      progress.Step(name);
    }
    // Through the atomic writer, like every image knurl writes.
    std::vector<uint8_t> bytes(static_cast<size_t>(w) * cols * h * rows * 4);
    grid.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, bytes.data());
    WriteImageRgba8(*output, w * cols, h * rows, bytes);
    std::printf("%s: %zu techniques on %s%s\n", output->c_str(), list.size(), scene.name.c_str(),
                have_font ? "" : " (no labels: DejaVuSans.ttf not found, install fonts-dejavu-core)");
    return 0;
  };
}

}  // namespace knurl::cli
