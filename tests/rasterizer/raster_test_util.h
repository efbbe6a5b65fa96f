// Drawing screen-space triangles straight into the rasterizer, for coverage and interpolation tests.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "rasterizer/clip_vertex.h"
#include "rasterizer/frame_buffer.h"
#include "rasterizer/geometry_source.h"
#include "rasterizer/renderer.h"

namespace knurl::test {

// A vertex at screen position (x, y) in pixels (y down), window depth z, clip w (the clip
// position is scaled by w so the projected position stays (x, y)), with varyings.
ClipVertex ScreenVertex(double x, double y, int width, int height, float z = 0.5f, float w = 1.0f,
                        std::vector<float> varyings = {});

// A geometry source holding ready clip-space triangles, emitted in chunks of `per_chunk`.
class TriangleListSource final : public GeometrySource {
 public:
  TriangleListSource(std::vector<ClipVertex> vertices, int varying_count, size_t per_chunk = 256)
      : vertices_(std::move(vertices)), varying_count_(varying_count), per_chunk_(per_chunk) {}
  int VaryingCount() const override { return varying_count_; }
  size_t ChunkCount() const override {
    return (vertices_.size() / 3 + per_chunk_ - 1) / per_chunk_;
  }
  void EmitChunk(size_t chunk, Binner& sink) const override {
    const size_t end = std::min(vertices_.size() / 3, (chunk + 1) * per_chunk_);
    for (size_t t = chunk * per_chunk_; t < end; ++t) {
      sink.Add(vertices_[3 * t], vertices_[3 * t + 1], vertices_[3 * t + 2]);
    }
  }

 private:
  std::vector<ClipVertex> vertices_;
  int varying_count_;
  size_t per_chunk_;
};

// Renders `vertices` (triangle list) with depth test off and no culling; returns the number of
// times each pixel was shaded.
std::vector<uint32_t> CountCoverage(const std::vector<ClipVertex>& vertices, int width, int height,
                                    int threads = 2);

// Renders `source` with `shader` (parameters: none) over a clear of -1, depth test on.
FrameBuffer RenderWith(GeometrySource& source, TileShadeFn shader, int width, int height,
                       CullMode cull = CullMode::kNone, int threads = 2);

// Renders `source` with VaryingsShader (varyings 0..3 as RGBA) over a clear of -1, depth test on.
FrameBuffer RenderVaryings(GeometrySource& source, int width, int height, CullMode cull = CullMode::kNone,
                           int threads = 2);

}  // namespace knurl::test
