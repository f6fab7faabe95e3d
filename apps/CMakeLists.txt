
# What the command-line tools share: argument parsing (cli_util) and one render job
# (render_job), used by tessera, tessera-conformance and the benchmarks in bench/.
add_library(tessera_cli_support STATIC tessera/cli_util.cpp tessera/render_job.cpp)
target_include_directories(tessera_cli_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tessera)
target_link_libraries(tessera_cli_support PUBLIC tessera_scenes)

add_executable(tessera_cli tessera/main.cpp tessera/render_command.cpp tessera/batch_command.cpp)
target_link_libraries(tessera_cli PRIVATE tessera_cli_support CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(tessera_cli PRIVATE TESSERA_VERSION="${PROJECT_VERSION}")
set_target_properties(tessera_cli PROPERTIES OUTPUT_NAME tessera RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
install(TARGETS tessera_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Conformance: cases shared by the tool and the offline golden tests.
add_library(tessera_conformance_cases STATIC conformance/cases.cpp)
target_include_directories(tessera_conformance_cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/conformance)
target_link_libraries(tessera_conformance_cases PUBLIC tessera_scenes)
add_executable(tessera_conformance conformance/main.cpp)
target_link_libraries(tessera_conformance PRIVATE tessera_conformance_cases tessera_cli_support CLI11::CLI11
  nlohmann_json::nlohmann_json)
set_target_properties(tessera_conformance PROPERTIES OUTPUT_NAME tessera-conformance RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
