// libFuzzer target: the glTF loader (.gltf JSON and .glb) must reject any input with LoadError,
// never crash, hang or read out of bounds. External URIs resolve inside an empty folder.
#include "scenes/scene_loader.hpp"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tessera::LoadLimits limits;
  limits.maxImagePixels = 1 << 20; // keep each run small; the checks are the same
  limits.maxVertices = 1 << 16;
  limits.maxIndices = 1 << 18;
  try {
    tessera::loadGltfBytes(std::string(reinterpret_cast<const char*>(data), size), "fuzz.gltf",
                           "/nonexistent-fuzz-dir", limits);
  } catch (const tessera::LoadError&) {
  }
  return 0;
}
