// Vertex stage: an indexed mesh through a model-view-projection matrix, with per-vertex float
// varyings supplied by the caller (a technique decides what they mean). Triangles are handed to
// the binner chunk by chunk: as an indexed batch over the vertices the chunk uses (transformed and
// projected once each, filtered in SIMD) where those lie close together in the vertex array, as
// the usual strip- or grid-ordered mesh has them, and triangle by triangle otherwise.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "rasterizer/clip_vertex.h"
#include "rasterizer/geometry_source.h"

namespace knurl {

class IndexedMeshSource final : public GeometrySource {
 public:
  // `varyings` holds varying_count floats per vertex. The spans must outlive the source.
  IndexedMeshSource(std::span<const glm::vec3> positions, std::span<const float> varyings,
                    int varying_count, std::span<const uint32_t> indices,
                    const glm::mat4& model_view_projection);

  // The same mesh in another frame: only the transform changes, and the index checks and chunk
  // tables of the constructor are not done again.
  void SetModelViewProjection(const glm::mat4& model_view_projection) { mvp_ = model_view_projection; }

  int VaryingCount() const override { return varying_count_; }
  size_t ChunkCount() const override;
  void EmitChunk(size_t chunk, Binner& sink) const override;

 private:
  std::span<const glm::vec3> positions_;
  std::span<const float> varyings_;
  int varying_count_;
  std::span<const uint32_t> indices_;
  glm::mat4 mvp_;
  // Per chunk, the range of vertices its triangles use, and its indices relative to the range's
  // first vertex; a chunk is an indexed batch only if the range is at most three vertices per
  // triangle, so it never projects more vertices than its triangles have corners.
  struct VertexRange {
    uint32_t first = 0, count = 0;
  };
  std::vector<VertexRange> chunk_vertices_;
  std::vector<uint32_t> chunk_indices_;
  ClipVertex Transformed(uint32_t index) const;  // vertex `index` in clip space, with its varyings
};

}  // namespace knurl
