// The mesh vertex stage hands a chunk to the binner as an indexed batch (vertices projected once,
// triangles filtered in SIMD) when the chunk's vertices lie close together, and triangle by
// triangle when they do not: both must give the same image, bit for bit.
#include <catch2/catch.hpp>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "rasterizer/vertex_stage.h"
#include "tests/rasterizer/raster_test_util.h"

namespace knurl::test {
namespace {

// A wavy grid seen in perspective, its near edge behind the near plane (so some triangles are
// clipped), folded so that some triangles face away (culled), with varyings that vary per vertex.
struct GridMesh {
  std::vector<glm::vec3> positions;
  std::vector<float> varyings;  // 4 per vertex
  std::vector<uint32_t> indices;
};

GridMesh WavyGrid(int cells) {
  GridMesh mesh;
  for (int j = 0; j <= cells; ++j) {
    for (int i = 0; i <= cells; ++i) {
      const float s = static_cast<float>(i) / cells, t = static_cast<float>(j) / cells;
      const float x = -3.0f + 6.0f * s, z = 0.5f - 12.0f * t;
      mesh.positions.push_back({x, -1.0f + 0.8f * std::sin(9.0f * s) * std::cos(7.0f * t), z});
      mesh.varyings.insert(mesh.varyings.end(), {s, t, std::sin(20.0f * s * t), 1.0f});
    }
  }
  const uint32_t row = cells + 1;
  for (uint32_t j = 0; j < static_cast<uint32_t>(cells); ++j) {
    for (uint32_t i = 0; i < static_cast<uint32_t>(cells); ++i) {
      const uint32_t a = j * row + i, b = a + 1, c = a + row, d = c + 1;
      mesh.indices.insert(mesh.indices.end(), {a, b, d, a, d, c});
    }
  }
  return mesh;
}

// The same triangles with every vertex moved to `spread` times its index (unused vertices
// between), so a chunk's vertex range exceeds three vertices per triangle.
GridMesh Spread(const GridMesh& mesh, uint32_t spread) {
  GridMesh out;
  const size_t count = mesh.positions.size();
  out.positions.assign(count * spread, glm::vec3(0.0f));
  out.varyings.assign(count * spread * 4, 0.0f);
  for (size_t v = 0; v < count; ++v) {
    out.positions[v * spread] = mesh.positions[v];
    std::copy_n(mesh.varyings.begin() + 4 * v, 4, out.varyings.begin() + 4 * v * spread);
  }
  for (uint32_t index : mesh.indices) out.indices.push_back(index * spread);
  return out;
}

FrameBuffer Render(const GridMesh& mesh, const glm::mat4& view_projection, int w, int h) {
  IndexedMeshSource source(mesh.positions, mesh.varyings, 4, mesh.indices, view_projection);
  return RenderVaryings(source, w, h, CullMode::kBack);
}

}  // namespace

TEST_CASE("a mesh chunk renders the same as an indexed batch and triangle by triangle", "[vertex_stage]") {
  const int w = 320, h = 240;
  const glm::mat4 view_projection = glm::perspective(glm::radians(60.0f), static_cast<float>(w) / h, 0.1f, 50.0f);
  const GridMesh compact = WavyGrid(48);  // 4608 triangles: three chunks
  const FrameBuffer batched = Render(compact, view_projection, w, h);
  const FrameBuffer one_by_one = Render(Spread(compact, 8), view_projection, w, h);
  int covered = 0, differing = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const glm::vec4 a = batched.ColorAt(x, y), b = one_by_one.ColorAt(x, y);
      if (a.a >= 0.0f) ++covered;
      if (a != b || batched.DepthAt(x, y) != one_by_one.DepthAt(x, y)) ++differing;
    }
  }
  INFO(covered << " covered pixels");
  CHECK(covered > w * h / 4);
  CHECK(covered < w * h);  // back faces culled and the sky left: the cases the paths must agree on
  CHECK(differing == 0);
}

}  // namespace knurl::test
