#include "scenes/procedural_materials.h"

#include <cmath>
#include <utility>
#include <vector>

#include "scenes/bench_spec.h"
#include "scenes/fractal_terrain.h"
#include "scenes/procedural_textures.h"

namespace knurl {
namespace {

std::shared_ptr<const Texture> Mipmapped(TextureLevel level, int channels, std::string name) {
  return std::make_shared<Texture>(MakeMipmappedTexture(
      std::move(level), channels, ColorSpace::kLinear, WrapMode::kRepeat, std::move(name)));
}

// Every procedural texture tiles, so the baked normals wrap around the borders.
ProceduralMaps FromLevels(TextureLevel albedo, TextureLevel height, float height_scale,
                          const std::string& name) {
  const double strength = static_cast<double>(height_scale) * height.width;
  TextureLevel normal = BakeNormalMap(height, strength, /*wrap=*/true);
  return {Mipmapped(std::move(albedo), 4, name + "-albedo"),
          Mipmapped(std::move(height), 1, name + "-height"),
          Mipmapped(std::move(normal), 4, name + "-normal")};
}

}  // namespace

ProceduralMaps BenchBrickMaps() {
  const bench_spec::Textures& t = bench_spec::SpecTextures();
  // Aliasing shared_ptrs: the textures live in a function-local static for the whole process.
  static const std::shared_ptr<const bench_spec::Textures> owner(
      &t, [](const bench_spec::Textures*) {});
  return {std::shared_ptr<const Texture>(owner, &t.albedo),
          std::shared_ptr<const Texture>(owner, &t.height),
          std::shared_ptr<const Texture>(owner, &t.normal)};
}

ProceduralMaps BrickMaps(int size, uint32_t seed, float height_scale) {
  BrickParams params;
  params.size = size;
  params.seed = seed;
  return FromLevels(BrickAlbedo(params), BrickHeight(params), height_scale, "brick");
}

ProceduralMaps CobblestoneMaps(int size, uint32_t seed, int stones_per_side, float height_scale) {
  HeightAndAlbedo maps = Cobblestones(size, seed, stones_per_side);
  return FromLevels(std::move(maps.albedo), std::move(maps.height), height_scale, "cobblestone");
}

ProceduralMaps FractalTerrainMaps(const FractalTerrainParams& params, float height_scale) {
  const std::vector<double> heights = RidgedMultifractal(params);
  const double strength = static_cast<double>(height_scale) * params.size;
  TextureLevel height{params.size, params.size, std::vector<uint32_t>(heights.size())};
  for (size_t i = 0; i < heights.size(); ++i) {
    height.texels[i] = PackRgba8(static_cast<uint32_t>(std::lround(heights[i] * 255.0)), 0, 0, 255);
  }
  // Normals from the unquantised heights: 8-bit steps times a mountain's strength would terrace.
  return {Mipmapped(TerrainAlbedo(heights, params.size, strength), 4, "terrain-albedo"),
          Mipmapped(std::move(height), 1, "terrain-height"),
          Mipmapped(BakeNormalMap(heights, params.size, params.size, strength, /*wrap=*/true), 4, "terrain-normal")};
}

}  // namespace knurl
