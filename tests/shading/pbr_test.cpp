// The PBR material as a user meets it: normal-map orientation (green is +Y, "up" in the image),
// the colour space of each texture, and the diagnostics for the guide's soft mistakes.
#include "core/image.hpp"
#include "raster/rasterizer.hpp"
#include "scenes/primitives.hpp"
#include "scenes/scene_renderer.hpp"
#include "shading/lighting.hpp"
#include "shading/shaders/pbr.hpp"

#include <array>
#include <bit>
#include <catch2/catch.hpp>
#include <cstring>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <vector>

using namespace tessera;

namespace {
// A plane (normal +Y, u along +X, v along +Z) seen from above, with image "up" (-v) pointing to
// -Z, lit by one directional light; returns the centre pixel's red value.
float litPlane(std::array<uint8_t, 3> normalTexel, glm::vec3 lightDir, bool srgbNormalMap = false,
               std::vector<Warning>* warnings = nullptr) {
  auto device = createDevice();
  if (warnings)
    device->errors().setWarningCallback([&](const Warning& w) { warnings->push_back(w); });
  Scene s;
  s.meshes.push_back(makePlane(2, 2));
  s.textures.push_back(
      {"normal", 1, 1, {normalTexel[0], normalTexel[1], normalTexel[2], 255}, srgbNormalMap});
  MaterialData m;
  m.name = "test";
  m.metallic = 0, m.roughness = 1;
  m.normalTexture = 0;
  s.materials.push_back(m);
  s.instances.push_back({0, 0, glm::mat4(1.0f)});
  CameraData cam;
  cam.view = glm::lookAtRH(glm::vec3(0, 3, 0), glm::vec3(0), glm::vec3(0, 0, -1));
  cam.znear = 0.1f, cam.zfar = 10;
  s.camera = cam;
  LightData l;
  l.direction = lightDir;
  l.intensity = 1;
  s.lights.push_back(l);
  FrameSettings fs;
  fs.width = fs.height = 8;
  SceneRenderer r(*device);
  auto out = r.render(r.upload(s, fs), fs);
  return readTexture(*out.color).pixel(4, 4)[0];
}
} // namespace

TEST_CASE("normal maps: green tilts towards image-up (-v), red towards +u",
          "[shading][pbr][normalmap]") {
  const float s = 0.70710678f;
  // Flat normal: N.L = cos 45 for a light 45 degrees off the normal.
  float flat = litPlane({128, 128, 255}, {0, -s, s});
  // Texel (0.5, 0.85, 0.85): tangent-space normal (0, 0.7, 0.7) -> world (0, s, -s) (-v is -Z).
  float toward = litPlane({128, 217, 217}, {0, -s, s}); // light arrives from -Z: N.L ~ 1
  float away = litPlane({128, 217, 217}, {0, -s, -s});  // light arrives from +Z: N.L ~ 0
  REQUIRE(toward > flat * 1.3f);
  REQUIRE(away < flat * 0.1f);
  // Red: tangent-space +X is +u = +X in the world.
  float redToward = litPlane({217, 128, 217}, {-s, -s, 0});
  float redAway = litPlane({217, 128, 217}, {s, -s, 0});
  REQUIRE(redToward > flat * 1.3f);
  REQUIRE(redAway < flat * 0.1f);
}

TEST_CASE("a degenerate (0,0,0) normal-map texel falls back to the geometric normal",
          "[shading][pbr][robust]") {
  const float s = 0.70710678f;
  float flat = litPlane({128, 128, 255}, {0, -s, s});
  float zero = litPlane({0, 0, 0}, {0, -s, s});
  REQUIRE(std::isfinite(zero));
  // (0,0,0) decodes to (-1,-1,-1), a valid direction pointing into the surface: dark, never NaN.
  REQUIRE(zero < flat);
  float mid = litPlane({128, 128, 128}, {0, -s, s}); // decodes to ~(0.004, 0.004, 0.004)
  REQUIRE(std::isfinite(mid));
}

TEST_CASE("a normal map bound as -srgb warns once, naming the texture and material",
          "[shading][pbr][diagnostics]") {
  std::vector<Warning> w;
  litPlane({128, 128, 255}, {0, -1, 0}, true, &w);
  REQUIRE(w.size() == 1);
  REQUIRE(w[0].code == "srgb-data-texture");
  REQUIRE_THAT(w[0].message,
               Catch::Matchers::Contains("'normal'") && Catch::Matchers::Contains("'test'"));
}

TEST_CASE("vs_main over 16 vertices gives each lane the scalar vertex shader's results bit for bit",
          "[shading][pbr][simd]") {
  // The vertex stage's SIMD path runs EntryPoint::vertexSimd where an entry point has it; the
  // scalar `vertex` is the reference. Random attributes and matrices (a perspective projection
  // and an arbitrary model with its normal matrix), 16 vertices at once against one at a time.
  const auto module = shaders::pbrShaderModule(shaders::ShadingArithmetic::Exact);
  const EntryPoint* vs = nullptr;
  for (const EntryPoint& e : module.entryPoints)
    if (e.stage == ShaderStageKind::Vertex && e.vertexSimd) vs = &e;
  REQUIRE(vs != nullptr);
  uint32_t seed = 99;
  const auto next = [&seed] {
    seed = seed * 1664525u + 1013904223u;
    return float(seed >> 8) / 16777216.0f * 4.0f - 2.0f; // [-2, 2)
  };
  shaders::FrameUniforms frame{};
  shaders::ObjectUniforms object{};
  const glm::mat4 proj = glm::perspectiveRH_ZO(0.9f, 1.5f, 0.1f, 50.0f);
  for (int trial = 0; trial < 8; ++trial) {
    glm::mat4 model(1.0f);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 3; ++r) model[c][r] = next();
    const glm::mat4 viewProj = proj * glm::translate(glm::mat4(1.0f), {0, 0, -6.0f});
    const glm::mat4 normal = glm::transpose(glm::inverse(model));
    std::memcpy(&frame.viewProj, &viewProj, sizeof viewProj);
    std::memcpy(&object.model, &model, sizeof model);
    std::memcpy(&object.normalMatrix, &normal, sizeof normal);
    BindingTable table;
    table.slots[0][0].data = reinterpret_cast<const std::byte*>(&frame);
    table.slots[1][0].data = reinterpret_cast<const std::byte*>(&object);
    VertexLanes<16> lanes;
    lanes.bindings = &table;
    VertexInvocation one[16];
    for (int l = 0; l < 16; ++l) {
      one[l].bindings = &table;
      for (int a = 0; a < 4; ++a)
        for (int c = 0; c < 4; ++c) one[l].attributes[a][c] = lanes.attributes[a][c].v[l] = next();
    }
    vs->vertexSimd(lanes);
    for (int l = 0; l < 16; ++l) {
      vs->vertex(one[l]);
      INFO("trial " << trial << " lane " << l);
      for (int c = 0; c < 4; ++c) {
        REQUIRE(std::bit_cast<uint32_t>(lanes.position[c][l]) ==
                std::bit_cast<uint32_t>(one[l].position[c]));
        for (int o = 0; o < 4; ++o)
          REQUIRE(std::bit_cast<uint32_t>(lanes.outputs[o][c][l]) ==
                  std::bit_cast<uint32_t>(one[l].outputs[o][c]));
      }
    }
  }
}

TEST_CASE(
    "a uniform light direction normalized once gives every lane the bits of its own normalize",
    "[shading][pbr][simd]") {
  // light_radiance normalizes a directional or spot light's direction once and broadcasts it
  // (normalizeUniform); the expected value is the per-lane normalize it replaced, for each
  // arithmetic the entry points are built with.
  uint32_t seed = 7;
  const auto next = [&seed] {
    seed = seed * 1664525u + 1013904223u;
    return float(seed >> 8) / 16777216.0f * 2.0f - 1.0f; // [-1, 1)
  };
  const auto check = [](auto lanes, float x, float y, float z) {
    using L = decltype(lanes);
    const wgsl::Vec3<L> once = shaders::normalizeUniform<L>(x, y, z);
    const wgsl::Vec3<L> each = wgsl::normalize(wgsl::Vec3<L>(L(x), L(y), L(z)));
    for (int l = 0; l < L::kCount; ++l) {
      INFO("(" << x << ", " << y << ", " << z << ") lane " << l);
      REQUIRE(std::memcmp(&once.x.v[l], &each.x.v[l], sizeof once.x.v[l]) == 0);
      REQUIRE(std::memcmp(&once.y.v[l], &each.y.v[l], sizeof once.y.v[l]) == 0);
      REQUIRE(std::memcmp(&once.z.v[l], &each.z.v[l], sizeof once.z.v[l]) == 0);
    }
  };
  std::vector<std::array<float, 3>> dirs = {
      {0, -1, 0}, {1e-30f, 2e-30f, -3e-30f}, {3e18f, -1e18f, 2e18f}, {-0.0f, 0.0f, 1.0f}};
  for (int i = 0; i < 200; ++i) dirs.push_back({next(), next(), next()});
  for (const auto& d : dirs) {
    check(Lanes<float, 16, ExactMath>{}, d[0], d[1], d[2]);
    check(Lanes<float, 16, FastMath>{}, d[0], d[1], d[2]);
    check(Lanes<float, 64, ExactMath>{}, d[0], d[1], d[2]);
    check(Lanes<double, 4, ExactMath>{}, d[0], d[1], d[2]);
    // The scalar path: the same function on plain floats.
    const wgsl::Vec3<float> s = shaders::normalizeUniform<float>(d[0], d[1], d[2]);
    const wgsl::Vec3<float> e = wgsl::normalize(wgsl::Vec3<float>(d[0], d[1], d[2]));
    REQUIRE(std::memcmp(&s, &e, sizeof s) == 0);
  }
}
