// Parsing helpers for the knurl command line: vectors given as "x,y,z" and enumerations by name,
// each failing with a message that names the flag.
#pragma once

#include <string>

#include <CLI/CLI.hpp>
#include <glm/glm.hpp>

namespace knurl::cli {

// "x,y,z" with three finite numbers; throws std::invalid_argument naming `flag` otherwise.
glm::vec3 ParseVec3(const std::string& flag, const std::string& text);

// CLI::Range(lo, hi) for floating-point flags that also refuses NaN (which every comparison in
// CLI::Range lets through) and infinities.
CLI::Validator FiniteRange(float lo, float hi);

}  // namespace knurl::cli
