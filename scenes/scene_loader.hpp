// Loading scenes from files: glTF 2.0 (.gltf with external or data-URI buffers and images, .glb)
// and Tessera's JSON scene files (docs/scene-format.md). Every failure throws LoadError with one
// line naming the file, the JSON location and what is wrong.
#pragma once
#include "scenes/scene.hpp"

#include <stdexcept>
#include <string>

namespace tessera {

struct LoadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Limits checked before allocating, so hostile input is an error, not an out-of-memory kill.
struct LoadLimits {
  uint64_t maxFileBytes = uint64_t(1) << 30;       // 1 GiB per file (glTF, .bin, image)
  uint32_t maxImageDimension = 16384;              // WebGPU's maxTextureDimension2D
  uint64_t maxImagePixels = uint64_t(8192) * 8192; // 256 MiB of RGBA8 per image
  uint64_t maxVertices = 1u << 26;                 // 64M vertices per primitive
  uint64_t maxIndices = 1u << 28;                  // 256M indices per primitive
};

Scene loadGltf(const std::string& path, const LoadLimits& limits = {});
Scene loadSceneFile(const std::string& path, const LoadLimits& limits = {});
// The same from memory (fuzzing, embedded content): `name` appears in errors; relative URIs and
// glTF references resolve against `dir` (glTF) or the folder of `name` (scene files).
Scene loadGltfBytes(const std::string& bytes, const std::string& name, const std::string& dir,
                    const LoadLimits& limits = {});
Scene loadSceneFileBytes(const std::string& bytes, const std::string& name,
                         const LoadLimits& limits = {});
// By extension: .gltf / .glb / .json; otherwise a built-in scene name (demo, ssao, ...).
Scene loadSceneOrBuiltin(const std::string& pathOrName, const LoadLimits& limits = {});

// Appends `src` to `dst` with every instance transformed by `transform` (scene files use this
// to place glTF models).
void appendScene(Scene& dst, const Scene& src, const glm::mat4& transform);

} // namespace tessera
