// End-to-end checks of `knurl reference` and `knurl compare --reference`: images written, the
// quality table as CSV and JSON with sane values, and unsupported input as one error line.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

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

// A scene file with one shape and small procedural maps (no second of texture generation per run).
std::string SmallScene(const std::string& dir, const std::string& shape) {
  const std::string path = dir + "/" + shape + ".json";
  std::ofstream(path) << R"({"camera": {"eye": [0, 0.5, 3], "target": [0, 0, 0]},
    "objects": [{"shape": ")"
                      << shape
                      << R"(", "material": {"albedo": {"procedural": "cobblestone", "size": 64},
                                         "height": {"procedural": "cobblestone", "size": 64}}}]})";
  return path;
}

// A loaded mesh the reference cannot displace: a sheet folded along its diagonal, whose two
// triangles each cover only half of their uv square (no planar patch), and no sphere or torus.
std::string FoldedSheet(const std::string& dir) {
  const std::string path = dir + "/folded.obj";
  std::ofstream(path) << "v -1 -1 0\nv 1 -1 0\nv 1 1 0.5\nv -1 1 0\n"
                         "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
                         "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n";
  return path;
}

}  // namespace

TEST_CASE("compare --reference measures techniques against the reference", "[cli][reference]") {
  const std::string dir = CleanDir("compare-reference");
  // 16 texels of uv tolerance: at 160 x 90 a pixel spans up to ~12 texels of the wall.
  const KnurlRun r = RunKnurl(
      "compare --reference --scene bench-wall --width 160 --height 90 --samples 1 --uv-tolerance 16"
      " --techniques texture,normal,pom,displacement -o " +
      dir + "/grid.png --csv-file " + dir + "/q.csv --json-file " + dir + "/q.json");
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("PSNR dB") != std::string::npos);
  CHECK(std::filesystem::file_size(dir + "/grid.png") > 1000);
  const auto rows = ParseQualityCsv(ReadText(dir + "/q.csv"));
  REQUIRE(rows.size() == 4);
  for (const auto& [name, row] : rows) {
    INFO(name);
    CHECK(row.ms > 0.0);
    CHECK(row.psnr > 10.0);  // the same wall, camera and light: far from unrelated images
    CHECK(row.psnr < 99.0);  // and never the reference itself
    CHECK(row.ssim > 0.1);
    CHECK(row.ssim < 1.0);
    CHECK(row.uv_off >= 0.0);
    CHECK(row.uv_off <= 1.0);
  }
  // Displacement builds the surface the reference marches (with level-5 heights on 64 x 64
  // cells): it finds the right spot far more often than texturing the flat polygon.
  CHECK(rows.at("displacement").uv_off < 0.7 * rows.at("texture").uv_off);
  const nlohmann::json json = nlohmann::json::parse(ReadText(dir + "/q.json"));
  CHECK(json.at("scene") == "bench-wall");
  CHECK(json.at("uv_tolerance_texels") == 16.0);
  REQUIRE(json.at("techniques").size() == 4);
  CHECK(json.at("techniques")[3].at("technique") == "displacement");
  CHECK(json.at("techniques")[3].at("psnr_db").get<double>() ==
        Approx(rows.at("displacement").psnr).margin(1e-3));
}

TEST_CASE("reference writes its image and its uv AOV", "[cli][reference]") {
  const std::string dir = CleanDir("reference-cli");
  const std::string sphere = SmallScene(dir, "sphere");
  for (const char* aov : {"color", "uv"}) {
    const KnurlRun r =
        RunKnurl("reference --scene " + sphere + " --width 48 --height 32 --samples 2 --aov " +
                 aov + " -o " + dir + "/" + aov + ".png");
    INFO(aov << ": " << r.err);
    CHECK(r.exit_code == 0);
    CHECK(std::filesystem::exists(dir + "/" + aov + ".png"));
  }
}

TEST_CASE("reference renders the torus, the cube and mirrored-quad", "[cli][reference]") {
  const std::string dir = CleanDir("reference-cli-shapes");
  for (const char* shape : {"torus", "cube", "mirrored-quad"}) {
    const std::string out = dir + "/" + std::string(shape) + ".png";
    const KnurlRun r = RunKnurl("reference --scene " + SmallScene(dir, shape) +
                                " --width 48 --height 32 --samples 1 --aov uv -o " + out);
    INFO(shape << ": " << r.err);
    CHECK(r.exit_code == 0);
    CHECK(std::filesystem::exists(out));
  }
}

TEST_CASE("reference input it cannot trace is one error line", "[cli][reference]") {
  const std::string dir = CleanDir("reference-cli-errors");
  const std::string sphere = SmallScene(dir, "sphere");
  // One error line naming what is wrong, and no image.
  const std::pair<std::string, std::string> bad[] = {
      {"reference --scene " + sphere + " --mesh " + FoldedSheet(dir), "neither planar patches"},
      {"reference --scene " + sphere + " --shadows on", "no shadows"},
      {"reference --scene " + sphere + " --samples 0", "--samples"},
      {"compare --scene " + sphere + " --csv-file x.csv", "--reference"}};
  for (const auto& [arguments, message] : bad) {
    const KnurlRun r = RunKnurl(arguments + " --width 16 --height 16 -o " + dir + "/bad.png");
    INFO(arguments << ": " << r.err);
    CHECK(r.exit_code != 0);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.err.find(message) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir + "/bad.png"));
  }
}

TEST_CASE("compare --reference renders every technique of knurl list by default",
          "[cli][reference]") {
  const std::string dir = CleanDir("compare-reference-all");
  const KnurlRun r = RunKnurl("compare --reference --scene " + SmallScene(dir, "quad") +
                              " --width 32 --height 18 --samples 1 --csv -o " + dir + "/all.png");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  for (const char* name : {"texture,", "normal,", "bump,", "parallax,", "parallax-limited,",
                           "steep,", "relief,", "pom,", "displacement,"}) {
    CHECK(r.out.find(std::string("\n") + name) != std::string::npos);
  }
}

}  // namespace knurl::test
