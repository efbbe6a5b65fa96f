#include "reference/image_metrics.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace knurl {
namespace {

constexpr int kWindow = 11;  // Wang et al. 2004, section III.C
constexpr double kSigma = 1.5;
constexpr double kPeak = 255.0;
constexpr double kC1 = (0.01 * kPeak) * (0.01 * kPeak);
constexpr double kC2 = (0.03 * kPeak) * (0.03 * kPeak);
constexpr double kIdenticalPsnr = 99.0;  // what `knurl diff` prints for identical images

std::array<double, kWindow> GaussianWeights() {
  std::array<double, kWindow> w{};
  double sum = 0.0;
  for (int i = 0; i < kWindow; ++i) {
    const double x = i - kWindow / 2;
    w[i] = std::exp(-x * x / (2.0 * kSigma * kSigma));
    sum += w[i];
  }
  for (double& v : w) v /= sum;  // the 2D window is the outer product: it sums to 1 too
  return w;
}

std::vector<double> Luma(std::span<const uint8_t> rgba) {
  std::vector<double> y(rgba.size() / 4);
  for (size_t i = 0; i < y.size(); ++i)
    y[i] = 0.299 * rgba[4 * i] + 0.587 * rgba[4 * i + 1] + 0.114 * rgba[4 * i + 2];
  return y;
}

// The Gaussian-weighted mean of `v` over each valid window, separably: rows, then columns.
std::vector<double> WindowMean(const std::vector<double>& v, int width, int height) {
  static const std::array<double, kWindow> w = GaussianWeights();
  const int out_w = width - kWindow + 1, out_h = height - kWindow + 1;
  std::vector<double> rows(static_cast<size_t>(out_w) * height),
      out(static_cast<size_t>(out_w) * out_h);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < out_w; ++x) {
      double s = 0.0;
      for (int k = 0; k < kWindow; ++k) s += w[k] * v[static_cast<size_t>(y) * width + x + k];
      rows[static_cast<size_t>(y) * out_w + x] = s;
    }
  }
  for (int y = 0; y < out_h; ++y) {
    for (int x = 0; x < out_w; ++x) {
      double s = 0.0;
      for (int k = 0; k < kWindow; ++k) s += w[k] * rows[static_cast<size_t>(y + k) * out_w + x];
      out[static_cast<size_t>(y) * out_w + x] = s;
    }
  }
  return out;
}

}  // namespace

double Psnr(std::span<const uint8_t> a, std::span<const uint8_t> b) {
  if (a.size() != b.size() || a.empty()) throw std::invalid_argument("PSNR: images differ in size");
  double squared = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    if (i % 4 == 3) continue;
    const double d = static_cast<double>(a[i]) - b[i];
    squared += d * d;
  }
  const double mse = squared / (a.size() / 4 * 3);
  return mse == 0.0 ? kIdenticalPsnr : 10.0 * std::log10(kPeak * kPeak / mse);
}

double Ssim(std::span<const uint8_t> a, std::span<const uint8_t> b, int width, int height) {
  const size_t bytes = static_cast<size_t>(width) * height * 4;
  if (a.size() != bytes || b.size() != bytes)
    throw std::invalid_argument("SSIM: images differ in size");
  if (width < kWindow || height < kWindow) {
    throw std::invalid_argument("SSIM: images must be at least " + std::to_string(kWindow) +
                                " pixels wide and high");
  }
  const std::vector<double> x = Luma(a), y = Luma(b);
  std::vector<double> xx(x.size()), yy(x.size()), xy(x.size());
  for (size_t i = 0; i < x.size(); ++i)
    xx[i] = x[i] * x[i], yy[i] = y[i] * y[i], xy[i] = x[i] * y[i];
  const std::vector<double> mx = WindowMean(x, width, height), my = WindowMean(y, width, height);
  const std::vector<double> mxx = WindowMean(xx, width, height),
                            myy = WindowMean(yy, width, height);
  const std::vector<double> mxy = WindowMean(xy, width, height);
  double sum = 0.0;
  for (size_t i = 0; i < mx.size(); ++i) {
    // Equation (13): ((2 mx my + C1)(2 sxy + C2)) / ((mx^2 + my^2 + C1)(sx^2 + sy^2 + C2)).
    const double vx = mxx[i] - mx[i] * mx[i], vy = myy[i] - my[i] * my[i],
                 cxy = mxy[i] - mx[i] * my[i];
    sum += ((2.0 * mx[i] * my[i] + kC1) * (2.0 * cxy + kC2)) /
           ((mx[i] * mx[i] + my[i] * my[i] + kC1) * (vx + vy + kC2));
  }
  return sum / static_cast<double>(mx.size());
}

}  // namespace knurl
