// Writes small glTF files for the loader tests: a quad (4 vertices, 6 indices), optional tangents,
// an optional PNG or JPEG base-colour texture, as .gltf with a data-URI or external buffer, or as .glb.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace tessera::test {

struct GltfQuad {
  bool tangents = false;
  bool texture = false;         // a 2x2 PNG referenced by the material's baseColorTexture
  bool textureInBuffer = false; // PNG in a bufferView (else a file next to the .gltf)
  bool jpeg = false;            // the texture as an 8x8 JPEG of kJpegColour instead
  static constexpr uint8_t kJpegColour[3] = {200, 30, 40};
  enum class Buffer { DataUri, External, Glb } buffer = Buffer::DataUri;
};

// Returns the document (edit it for error cases) and the binary payload (vertex data + PNG).
struct GltfFile {
  nlohmann::json doc;
  std::string bin;
};
GltfFile makeQuad(const GltfQuad& q, const std::string& dir);
// Writes doc (+ bin per the buffer mode) to path.
void writeGltf(const std::string& path, GltfFile f, GltfQuad::Buffer mode);
std::string tempDir(const std::string& name);
std::string base64(const std::string& bytes);

} // namespace tessera::test
