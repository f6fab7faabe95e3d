find_package(Catch2 2.13 CONFIG REQUIRED)
# OpenImageIO: the tests' independent image reader and writer (the library has its own codecs).
# Debian 12's OpenImageIOConfig.cmake names OpenCV's include folder, so the config package fails
# to generate without OpenCV's headers; the pkg-config file is correct.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
include(Catch)

add_library(tessera_test_support STATIC support/catch_main.cpp support/render_helpers.cpp)
target_include_directories(tessera_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessera_test_support PUBLIC tessera_scenes Catch2::Catch2)

# One executable per module folder, mirroring the source layout.
function(tessera_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE tessera_test_support)
  catch_discover_tests(${name} PROPERTIES ENVIRONMENT "TESSERA_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

tessera_test(test_core core/format_test.cpp core/half_test.cpp core/validation_test.cpp core/copy_test.cpp
  core/error_scope_test.cpp core/trace_test.cpp core/image_codec_test.cpp)
target_link_libraries(test_core PRIVATE OpenEXR::OpenEXR)
tessera_test(test_raster raster/coordinates_test.cpp raster/fill_rule_test.cpp raster/interpolation_test.cpp
  raster/output_merge_test.cpp raster/topology_test.cpp raster/msaa_test.cpp raster/determinism_test.cpp
  raster/vertex_fetch_test.cpp raster/pixel_history_test.cpp
  raster/hard_cases_test.cpp raster/quad_batching_test.cpp raster/whole_blocks_test.cpp
  raster/work_counts_test.cpp raster/binning_test.cpp raster/lane_packing_test.cpp
  raster/early_depth_test.cpp raster/sample_bounds_test.cpp)

# Install + find_package(tessera CONFIG) from a downstream project.
add_test(NAME install.downstream_find_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install.downstream_find_package PROPERTIES TIMEOUT 600)
tessera_test(test_shading shading/brdf_test.cpp shading/sampling_test.cpp shading/pbr_test.cpp
  shading/diagnostics_test.cpp shading/arithmetic_test.cpp shading/ssao_test.cpp
  shading/grade_test.cpp)
# The sampling tests again with AVX-512 VBMI turned off (core/cpu_features.hpp): the sRGB decode
# of x86-64-v4 CPUs without it, which this machine's CPU would otherwise never run.
add_test(NAME shading.sampling_without_vbmi COMMAND test_shading "[sampling]")
set_tests_properties(shading.sampling_without_vbmi PROPERTIES ENVIRONMENT "TESSERA_NO_VBMI=1;TESSERA_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
tessera_test(test_passes passes/frame_graph_test.cpp passes/effects_graph_test.cpp passes/post_passes_test.cpp
             passes/soak_test.cpp)
tessera_test(test_scenes scenes/gltf_test.cpp scenes/scene_file_test.cpp scenes/gltf_writer.cpp scenes/fuzz_regression_test.cpp)
target_link_libraries(test_scenes PRIVATE PkgConfig::OIIO)
tessera_test(test_apps apps/cli_test.cpp)
target_link_libraries(test_apps PRIVATE PkgConfig::OIIO)
target_compile_definitions(test_apps PRIVATE TESSERA_CLI="$<TARGET_FILE:tessera_cli>")
add_dependencies(test_apps tessera_cli)
tessera_test(test_conformance conformance/golden_test.cpp)
target_link_libraries(test_conformance PRIVATE tessera_conformance_cases nlohmann_json::nlohmann_json)
# The rasterizer's tests, the sampling tests and the Dawn goldens again with the hand-written
# x86-64-v4 paths turned off (core/cpu_features.hpp): the generic 16-lane loops that CPUs without
# AVX-512 run, which this machine's CPU would otherwise never run.
add_test(NAME raster.without_v4 COMMAND test_raster)
add_test(NAME shading.sampling_without_v4 COMMAND test_shading "[sampling]")
add_test(NAME conformance.goldens_without_v4 COMMAND test_conformance)
set_tests_properties(raster.without_v4 shading.sampling_without_v4 conformance.goldens_without_v4
  PROPERTIES ENVIRONMENT "TESSERA_NO_V4=1;TESSERA_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
