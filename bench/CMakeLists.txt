# Google Benchmark microbenchmarks of every stage and functor; the llvmpipe peer is optional.
file(GLOB knurl_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
if(knurl_bench_sources)
  # The benchmarks drive the same minimal functors and SIMD kernels the tests check.
  add_executable(knurl_microbench ${knurl_bench_sources}
                 ${CMAKE_SOURCE_DIR}/tests/rasterizer/test_functors.cpp
                 ${CMAKE_SOURCE_DIR}/tests/rasterizer/raster_test_util.cpp
                 ${CMAKE_SOURCE_DIR}/tests/techniques/height_search_kernels.cpp
                 ${CMAKE_SOURCE_DIR}/tests/techniques/two_channel_kernels.cpp
                 ${CMAKE_SOURCE_DIR}/tests/techniques/relief_exact_kernels.cpp)
  target_include_directories(knurl_microbench PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(knurl_microbench PRIVATE knurl_scenes benchmark::benchmark benchmark::benchmark_main)
endif()

if(KNURL_BUILD_PEER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/peer/CMakeLists.txt)
  add_subdirectory(peer)
endif()
