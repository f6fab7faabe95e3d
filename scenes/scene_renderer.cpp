#include "scenes/scene_renderer.hpp"

#include "scenes/primitives.hpp"
#include "shading/mipmaps.hpp"

#include <cstring>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace tessera {

SceneRenderer::SceneRenderer(Device& device) : device_(device), renderer_(device) {}

namespace {
wgsl::mat4x4f toGpu(const glm::mat4& m) {
  wgsl::mat4x4f r;
  std::memcpy(&r, glm::value_ptr(m), 64); // both column-major
  return r;
}

template <class T>
std::shared_ptr<Buffer> makeBuffer(Device& d, const std::string& label, uint32_t usage,
                                   const T* data, size_t bytes) {
  size_t padded = (bytes + 3) / 4 * 4;
  auto b = d.createBuffer({label, std::max<size_t>(padded, 4), usage | BufferUsage::CopyDst});
  if (bytes) {
    std::vector<std::byte> tmp(padded);
    std::memcpy(tmp.data(), data, bytes);
    d.queue().writeBuffer(*b, 0, tmp.data(), padded);
  }
  return b;
}
} // namespace

GpuScene SceneRenderer::upload(const Scene& scene, const FrameSettings& settings) {
  Device& d = device_;
  GpuScene g;
  float aspect = float(settings.width) / float(settings.height);
  CameraData cam = scene.camera.value_or(autoFrame(scene, aspect));
  float camAspect = cam.aspect.value_or(aspect);
  glm::mat4 proj = cam.zfar > 0 ? perspectiveZO(cam.yfov, camAspect, cam.znear, cam.zfar)
                                : perspectiveInfiniteZO(cam.yfov, camAspect, cam.znear);
  glm::mat4 viewProj = proj * cam.view;
  glm::mat4 invView = glm::inverse(cam.view);
  std::memcpy(g.projection, glm::value_ptr(proj), 64);
  glm::mat4 invProj = glm::inverse(proj);
  std::memcpy(g.inverseProjection, glm::value_ptr(invProj), 64);
  glm::mat4 invViewProj = glm::inverse(viewProj);
  std::memcpy(g.inverseViewProj, glm::value_ptr(invViewProj), 64);
  std::memcpy(g.inverseView, glm::value_ptr(invView), 64);

  auto& f = g.frame;
  f = {};
  f.viewProj = toGpu(viewProj);
  f.view = toGpu(cam.view);
  f.cameraPos = {invView[3][0], invView[3][1], invView[3][2], 1.0f};
  int nLights = std::min<int>(int(scene.lights.size()), shaders::kMaxLights);
  f.ambient = {scene.ambient.x, scene.ambient.y, scene.ambient.z, float(nLights)};
  for (int i = 0; i < nLights; ++i) {
    const LightData& l = scene.lights[i];
    float type = l.type == LightData::Type::Directional
                     ? 0.0f
                     : (l.type == LightData::Type::Point ? 1.0f : 2.0f);
    glm::vec3 dir =
        glm::length(l.direction) > 0 ? glm::normalize(l.direction) : glm::vec3(0, 0, -1);
    f.lights[i].positionType = {l.position.x, l.position.y, l.position.z, type};
    f.lights[i].directionRange = {dir.x, dir.y, dir.z, l.range};
    f.lights[i].colorIntensity = {l.color.r, l.color.g, l.color.b, l.intensity};
    f.lights[i].cone = {std::cos(l.innerConeAngle), std::cos(l.outerConeAngle), 0.0f, 0.0f};
  }
  g.frameUniforms = makeBuffer(d, "frame uniforms", BufferUsage::Uniform, &f, sizeof f);

  // Meshes: interleaved position, normal, uv, tangent.
  struct GpuMesh {
    std::shared_ptr<Buffer> vb, ib;
    uint32_t count;
  };
  std::vector<GpuMesh> meshes;
  for (const MeshData& src : scene.meshes) {
    MeshData m = src;
    if (m.normals.size() != m.positions.size()) generateNormals(m);
    if (m.uvs.size() != m.positions.size()) m.uvs.assign(m.positions.size(), glm::vec2(0.0f));
    if (m.tangents.size() != m.positions.size()) generateTangents(m);
    std::vector<float> v;
    v.reserve(m.positions.size() * kVertexFloats);
    for (size_t i = 0; i < m.positions.size(); ++i) {
      const auto &p = m.positions[i], &n = m.normals[i];
      const auto& uv = m.uvs[i];
      const auto& t = m.tangents[i];
      v.insert(v.end(), {p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y, t.x, t.y, t.z, t.w});
    }
    meshes.push_back(
        {makeBuffer(d, m.name + " vertices", BufferUsage::Vertex, v.data(), v.size() * 4),
         makeBuffer(d, m.name + " indices", BufferUsage::Index, m.indices.data(),
                    m.indices.size() * 4),
         uint32_t(m.indices.size())});
  }

  // Textures (with mip chains) and the defaults used where a material has none.
  std::vector<std::shared_ptr<TextureView>> views;
  for (const TextureData& t : scene.textures)
    views.push_back(
        createTextureWithMips(d, t.name, t.rgba8.data(), t.width, t.height, t.srgb)->createView());
  const uint8_t white[4] = {255, 255, 255, 255}, flat[4] = {128, 128, 255, 255};
  auto whiteSrgb = createTextureWithMips(d, "default albedo", white, 1, 1, true)->createView();
  auto whiteLinear =
      createTextureWithMips(d, "default metallic-roughness", white, 1, 1, false)->createView();
  auto flatNormal = createTextureWithMips(d, "default normal", flat, 1, 1, false)->createView();
  auto pick = [&](int idx, const std::shared_ptr<TextureView>& fallback, bool wantSrgb,
                  const char* role, const std::string& material) {
    if (idx < 0 || idx >= int(views.size())) return fallback;
    if (!wantSrgb && scene.textures[idx].srgb)
      d.errors().warnOnce(
          "srgb-data-texture", scene.textures[idx].name,
          "texture '" + scene.textures[idx].name + "' is the " + role + " of material '" +
              material +
              "' but is -srgb: data textures must be rgba8unorm (linear), or values are distorted");
    return views[idx];
  };

  std::vector<std::shared_ptr<BindGroup>> materialGroups;
  for (const MaterialData& m : scene.materials) {
    shaders::MaterialUniforms mu{};
    mu.baseColorFactor = {m.baseColorFactor.r, m.baseColorFactor.g, m.baseColorFactor.b,
                          m.baseColorFactor.a};
    mu.emissive = {m.emissive.r, m.emissive.g, m.emissive.b, 0.0f};
    mu.metallic = m.metallic, mu.roughness = m.roughness, mu.normalScale = m.normalScale;
    // Occlusion is read from the R channel of the metallic-roughness texture (glTF's common
    // ORM packing); with no occlusion map, the strength is 0 so R is ignored.
    bool orm = m.occlusionTexture >= 0 && m.occlusionTexture == m.metallicRoughnessTexture;
    mu.occlusionStrength = orm ? m.occlusionStrength : 0.0f;
    auto ubo = makeBuffer(d, m.name + " material", BufferUsage::Uniform, &mu, sizeof mu);
    auto sampler = d.createSampler(m.sampler);
    std::vector<BindGroupEntry> e(6);
    e[0].binding = 0, e[0].buffer = g.frameUniforms;
    e[1].binding = 1, e[1].buffer = ubo;
    e[2].binding = 2,
    e[2].textureView = pick(m.baseColorTexture, whiteSrgb, true, "base colour", m.name);
    e[3].binding = 3,
    e[3].textureView = pick(m.normalTexture, flatNormal, false, "normal map", m.name);
    e[4].binding = 4, e[4].textureView = pick(m.metallicRoughnessTexture, whiteLinear, false,
                                              "metallic-roughness map", m.name);
    e[5].binding = 5, e[5].sampler = sampler;
    materialGroups.push_back(d.createBindGroup({m.name, renderer_.materialLayout(), e}));
  }
  for (const Instance& inst : scene.instances) {
    shaders::ObjectUniforms ou;
    ou.model = toGpu(inst.transform);
    ou.normalMatrix = toGpu(glm::inverseTranspose(inst.transform));
    auto ubo = makeBuffer(d, "object", BufferUsage::Uniform, &ou, sizeof ou);
    BindGroupEntry e;
    e.binding = 0, e.buffer = ubo;
    auto og = d.createBindGroup({"object", renderer_.objectLayout(), {e}});
    const GpuMesh& gm = meshes.at(inst.mesh);
    g.draws.push_back({gm.vb, gm.ib, gm.count, materialGroups.at(inst.material), og,
                       scene.meshes[inst.mesh].name + " / " + scene.materials[inst.material].name});
  }
  return g;
}

FrameOutput SceneRenderer::render(const GpuScene& gpu, const FrameSettings& settings,
                                  const AovRequest& aovs) {
  return renderer_.render(gpu, settings, aovs);
}

} // namespace tessera
