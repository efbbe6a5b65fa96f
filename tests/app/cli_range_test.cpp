// Every range-checked or enumerated flag of the knurl program given a value just outside its range
// (or not a number, NaN, infinite, or not one of its names): one error line naming the flag, the
// exit code of its kind of error, and nothing written. Also a mesh without uvs handed to a technique that needs them.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace knurl::test {
namespace {

// knurl's exit codes: 2 for what CLI11 refuses while parsing (ranges, numbers, IsMember), 1 for
// knurl's own checks of the parsed values (names, vectors, flags against each other).
constexpr int kUsageError = 2;
constexpr int kValueError = 1;

struct BadFlag {
  std::string arguments;  // after the command, before -o
  std::string mentioned;  // the flag the error must name
  int exit_code = kUsageError;
};

size_t LineCount(const std::string& text) {
  size_t lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
}

// Runs `knurl <command> <case> -o out` for every case and checks the answer.
void CheckRefused(const std::string& command, const std::vector<BadFlag>& cases) {
  const std::string out = OutputDir() + "/cli_range_" + command + ".png";
  for (const BadFlag& c : cases) {
    std::filesystem::remove(out);
    const KnurlRun r = RunKnurl(command + " " + c.arguments + " -o " + out);
    INFO("knurl " << command << " " << c.arguments << "\nstderr: " << r.err);
    CHECK(r.exit_code == c.exit_code);
    CHECK(LineCount(r.err) == 1);
    CHECK(r.err.find(c.mentioned) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));
  }
}

}  // namespace

// Each knurl start costs about 0.3 s of CPU, so the cases come in groups of at most 12 (< 5 s).
TEST_CASE("image size and thread flags outside their range are refused before rendering", "[cli]") {
  CheckRefused("render",
               {{"--width 16385", "--width"},  // kMaxViewportSize + 1, checked before allocating
                {"--width 0", "--width"},
                {"--height 0", "--height"},
                {"--height 16385", "--height"},
                {"--width 12.5", "--width"},
                {"--width many", "--width"},
                {"--threads 257", "--threads"},
                {"--frame -1", "--frame"}});
}

TEST_CASE("camera and height flags outside their range, NaN or infinite are refused", "[cli]") {
  CheckRefused("render",
               {{"--fov 0.5", "--fov"},
                {"--fov 179.5", "--fov"},
                {"--fov nan", "--fov"},
                {"--height-scale nan", "--height-scale"},
                {"--height-bias inf", "--height-bias"},
                {"--height-scale 1.01", "--height-scale"},
                {"--height-scale -0.01", "--height-scale"},
                {"--height-bias -1.5", "--height-bias"},
                {"--height-bias 1.5", "--height-bias"}});
}

TEST_CASE("search and shadow flags outside their range are refused", "[cli]") {
  CheckRefused("render",
               {{"--min-layers 513", "--min-layers"},
                {"--max-layers 0", "--max-layers"},
                {"--min-layers 64 --max-layers 8", "--max-layers", kValueError},
                {"--refine-steps -1", "--refine-steps"},
                {"--refine-steps 33", "--refine-steps"},
                {"--shadow-softness -1", "--shadow-softness"},
                {"--shadow-softness nan", "--shadow-softness"},
                {"--shadow-softness 1001", "--shadow-softness"},
                {"--shadow-map-size 63", "--shadow-map-size"},
                {"--shadow-map-size 8193", "--shadow-map-size"},
                {"--shadow-filter 5", "--shadow-filter"}});
}

TEST_CASE("dicing and other commands' counts outside their range are refused", "[cli]") {
  CheckRefused("render", {{"--dice-rate 0.2", "--dice-rate"},
                          {"--dice-rate 65", "--dice-rate"},
                          {"--dice-rate -inf", "--dice-rate"}});
  CheckRefused("bench", {{"--frames 0", "--frames"}, {"--warmup -1", "--warmup"}});
  CheckRefused("compare", {{"--columns 0", "--columns"}, {"--columns 17", "--columns"}});
}

TEST_CASE("every named-choice and vector flag with a wrong value is refused", "[cli]") {
  CheckRefused("render",
               {{"--shadows maybe", "--shadows"},
                {"--self-shadow fuzzy", "--self-shadow", kValueError},
                {"--normal-space screen", "--normal-space", kValueError},
                {"--normal-format rgba", "--normal-format", kValueError},
                {"--height-convention up", "--height-convention", kValueError},
                {"--aov alpha", "--aov", kValueError},
                {"--camera-target 1,2,3,4", "--camera-target", kValueError},
                {"--light-dir 0,0,0", "--light-dir", kValueError},
                {"--light-dir 1,nan,0", "--light-dir", kValueError}});
}

TEST_CASE("a mesh without uvs given to a technique that needs them is one error naming both", "[cli]") {
  const std::string mesh = OutputDir() + "/cli_no_uvs.obj";
  {
    std::ofstream file(mesh);
    file << "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n";
  }
  const std::string out = OutputDir() + "/cli_no_uvs.png";
  for (const char* technique : {"normal", "pom", "displacement"}) {
    std::filesystem::remove(out);
    const KnurlRun r = RunKnurl(std::string("render --mesh ") + mesh + " --technique " + technique +
                                " --width 32 --height 32 -o " + out);
    INFO("technique " << technique << "\nstderr: " << r.err);
    CHECK(r.exit_code != 0);
    CHECK(LineCount(r.err) == 1);
    CHECK(r.err.find("cli_no_uvs.obj") != std::string::npos);
    CHECK(r.err.find(technique) != std::string::npos);
    CHECK(r.err.find("texture coordinates") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));
  }
  // Plain texturing needs no uvs of its own here and renders.
  const KnurlRun r = RunKnurl("render --mesh " + mesh + " --technique texture --width 32 --height 32 -o " + out);
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(std::filesystem::exists(out));
}

}  // namespace knurl::test
