add_library(tessera_shading texture_builtins.cpp shaders/pbr.cpp shaders/post.cpp)
add_library(tessera::shading ALIAS tessera_shading)
target_link_libraries(tessera_shading PUBLIC tessera_raster)
