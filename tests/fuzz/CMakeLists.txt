# libFuzzer binaries, one per entry point of fuzz_entries.h (KNURL_FUZZ=ON, clang only; the
# top-level CMakeLists instruments everything for coverage, ASan and UBSan). Each binary compiles
# only the sources its input path reaches, not the technique shaders, so a fuzz build is quick.
# The entry points and the corpus replay test are also part of knurl_tests in every build.
set(src ${CMAKE_SOURCE_DIR})
set(fuzz_mesh_sources ${src}/scenes/mesh_file.cpp ${src}/scenes/loaders/obj_loader.cpp
    ${src}/scenes/loaders/gltf_loader.cpp ${src}/scenes/loaders/image_loader.cpp
    ${src}/techniques/mikktspace.cpp ${src}/techniques/vertex_normals.cpp
    ${src}/techniques/tangent_frame.cpp ${src}/techniques/texture.cpp)
file(GLOB fuzz_raster_sources ${src}/rasterizer/*.cpp)
list(APPEND fuzz_raster_sources ${src}/tests/rasterizer/raster_test_util.cpp
     ${src}/tests/rasterizer/test_functors.cpp)

function(knurl_fuzzer name entry)
  add_executable(fuzz_${name} fuzz_main.cpp ${name}_fuzz.cpp fuzz_support.cpp mesh_invariants.cpp ${ARGN})
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(fuzz_${name} PRIVATE KNURL_FUZZ_ENTRY=${entry})
  target_link_libraries(fuzz_${name} PRIVATE glm::glm hwy::hwy TBB::tbb OpenImageIO::OpenImageIO
                        nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endfunction()

knurl_fuzzer(obj_loader FuzzObjLoader ${fuzz_mesh_sources})
knurl_fuzzer(gltf_loader FuzzGltfLoader ${fuzz_mesh_sources})
knurl_fuzzer(triangle_setup FuzzTriangleSetup ${fuzz_raster_sources})
# The parser maps technique names through techniques/technique.cpp, which also refers to the
# shaders: this one links the whole technique library (a slower build).
knurl_fuzzer(scene_file FuzzSceneFile ${fuzz_mesh_sources} ${src}/scenes/scene_file.cpp
             ${src}/scenes/bench_spec.cpp ${src}/scenes/fractal_terrain.cpp ${src}/scenes/procedural_materials.cpp
             ${src}/scenes/procedural_textures.cpp ${src}/scenes/shapes.cpp)
target_link_libraries(fuzz_scene_file PRIVATE knurl_techniques)
