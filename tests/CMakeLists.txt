# One Catch2 binary; every TEST_CASE is registered with CTest on its own.
include(Catch)
file(GLOB_RECURSE knurl_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB_RECURSE knurl_test_helpers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rasterizer/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/techniques/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/*.cpp)
list(FILTER knurl_test_helpers EXCLUDE REGEX "_test\\.cpp$|fuzz/fuzz_main\\.cpp$")
add_executable(knurl_tests test_main.cpp test_support.cpp ${knurl_test_helpers} ${knurl_test_sources})
target_include_directories(knurl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR})
target_link_libraries(knurl_tests PRIVATE knurl_scenes knurl_reference Catch2::Catch2)
target_compile_definitions(knurl_tests PRIVATE
  KNURL_DEFAULT_ASSETS_DIR="${KNURL_ASSETS_DIR}"
  KNURL_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output"
  KNURL_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus"
  KNURL_BINARY="$<TARGET_FILE:knurl>")
add_dependencies(knurl_tests knurl)
catch_discover_tests(knurl_tests PROPERTIES TIMEOUT 300)

# ThreadSanitizer run (KNURL_TSAN, tools/sanitize.sh): the rasterizer's multi-threaded tests
# (Renderer with 2 threads: parallel binning, parallel tiles, scratch tiles, resolve) in a binary of
# their own that needs no technique shaders, so the TSan build stays small (with KNURL_SANITIZE it
# is a quick ASan + UBSan check of the rasterizer alone). interpolation_test.cpp is left out: it
# renders built-in scenes, which need the techniques.
if(KNURL_TSAN OR KNURL_SANITIZE)
  file(GLOB knurl_raster_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rasterizer/*.cpp)
  list(FILTER knurl_raster_test_sources EXCLUDE REGEX "interpolation_test\\.cpp$")
  add_executable(knurl_raster_tests test_main.cpp test_support.cpp ${knurl_raster_test_sources})
  target_include_directories(knurl_raster_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR})
  target_link_libraries(knurl_raster_tests PRIVATE knurl_rasterizer Catch2::Catch2)
  target_compile_definitions(knurl_raster_tests PRIVATE
    KNURL_DEFAULT_ASSETS_DIR="${KNURL_ASSETS_DIR}"
    KNURL_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output"
    KNURL_BINARY="$<TARGET_FILE:knurl>")
endif()
