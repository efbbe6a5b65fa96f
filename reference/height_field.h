// Height field: level 0 of a height map as floats, sampled bilinearly (GL_LINEAR: texel centres at
// (i + 0.5) / size) with the texture's wrap mode and the height convention applied — the value the
// displacement stage's height fetch returns at mip level 0, so the reference displaces the very
// surface `displacement` tessellates.
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "techniques/surface_params.h"
#include "techniques/texture.h"

namespace knurl {

class HeightField {
 public:
  // Throws std::invalid_argument naming the texture when it has no levels.
  HeightField(const Texture& height, HeightConvention convention);

  float At(glm::vec2 uv) const;  // in [0, 1]; non-finite uv reads 0, as the displacement stage does
  int Width() const { return width_; }
  int Height() const { return height_; }
  float Lowest() const {
    return lowest_;
  }  // extremes of the texels: bounds of every bilinear value
  float Highest() const { return highest_; }

 private:
  float Texel(int x, int y) const;
  int width_, height_;
  WrapMode wrap_;
  bool power_of_two_;
  std::vector<float> values_;  // row-major, convention applied
  float lowest_, highest_;
};

}  // namespace knurl
