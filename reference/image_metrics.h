// Image quality metrics of a rendered image against the reference, on RGBA8 images as written
// (row-major, 4 bytes per pixel; alpha ignored):
// - PSNR over R, G, B with peak 255, as `knurl diff` computes it; identical images give 99 dB.
// - SSIM (Wang, Bovik, Sheikh & Simoncelli 2004, "Image quality assessment: from error visibility
// to
//   structural similarity") on Rec. 601 luma Y = 0.299 R + 0.587 G + 0.114 B, with the paper's
//   constants: an 11 x 11 circular-symmetric Gaussian window of sigma 1.5 (weights normalised to
//   sum 1), C1 = (0.01 L)^2, C2 = (0.03 L)^2, L = 255; the mean of the SSIM map over every window
//   that lies wholly inside the image (the paper's "valid" region). 1 for identical images.
#pragma once

#include <cstdint>
#include <span>

namespace knurl {

double Psnr(std::span<const uint8_t> a, std::span<const uint8_t> b);
// Throws std::invalid_argument when the sizes differ or the image is smaller than the window.
double Ssim(std::span<const uint8_t> a, std::span<const uint8_t> b, int width, int height);

}  // namespace knurl
