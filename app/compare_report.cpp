#include "app/compare_report.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace knurl::cli {
namespace {

void WriteTextAtomically(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary);
    out << text;
    if (!out.flush()) throw std::runtime_error("cannot write '" + path + "'");
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    throw std::runtime_error("cannot write '" + path + "'");
  }
}

}  // namespace

void PrintQualityTable(std::FILE* out, const QualityReport& r) {
  std::fprintf(out, "%s, %dx%d; reference: %d rays per pixel, step %.3g texels, %.1f s\n",
               r.scene.c_str(), r.width, r.height, r.reference_samples, r.reference_step,
               r.reference_seconds);
  char uv_header[32];
  std::snprintf(uv_header, sizeof uv_header, "uv >%gtx %%", r.uv_tolerance);
  std::fprintf(out, "%-18s %9s %9s %7s %12s\n", "technique", "ms", "PSNR dB", "SSIM", uv_header);
  for (const TechniqueQuality& q : r.rows) {
    std::fprintf(out, "%-18s %9.2f %9.2f %7.4f %12.2f\n", q.technique.c_str(), q.ms, q.psnr_db,
                 q.ssim, 100.0 * q.uv_off);
  }
}

std::string QualityCsv(const QualityReport& r) {
  std::string text = "technique,ms,triangles,psnr_db,ssim,uv_off_fraction\n";
  char line[256];
  for (const TechniqueQuality& q : r.rows) {
    std::snprintf(line, sizeof line, "%s,%.3f,%zu,%.3f,%.5f,%.5f\n", q.technique.c_str(), q.ms,
                  q.triangles, q.psnr_db, q.ssim, q.uv_off);
    text += line;
  }
  return text;
}

void WriteQualityCsv(const std::string& path, const QualityReport& r) {
  WriteTextAtomically(path, QualityCsv(r));
}

void WriteQualityJson(const std::string& path, const QualityReport& r) {
  nlohmann::json rows = nlohmann::json::array();
  for (const TechniqueQuality& q : r.rows) {
    rows.push_back({{"technique", q.technique},
                    {"ms", q.ms},
                    {"triangles", q.triangles},
                    {"psnr_db", q.psnr_db},
                    {"ssim", q.ssim},
                    {"uv_off_fraction", q.uv_off}});
  }
  const nlohmann::json doc = {{"scene", r.scene},
                              {"width", r.width},
                              {"height", r.height},
                              {"reference",
                               {{"rays_per_pixel", r.reference_samples},
                                {"step_texels", r.reference_step},
                                {"seconds", r.reference_seconds}}},
                              {"uv_tolerance_texels", r.uv_tolerance},
                              {"techniques", rows}};
  WriteTextAtomically(path, doc.dump(2) + "\n");
}

}  // namespace knurl::cli
