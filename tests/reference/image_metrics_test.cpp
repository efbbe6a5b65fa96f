// PSNR and SSIM against closed forms: identical images, a uniform offset, and SSIM's luminance term
// on flat images (whose variances are zero, so the structure term is exactly 1).
#include "reference/image_metrics.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

namespace knurl {
namespace {

std::vector<uint8_t> Flat(int w, int h, uint8_t value) {
  std::vector<uint8_t> image(static_cast<size_t>(w) * h * 4, value);
  for (size_t i = 3; i < image.size(); i += 4) image[i] = 255;
  return image;
}

}  // namespace

TEST_CASE("PSNR of identical, offset and alpha-only different images", "[metrics]") {
  std::mt19937 rng(3);
  std::vector<uint8_t> a(32 * 16 * 4);
  for (uint8_t& v : a) v = static_cast<uint8_t>(rng() % 200);
  CHECK(Psnr(a, a) == 99.0);
  std::vector<uint8_t> b = a;
  for (size_t i = 0; i < b.size(); ++i) b[i] += (i % 4 == 3) ? 50 : 1;           // alpha is ignored
  CHECK(Psnr(a, b) == Approx(10.0 * std::log10(255.0 * 255.0)).epsilon(1e-12));  // MSE 1: 48.13 dB
}

TEST_CASE("SSIM is 1 for identical images and the luminance term for flat ones", "[metrics]") {
  std::mt19937 rng(5);
  std::vector<uint8_t> a(40 * 30 * 4);
  for (uint8_t& v : a) v = static_cast<uint8_t>(rng());
  CHECK(Ssim(a, a, 40, 30) == Approx(1.0).epsilon(1e-12));
  // Flat grey 100 against 120: SSIM = (2 100 120 + C1) / (100^2 + 120^2 + C1), C1 = 6.5025.
  const double c1 = (0.01 * 255) * (0.01 * 255);
  CHECK(Ssim(Flat(20, 20, 100), Flat(20, 20, 120), 20, 20) ==
        Approx((2.0 * 100 * 120 + c1) / (100.0 * 100 + 120.0 * 120 + c1)).epsilon(1e-9));
  // Noise against its negative: structure anti-correlated, far below the offset's score.
  std::vector<uint8_t> negative = a;
  for (size_t i = 0; i < negative.size(); ++i) negative[i] = (i % 4 == 3) ? a[i] : 255 - a[i];
  CHECK(Ssim(a, negative, 40, 30) < 0.0);
  CHECK_THROWS(
      Ssim(Flat(10, 20, 0), Flat(10, 20, 0), 10, 20));  // narrower than the 11-pixel window
}

}  // namespace knurl
