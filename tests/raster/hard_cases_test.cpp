// Awkward inputs real content contains, each with a bound from the spec or an independent
// computation; no NaN or Inf reaches any output.
#include "support/render_helpers.hpp"

#include "scenes/demo_scenes.hpp"
#include "scenes/scene_renderer.hpp"
#include "shading/shaders/post.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace tessera;
using namespace tessera::test;

namespace {
bool allFinite(const Image& img) {
  for (float v : img.rgba)
    if (!std::isfinite(v)) return false;
  return true;
}
int lit(const Image& img) {
  int n = 0;
  for (uint32_t y = 0; y < img.height; ++y)
    for (uint32_t x = 0; x < img.width; ++x) n += img.pixel(x, y)[0] > 0.5f;
  return n;
}
ColorVertex P(float x, float y, float z, float w) { return {x, y, z, w, 1, 1, 1, 1}; }
} // namespace

namespace {
// A 4x4 depth32float attachment that can be read back.
std::shared_ptr<Texture> depth32(Harness& h) {
  TextureDescriptor d;
  d.size = {4, 4, 1};
  d.format = TextureFormat::Depth32Float;
  d.usage = TextureUsage::RenderAttachment | TextureUsage::CopySrc;
  return h.device->createTexture(d);
}
} // namespace

TEST_CASE("zero-area and sliver triangles cover nothing or only what they contain",
          "[raster][hard]") {
  Harness h;
  auto t = h.target(32, 32);
  // Degenerate: all three vertices on a line; a sliver 1e-4 pixels thick between pixel rows.
  std::vector<ColorVertex> v = {P(-1, -1, 0.5f, 1),   P(0, 0, 0.5f, 1),
                                P(1, 1, 0.5f, 1),     P(-1, 0.01f, 0.5f, 1),
                                P(1, 0.01f, 0.5f, 1), P(1, 0.01f + 2e-5f, 0.5f, 1)};
  h.draw(t, h.colorPipeline(TextureFormat::RGBA8Unorm), h.vertices(v), 6);
  // The sliver sits between row centres (y = 0.01 in clip space is 15.84 px): no centre inside.
  REQUIRE(lit(h.read(t)) == 0);
}

TEST_CASE("huge triangles and huge world coordinates rasterize exactly", "[raster][hard]") {
  Harness h;
  auto t = h.target(64, 64);
  // A triangle 1e4 pixels wide (clip coordinates up to 300 w) still covers exactly the quad's
  // half-plane: its hypotenuse passes through the target's diagonal.
  std::vector<ColorVertex> v = {P(-313, -313, 0.5f, 1), P(313, -313, 0.5f, 1),
                                P(-313, 313, 0.5f, 1)};
  h.draw(t, h.colorPipeline(TextureFormat::RGBA8Unorm), h.vertices(v), 3);
  Image img = h.read(t);
  for (uint32_t y = 0; y < 64; ++y)
    for (uint32_t x = 0; x < 64; ++x) {
      // Inside iff below the line x_ndc + y_ndc = 0 in clip space: x + (63 - y) < 63 in pixels.
      double nx = (x + 0.5) / 32 - 1, ny = 1 - (y + 0.5) / 32;
      REQUIRE((img.pixel(x, y)[0] == 1.0f) == (nx + ny < 0));
    }
  // World coordinates of 1e6 with w of 1e6: identical in NDC to the unit quad.
  std::vector<ColorVertex> far = quad(-1, -1, 1, 1, 0.5f, 1, 1, 1, 1);
  for (auto& p : far) p.x *= 1e6f, p.y *= 1e6f, p.z *= 1e6f, p.w = 1e6f;
  h.draw(t, h.colorPipeline(TextureFormat::RGBA8Unorm), h.vertices(far), 6);
  REQUIRE(lit(h.read(t)) == 64 * 64);
}

TEST_CASE("vertices behind the camera and on the near plane are clipped, not wrapped",
          "[raster][hard]") {
  Harness h;
  auto t = h.target(32, 32);
  // One vertex with w < 0 (behind the eye), one with w ~ 0: the visible part is the clipped
  // polygon in front, never a triangle wrapped through infinity.
  std::vector<ColorVertex> v = {P(-0.5f, -0.5f, 0.5f, 1), P(0.5f, -0.5f, 0.5f, 1),
                                P(0.2f, 0.9f, -0.5f, -1)};
  h.draw(t, h.colorPipeline(TextureFormat::RGBA8Unorm), h.vertices(v), 3);
  Image img = h.read(t);
  REQUIRE(allFinite(img));
  // Along each side y = -0.5 + 1.4 t and w = 1 - 2 t: y/w rises from -0.5 at the base towards
  // +infinity as w -> 0 (the visible part ends at z = 0, t = 0.5). So nothing lies below the
  // base (y_ndc < -0.5, rows 24 and down) and the visible wedge reaches the top row.
  for (uint32_t y = 25; y < 32; ++y)
    for (uint32_t x = 0; x < 32; ++x) REQUIRE(img.pixel(x, y)[0] == 0.0f);
  int top = 0;
  for (uint32_t x = 0; x < 32; ++x) top += img.pixel(x, 0)[0] > 0.5f;
  REQUIRE(top > 0);
  REQUIRE(lit(img) > 40);
  // A triangle whose apex lies behind the eye on the line through the base projects to a line:
  // y = -0.5 w along both sides, so it covers nothing.
  std::vector<ColorVertex> flat = {P(-0.5f, -0.5f, 0.5f, 1), P(0.5f, -0.5f, 0.5f, 1),
                                   P(0.2f, 0.5f, -0.5f, -1)};
  h.draw(t, h.colorPipeline(TextureFormat::RGBA8Unorm), h.vertices(flat), 3);
  REQUIRE(lit(h.read(t)) == 0);
  std::vector<ColorVertex> nearPlane = {P(-1, -1, 0, 1e-30f), P(1, -1, 0, 1e-30f),
                                        P(0, 1, 0.5f, 1)};
  h.draw(t, h.colorPipeline(TextureFormat::RGBA8Unorm), h.vertices(nearPlane), 3);
  REQUIRE(allFinite(h.read(t)));
}

TEST_CASE("a 16384x16384 target: edge functions do not overflow at the far corner",
          "[raster][hard]") {
  Harness h;
  auto t = h.target(16384, 16384, TextureFormat::R8Unorm);
  // A 3-pixel triangle at the bottom-right corner.
  auto px = [](float x, float y) { return P(x / 16384 * 2 - 1, 1 - y / 16384 * 2, 0.5f, 1); };
  std::vector<ColorVertex> v = {px(16380, 16380), px(16384, 16380), px(16380, 16384)};
  h.draw(t, h.colorPipeline(TextureFormat::R8Unorm), h.vertices(v), 3);
  // Pixel centres (16380.5..16382.5): x + y < 32764 inside the right triangle.
  int covered = 0;
  for (uint32_t y = 16380; y < 16384; ++y)
    for (uint32_t x = 16380; x < 16384; ++x) covered += uint8_t(*t->texel(0, 0, x, y)) == 255;
  REQUIRE(covered == 6); // rows of 3, 2, 1 centres inside, plus none on the hypotenuse
  REQUIRE(uint8_t(*t->texel(0, 0, 0, 0)) == 0);
}

TEST_CASE("depth near the far plane keeps its ordering in depth32float", "[raster][hard][depth]") {
  Harness h;
  auto color = h.target(4, 4);
  auto depth = depth32(h);
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
  pd.depthStencil = DepthStencilState{TextureFormat::Depth32Float, true, CompareFunction::Less};
  // Two quads 2 ulps apart just below 1.0: the nearer (drawn second) must win.
  float z1 = std::nextafter(1.0f, 0.0f), z0 = std::nextafter(std::nextafter(z1, 0.0f), 0.0f);
  auto a = quad(-1, -1, 1, 1, z1, 1, 0, 0, 1), b = quad(-1, -1, 1, 1, z0, 0, 1, 0, 1);
  a.insert(a.end(), b.begin(), b.end());
  h.draw(color, pd, h.vertices(a), 12, {}, depth, 1.0f);
  REQUIRE(h.read(color).pixel(1, 1)[1] == 1.0f);
  REQUIRE(h.read(depth).pixel(1, 1)[0] == z0);
}

TEST_CASE("depth bias extremes are clamped to the viewport depth range", "[raster][hard][depth]") {
  Harness h;
  auto color = h.target(4, 4);
  auto depth = depth32(h);
  for (int32_t bias : {INT32_MAX, INT32_MIN}) {
    auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
    pd.depthStencil = DepthStencilState{TextureFormat::Depth32Float, true, CompareFunction::Always};
    pd.depthStencil->depthBias = bias;
    pd.depthStencil->depthBiasSlopeScale = bias > 0 ? 1e30f : -1e30f;
    h.draw(color, pd, h.vertices(quad(-1, -1, 1, 1, 0.5f, 1, 1, 1, 1)), 6, {}, depth, 0.5f);
    float z = h.read(depth).pixel(2, 2)[0];
    REQUIRE(z == (bias > 0 ? 1.0f : 0.0f));
  }
}

TEST_CASE("additive blending that overflows rgba16float saturates to +Inf, not NaN",
          "[raster][hard][blend]") {
  Harness h;
  auto t = h.target(2, 2, TextureFormat::RGBA16Float);
  auto pd = h.colorPipeline(TextureFormat::RGBA16Float);
  BlendState b;
  b.color = b.alpha = {BlendOperation::Add, BlendFactor::One, BlendFactor::One};
  pd.fragment->targets[0].blend = b;
  auto v = quad(-1, -1, 1, 1, 0.5f, 40000.0f, 40000.0f, 40000.0f, 1);
  auto two = v;
  two.insert(two.end(), v.begin(), v.end());
  h.draw(t, pd, h.vertices(two), 12);
  // 80000 exceeds the largest half (65504) and rounds to +Inf (IEEE round to nearest).
  REQUIRE(std::isinf(h.read(t).pixel(0, 0)[0]));
}

TEST_CASE("tone mapping and bloom turn Inf and NaN HDR input into finite output",
          "[shading][hard][post]") {
  // The scalar curves: sanitised input goes through each operator to [0, 1].
  for (float x : {0.0f, 1e-30f, 0.5f, 1e4f, 65504.0f}) {
    float a = shaders::acesFit(x);
    REQUIRE((std::isfinite(a) && a >= 0 && a <= 1));
    float c[3] = {x, x * 0.5f, 0};
    shaders::pbrNeutral(c);
    for (float v : c) REQUIRE(std::isfinite(v));
  }
  // A frame whose lit image contains Inf (an emitter of 1e30) and NaN (0 * Inf): the post chain
  // must produce a finite image.
  auto device = createDevice();
  SceneRenderer r(*device);
  Scene s = postShowcaseScene();
  s.materials[1].emissive = glm::vec3(INFINITY, 1e30f, NAN);
  FrameSettings fs = s.settings;
  fs.width = 64, fs.height = 36;
  fs.outputFormat = TextureFormat::RGBA16Float;
  REQUIRE(allFinite(readTexture(*r.render(r.upload(s, fs), fs).color)));
}

TEST_CASE("SSAO and SSR handle sky pixels, screen borders and rays leaving the screen",
          "[passes][hard]") {
  auto device = createDevice();
  SceneRenderer r(*device);
  for (const char* name : {"ssao", "reflections"}) {
    Scene s = builtinScene(name);
    FrameSettings fs = s.settings;
    fs.width = 96, fs.height = 54;
    fs.effects = parseEffects("ssao,ssr");
    fs.ssao.radius = 50.0f;    // samples far off screen and across every depth discontinuity
    fs.ssr.maxDistance = 1e4f; // rays leave the screen
    fs.outputFormat = TextureFormat::RGBA16Float;
    AovRequest aov;
    aov.ao = true;
    auto out = r.render(r.upload(s, fs), fs, aov);
    Image img = readTexture(*out.color), ao = readTexture(*out.ao);
    INFO(name);
    REQUIRE(allFinite(img));
    REQUIRE(allFinite(ao));
    for (size_t i = 0; i < ao.rgba.size(); i += 4)
      REQUIRE((ao.rgba[i] >= 0.0f && ao.rgba[i] <= 1.0f));
    // Sky pixels (the top-left corner is sky in both scenes) keep AO 1 and the clear colour.
    REQUIRE(ao.pixel(0, 0)[0] == 1.0f);
  }
}
