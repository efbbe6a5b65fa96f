#include "app/cli_parse.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace knurl::cli {

glm::vec3 ParseVec3(const std::string& flag, const std::string& text) {
  glm::vec3 v;
  std::stringstream in(text);
  char comma1 = 0, comma2 = 0;
  in >> v.x >> comma1 >> v.y >> comma2 >> v.z;
  if (!in || comma1 != ',' || comma2 != ',' || !(in >> std::ws).eof() || !std::isfinite(v.x) ||
      !std::isfinite(v.y) || !std::isfinite(v.z)) {
    throw std::invalid_argument(flag + ": expected three numbers x,y,z, got '" + text + "'");
  }
  return v;
}

CLI::Validator FiniteRange(float lo, float hi) {
  const CLI::Range range(lo, hi);
  return CLI::Validator(
      [range](std::string& text) -> std::string {
        float value = 0.0f;
        if (CLI::detail::lexical_cast(text, value) && !std::isfinite(value)) {
          return "Value " + text + " is not a finite number";
        }
        return range(text);
      },
      range.get_description());
}

}  // namespace knurl::cli
