// JSON scene files: primitives, glTF references, camera, lights, effects and their parameters.
#include "scenes/gltf_writer.hpp"
#include "scenes/scene_loader.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

using namespace tessera;
using namespace tessera::test;
using Catch::Matchers::Contains;

TEST_CASE("a scene file places primitives and glTF models and sets the frame",
          "[scenes][scenefile]") {
  std::string dir = tempDir("scenefile");
  GltfFile f = makeQuad({}, dir);
  writeGltf(dir + "/quad.gltf", f, GltfQuad::Buffer::DataUri);
  std::ofstream(dir + "/scene.json") << R"({
    "output": {"width": 320, "height": 200, "msaa": 4},
    "effects": ["ssao", "tonemap"],
    "ssao": {"samples": 32, "radius": 0.75},
    "tonemap": {"operator": "pbr-neutral", "exposure": 1.5},
    "ambient": [0.1, 0.2, 0.3],
    "camera": {"position": [0, 1, 5], "target": [0, 0, 0], "yfov": 0.7, "znear": 0.05},
    "lights": [{"type": "point", "position": [1, 2, 3], "intensity": 40}],
    "objects": [
      {"primitive": "sphere", "radius": 0.5, "translation": [1, 0, 0], "material": {"baseColor": [1, 0, 0, 1], "metallic": 1}},
      {"gltf": "quad.gltf", "translation": [0, 0, -2], "scale": 2}
    ]
  })";
  Scene s = loadSceneFile(dir + "/scene.json");
  REQUIRE(s.settings.width == 320);
  REQUIRE(s.settings.msaa == 4);
  REQUIRE(s.settings.effects.ssao);
  REQUIRE(s.settings.effects.tonemap);
  REQUIRE_FALSE(s.settings.effects.bloom);
  REQUIRE(s.settings.ssao.samples == 32);
  REQUIRE(s.settings.toneMap == shaders::ToneMapOperator::KhronosPbrNeutral);
  REQUIRE(s.ambient == glm::vec3(0.1f, 0.2f, 0.3f));
  REQUIRE(s.lights.size() == 1);
  REQUIRE(s.meshes.size() == 2);
  REQUIRE(s.instances.size() == 3); // sphere + the quad's two nodes
  REQUIRE(s.materials[0].metallic == 1.0f);
  // The glTF's instances are placed by the object's transform (translate z -2, scale 2).
  glm::vec4 p = s.instances[1].transform * glm::vec4(0, 0, 0, 1);
  REQUIRE(p.z == Approx(-2.0f - 2 * 3.0f));
  REQUIRE(s.camera->znear == 0.05f);
}

TEST_CASE("scene file errors name the JSON location", "[scenes][scenefile][errors]") {
  std::string dir = tempDir("scenefile-errors");
  auto check = [&](const char* json, std::vector<std::string> expect) {
    std::ofstream(dir + "/s.json") << json;
    try {
      loadSceneFile(dir + "/s.json");
      FAIL("expected a LoadError for " << json);
    } catch (const LoadError& e) {
      for (auto& x : expect) REQUIRE_THAT(std::string(e.what()), Contains(x));
    }
  };
  check(R"({"effects": ["ssao", "sparkle"]})", {"/effects", "sparkle"});
  check(R"({"objects": [{"primitive": "torus"}]})", {"/objects/0/primitive", "torus"});
  check(R"({"objects": [{"gltf": "../x.gltf"}]})", {"/objects/0/gltf", "'..'"});
  check(R"({"camera": {"position": [0, 0], "target": [0, 0, 1]}})",
        {"/camera/position", "3 numbers"});
  check(R"({"output": {"msaa": 2}})", {"/output/msaa"});
  check(R"({"lights": [{"type": "area"}]})", {"/lights/0/type"});
  check(R"([1, 2, 3])", {"expected an object"});
}
