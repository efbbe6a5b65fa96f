// `knurl reference`: the exact reference image of a scene — the true displaced height field ray
// marched per pixel (reference/reference_renderer.h) in the camera and light of the rasterized
// techniques — or one of its AOVs (depth, normal, uv), written atomically like every knurl image.
#include <tbb/task_arena.h>

#include <chrono>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "app/commands.h"
#include "app/progress.h"
#include "app/scene_options.h"
#include "rasterizer/image_writer.h"
#include "reference/reference_renderer.h"
#include "scenes/builtin_scenes.h"

namespace knurl::cli {

void AddReferenceOptions(CLI::App& c, ReferenceSettings& settings) {
  c.add_option("--samples", settings.samples, "reference: N x N rays per pixel")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  c.add_option("--step", settings.step_texels,
               "reference: march step, in level-0 height texels of uv motion")
      ->check(CLI::Range(0.01f, 4.0f))
      ->capture_default_str();
}

Command AddReferenceCommand(CLI::App& app) {
  CLI::App* c = app.add_subcommand(
      "reference",
      "ray-march the true displaced surface: the exact image every technique is measured against");
  auto options = std::make_shared<SceneOptions>();
  auto output = std::make_shared<std::string>("reference.png");
  auto reference = std::make_shared<ReferenceSettings>();
  AddSceneOptions(*c, *options, kDefaultScene);
  AddReferenceOptions(*c, *reference);
  c->add_option("--frame", reference->frame, "turntable frame to render")
      ->check(CLI::Range(0, 1000000));
  c->add_option("-o,--output", *output, "output image (.png/.jpg/.tga/.tif 8-bit, .exr float)")
      ->capture_default_str();
  return [options, output, reference] {
    CheckWritableImagePath(*output);
    const Scene scene = BuildScene(*options);
    if (ChosenSettings(*options, scene).shadows)
      throw std::invalid_argument("the reference traces no shadows: render with --shadows off");
    ReferenceSettings settings = *reference;
    settings.output = ChosenOutput(*options);
    tbb::task_arena arena(options->threads > 0 ? options->threads : tbb::task_arena::automatic);
    Progress progress("reference", scene.height);
    const auto start = std::chrono::steady_clock::now();
    const ReferenceImage image = arena.execute(
        [&] { return RenderReference(scene, settings, [&](int, int) { progress.Step(""); }); });
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (IsFloatImagePath(*output)) {
      WriteImageRgbaFloat(*output, image.width, image.height, image.rgba);
    } else {
      const bool linear = scene.linear_output || settings.output != OutputChannel::kColor;
      WriteImageRgba8(*output, image.width, image.height,
                      ReferenceRgba8(image, linear ? Encoding8::kLinear : Encoding8::kSrgb));
    }
    std::printf("%s: reference of %s, %dx%d, %d samples per pixel, step %.3g texels, %.1f s\n",
                output->c_str(), scene.name.c_str(), image.width, image.height,
                settings.samples * settings.samples, settings.step_texels, seconds);
    return 0;
  };
}

}  // namespace knurl::cli
