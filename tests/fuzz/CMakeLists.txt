# libFuzzer targets (clang only): configure with -DCMAKE_CXX_COMPILER=clang++ -DTESSERA_FUZZ=ON.
foreach(name gltf scene trace)
  add_executable(fuzz_${name} ${name}_fuzzer.cpp)
  target_link_libraries(fuzz_${name} PRIVATE tessera_scenes)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
