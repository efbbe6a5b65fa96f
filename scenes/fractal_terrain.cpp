// Ridged multifractal terrain on periodic Perlin gradient noise, and its height/slope albedo.
#include "scenes/fractal_terrain.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "rasterizer/parallel_loop.h"

namespace knurl {
namespace {

// A 32-bit integer hash with full avalanche (the "lowbias32" mixer of Wellons's hash prospector):
// neighbouring lattice points get unrelated gradients.
uint32_t Mix(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

// Perlin noise (Perlin 2002, "Improving Noise": quintic fade, gradients dotted with the offset to
// each corner) on a lattice of period x period cells that wraps, so it tiles the unit square.
class PeriodicGradientNoise {
 public:
  PeriodicGradientNoise(int period, uint32_t seed) : period_(period), gradients_(static_cast<size_t>(period) * period) {
    for (int y = 0; y < period; ++y) {
      for (int x = 0; x < period; ++x) {
        const uint32_t h = Mix(Mix(Mix(seed) ^ static_cast<uint32_t>(x)) ^ static_cast<uint32_t>(y) * 0x9e3779b9u);
        const double angle = h * (2.0 * std::numbers::pi / 4294967296.0);
        gradients_[static_cast<size_t>(y) * period + x] = {std::cos(angle), std::sin(angle)};
      }
    }
  }

  // Noise at (u, v) in tile units ([0, 1) is one tile; any value wraps). About [-0.7, 0.7].
  double operator()(double u, double v) const {
    const double x = u * period_, y = v * period_;
    const double fx0 = std::floor(x), fy0 = std::floor(y);
    const int x0 = Wrap(static_cast<int>(fx0)), y0 = Wrap(static_cast<int>(fy0));
    const int x1 = x0 + 1 == period_ ? 0 : x0 + 1, y1 = y0 + 1 == period_ ? 0 : y0 + 1;
    const double dx = x - fx0, dy = y - fy0;
    const auto corner = [&](int cx, int cy, double ox, double oy) {
      const Gradient& g = gradients_[static_cast<size_t>(cy) * period_ + cx];
      return g.x * ox + g.y * oy;
    };
    const double n00 = corner(x0, y0, dx, dy), n10 = corner(x1, y0, dx - 1, dy);
    const double n01 = corner(x0, y1, dx, dy - 1), n11 = corner(x1, y1, dx - 1, dy - 1);
    const double sx = Fade(dx), sy = Fade(dy);
    const double bottom = n00 + (n10 - n00) * sx, top = n01 + (n11 - n01) * sx;
    return bottom + (top - bottom) * sy;
  }

 private:
  struct Gradient {
    double x, y;
  };
  // 6t^5 - 15t^4 + 10t^3: C2 across cells, so the terrain's normals have no creases at the lattice.
  static double Fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
  // i mod period, non-negative; inside the tile (the common case) without a division.
  int Wrap(int i) const { return i >= 0 && i < period_ ? i : ((i % period_) + period_) % period_; }

  int period_;
  std::vector<Gradient> gradients_;
};

double Smoothstep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

uint32_t Quantize8(double v) { return static_cast<uint32_t>(std::floor(std::clamp(v, 0.0, 1.0) * 255.0 + 0.5)); }

}  // namespace

std::vector<double> RidgedMultifractal(const FractalTerrainParams& p) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("fractal terrain: " + what); };
  if (p.size < 8) fail("size " + std::to_string(p.size) + " is below 8");
  if (p.base_period < 1) fail("base_period " + std::to_string(p.base_period) + " is below 1");
  if (p.octaves < 1 || p.octaves > 16) fail("octaves " + std::to_string(p.octaves) + " is not in 1..16");
  if (!(p.exponent > 0.0)) fail("exponent " + std::to_string(p.exponent) + " is not positive");
  const double finest_period = static_cast<double>(p.base_period) * std::ldexp(1.0, p.octaves - 1);
  if (p.size / finest_period < 2.0) {
    fail("the finest octave has " + std::to_string(p.size / finest_period) + " texels per lattice cell, needs 2");
  }
  std::vector<PeriodicGradientNoise> octaves;
  for (int i = 0; i < p.octaves; ++i) octaves.emplace_back(p.base_period << i, p.seed + 7919u * i);
  std::vector<double> weights(p.octaves);
  for (int i = 0; i < p.octaves; ++i) weights[i] = std::exp2(-i * p.h);
  std::vector<double> heights(static_cast<size_t>(p.size) * p.size);
  // Rows are independent: in parallel, each written by one task, so the result is the same.
  ParallelFor(0, p.size, [&](int y) {
    for (int x = 0; x < p.size; ++x) {
      const double u = (x + 0.5) / p.size, v = (y + 0.5) / p.size;  // texel centres
      double signal = p.offset - std::abs(octaves[0](u, v));
      signal *= signal;
      double result = signal;
      for (int i = 1; i < p.octaves; ++i) {
        const double weight = std::clamp(signal * p.gain, 0.0, 1.0);
        signal = p.offset - std::abs(octaves[i](u, v));
        signal *= signal * weight;
        result += signal * weights[i];
      }
      heights[static_cast<size_t>(y) * p.size + x] = result;
    }
  });
  const auto [lo, hi] = std::minmax_element(heights.begin(), heights.end());
  const double low = *lo, range = std::max(*hi - *lo, 1e-12);
  for (double& h : heights) h = std::pow((h - low) / range, p.exponent);
  return heights;
}

TextureLevel TerrainAlbedo(const std::vector<double>& heights, int size, double strength) {
  if (size < 1 || heights.size() != static_cast<size_t>(size) * size) {
    throw std::invalid_argument("TerrainAlbedo: " + std::to_string(heights.size()) + " heights for " +
                                std::to_string(size) + "^2 texels");
  }
  // Linear colours: green grass, olive dry grass, grey-brown rock, slightly blue snow.
  const double grass[3] = {0.07, 0.12, 0.03}, soil[3] = {0.15, 0.15, 0.06};
  const double rock[3] = {0.25, 0.23, 0.21}, snow[3] = {0.78, 0.80, 0.85};
  const PeriodicGradientNoise variation(64, 4242);  // patches of a few dozen texels: meadows, scree
  const auto at = [&](int x, int y) {
    return heights[static_cast<size_t>((y + size) % size) * size + (x + size) % size];
  };
  TextureLevel albedo{size, size, std::vector<uint32_t>(static_cast<size_t>(size) * size)};
  ParallelFor(0, size, [&](int y) {
    for (int x = 0; x < size; ++x) {
      const double h = at(x, y);
      // Rise per unit run: the central-difference gradient scaled by the height of white in texels.
      const double gx = (at(x + 1, y) - at(x - 1, y)) * 0.5 * strength;
      const double gy = (at(x, y + 1) - at(x, y - 1)) * 0.5 * strength;
      const double slope = std::sqrt(gx * gx + gy * gy);
      const double n = variation((x + 0.5) / size, (y + 0.5) / size);
      const double soil_mix = Smoothstep(0.1, 0.35, h + 0.3 * n);
      const double rock_mix = std::max(Smoothstep(0.8, 1.5, slope), Smoothstep(0.35, 0.55, h + 0.2 * n));
      const double snow_mix = Smoothstep(0.55, 0.62, h + 0.15 * n) * (1.0 - Smoothstep(0.8, 1.4, slope));
      double c[3];
      for (int k = 0; k < 3; ++k) {
        c[k] = grass[k] + (soil[k] - grass[k]) * soil_mix;
        c[k] += (rock[k] - c[k]) * rock_mix;
        c[k] += (snow[k] - c[k]) * snow_mix;
        c[k] *= 1.0 + 0.25 * n;
      }
      albedo.texels[static_cast<size_t>(y) * size + x] = PackRgba8(Quantize8(c[0]), Quantize8(c[1]), Quantize8(c[2]), 255);
    }
  });
  return albedo;
}

}  // namespace knurl
