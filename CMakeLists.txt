cmake_minimum_required(VERSION 3.20)
project(knurl LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra)
# No -march: Highway compiles every x86 target into the binary and picks AVX-512/AVX2/SSE4 at run time
# (Highway 1.0.3 refuses -march=native on AVX-512 machines: "best baseline should be included").

set(KNURL_ASSETS_DIR "${CMAKE_SOURCE_DIR}/../shared/assets" CACHE PATH
    "Third-party test assets (NormalTangentTest, mybrick, spot); tests that need them skip when absent")
option(KNURL_BUILD_PEER "Build the llvmpipe peer harness in bench/peer (needs EGL + OpenGL)" ON)
option(KNURL_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(KNURL_TSAN "Build with ThreadSanitizer" OFF)
if(KNURL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(KNURL_SANITIZE=1)  # for the few time bounds in tests
endif()
if(KNURL_TSAN)
  add_compile_options(-fsanitize=thread)
  add_link_options(-fsanitize=thread)
endif()
# The TSan build compiles fewer Highway targets (tools/sanitize.sh: scalar, AVX2 and AVX-512 remain,
# i.e. 1, 8 and 16 lanes; the ASan build keeps only AVX-512), which halves its compile time; release
# builds keep them all.
set(KNURL_HWY_DISABLED_TARGETS "" CACHE STRING "Highway targets not to compile, e.g. (HWY_SSSE3|HWY_SSE4)")
if(KNURL_HWY_DISABLED_TARGETS)
  add_compile_definitions("HWY_DISABLED_TARGETS=${KNURL_HWY_DISABLED_TARGETS}")
endif()
option(KNURL_FUZZ "Build the libFuzzer targets in tests/fuzz (clang++ only; build only fuzz_* targets)" OFF)
if(KNURL_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(glm REQUIRED)
find_package(hwy REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(Catch2 REQUIRED)
find_package(benchmark REQUIRED)

# Debian's OpenImageIO target lists /usr/include/opencv4 although nothing we use needs OpenCV.
get_target_property(oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER oiio_includes EXCLUDE REGEX "opencv")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${oiio_includes}")

add_subdirectory(rasterizer)
add_subdirectory(techniques)
add_subdirectory(scenes)
add_subdirectory(reference)
add_subdirectory(app)
add_subdirectory(bench)

enable_testing()
add_subdirectory(tests)
if(KNURL_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
