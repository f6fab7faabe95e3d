// Inputs the fuzzers found crashing, kept as regression tests: each must fail with LoadError.
#include "scenes/scene_loader.hpp"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

TEST_CASE("fuzzer-found inputs are rejected with a clear error", "[scenes][fuzz]") {
  const char* src = std::getenv("TESSERA_SOURCE_DIR");
  REQUIRE(src);
  int n = 0;
  for (auto& e : fs::directory_iterator(fs::path(src) / "tests/fuzz/regressions")) {
    std::ifstream in(e.path(), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    INFO(e.path().string());
    if (e.path().extension() == ".json")
      REQUIRE_THROWS_AS(tessera::loadSceneFileBytes(bytes, e.path().string()), tessera::LoadError);
    else
      REQUIRE_THROWS_AS(tessera::loadGltfBytes(bytes, e.path().string(), "/nonexistent"),
                        tessera::LoadError);
    ++n;
  }
  REQUIRE(n >= 2);
}
