add_library(tessera_raster vertex_stage.cpp setup.cpp binning.cpp tile_kernel.cpp lane_pool.cpp
                           render_pass.cpp
                           pixel_history.cpp)
add_library(tessera::raster ALIAS tessera_raster)
target_link_libraries(tessera_raster PUBLIC tessera_core PRIVATE TBB::tbb)
