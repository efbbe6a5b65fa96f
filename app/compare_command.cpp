// `knurl compare`: one scene rendered with several techniques into a labelled grid — the lecture's
// comparison slide — each cell with its technique name and frame time; the times also go to stdout.
// With --reference, the exact reference (reference/reference_renderer.h) is rendered too and leads
// the grid, every technique of `knurl list` is rendered unless --techniques says otherwise, and
// each is measured against it (compare_report.h): PSNR, SSIM and the uv found, besides the frame
// time.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "app/commands.h"
#include "app/compare_report.h"
#include "app/progress.h"
#include "app/scene_options.h"
#include "rasterizer/image_writer.h"
#include "reference/image_metrics.h"
#include "reference/uv_agreement.h"
#include "scenes/scene_renderer.h"

namespace knurl::cli {
namespace {

constexpr const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
constexpr const char* kDefaultTechniques =
    "texture,normal,parallax,parallax-limited,steep,relief,relief-exact,pom,displacement";
constexpr int kTimedFrames = 3;  // after one warm-up frame; the median is reported

std::vector<Technique> ParseTechniqueList(const std::string& list) {
  std::vector<Technique> out;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    const auto t = ParseTechnique(name);
    if (!t)
      throw std::invalid_argument("--techniques: unknown technique '" + name +
                                  "' (see `knurl list`)");
    out.push_back(*t);
  }
  if (out.empty()) throw std::invalid_argument("--techniques: empty list");
  return out;
}

void CheckWritableFile(const std::string& flag, const std::string& path) {
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  if (!folder.empty() && !std::filesystem::is_directory(folder)) {
    throw std::runtime_error(flag + ": folder '" + folder.string() + "' does not exist");
  }
}

// A labelled cell of the grid.
class Grid {
 public:
  Grid(int cell_w, int cell_h, int cells, int columns)
      : w_(cell_w),
        h_(cell_h),
        cols_(std::min(columns, cells)),
        rows_((cells + cols_ - 1) / cols_),
        image_(OIIO::ImageSpec(w_ * cols_, h_ * rows_, 4, OIIO::TypeDesc::UINT8)),
        have_font_(std::filesystem::exists(kFont)) {
    const float black[] = {0.0f, 0.0f, 0.0f, 1.0f};  // cells left over in the last row: opaque black
    OIIO::ImageBufAlgo::fill(image_, black);
  }

  void Put(int index, const std::vector<uint8_t>& pixels, const std::string& label) {
    const int x0 = (index % cols_) * w_, y0 = (index / cols_) * h_;
    OIIO::ImageBuf cell(OIIO::ImageSpec(w_, h_, 4, OIIO::TypeDesc::UINT8),
                        const_cast<uint8_t*>(pixels.data()));
    OIIO::ImageBufAlgo::paste(image_, x0, y0, 0, 0, cell);
    if (have_font_) {
      const float white[] = {1, 1, 1, 1};
      OIIO::ImageBufAlgo::render_text(image_, x0 + 10, y0 + 26, label, 20, kFont, white);
    }
  }
  // Through the atomic writer, like every image knurl writes.
  void Write(const std::string& path) const {
    std::vector<uint8_t> bytes(static_cast<size_t>(w_) * cols_ * h_ * rows_ * 4);
    image_.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, bytes.data());
    WriteImageRgba8(path, w_ * cols_, h_ * rows_, bytes);
  }
  bool HasFont() const { return have_font_; }

 private:
  int w_, h_, cols_, rows_;
  OIIO::ImageBuf image_;
  bool have_font_;
};

struct TimedFrame {
  double ms;
  FrameStats stats;
};

TimedFrame RenderTimed(SceneRenderer& scene_renderer, Renderer& renderer, FrameBuffer& frame) {
  scene_renderer.Render(renderer, frame);  // warm-up: caches and first-touch memory
  std::vector<double> times;
  FrameStats stats;
  for (int i = 0; i < kTimedFrames; ++i) {
    const auto start = std::chrono::steady_clock::now();
    stats = scene_renderer.Render(renderer, frame);
    times.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
  }
  std::sort(times.begin(), times.end());
  return {times[times.size() / 2], stats};
}

}  // namespace

Command AddCompareCommand(CLI::App& app) {
  CLI::App* c =
      app.add_subcommand("compare", "render a scene with several techniques into a labelled grid");
  auto options = std::make_shared<SceneOptions>();
  auto techniques = std::make_shared<std::string>(kDefaultTechniques);
  auto output = std::make_shared<std::string>("compare.png");
  auto columns = std::make_shared<int>(4);
  auto csv = std::make_shared<bool>(false);
  auto with_reference = std::make_shared<bool>(false);
  auto reference = std::make_shared<ReferenceSettings>();
  auto csv_file = std::make_shared<std::string>();
  auto json_file = std::make_shared<std::string>();
  auto uv_tolerance = std::make_shared<float>(1.0f);
  AddSceneOptions(*c, *options, "brick-wall");
  CLI::Option* techniques_option =
      c->add_option("--techniques", *techniques,
                    "comma-separated techniques (with --reference: all of `knurl list`)")
          ->capture_default_str();
  c->add_option("--columns", *columns, "cells per row")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  c->add_option("-o,--output", *output, "grid image")->capture_default_str();
  c->add_flag("--csv", *csv,
              "print technique,ms,triangles as CSV (with --reference: the quality table)");
  c->add_flag(
      "--reference", *with_reference,
      "also ray-march the exact reference and measure each technique against it (PSNR, SSIM, uv)");
  AddReferenceOptions(*c, *reference);
  c->add_option("--uv-tolerance", *uv_tolerance,
                "with --reference: texels a found uv may be off the exact one")
      ->check(CLI::Range(0.0f, 1e6f))
      ->capture_default_str();
  c->add_option("--csv-file", *csv_file,
                "with --reference: write the quality table as CSV to this file");
  c->add_option("--json-file", *json_file,
                "with --reference: write the quality table as JSON to this file");
  return [=] {
    CheckWritableImagePath(*output);
    if (!*with_reference && (!csv_file->empty() || !json_file->empty())) {
      throw std::invalid_argument("--csv-file and --json-file need --reference");
    }
    if (!csv_file->empty()) CheckWritableFile("--csv-file", *csv_file);
    if (!json_file->empty()) CheckWritableFile("--json-file", *json_file);
    std::vector<Technique> list;
    if (*with_reference && techniques_option->count() == 0) {
      for (const TechniqueInfo& info : AllTechniques()) list.push_back(info.technique);
    } else {
      list = ParseTechniqueList(*techniques);
    }
    SceneOptions cell_options = *options;
    if (!cell_options.width) cell_options.width = 640;
    if (!cell_options.height) cell_options.height = 360;
    const Scene scene = BuildScene(cell_options);
    if (*with_reference && ChosenSettings(*options, scene).shadows) {
      throw std::invalid_argument("the reference traces no shadows: render with --shadows off");
    }
    const int w = scene.width, h = scene.height;
    const Encoding8 encoding = scene.linear_output ? Encoding8::kLinear : Encoding8::kSrgb;
    const int cells = static_cast<int>(list.size()) + (*with_reference ? 1 : 0);
    Grid grid(w, h, cells, *columns);
    Renderer renderer(options->threads);

    std::optional<ReferenceImage> exact;
    std::vector<uint8_t> exact_pixels;
    QualityReport report{
        scene.name,    w, h, reference->samples * reference->samples, reference->step_texels, 0.0,
        *uv_tolerance, {}};
    if (*with_reference) {
      tbb::task_arena arena(options->threads > 0 ? options->threads : tbb::task_arena::automatic);
      Progress progress("reference", h);
      const auto start = std::chrono::steady_clock::now();
      exact = arena.execute(
          [&] { return RenderReference(scene, *reference, [&](int, int) { progress.Step(""); }); });
      report.reference_seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      exact_pixels = ReferenceRgba8(*exact, encoding);
      char label[64];
      std::snprintf(label, sizeof label, "reference  %.1f s", report.reference_seconds);
      grid.Put(0, exact_pixels, label);
    }

    Progress progress("compare", static_cast<int>(list.size()));
    if (*csv && !exact) std::printf("technique,ms,triangles\n");
    for (size_t i = 0; i < list.size(); ++i) {
      RenderSettings settings = ChosenSettings(*options, scene);
      settings.technique = list[i];
      SceneRenderer scene_renderer(scene, settings);
      FrameBuffer frame(w, h);
      const TimedFrame timed = RenderTimed(scene_renderer, renderer, frame);
      const auto pixels = ResolveRgba8(frame, encoding);
      const char* name = InfoOf(list[i]).name;
      char label[128];
      if (exact) {
        TechniqueQuality q{name,
                           timed.ms,
                           timed.stats.set_up_triangles,
                           Psnr(pixels, exact_pixels),
                           Ssim(pixels, exact_pixels, w, h),
                           0.0};
        RenderSettings uv_settings = settings;
        uv_settings.output = OutputChannel::kUv;
        SceneRenderer uv_renderer(scene, uv_settings);
        FrameBuffer uv_frame(w, h);
        uv_renderer.Render(renderer, uv_frame);
        q.uv_off =
            CompareUv(*exact, ResolveRgbaFloat(uv_frame), ResolveDepth(uv_frame), *uv_tolerance)
                .OffFraction();
        report.rows.push_back(q);
        std::snprintf(label, sizeof label, "%s  %.1f ms  %.1f dB", name, timed.ms, q.psnr_db);
      } else {
        std::snprintf(label, sizeof label, "%s  %.1f ms", name, timed.ms);
        if (*csv) {
          std::printf("%s,%.3f,%zu\n", name, timed.ms, timed.stats.set_up_triangles);
        } else {
          // Submitted: the mesh's triangles, or for displacement the micro-triangles it diced.
          std::printf("%-18s %8.2f ms  %zu triangles set up of %zu submitted\n", name, timed.ms,
                      timed.stats.set_up_triangles, timed.stats.submitted_triangles);
        }
      }
      grid.Put(static_cast<int>(i) + (exact ? 1 : 0), pixels, label);
      progress.Step(name);
    }
    if (exact) {
      if (*csv) {
        std::fputs(QualityCsv(report).c_str(), stdout);
      } else {
        PrintQualityTable(stdout, report);
      }
      if (!csv_file->empty()) WriteQualityCsv(*csv_file, report);
      if (!json_file->empty()) WriteQualityJson(*json_file, report);
    }
    grid.Write(*output);
    std::printf(
        "%s: %zu techniques on %s%s\n", output->c_str(), list.size(), scene.name.c_str(),
        grid.HasFont() ? "" : " (no labels: DejaVuSans.ttf not found, install fonts-dejavu-core)");
    return 0;
  };
}

}  // namespace knurl::cli
