add_executable(tessera_bench bench_main.cpp)
target_link_libraries(tessera_bench PRIVATE tessera_scenes CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(tessera_bench PROPERTIES OUTPUT_NAME tessera-bench RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
