add_library(tessera_core
  error.cpp format.cpp half.cpp vertex_format.cpp device.cpp pipeline.cpp resources.cpp
  commands.cpp queue.cpp image_io.cpp png_file.cpp exr_file.cpp jpeg_file.cpp trace_recorder.cpp image_compare.cpp sha256.cpp trace_reader.cpp)
add_library(tessera::core ALIAS tessera_core)
target_include_directories(tessera_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/tessera>)
target_compile_options(tessera_core PUBLIC ${TESSERA_FP_FLAGS})
target_link_libraries(tessera_core PUBLIC fmt::fmt PRIVATE PNG::PNG JPEG::JPEG OpenEXR::OpenEXR nlohmann_json::nlohmann_json)
