// Renderer::RenderFrame's clear (rasterizer/renderer.h ClearColor): a flat colour, or a vertical
// gradient linear in the row centre from the top row to the bottom row, across tile borders.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/renderer.h"

namespace knurl {
namespace {

TEST_CASE("a gradient clear is linear in the row from the top colour to the bottom one", "[renderer][clear]") {
  // 150 x 130: partial tiles on the right and at the bottom; two worker threads.
  Renderer renderer(2);
  FrameBuffer frame(150, 130);
  const glm::vec4 top(0.1f, 0.2f, 0.6f, 1.0f), bottom(0.6f, 0.7f, 0.8f, 1.0f);
  renderer.RenderFrame(frame, ClearColor(top, bottom), std::vector<DrawCommand>{});
  float worst = 0.0f;
  for (int y = 0; y < frame.Height(); ++y) {
    const glm::vec4 expected = top + (bottom - top) * ((y + 0.5f) / frame.Height());
    for (int x = 0; x < frame.Width(); ++x) {
      const glm::vec4 c = frame.ColorAt(x, y);
      for (int k = 0; k < 4; ++k) worst = std::max(worst, std::abs(c[k] - expected[k]));
      REQUIRE(frame.DepthAt(x, y) == 1.0f);
    }
  }
  INFO("largest difference from the row's linear colour: " << worst);
  CHECK(worst <= 1e-6f);
  // A flat clear stays one colour everywhere.
  renderer.RenderFrame(frame, glm::vec4(0.3f, 0.4f, 0.5f, 1.0f), std::vector<DrawCommand>{});
  CHECK(frame.ColorAt(0, 0) == glm::vec4(0.3f, 0.4f, 0.5f, 1.0f));
  CHECK(frame.ColorAt(149, 129) == glm::vec4(0.3f, 0.4f, 0.5f, 1.0f));
}

}  // namespace
}  // namespace knurl
