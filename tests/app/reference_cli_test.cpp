// End-to-end checks of `knurl reference` and `knurl compare --reference`: images written, the
// quality table as CSV and JSON with sane values, and unsupported input as one error line.
#include <catch2/catch.hpp>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "test_support.h"

namespace knurl::test {
namespace {

std::string CleanDir(const std::string& name) {
  const std::string dir = OutputDir() + "/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

struct CsvRow {
  double ms, psnr, ssim, uv_off;
};

std::map<std::string, CsvRow> ParseQualityCsv(const std::string& text) {
  std::map<std::string, CsvRow> rows;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  REQUIRE(line == "technique,ms,triangles,psnr_db,ssim,uv_off_fraction");
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string name, value;
    std::getline(fields, name, ',');
    std::vector<double> v;
    while (std::getline(fields, value, ',')) v.push_back(std::stod(value));
    REQUIRE(v.size() == 5);
    rows[name] = {v[0], v[2], v[3], v[4]};
  }
  return rows;
}

}  // namespace

TEST_CASE("compare --reference measures techniques against the reference", "[cli][reference]") {
  const std::string dir = CleanDir("compare-reference");
  const KnurlRun r = RunKnurl("compare --reference --scene bench-wall --width 160 --height 90 --samples 1"
                              " --techniques texture,normal,pom,displacement -o " + dir + "/grid.png --csv-file " +
                              dir + "/q.csv --json-file " + dir + "/q.json");
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("PSNR dB") != std::string::npos);
  CHECK(std::filesystem::file_size(dir + "/grid.png") > 1000);
  const auto rows = ParseQualityCsv(ReadText(dir + "/q.csv"));
  REQUIRE(rows.size() == 4);
  for (const auto& [name, row] : rows) {
    INFO(name);
    CHECK(row.ms > 0.0);
    CHECK(row.psnr > 5.0);
    CHECK(row.psnr < 99.0);
    CHECK(row.ssim > 0.0);
    CHECK(row.ssim <= 1.0);
    CHECK(row.uv_off >= 0.0);
    CHECK(row.uv_off <= 1.0);
  }
  // Displacement tessellates the very surface the reference marches: it finds the right texel far
  // more often than texturing the flat polygon, and looks closer.
  CHECK(rows.at("displacement").uv_off < 0.5 * rows.at("texture").uv_off);
  CHECK(rows.at("displacement").psnr > rows.at("texture").psnr);
  const nlohmann::json json = nlohmann::json::parse(ReadText(dir + "/q.json"));
  CHECK(json.at("scene") == "bench-wall");
  REQUIRE(json.at("techniques").size() == 4);
  CHECK(json.at("techniques")[3].at("technique") == "displacement");
  CHECK(json.at("techniques")[3].at("psnr_db").get<double>() == Approx(rows.at("displacement").psnr).margin(1e-3));
}

TEST_CASE("reference writes its image and AOVs, and refuses what it cannot trace", "[cli][reference]") {
  const std::string dir = CleanDir("reference-cli");
  for (const char* aov : {"color", "uv", "depth", "normal"}) {
    const KnurlRun r = RunKnurl(std::string("reference --scene stone-sphere --width 48 --height 32 --samples 1 --aov ") +
                                aov + " -o " + dir + "/" + aov + ".png");
    INFO(aov << ": " << r.err);
    CHECK(r.exit_code == 0);
    CHECK(std::filesystem::exists(dir + "/" + aov + ".png"));
  }
  for (const std::string arguments : {"reference --scene torus", "reference --scene quad --shadows on",
                                      "reference --scene quad --samples 0", "reference --scene quad --step 9",
                                      "compare --scene quad --csv-file x.csv"}) {
    const KnurlRun r = RunKnurl(arguments + " --width 16 --height 16 -o " + dir + "/bad.png");
    INFO(arguments << ": " << r.err);
    CHECK(r.exit_code != 0);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(dir + "/bad.png"));
  }
  CHECK_THAT(RunKnurl("reference --scene torus --width 16 --height 16 -o " + dir + "/t.png").err,
             Catch::Matchers::Contains("object 'torus'"));
}

}  // namespace knurl::test
