add_library(tessera_scenes primitives.cpp camera.cpp demo_scenes.cpp scene_renderer.cpp json_util.cpp
  gltf_loader.cpp scene_file.cpp)
add_library(tessera::scenes ALIAS tessera_scenes)
target_link_libraries(tessera_scenes PUBLIC tessera_passes glm::glm)
target_link_libraries(tessera_scenes PRIVATE nlohmann_json::nlohmann_json)
