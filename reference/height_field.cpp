#include "reference/height_field.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "techniques/texture_sampler_reference.h"

namespace knurl {

HeightField::HeightField(const Texture& height, HeightConvention convention) {
  if (height.levels.empty())
    throw std::invalid_argument("height map '" + height.name + "' has no levels");
  const TextureLevel& level = height.levels[0];
  width_ = level.width, height_ = level.height, wrap_ = height.wrap;
  power_of_two_ = (width_ & (width_ - 1)) == 0 && (height_ & (height_ - 1)) == 0;
  values_.resize(level.texels.size());
  for (size_t i = 0; i < values_.size(); ++i) {
    const float h = static_cast<float>(level.texels[i] & 0xFFu) * (1.0f / 255.0f);  // R channel
    values_[i] = convention == HeightConvention::kDepth ? 1.0f - h : h;
  }
  const auto [lo, hi] = std::minmax_element(values_.begin(), values_.end());
  lowest_ = *lo, highest_ = *hi;
}

float HeightField::Texel(int x, int y) const {
  if (wrap_ == WrapMode::kRepeat && power_of_two_) {  // the common case: masks, no division
    return values_[static_cast<size_t>(y & (height_ - 1)) * width_ + (x & (width_ - 1))];
  }
  return values_[static_cast<size_t>(WrapTexelIndex(y, height_, wrap_)) * width_ +
                 WrapTexelIndex(x, width_, wrap_)];
}

float HeightField::At(glm::vec2 uv) const {
  if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) return 0.0f;
  const float x = uv.x * width_ - 0.5f, y = uv.y * height_ - 0.5f;
  const float fx0 = std::floor(x), fy0 = std::floor(y);
  const int x0 = static_cast<int>(fx0), y0 = static_cast<int>(fy0);
  const float fx = x - fx0, fy = y - fy0;
  const float top = Texel(x0, y0) * (1 - fx) + Texel(x0 + 1, y0) * fx;
  const float bottom = Texel(x0, y0 + 1) * (1 - fx) + Texel(x0 + 1, y0 + 1) * fx;
  return top * (1 - fy) + bottom * fy;
}

}  // namespace knurl
