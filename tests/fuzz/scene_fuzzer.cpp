// libFuzzer target: the JSON scene-file parser.
#include "scenes/scene_loader.hpp"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tessera::LoadLimits limits;
  limits.maxVertices = 1 << 16;
  try {
    tessera::loadSceneFileBytes(std::string(reinterpret_cast<const char*>(data), size),
                                "/nonexistent-fuzz-dir/scene.json", limits);
  } catch (const tessera::LoadError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
