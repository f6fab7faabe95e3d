// Bit-identical output for every thread count and run, between the SIMD and the scalar
// reference shading paths, and with packed lanes (RasterOptions::packLanes) or without.
#include "support/render_helpers.hpp"

#include "scenes/demo_scenes.hpp"
#include "scenes/scene_renderer.hpp"

#include <catch2/catch.hpp>

using namespace tessera;

namespace {
std::vector<uint8_t>
renderBytes(const std::string& scene, uint32_t threads, bool simd,
            shaders::ShadingArithmetic arithmetic = shaders::ShadingArithmetic::Exact,
            bool packLanes = true) {
  RasterOptions o;
  o.threads = threads;
  o.simd = simd;
  o.packLanes = packLanes;
  auto device = createDevice(o);
  SceneRenderer r(*device);
  Scene s = builtinScene(scene);
  FrameSettings fs = s.settings;
  fs.width = 96, fs.height = 54;
  fs.outputFormat = TextureFormat::RGBA16Float;
  fs.arithmetic = arithmetic;
  auto gpu = r.upload(s, fs);
  auto out = r.render(gpu, fs);
  const auto& sub = out.color->subresource(0, 0);
  return std::vector<uint8_t>(reinterpret_cast<const uint8_t*>(sub.data()),
                              reinterpret_cast<const uint8_t*>(sub.data()) + sub.size());
}
} // namespace

TEST_CASE("frames are bit-identical with 1, 2 and 7 threads and across runs",
          "[raster][determinism]") {
  for (const char* scene : {"demo", "ssao"}) {
    auto one = renderBytes(scene, 1, true);
    INFO(scene);
    REQUIRE(renderBytes(scene, 2, true) == one);
    REQUIRE(renderBytes(scene, 7, true) == one);
    REQUIRE(renderBytes(scene, 2, true) == one);
  }
}

TEST_CASE("the SIMD path and the scalar reference path agree bit for bit",
          "[raster][determinism][simd]") {
  for (const std::string& scene : builtinSceneNames()) {
    INFO(scene);
    REQUIRE(renderBytes(scene, 2, true) == renderBytes(scene, 2, false));
  }
}

TEST_CASE("packed lanes and quad batches agree bit for bit", "[raster][determinism][packing]") {
  // The PBR entry points pack (fs_main, fs_gbuffer): every scene's frame with and without.
  for (const std::string& scene : builtinSceneNames()) {
    INFO(scene);
    REQUIRE(renderBytes(scene, 2, true) ==
            renderBytes(scene, 2, true, shaders::ShadingArithmetic::Exact, false));
  }
}

TEST_CASE("the fast and reference arithmetics also agree between the SIMD and scalar paths",
          "[raster][determinism][simd]") {
  for (auto a : {shaders::ShadingArithmetic::Fast, shaders::ShadingArithmetic::Reference})
    for (const char* scene : {"demo", "ssao"}) {
      INFO(scene << " " << shaders::toString(a));
      REQUIRE(renderBytes(scene, 2, true, a) == renderBytes(scene, 2, false, a));
    }
}
