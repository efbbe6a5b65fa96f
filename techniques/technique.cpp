#include "techniques/technique.h"

#include <array>
#include <stdexcept>

namespace knurl {

// Defined by the per-technique translation units (each compiled for every SIMD target).
TileShadeFn NonSearchingShader(Technique technique);
TileShadeFn MicroTriangleShader(DisplacementNormals normals);
TileShadeFn HeightSearchShader(Technique technique, bool writes_depth);
TileShadeFn ReliefExactShader(bool writes_depth);

namespace {
constexpr std::array kTechniques = {
    TechniqueInfo{Technique::kTexture, "texture", "albedo texture, lit with the geometric normal", false},
    TechniqueInfo{Technique::kNormal, "normal", "normal mapping (--normal-space tangent|object|world)", false},
    TechniqueInfo{Technique::kBump, "bump", "bump mapping from the height map (Blinn 1978)", true},
    TechniqueInfo{Technique::kParallax, "parallax", "parallax mapping, uv + h v.xy / v.z (Kaneko 2001)", true},
    TechniqueInfo{Technique::kParallaxLimited, "parallax-limited", "parallax with offset limiting, uv + h v.xy (Welsh 2004)", true},
    TechniqueInfo{Technique::kSteep, "steep", "steep parallax: linear search in layers (McGuire 2005)", true},
    TechniqueInfo{Technique::kRelief, "relief", "relief mapping: linear + binary search (Policarpo 2005)", true},
    TechniqueInfo{Technique::kPom, "pom", "parallax occlusion mapping (Tatarchuk 2006)", true},
    TechniqueInfo{Technique::kReliefExact, "relief-exact", "exact first hit by max-mip traversal (Tevs 2008, Drobot 2009)", true},
    TechniqueInfo{Technique::kDisplacement, "displacement", "tessellated and displaced geometry, normal mapped", true},
};
}  // namespace

std::span<const TechniqueInfo> AllTechniques() { return kTechniques; }

std::optional<Technique> ParseTechnique(std::string_view name) {
  for (const TechniqueInfo& info : kTechniques) {
    if (name == info.name) return info.technique;
  }
  return std::nullopt;
}

const TechniqueInfo& InfoOf(Technique technique) {
  for (const TechniqueInfo& info : kTechniques) {
    if (info.technique == technique) return info;
  }
  throw std::logic_error("unknown technique");
}

TileShadeFn SurfaceShader(Technique technique, bool writes_depth) {
  TileShadeFn shader = nullptr;
  switch (technique) {
    case Technique::kTexture:
    case Technique::kNormal:
    case Technique::kBump:
    case Technique::kParallax:
    case Technique::kParallaxLimited: shader = NonSearchingShader(technique); break;
    case Technique::kDisplacement: shader = NonSearchingShader(Technique::kNormal); break;
    case Technique::kSteep:
    case Technique::kRelief:
    case Technique::kPom: shader = HeightSearchShader(technique, writes_depth); break;
    case Technique::kReliefExact: shader = ReliefExactShader(writes_depth); break;
  }
  if (!shader) throw std::runtime_error("knurl needs a CPU with SSSE3 or better");
  return shader;
}

TileShadeFn DisplacementShader(DisplacementNormals normals) {
  TileShadeFn shader = MicroTriangleShader(normals);
  if (!shader) throw std::runtime_error("knurl needs a CPU with SSSE3 or better");
  return shader;
}

}  // namespace knurl
