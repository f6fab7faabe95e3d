#include "scenes/demo_scenes.hpp"

#include "core/format.hpp"
#include "scenes/primitives.hpp"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <numbers>
#include <stdexcept>

namespace tessera {

namespace {
constexpr float kPi = std::numbers::pi_v<float>;

uint8_t toByte(float v, bool srgb) { return uint8_t(floatToUnorm(srgb ? linearToSrgb(v) : v, 8)); }

int addTexture(Scene& s, TextureData t) {
  s.textures.push_back(std::move(t));
  return int(s.textures.size() - 1);
}
int addMesh(Scene& s, MeshData m) {
  s.meshes.push_back(std::move(m));
  return int(s.meshes.size() - 1);
}
int addMaterial(Scene& s, MaterialData m) {
  s.materials.push_back(std::move(m));
  return int(s.materials.size() - 1);
}

SamplerDescriptor trilinearRepeat() {
  SamplerDescriptor d;
  d.label = "trilinear repeat";
  d.addressModeU = d.addressModeV = AddressMode::Repeat;
  d.magFilter = d.minFilter = FilterMode::Linear;
  d.mipmapFilter = MipmapFilterMode::Linear;
  return d;
}

CameraData lookAt(glm::vec3 eye, glm::vec3 target, float yfov, float znear, float zfar) {
  CameraData c;
  c.view = glm::lookAtRH(eye, target, glm::vec3(0, 1, 0));
  c.yfov = yfov, c.znear = znear, c.zfar = zfar;
  return c;
}

LightData sun(glm::vec3 direction, glm::vec3 color, float lux) {
  LightData l;
  l.type = LightData::Type::Directional;
  l.direction = glm::normalize(direction);
  l.color = color, l.intensity = lux;
  return l;
}
} // namespace

TextureData checkerAlbedo(uint32_t size, glm::vec3 a, glm::vec3 b, uint32_t checks) {
  TextureData t{"checker albedo", size, size, std::vector<uint8_t>(size_t(size) * size * 4), true};
  for (uint32_t y = 0; y < size; ++y)
    for (uint32_t x = 0; x < size; ++x) {
      bool odd = ((x * checks / size) + (y * checks / size)) % 2;
      glm::vec3 c = odd ? b : a;
      uint8_t* p = &t.rgba8[(size_t(y) * size + x) * 4];
      p[0] = toByte(c.r, true), p[1] = toByte(c.g, true), p[2] = toByte(c.b, true), p[3] = 255;
    }
  return t;
}

TextureData bumpNormalMap(uint32_t size, uint32_t bumps, float strength) {
  // Height h = strength * sin(2 pi k u) sin(2 pi k v); tangent-space normal (-dh/du, +dh/dv, 1)
  // because tangent-space +Y is "up" in the image, the -v direction (glTF convention).
  TextureData t{"bump normal map", size, size, std::vector<uint8_t>(size_t(size) * size * 4),
                false};
  float k = 2.0f * kPi * float(bumps);
  for (uint32_t y = 0; y < size; ++y)
    for (uint32_t x = 0; x < size; ++x) {
      float u = (x + 0.5f) / size, v = (y + 0.5f) / size;
      float dhdu = strength * k * std::cos(k * u) * std::sin(k * v) / float(bumps * 8);
      float dhdv = strength * k * std::sin(k * u) * std::cos(k * v) / float(bumps * 8);
      glm::vec3 n = glm::normalize(glm::vec3(-dhdu, dhdv, 1.0f));
      uint8_t* p = &t.rgba8[(size_t(y) * size + x) * 4];
      p[0] = toByte(n.x * 0.5f + 0.5f, false), p[1] = toByte(n.y * 0.5f + 0.5f, false);
      p[2] = toByte(n.z * 0.5f + 0.5f, false), p[3] = 255;
    }
  return t;
}

TextureData flatNormalMap() { return {"flat normal", 1, 1, {128, 128, 255, 255}, false}; }
TextureData whiteTexture(bool srgb) { return {"white", 1, 1, {255, 255, 255, 255}, srgb}; }

Scene demoSpheresScene(uint32_t segments, uint32_t rings) {
  Scene s;
  int sphere = addMesh(s, makeSphere(0.42f, segments, rings));
  int ground = addMesh(s, makePlane(16.0f, 16.0f, 8.0f));
  int albedo = addTexture(s, checkerAlbedo(256, {0.80f, 0.80f, 0.80f}, {0.62f, 0.62f, 0.62f}, 8));
  int normal = addTexture(s, bumpNormalMap(256, 6, 1.0f));
  int white = addTexture(s, whiteTexture(false));
  int groundAlbedo =
      addTexture(s, checkerAlbedo(256, {0.30f, 0.30f, 0.32f}, {0.18f, 0.18f, 0.20f}, 2));
  int flat = addTexture(s, flatNormalMap());
  const int n = 7;
  for (int row = 0; row < n; ++row)
    for (int col = 0; col < n; ++col) {
      MaterialData m;
      m.name = "sphere r" + std::to_string(row) + " m" + std::to_string(col);
      // A hue per column so metal and dielectric spheres read differently.
      float hue = float(col) / float(n);
      m.baseColorFactor = glm::vec4(0.55f + 0.4f * std::cos(2 * kPi * hue),
                                    0.55f + 0.4f * std::cos(2 * kPi * (hue - 0.33f)),
                                    0.55f + 0.4f * std::cos(2 * kPi * (hue - 0.67f)), 1.0f);
      m.metallic = float(col) / float(n - 1);
      m.roughness = std::max(0.05f, float(row) / float(n - 1));
      m.normalScale = 0.35f;
      m.baseColorTexture = albedo, m.normalTexture = normal, m.metallicRoughnessTexture = white;
      m.sampler = trilinearRepeat();
      int mat = addMaterial(s, m);
      glm::mat4 t =
          glm::translate(glm::mat4(1.0f), glm::vec3((col - 3) * 1.0f, (3 - row) * 1.0f, 0.0f));
      s.instances.push_back({sphere, mat, t});
    }
  MaterialData g;
  g.name = "ground";
  g.metallic = 0.0f, g.roughness = 0.8f;
  g.baseColorTexture = groundAlbedo, g.normalTexture = flat, g.metallicRoughnessTexture = white;
  g.sampler = trilinearRepeat();
  int gm = addMaterial(s, g);
  s.instances.push_back({ground, gm, glm::translate(glm::mat4(1.0f), glm::vec3(0, -3.6f, 0))});
  s.camera = lookAt({0.0f, 0.4f, 10.5f}, {0.0f, -0.2f, 0.0f}, 0.72f, 0.1f, 100.0f);
  s.lights.push_back(sun({-0.4f, -0.6f, -0.7f}, {1.0f, 0.96f, 0.9f}, 3.0f));
  LightData p;
  p.type = LightData::Type::Point;
  p.position = {3.0f, 3.0f, 4.0f};
  p.color = {0.6f, 0.75f, 1.0f};
  p.intensity = 30.0f;
  s.lights.push_back(p);
  s.ambient = {0.05f, 0.05f, 0.06f};
  s.settings.effects.tonemap = true;
  return s;
}

Scene ssaoShowcaseScene() {
  Scene s;
  int plane = addMesh(s, makePlane(12.0f, 12.0f, 4.0f));
  int cube = addMesh(s, makeCube(1.0f));
  int sphere = addMesh(s, makeSphere(0.5f, 48, 24));
  int white = addTexture(s, whiteTexture(true));
  int whiteLinear = addTexture(s, whiteTexture(false));
  int flat = addTexture(s, flatNormalMap());
  MaterialData m;
  m.name = "clay";
  m.baseColorFactor = glm::vec4(0.8f, 0.78f, 0.74f, 1.0f);
  m.metallic = 0.0f, m.roughness = 0.9f;
  m.baseColorTexture = white, m.normalTexture = flat, m.metallicRoughnessTexture = whiteLinear;
  int mat = addMaterial(s, m);
  s.instances.push_back({plane, mat, glm::mat4(1.0f)});
  s.instances.push_back({cube, mat, glm::translate(glm::mat4(1.0f), {-1.2f, 0.5f, 0.0f})});
  s.instances.push_back({cube, mat, glm::translate(glm::mat4(1.0f), {-0.4f, 0.5f, -1.0f})});
  s.instances.push_back({sphere, mat, glm::translate(glm::mat4(1.0f), {1.0f, 0.5f, 0.3f})});
  s.instances.push_back({sphere, mat, glm::translate(glm::mat4(1.0f), {0.2f, 0.5f, 1.0f})});
  s.camera = lookAt({3.5f, 3.0f, 5.0f}, {0.0f, 0.3f, 0.0f}, 0.7f, 0.1f, 50.0f);
  s.lights.push_back(sun({-0.3f, -1.0f, -0.2f}, {1, 1, 1}, 0.6f));
  s.ambient = {0.7f, 0.7f, 0.75f};
  s.settings.effects.ssao = true;
  s.settings.effects.tonemap = true;
  return s;
}

Scene reflectionsShowcaseScene() {
  Scene s;
  int plane = addMesh(s, makePlane(14.0f, 14.0f, 7.0f));
  int cube = addMesh(s, makeCube(1.0f));
  int sphere = addMesh(s, makeSphere(0.6f, 48, 24));
  int floorAlbedo =
      addTexture(s, checkerAlbedo(256, {0.35f, 0.35f, 0.38f}, {0.08f, 0.08f, 0.09f}, 4));
  int white = addTexture(s, whiteTexture(true));
  int whiteLinear = addTexture(s, whiteTexture(false));
  int flat = addTexture(s, flatNormalMap());
  MaterialData floor;
  floor.name = "glossy floor";
  floor.metallic = 0.6f, floor.roughness = 0.15f;
  floor.baseColorTexture = floorAlbedo, floor.normalTexture = flat,
  floor.metallicRoughnessTexture = whiteLinear;
  floor.sampler = trilinearRepeat();
  int fm = addMaterial(s, floor);
  const glm::vec4 colors[3] = {
      {0.9f, 0.2f, 0.15f, 1}, {0.2f, 0.7f, 0.3f, 1}, {0.2f, 0.35f, 0.9f, 1}};
  s.instances.push_back({plane, fm, glm::mat4(1.0f)});
  for (int i = 0; i < 3; ++i) {
    MaterialData m;
    m.name = "object " + std::to_string(i);
    m.baseColorFactor = colors[i];
    m.metallic = 0.0f, m.roughness = 0.4f;
    m.baseColorTexture = white, m.normalTexture = flat, m.metallicRoughnessTexture = whiteLinear;
    int mi = addMaterial(s, m);
    glm::vec3 pos((i - 1) * 1.6f, i == 1 ? 0.6f : 0.5f, i == 1 ? -0.6f : 0.0f);
    s.instances.push_back({i == 1 ? sphere : cube, mi, glm::translate(glm::mat4(1.0f), pos)});
  }
  s.camera = lookAt({0.0f, 1.6f, 5.5f}, {0.0f, 0.4f, 0.0f}, 0.75f, 0.1f, 50.0f);
  s.lights.push_back(sun({-0.5f, -0.8f, -0.4f}, {1, 0.97f, 0.92f}, 2.5f));
  s.ambient = {0.15f, 0.15f, 0.17f};
  s.settings.effects.ssr = true;
  s.settings.effects.tonemap = true;
  return s;
}

Scene postShowcaseScene() {
  Scene s;
  int sphere = addMesh(s, makeSphere(0.5f, 48, 24));
  int plane = addMesh(s, makePlane(10.0f, 10.0f, 5.0f));
  int white = addTexture(s, whiteTexture(true));
  int whiteLinear = addTexture(s, whiteTexture(false));
  int flat = addTexture(s, flatNormalMap());
  int floorAlbedo = addTexture(s, checkerAlbedo(128, {0.5f, 0.5f, 0.5f}, {0.2f, 0.2f, 0.2f}, 4));
  MaterialData floor;
  floor.name = "floor";
  floor.metallic = 0.0f, floor.roughness = 0.6f;
  floor.baseColorTexture = floorAlbedo, floor.normalTexture = flat,
  floor.metallicRoughnessTexture = whiteLinear;
  floor.sampler = trilinearRepeat();
  s.instances.push_back({plane, addMaterial(s, floor), glm::mat4(1.0f)});
  const glm::vec3 glow[3] = {{8.0f, 2.0f, 0.5f}, {1.0f, 6.0f, 2.0f}, {0.8f, 2.0f, 12.0f}};
  for (int i = 0; i < 3; ++i) {
    MaterialData m;
    m.name = "emitter " + std::to_string(i);
    m.baseColorFactor = glm::vec4(0.1f, 0.1f, 0.1f, 1.0f);
    m.metallic = 0.0f, m.roughness = 0.5f;
    m.emissive = glow[i]; // HDR: well above 1, so bloom picks it up
    m.baseColorTexture = white, m.normalTexture = flat, m.metallicRoughnessTexture = whiteLinear;
    s.instances.push_back(
        {sphere, addMaterial(s, m), glm::translate(glm::mat4(1.0f), {(i - 1) * 1.5f, 0.5f, 0.0f})});
  }
  MaterialData chrome;
  chrome.name = "chrome";
  chrome.baseColorFactor = glm::vec4(0.95f, 0.93f, 0.88f, 1.0f);
  chrome.metallic = 1.0f, chrome.roughness = 0.08f;
  chrome.baseColorTexture = white, chrome.normalTexture = flat,
  chrome.metallicRoughnessTexture = whiteLinear;
  s.instances.push_back(
      {sphere, addMaterial(s, chrome), glm::translate(glm::mat4(1.0f), {0.0f, 0.5f, 1.4f})});
  s.camera = lookAt({0.0f, 1.5f, 4.8f}, {0.0f, 0.5f, 0.0f}, 0.75f, 0.1f, 50.0f);
  s.lights.push_back(sun({0.3f, -0.7f, -0.6f}, {1, 1, 1}, 4.0f));
  s.ambient = {0.03f, 0.03f, 0.04f};
  s.settings.effects.bloom = s.settings.effects.tonemap = s.settings.effects.grade =
      s.settings.effects.fxaa = true;
  s.settings.grade.saturation = 1.15f;
  s.settings.grade.contrast = 1.05f;
  return s;
}

const std::vector<std::string>& builtinSceneNames() {
  static const std::vector<std::string> names = {"demo", "ssao", "reflections", "post"};
  return names;
}

Scene builtinScene(const std::string& name) {
  if (name == "demo") return demoSpheresScene();
  if (name == "ssao") return ssaoShowcaseScene();
  if (name == "reflections") return reflectionsShowcaseScene();
  if (name == "post") return postShowcaseScene();
  throw std::invalid_argument("unknown built-in scene '" + name +
                              "' (demo, ssao, reflections, post)");
}

} // namespace tessera
