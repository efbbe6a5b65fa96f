// Runs a test body once per Highway target this CPU can run (tests/rasterizer/test_functors.h's
// RunnableTargets), with that target forced for dynamic dispatch, and restores Highway's own
// choice afterwards (also when an assertion throws). For tests of the SIMD kernels.
#pragma once

#include <catch2/catch.hpp>
#include <cstdint>
#include <vector>

#include <hwy/targets.h>

#include "tests/rasterizer/test_functors.h"

namespace knurl::test {

template <class Body>
void ForEachTarget(Body body) {
  struct Restore {
    ~Restore() { hwy::SetSupportedTargetsForTest(0); }
  } restore;
  const std::vector<int64_t> targets = RunnableTargets();
  REQUIRE(!targets.empty());
  for (const int64_t target : targets) {
    hwy::SetSupportedTargetsForTest(target);
    INFO("target " << TargetName(target));
    body();
  }
}

}  // namespace knurl::test
