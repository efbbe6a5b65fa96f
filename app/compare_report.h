// The quality/cost report of `knurl compare --reference`: one row per technique — frame time,
// PSNR and SSIM against the reference image, and the share of covered pixels whose uv is more than
// a texel from the exact one — as an aligned table (stdout), CSV and JSON (files, for scripts).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace knurl::cli {

struct TechniqueQuality {
  std::string technique;
  double ms;         // median frame time
  size_t triangles;  // set up per frame
  double psnr_db;
  double ssim;
  double uv_off;  // fraction in [0, 1] of covered pixels more than uv_tolerance texels off
};

struct QualityReport {
  std::string scene;
  int width, height;
  int reference_samples;  // rays per pixel
  double reference_step;  // texels
  double reference_seconds;
  double uv_tolerance;  // texels
  std::vector<TechniqueQuality> rows;
};

void PrintQualityTable(std::FILE* out, const QualityReport& report);
std::string QualityCsv(const QualityReport& report);
// Written atomically (temporary file, then rename); throws std::runtime_error naming the file.
void WriteQualityCsv(const std::string& path, const QualityReport& report);
void WriteQualityJson(const std::string& path, const QualityReport& report);

}  // namespace knurl::cli
