# libFuzzer binaries, one per entry point of fuzz_entries.h (KNURL_FUZZ=ON, clang only; the
# top-level CMakeLists instruments every library for coverage, ASan and UBSan). The entry points
# and the corpus replay test are also part of knurl_tests in every build.
set(knurl_fuzz_entries obj_loader:FuzzObjLoader gltf_loader:FuzzGltfLoader scene_file:FuzzSceneFile
    triangle_setup:FuzzTriangleSetup)
foreach(pair ${knurl_fuzz_entries})
  string(REPLACE ":" ";" pair ${pair})
  list(GET pair 0 name)
  list(GET pair 1 entry)
  add_executable(fuzz_${name} fuzz_main.cpp ${name}_fuzz.cpp fuzz_support.cpp mesh_invariants.cpp
                 ../rasterizer/raster_test_util.cpp ../rasterizer/test_functors.cpp)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(fuzz_${name} PRIVATE KNURL_FUZZ_ENTRY=${entry})
  target_link_libraries(fuzz_${name} PRIVATE knurl_scenes)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
