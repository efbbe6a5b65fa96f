#include "rasterizer/vertex_stage.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace knurl {

// Triangles per front-end chunk: small enough to balance two threads on a 16k-triangle sphere,
// large enough that per-chunk overhead (one pass over the tiles) stays negligible.
constexpr size_t kTrianglesPerChunk = 2048;

IndexedMeshSource::IndexedMeshSource(std::span<const glm::vec3> positions,
                                     std::span<const float> varyings, int varying_count,
                                     std::span<const uint32_t> indices,
                                     const glm::mat4& model_view_projection)
    : positions_(positions),
      varyings_(varyings),
      varying_count_(varying_count),
      indices_(indices),
      mvp_(model_view_projection) {
  if (varying_count < 0 || varying_count > kMaxVaryings) {
    throw std::invalid_argument("vertex stage: " + std::to_string(varying_count) +
                                " varyings, at most " + std::to_string(kMaxVaryings));
  }
  if (varyings.size() != positions.size() * static_cast<size_t>(varying_count)) {
    throw std::invalid_argument("vertex stage: varyings do not match the vertex count");
  }
  if (indices.size() % 3 != 0) throw std::invalid_argument("vertex stage: index count not a multiple of 3");
  for (uint32_t index : indices) {
    if (index >= positions.size()) {
      throw std::invalid_argument("vertex stage: index " + std::to_string(index) +
                                  " out of range for " + std::to_string(positions.size()) +
                                  " vertices");
    }
  }
  chunk_vertices_.resize(ChunkCount());
  chunk_indices_.resize(indices.size());
  for (size_t chunk = 0; chunk < chunk_vertices_.size(); ++chunk) {
    const size_t begin = 3 * chunk * kTrianglesPerChunk;
    const size_t end = std::min(indices.size(), begin + 3 * kTrianglesPerChunk);
    const auto [low, high] = std::minmax_element(indices.begin() + begin, indices.begin() + end);
    chunk_vertices_[chunk] = {*low, *high - *low + 1};
    for (size_t i = begin; i < end; ++i) chunk_indices_[i] = indices[i] - *low;
  }
}

ClipVertex IndexedMeshSource::Transformed(uint32_t index) const {
  ClipVertex v;
  v.clip = mvp_ * glm::vec4(positions_[index], 1.0f);
  const float* src = varyings_.data() + static_cast<size_t>(index) * varying_count_;
  std::copy(src, src + varying_count_, v.varyings.begin());
  return v;
}

size_t IndexedMeshSource::ChunkCount() const {
  const size_t triangles = indices_.size() / 3;
  return (triangles + kTrianglesPerChunk - 1) / kTrianglesPerChunk;
}

void IndexedMeshSource::EmitChunk(size_t chunk, Binner& sink) const {
  const size_t begin = 3 * chunk * kTrianglesPerChunk;
  const size_t end = std::min(indices_.size(), begin + 3 * kTrianglesPerChunk);
  const VertexRange range = chunk_vertices_[chunk];
  if (range.count <= end - begin) {
    // The chunk's vertices, transformed here into the thread's buffer (still in cache for the
    // binner) rather than all of them in a parallel loop of their own before the chunks: bench-sphere
    // T's frame then had one fork and join less.
    thread_local std::vector<ClipVertex> vertices;
    vertices.resize(range.count);
    for (uint32_t i = 0; i < range.count; ++i) vertices[i] = Transformed(range.first + i);
    sink.AddIndexed(vertices, std::span(chunk_indices_).subspan(begin, end - begin));
    return;
  }
  for (size_t i = begin; i < end; i += 3) {
    sink.Add(Transformed(indices_[i]), Transformed(indices_[i + 1]), Transformed(indices_[i + 2]));
  }
}

}  // namespace knurl
