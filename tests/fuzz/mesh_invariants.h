// What every mesh handed to the techniques must satisfy (techniques/mesh.h, after
// PrepareForShading): used by the loader fuzz entries to check what a loader accepted.
#pragma once

#include "techniques/mesh.h"

namespace knurl::fuzz {

// Throws FuzzFinding naming the first broken rule: indices in threes and in range; positions,
// uvs, normals and tangents finite with one entry per position (uvs may be absent); normals and
// tangent xyz unit length; tangent w = +-1; |position| <= max_coordinate per component.
void CheckShadableMesh(const Mesh& mesh, float max_coordinate);

}  // namespace knurl::fuzz
