add_library(tessera_shading texture_builtins.cpp mipmaps.cpp shaders/pbr.cpp shaders/post.cpp shaders/effects.cpp shaders/screen_space.cpp shaders/test_shaders.cpp)
add_library(tessera::shading ALIAS tessera_shading)
target_link_libraries(tessera_shading PUBLIC tessera_raster)
