#include "tests/rasterizer/raster_test_util.h"

#include "tests/rasterizer/test_functors.h"

namespace knurl::test {

ClipVertex ScreenVertex(double x, double y, int width, int height, float z, float w,
                        std::vector<float> varyings) {
  ClipVertex v{};
  const double ndc_x = 2.0 * x / width - 1.0;
  const double ndc_y = 1.0 - 2.0 * y / height;
  const double ndc_z = 2.0 * z - 1.0;
  v.clip = glm::vec4(static_cast<float>(ndc_x * w), static_cast<float>(ndc_y * w),
                     static_cast<float>(ndc_z * w), w);
  for (size_t i = 0; i < varyings.size(); ++i) v.varyings[i] = varyings[i];
  return v;
}

std::vector<uint32_t> CountCoverage(const std::vector<ClipVertex>& vertices, int width, int height,
                                    int threads) {
  std::vector<uint32_t> counts(static_cast<size_t>(width) * height, 0);
  CountWritesParams params{width, &counts};
  TriangleListSource source(vertices, 0);
  DrawCommand draw{&source, CountWritesShader(), &params, {}};
  draw.state.cull = CullMode::kNone;
  draw.state.depth_test = false;
  draw.state.depth_write = false;
  FrameBuffer frame(width, height);
  Renderer renderer(threads);
  renderer.RenderFrame(frame, glm::vec4(0.0f), {&draw, 1});
  return counts;
}

FrameBuffer RenderWith(GeometrySource& source, TileShadeFn shader, int width, int height, CullMode cull,
                       int threads) {
  FrameBuffer frame(width, height);
  DrawCommand draw{&source, shader, nullptr, {}};
  draw.state.cull = cull;
  Renderer renderer(threads);
  renderer.RenderFrame(frame, glm::vec4(-1.0f), {&draw, 1});
  return frame;
}

FrameBuffer RenderVaryings(GeometrySource& source, int width, int height, CullMode cull, int threads) {
  return RenderWith(source, VaryingsShader(), width, height, cull, threads);
}

}  // namespace knurl::test
