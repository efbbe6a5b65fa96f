# The rasterizer: vertex -> clip -> setup -> bin -> tile raster -> resolve. Knows nothing of techniques.
file(GLOB knurl_rasterizer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(knurl_rasterizer STATIC ${knurl_rasterizer_sources})
target_include_directories(knurl_rasterizer PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(knurl_rasterizer PUBLIC glm::glm hwy::hwy TBB::tbb OpenImageIO::OpenImageIO)
# The SIMD projection must equal ClipOutcode and ProjectVertex bit for bit (vertex_projection.cpp);
# a gradient clear must be the same on every target (tile_clear.cpp); the SIMD varying planes must
# equal PlaneOf (varying_planes.cpp), and the batched setup SetupProjectedTriangle (triangle_setup_batch.cpp).
set_source_files_properties(vertex_projection.cpp tile_clear.cpp varying_planes.cpp triangle_setup_batch.cpp
                            PROPERTIES COMPILE_OPTIONS
                            -ffp-contract=off)
