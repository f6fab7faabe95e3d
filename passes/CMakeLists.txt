add_library(tessera_passes gpu_scene.cpp frame_graph.cpp frame_settings.cpp fullscreen_pass.cpp post_passes.cpp
  screen_space_passes.cpp frame_renderer.cpp)
add_library(tessera::passes ALIAS tessera_passes)
target_link_libraries(tessera_passes PUBLIC tessera_shading)
