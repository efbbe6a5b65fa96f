# Fragment functors, texture sampling, tangent frames and the displacement stage.
file(GLOB knurl_techniques_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(knurl_techniques STATIC ${knurl_techniques_sources})
target_link_libraries(knurl_techniques PUBLIC knurl_rasterizer)
# The SIMD heights, interpolation and displacement must equal the scalar ones bit for bit
# (height_points.cpp, patch_interpolation.cpp, micro_vertex_displacement.cpp).
set_source_files_properties(height_points.cpp patch_interpolation.cpp micro_vertex_displacement.cpp
                            PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
