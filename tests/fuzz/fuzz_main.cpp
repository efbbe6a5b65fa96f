// libFuzzer driver (clang -fsanitize=fuzzer): built once per entry point, named by the
// KNURL_FUZZ_ENTRY definition (tests/fuzz/CMakeLists.txt). A FuzzFinding or any other escaping
// exception is printed and aborts, which libFuzzer records as a crash with its input.
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "tests/fuzz/fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    knurl::fuzz::KNURL_FUZZ_ENTRY({data, size});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "knurl fuzz finding: %s\n", e.what());
    std::abort();
  }
  return 0;
}
