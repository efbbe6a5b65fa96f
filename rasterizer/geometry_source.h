// Geometry sources feed the front end: a draw's primitives, split into chunks that are turned into
// clip-space triangles independently (in parallel) and handed to a Binner. The mesh source
// (vertex_stage.h) and the displacement stage (techniques/) implement it.
#pragma once

#include <cstddef>

#include "rasterizer/binner.h"

namespace knurl {

class GeometrySource {
 public:
  virtual ~GeometrySource() = default;
  // Floats of varyings per vertex (<= kMaxVaryings).
  virtual int VaryingCount() const = 0;
  // Called once per frame before EmitChunk, on one thread of the renderer's task arena (its TBB
  // loops run on the renderer's threads).
  virtual void Prepare() {}
  virtual size_t ChunkCount() const = 0;
  // Emits chunk `chunk`'s triangles, in a fixed order. Called concurrently for different chunks.
  virtual void EmitChunk(size_t chunk, Binner& sink) const = 0;
};

}  // namespace knurl
