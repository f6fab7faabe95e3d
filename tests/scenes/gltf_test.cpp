// glTF loading of files the tests write themselves: data URIs, external buffers and images,
// .glb, node hierarchies, cameras, lights, generated tangents; and clear errors for bad input.
#include "core/image.hpp"
#include "raster/rasterizer.hpp"
#include "scenes/gltf_writer.hpp"
#include "scenes/scene_loader.hpp"
#include "scenes/scene_renderer.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

using namespace tessera;
using namespace tessera::test;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {
std::string write(const std::string& name, GltfQuad q,
                  const std::function<void(nlohmann::json&)>& edit = {}) {
  std::string dir = tempDir(name);
  GltfFile f = makeQuad(q, dir);
  if (edit) edit(f.doc);
  std::string path = dir + (q.buffer == GltfQuad::Buffer::Glb ? "/model.glb" : "/model.gltf");
  writeGltf(path, f, q.buffer);
  return path;
}
} // namespace

TEST_CASE("a glTF with a data-URI buffer loads meshes, hierarchy and camera", "[scenes][gltf]") {
  Scene s = loadGltf(write("datauri", {}));
  REQUIRE(s.meshes.size() == 1);
  REQUIRE(s.instances.size() == 2); // node 0 and its child node 2 both use mesh 0
  // Child transform = parent (translate 0,0,-3) * child (translate 0.5,0,0, scale 0.25).
  glm::vec4 p = s.instances[1].transform * glm::vec4(1, 0, 0, 1);
  REQUIRE(p.x == Approx(0.75f));
  REQUIRE(p.z == Approx(-3.0f));
  REQUIRE(s.camera);
  REQUIRE(s.camera->zfar == 0.0f); // zfar absent: infinite far plane
  REQUIRE(s.camera->view[3][2] == Approx(-1.0f));
  REQUIRE(s.meshes[0].indices == std::vector<uint32_t>{0, 1, 2, 0, 2, 3});
  // Plain glTF: no ambient, no effects.
  REQUIRE(s.ambient == glm::vec3(0));
  REQUIRE_FALSE(s.settings.effects.any());
}

TEST_CASE("missing tangents are generated from the UVs with glTF handedness",
          "[scenes][gltf][tangents]") {
  Scene s = loadGltf(write("tangents", {}));
  const MeshData& m = s.meshes[0];
  REQUIRE(m.tangents.size() == 4);
  // u increases along +X; v increases downward (image down) = -Y here, so +Y (image up) must be
  // cross(n, t) * w: n = +Z, t = +X gives +Y, so w = +1.
  for (auto& t : m.tangents) {
    REQUIRE(t.x == Approx(1.0f));
    REQUIRE(t.w == 1.0f);
  }
  Scene given = loadGltf(write("tangents-given", {.tangents = true}));
  REQUIRE(given.meshes[0].tangents[0].w == 1.0f);
}

TEST_CASE("external buffers, external and embedded PNG images, and .glb all load",
          "[scenes][gltf]") {
  Scene ext = loadGltf(write("external", {.texture = true, .buffer = GltfQuad::Buffer::External}));
  REQUIRE(ext.textures.size() == 1);
  REQUIRE(ext.textures[0].width == 2);
  REQUIRE(ext.textures[0].srgb);            // base colour: sRGB
  REQUIRE(ext.textures[0].rgba8[0] == 255); // red texel first
  REQUIRE(ext.textures[0].rgba8[5] == 255); // green second
  REQUIRE(ext.materials[0].sampler.magFilter == FilterMode::Nearest);
  REQUIRE(ext.materials[0].sampler.addressModeU == AddressMode::ClampToEdge);
  Scene glb = loadGltf(
      write("glb", {.texture = true, .textureInBuffer = true, .buffer = GltfQuad::Buffer::Glb}));
  REQUIRE(glb.textures.size() == 1);
  REQUIRE(glb.textures[0].rgba8[8 + 2] == 255); // blue third
  REQUIRE(glb.instances.size() == 2);
}

TEST_CASE("JPEG images load, external and in a buffer", "[scenes][gltf]") {
  for (bool inBuffer : {false, true}) {
    Scene s = loadGltf(
        write(inBuffer ? "jpeg-buffer" : "jpeg-file", {.texture = true,
                                                       .textureInBuffer = inBuffer,
                                                       .jpeg = true,
                                                       .buffer = GltfQuad::Buffer::External}));
    REQUIRE(s.textures.size() == 1);
    REQUIRE(s.textures[0].width == 8);
    REQUIRE(s.textures[0].height == 8);
    // JPEG is lossy: one flat block at quality 100 comes back within the YCbCr round trip's
    // rounding (1 per channel).
    for (size_t i = 0; i < 64; ++i) {
      for (int c = 0; c < 3; ++c)
        REQUIRE(std::abs(int(s.textures[0].rgba8[i * 4 + c]) - int(GltfQuad::kJpegColour[c])) <= 1);
      REQUIRE(s.textures[0].rgba8[i * 4 + 3] == 255);
    }
  }
}

TEST_CASE("KHR_lights_punctual lights take their node's position and -Z direction",
          "[scenes][gltf][lights]") {
  Scene s = loadGltf(write("lights", {}, [](nlohmann::json& d) {
    d["extensionsUsed"] = {"KHR_lights_punctual"};
    d["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "spot"},
         {"intensity", 20},
         {"color", {1, 0.5, 0.25}},
         {"spot", {{"innerConeAngle", 0.1}, {"outerConeAngle", 0.5}}}}};
    d["nodes"].push_back({{"translation", {1, 2, 3}},
                          {"rotation", {-0.7071068, 0, 0, 0.7071068}},
                          {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    d["scenes"][0]["nodes"].push_back(3);
  }));
  REQUIRE(s.lights.size() == 1);
  REQUIRE(s.lights[0].type == LightData::Type::Spot);
  REQUIRE(s.lights[0].position == glm::vec3(1, 2, 3));
  // Rotation -90 degrees about X turns -Z into -Y: the light points down.
  REQUIRE(s.lights[0].direction.y == Approx(-1.0f).margin(1e-5));
  REQUIRE(s.lights[0].outerConeAngle == Approx(0.5f));
}

TEST_CASE("a loaded glTF renders with its own camera", "[scenes][gltf]") {
  Scene s = loadGltf(write("render", {.texture = true}));
  s.lights.push_back(LightData{});
  auto device = createDevice();
  SceneRenderer r(*device);
  FrameSettings fs;
  fs.width = 32, fs.height = 32;
  auto out = r.render(r.upload(s, fs), fs);
  Image img = readTexture(*out.color);
  REQUIRE(img.pixel(16, 16)[3] > 0.5f); // the quad fills the centre
}

TEST_CASE("bad glTF input gets one clear error naming the file and JSON location",
          "[scenes][gltf][errors]") {
  using J = nlohmann::json;
  struct Case {
    const char* name;
    std::function<void(J&)> edit;
    std::vector<std::string> expect;
  } cases[] = {
      {"unsupported-ext",
       [](J& d) { d["extensionsRequired"] = {"KHR_draco_mesh_compression"}; },
       {"/extensionsRequired/0", "KHR_draco_mesh_compression", "not supported"}},
      {"index-range",
       [](J& d) { d["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 42; },
       {"/meshes/0/primitives/0/attributes/POSITION", "out of range"}},
      {"wrong-type",
       [](J& d) { d["accessors"][0]["count"] = "four"; },
       {"/accessors/0/count", "unsigned integer"}},
      {"missing-field", [](J& d) { d["accessors"][0].erase("type"); }, {"/accessors/0", "'type'"}},
      {"accessor-overrun",
       [](J& d) { d["accessors"][0]["count"] = 400; },
       {"/accessors/0", "past the end"}},
      {"huge-count",
       [](J& d) { d["accessors"][0]["count"] = 1ull << 40; },
       {"/accessors/0/count", "limit"}},
      {"view-overrun",
       [](J& d) { d["bufferViews"][0]["byteLength"] = 1 << 20; },
       {"/bufferViews/0", "outside its buffer"}},
      // Indices read from the position floats: 0x0000, 0xBF80 (-1.0f's high half) = 49024.
      {"bad-index",
       [](J& d) { d["accessors"][3]["bufferView"] = 0; },
       {"/meshes/0/primitives/0/indices", ">= the vertex count"}},
      {"traversal",
       [](J& d) { d["buffers"][0]["uri"] = "../../etc/passwd"; },
       {"/buffers/0/uri", "'..'"}},
      {"absolute",
       [](J& d) { d["buffers"][0]["uri"] = "/etc/passwd"; },
       {"/buffers/0/uri", "absolute"}},
      {"remote",
       [](J& d) { d["buffers"][0]["uri"] = "https://example.invalid/x.bin"; },
       {"/buffers/0/uri", "not a relative path"}},
      {"bad-data-uri",
       [](J& d) { d["buffers"][0]["uri"] = "data:application/octet-stream;base64,@@@@"; },
       {"/buffers/0/uri", "malformed data URI"}},
      {"version", [](J& d) { d["asset"]["version"] = "1.0"; }, {"/asset/version", "not 2.x"}},
  };
  for (auto& c : cases) {
    std::string path = write(c.name, {}, c.edit);
    INFO(c.name);
    try {
      loadGltf(path);
      FAIL("expected a LoadError");
    } catch (const LoadError& e) {
      std::string msg = e.what();
      REQUIRE_THAT(msg, Contains(path));
      for (auto& x : c.expect) REQUIRE_THAT(msg, Contains(x));
      REQUIRE(msg.find('\n') == std::string::npos); // one line
    }
  }
}

TEST_CASE("truncated and non-JSON files are rejected cleanly", "[scenes][gltf][errors]") {
  std::string dir = tempDir("truncated");
  std::string good = write("truncated-src", {.buffer = GltfQuad::Buffer::Glb});
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (size_t cut : {size_t(3), size_t(11), size_t(30), bytes.size() / 2, bytes.size() - 1}) {
    std::string p = dir + "/cut.glb";
    std::ofstream(p, std::ios::binary) << bytes.substr(0, cut);
    INFO("cut at " << cut);
    REQUIRE_THROWS_AS(loadGltf(p), LoadError);
  }
  std::ofstream(dir + "/bad.gltf") << "{ \"asset\": { \"version\": \"2.0\" ";
  REQUIRE_THROWS_WITH(loadGltf(dir + "/bad.gltf"), Contains("invalid JSON"));
  REQUIRE_THROWS_WITH(loadGltf(dir + "/missing.gltf"), Contains("cannot open"));
}
