// The CPU scene: meshes, textures, materials, instances, camera, lights, and the frame settings
// (size, effects, MSAA) a scene file asks for. glTF files and JSON scene files load into this.
#pragma once
#include "core/resources.hpp"
#include "passes/frame_settings.hpp"

#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

namespace tessera {

struct MeshData {
  std::string name;
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::vec2> uvs;
  std::vector<glm::vec4> tangents; // xyz + handedness w; generated when absent
  std::vector<uint32_t> indices;   // triangle list
};

struct TextureData {
  std::string name;
  uint32_t width = 1, height = 1;
  std::vector<uint8_t> rgba8; // 4 bytes per texel, top row first
  bool srgb = false;          // albedo/emissive: true; normal/metallic-roughness/occlusion: false
};

struct MaterialData {
  std::string name;
  glm::vec4 baseColorFactor{1.0f};
  float metallic = 1.0f, roughness = 1.0f; // glTF defaults
  float normalScale = 1.0f, occlusionStrength = 1.0f;
  glm::vec3 emissive{0.0f};
  int baseColorTexture = -1, normalTexture = -1, metallicRoughnessTexture = -1,
      occlusionTexture = -1;
  SamplerDescriptor sampler;
};

struct Instance {
  int mesh = 0, material = 0;
  glm::mat4 transform{1.0f};
};

struct CameraData {
  glm::mat4 view{1.0f}; // world -> view
  float yfov = 0.8f;    // radians
  float znear = 0.1f;
  float zfar = 0.0f;           // 0: infinite far plane
  std::optional<float> aspect; // default: the output's width / height
};

struct LightData {
  enum class Type { Directional, Point, Spot } type = Type::Directional;
  glm::vec3 position{0.0f}, direction{0.0f, 0.0f, -1.0f};
  glm::vec3 color{1.0f};
  float intensity = 1.0f, range = 0.0f;
  float innerConeAngle = 0.0f, outerConeAngle = 0.7853982f;
};

struct Scene {
  std::vector<MeshData> meshes;
  std::vector<TextureData> textures;
  std::vector<MaterialData> materials;
  std::vector<Instance> instances;
  std::optional<CameraData> camera; // absent: automatic framing of the bounds
  std::vector<LightData> lights;
  glm::vec3 ambient{0.0f};
  FrameSettings settings;
};

// [0,1]-depth perspective projections (WebGPU clip space), right-handed view space.
glm::mat4 perspectiveZO(float yfov, float aspect, float znear, float zfar);
glm::mat4 perspectiveInfiniteZO(float yfov, float aspect, float znear);
// A camera looking at the scene's bounds from +Z, slightly above, far enough to see it all.
CameraData autoFrame(const Scene& scene, float aspect);

} // namespace tessera
