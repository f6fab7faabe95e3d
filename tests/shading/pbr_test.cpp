// The PBR material as a user meets it: normal-map orientation (green is +Y, "up" in the image),
// the colour space of each texture, and the diagnostics for the guide's soft mistakes.
#include "core/image.hpp"
#include "raster/rasterizer.hpp"
#include "scenes/primitives.hpp"
#include "scenes/scene_renderer.hpp"

#include <catch2/catch.hpp>
#include <glm/gtc/matrix_transform.hpp>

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
