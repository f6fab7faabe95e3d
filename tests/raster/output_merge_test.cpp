// Output merge: depth compare functions, depth write, depth bias, stencil, blending (every factor
// and operation, against an independent evaluation), write masks, load and store ops.
#include "raster/output_merge.hpp"
#include "raster/pixel_history.hpp"
#include "support/render_helpers.hpp"

#include <algorithm>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

using namespace tessera;
using namespace tessera::test;

namespace {
std::shared_ptr<Texture> depthTex(Harness& h, TextureFormat f = TextureFormat::Depth32Float) {
  TextureDescriptor d;
  d.size = {4, 4, 1};
  d.format = f;
  d.usage = TextureUsage::RenderAttachment | TextureUsage::CopySrc;
  return h.device->createTexture(d);
}
} // namespace

TEST_CASE("every depth compare function passes exactly when its relation holds",
          "[raster][depth]") {
  Harness h;
  auto color = h.target(4, 4);
  auto depth = depthTex(h);
  const CompareFunction fns[] = {CompareFunction::Never,        CompareFunction::Less,
                                 CompareFunction::Equal,        CompareFunction::LessEqual,
                                 CompareFunction::Greater,      CompareFunction::NotEqual,
                                 CompareFunction::GreaterEqual, CompareFunction::Always};
  for (CompareFunction f : fns)
    for (float stored : {0.25f, 0.5f, 0.75f}) {
      auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
      pd.depthStencil = DepthStencilState{TextureFormat::Depth32Float, true, f};
      h.draw(color, pd, h.vertices(quad(-1, -1, 1, 1, 0.5f, 1, 1, 1, 1)), 6, {0, 0, 0, 0}, depth,
             stored);
      float frag = 0.5f;
      bool expect = f == CompareFunction::Never          ? false
                    : f == CompareFunction::Less         ? frag < stored
                    : f == CompareFunction::Equal        ? frag == stored
                    : f == CompareFunction::LessEqual    ? frag <= stored
                    : f == CompareFunction::Greater      ? frag > stored
                    : f == CompareFunction::NotEqual     ? frag != stored
                    : f == CompareFunction::GreaterEqual ? frag >= stored
                                                         : true;
      INFO(toString(f) << " stored " << stored);
      REQUIRE((h.read(color).pixel(1, 1)[0] == 1.0f) == expect);
      REQUIRE(h.read(depth).pixel(1, 1)[0] == (expect ? frag : stored));
    }
}

TEST_CASE("depthWriteEnabled false keeps the depth buffer", "[raster][depth]") {
  Harness h;
  auto color = h.target(4, 4);
  auto depth = depthTex(h);
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
  pd.depthStencil = DepthStencilState{TextureFormat::Depth32Float, false, CompareFunction::Less};
  h.draw(color, pd, h.vertices(quad(-1, -1, 1, 1, 0.3f, 1, 1, 1, 1)), 6, {}, depth, 0.9f);
  REQUIRE(h.read(color).pixel(0, 0)[0] == 1.0f);
  REQUIRE(h.read(depth).pixel(0, 0)[0] == 0.9f);
}

TEST_CASE("depth bias follows the spec: bias * r + slopeScale * maxSlope, clamped",
          "[raster][depth][bias]") {
  Harness h;
  auto color = h.target(4, 4);
  SECTION("constant bias on depth32float: r = 2^(exponent(max z) - 23)") {
    auto depth = depthTex(h);
    auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
    pd.depthStencil = DepthStencilState{TextureFormat::Depth32Float, true, CompareFunction::Always};
    pd.depthStencil->depthBias = 1000;
    h.draw(color, pd, h.vertices(quad(-1, -1, 1, 1, 0.5f, 1, 1, 1, 1)), 6, {}, depth, 1.0f);
    // z = 0.5 has exponent -1, so r = 2^-24.
    REQUIRE(h.read(depth).pixel(2, 2)[0] == float(0.5 + 1000.0 * std::ldexp(1.0, -24)));
    pd.depthStencil->depthBiasClamp = 1e-5f;
    h.draw(color, pd, h.vertices(quad(-1, -1, 1, 1, 0.5f, 1, 1, 1, 1)), 6, {}, depth, 1.0f);
    REQUIRE(h.read(depth).pixel(2, 2)[0] == float(0.5f + 1e-5f));
  }
  SECTION("constant bias on depth16unorm: r = 2^-16") {
    auto depth = depthTex(h, TextureFormat::Depth16Unorm);
    auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
    pd.depthStencil = DepthStencilState{TextureFormat::Depth16Unorm, true, CompareFunction::Always};
    pd.depthStencil->depthBias = 3;
    h.draw(color, pd, h.vertices(quad(-1, -1, 1, 1, 0.25f, 1, 1, 1, 1)), 6, {}, depth, 1.0f);
    double expected = std::floor((0.25 + 3.0 / 65536.0) * 65535.0 + 0.5) / 65535.0;
    REQUIRE(h.read(depth).pixel(1, 1)[0] == Approx(expected).margin(1e-9));
  }
  SECTION("slope-scaled bias uses max(|dz/dx|, |dz/dy|) in framebuffer units") {
    auto depth = depthTex(h);
    auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
    pd.depthStencil = DepthStencilState{TextureFormat::Depth32Float, true, CompareFunction::Always};
    pd.depthStencil->depthBiasSlopeScale = 2.0f;
    // z goes from 0.2 at x = -1 to 0.6 at x = +1 over 4 pixels: dz/dx = 0.1 per pixel.
    std::vector<ColorVertex> v = {{-1, -1, 0.2f, 1, 1, 1, 1, 1}, {1, -1, 0.6f, 1, 1, 1, 1, 1},
                                  {1, 1, 0.6f, 1, 1, 1, 1, 1},   {-1, -1, 0.2f, 1, 1, 1, 1, 1},
                                  {1, 1, 0.6f, 1, 1, 1, 1, 1},   {-1, 1, 0.2f, 1, 1, 1, 1, 1}};
    h.draw(color, pd, h.vertices(v), 6, {}, depth, 1.0f);
    double zAtPixel1 = 0.2 + 0.4 * (1.5 / 4.0);
    REQUIRE(h.read(depth).pixel(1, 2)[0] == Approx(zAtPixel1 + 2.0 * 0.1).margin(1e-6));
  }
}

TEST_CASE("stencil test, reference, masks and operations", "[raster][stencil]") {
  Harness h;
  auto color = h.target(4, 4);
  auto ds = depthTex(h, TextureFormat::Depth24PlusStencil8);
  auto stencilOf = [&](uint32_t x, uint32_t y) {
    auto buf = h.device->createBuffer({"s", 256 * 4, BufferUsage::CopyDst | BufferUsage::MapRead});
    auto enc = h.device->createCommandEncoder();
    ImageCopyTexture src{ds};
    src.aspect = TextureAspect::StencilOnly;
    enc->copyTextureToBuffer(src, {buf, 0, 256, 4}, {4, 4, 1});
    h.device->queue().submit({enc->finish()});
    buf->mapAsync(MapMode::Read);
    uint8_t v = uint8_t(buf->getMappedRange()[y * 256 + x]);
    buf->unmap();
    return v;
  };
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
  DepthStencilState st{TextureFormat::Depth24PlusStencil8, false, CompareFunction::Always};
  st.stencilFront = st.stencilBack = {CompareFunction::Always, StencilOperation::Keep,
                                      StencilOperation::Keep, StencilOperation::Replace};
  pd.depthStencil = st;
  // Left half: write 7.
  h.draw(color, pd, h.vertices(quad(-1, -1, 0, 1, 0.5f, 1, 1, 1, 1)), 6, {}, ds, 1.0f,
         [](RenderPassEncoder& p) { p.setStencilReference(7); });
  REQUIRE(stencilOf(0, 0) == 7);
  REQUIRE(stencilOf(3, 0) == 0);
  // Second pass loads the stencil: Equal 7 passes only on the left; IncrementClamp there.
  auto pipeline = [&](CompareFunction cmp, StencilOperation pass) {
    auto p2 = h.colorPipeline(TextureFormat::RGBA8Unorm);
    DepthStencilState s2{TextureFormat::Depth24PlusStencil8, false, CompareFunction::Always};
    s2.stencilFront = s2.stencilBack = {cmp, StencilOperation::Zero, StencilOperation::Keep, pass};
    p2.depthStencil = s2;
    return h.device->createRenderPipeline(p2);
  };
  auto enc = h.device->createCommandEncoder();
  RenderPassColorAttachment ca;
  ca.view = color->createView();
  ca.loadOp = LoadOp::Clear, ca.storeOp = StoreOp::Store;
  RenderPassDepthStencilAttachment da;
  da.view = ds->createView();
  da.depthLoadOp = LoadOp::Load, da.depthStoreOp = StoreOp::Store;
  da.stencilLoadOp = LoadOp::Load, da.stencilStoreOp = StoreOp::Store;
  auto pass = enc->beginRenderPass({"stencil", {ca}, da});
  pass->setPipeline(pipeline(CompareFunction::Equal, StencilOperation::IncrementClamp));
  pass->setStencilReference(7);
  pass->setVertexBuffer(0, h.vertices(quad(-1, -1, 1, 1, 0.5f, 1, 1, 1, 1)));
  pass->draw(6);
  pass->end();
  h.device->queue().submit({enc->finish()});
  REQUIRE(stencilOf(0, 0) == 8); // passed: incremented
  REQUIRE(stencilOf(3, 0) == 0); // failed: failOp Zero on 0
  Image c = h.read(color);
  REQUIRE(c.pixel(0, 0)[0] == 1.0f);
  REQUIRE(c.pixel(3, 0)[0] == 0.0f);
}

TEST_CASE("blending: every factor and operation against an independent evaluation",
          "[raster][blend]") {
  const BlendFactor factors[] = {BlendFactor::Zero,
                                 BlendFactor::One,
                                 BlendFactor::Src,
                                 BlendFactor::OneMinusSrc,
                                 BlendFactor::SrcAlpha,
                                 BlendFactor::OneMinusSrcAlpha,
                                 BlendFactor::Dst,
                                 BlendFactor::OneMinusDst,
                                 BlendFactor::DstAlpha,
                                 BlendFactor::OneMinusDstAlpha,
                                 BlendFactor::SrcAlphaSaturated,
                                 BlendFactor::Constant,
                                 BlendFactor::OneMinusConstant};
  const BlendOperation ops[] = {BlendOperation::Add, BlendOperation::Subtract,
                                BlendOperation::ReverseSubtract, BlendOperation::Min,
                                BlendOperation::Max};
  const double src[4] = {0.8, 0.4, 0.2, 0.6}, dst[4] = {0.25, 0.5, 0.75, 0.5},
               k[4] = {0.3, 0.6, 0.9, 0.2};
  auto factor = [&](BlendFactor f, int c) -> double {
    switch (f) {
    case BlendFactor::Zero:
      return 0;
    case BlendFactor::One:
      return 1;
    case BlendFactor::Src:
      return src[c];
    case BlendFactor::OneMinusSrc:
      return 1 - src[c];
    case BlendFactor::SrcAlpha:
      return src[3];
    case BlendFactor::OneMinusSrcAlpha:
      return 1 - src[3];
    case BlendFactor::Dst:
      return dst[c];
    case BlendFactor::OneMinusDst:
      return 1 - dst[c];
    case BlendFactor::DstAlpha:
      return dst[3];
    case BlendFactor::OneMinusDstAlpha:
      return 1 - dst[3];
    case BlendFactor::SrcAlphaSaturated:
      return c == 3 ? 1 : std::min(src[3], 1 - dst[3]);
    case BlendFactor::Constant:
      return k[c];
    case BlendFactor::OneMinusConstant:
      return 1 - k[c];
    }
    return 0;
  };
  Harness h;
  auto t = h.target(2, 2, TextureFormat::RGBA16Float);
  auto vb = h.vertices(
      quad(-1, -1, 1, 1, 0.5f, float(src[0]), float(src[1]), float(src[2]), float(src[3])));
  for (auto op : ops)
    for (auto sf : factors)
      for (auto df : factors) {
        if ((op == BlendOperation::Min || op == BlendOperation::Max) &&
            (sf != BlendFactor::One || df != BlendFactor::One))
          continue; // WebGPU requires factors One for min/max
        auto pd = h.colorPipeline(TextureFormat::RGBA16Float);
        BlendState b;
        b.color = b.alpha = {op, sf, df};
        pd.fragment->targets[0].blend = b;
        h.draw(t, pd, vb, 6, {dst[0], dst[1], dst[2], dst[3]}, nullptr, 1,
               [&](RenderPassEncoder& p) {
                 p.setBlendConstant({k[0], k[1], k[2], k[3]});
               });
        Image img = h.read(t);
        const float* got = img.pixel(0, 0);
        for (int c = 0; c < 4; ++c) {
          double s = src[c] * factor(sf, c), d = dst[c] * factor(df, c);
          double e = op == BlendOperation::Add               ? s + d
                     : op == BlendOperation::Subtract        ? s - d
                     : op == BlendOperation::ReverseSubtract ? d - s
                     : op == BlendOperation::Min             ? std::min(src[c], dst[c])
                                                             : std::max(src[c], dst[c]);
          INFO("op " << int(op) << " src " << int(sf) << " dst " << int(df) << " channel " << c);
          // rgba16float stores 11 significant bits: relative error <= 2^-11, plus the
          // half-precision rounding of the clear value and the source.
          REQUIRE(got[c] == Approx(e).margin(2e-3));
        }
      }
}

TEST_CASE("unorm targets clamp the blend source and constant to 0..1", "[raster][blend]") {
  Harness h;
  auto t = h.target(2, 2, TextureFormat::RGBA8Unorm);
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
  BlendState b;
  b.color = b.alpha = {BlendOperation::Subtract, BlendFactor::One, BlendFactor::Constant};
  pd.fragment->targets[0].blend = b;
  // src 2.0 clamps to 1; constant 3 clamps to 1; dst 0.5 is stored as 128/255:
  // 1 * 1 - (128/255) * 1 = 127/255. Without the clamps the result would be 2 - 3 * 128/255 < 0.
  h.draw(t, pd, h.vertices(quad(-1, -1, 1, 1, 0.5f, 2, 2, 2, 2)), 6, {0.5, 0.5, 0.5, 0.5}, nullptr,
         1, [](RenderPassEncoder& p) {
           p.setBlendConstant({3, 3, 3, 3});
         });
  REQUIRE(h.read(t).pixel(0, 0)[0] == Approx(127.0 / 255.0).margin(1e-6));
}

TEST_CASE("sRGB targets blend in linear space and encode on write", "[raster][blend][srgb]") {
  Harness h;
  auto t = h.target(2, 2, TextureFormat::RGBA8UnormSrgb);
  auto pd = h.colorPipeline(TextureFormat::RGBA8UnormSrgb);
  BlendState b;
  b.color = b.alpha = {BlendOperation::Add, BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha};
  pd.fragment->targets[0].blend = b;
  h.draw(t, pd, h.vertices(quad(-1, -1, 1, 1, 0.5f, 1, 1, 1, 0.5f)), 6, {0, 0, 0, 1});
  auto bytes = h.readBytes(t);
  // Linear 0.5 encodes to sRGB 0.7354 -> byte 188 (a naive blend of encoded values gives 128).
  REQUIRE(int(bytes[0]) == 188);
}

TEST_CASE("write masks keep unmasked channels", "[raster][blend]") {
  Harness h;
  auto t = h.target(2, 2);
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
  pd.fragment->targets[0].writeMask = ColorWrite::Red | ColorWrite::Alpha;
  h.draw(t, pd, h.vertices(quad(-1, -1, 1, 1, 0.5f, 1, 1, 1, 1)), 6, {0.2, 0.4, 0.6, 0.0});
  auto bytes = h.readBytes(t);
  REQUIRE(bytes[0] == 255);
  REQUIRE(bytes[1] == 102);
  REQUIRE(bytes[2] == 153);
  REQUIRE(bytes[3] == 255);
}

TEST_CASE("loadOp load keeps contents; storeOp discard leaves zeros", "[raster][loadstore]") {
  Harness h;
  auto t = h.target(4, 4);
  auto vb = h.vertices(quad(-1, -1, 0, 1, 0.5f, 1, 1, 1, 1));
  h.draw(t, h.colorPipeline(TextureFormat::RGBA8Unorm), vb, 6, {0, 0, 1, 1});
  auto enc = h.device->createCommandEncoder();
  RenderPassColorAttachment ca;
  ca.view = t->createView();
  ca.loadOp = LoadOp::Load, ca.storeOp = StoreOp::Store;
  enc->beginRenderPass({"load", {ca}, {}})->end();
  h.device->queue().submit({enc->finish()});
  Image img = h.read(t);
  REQUIRE(img.pixel(0, 0)[0] == 1.0f); // drawn half kept
  REQUIRE(img.pixel(3, 0)[2] == 1.0f); // cleared half kept
  auto enc2 = h.device->createCommandEncoder();
  ca.storeOp = StoreOp::Discard;
  enc2->beginRenderPass({"discard", {ca}, {}})->end();
  h.device->queue().submit({enc2->finish()});
  auto bytes = h.readBytes(t);
  for (uint8_t b : bytes) REQUIRE(b == 0);
}

TEST_CASE("fragments that discard or write frag_depth are merged accordingly", "[raster][depth]") {
  Harness h;
  auto color = h.target(4, 4);
  auto depth = depthTex(h);
  // Alpha 0.25 discards (< 0.5); alpha 0.75 is written, with frag_depth = alpha.
  auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm, "vs_color", "fs_discard");
  h.draw(color, pd, h.vertices(quad(-1, -1, 1, 1, 0.5f, 1, 0, 0, 0.25f)), 6, {0, 1, 0, 1});
  REQUIRE(h.read(color).pixel(1, 1)[1] == 1.0f);
  auto pd2 = h.colorPipeline(TextureFormat::RGBA8Unorm, "vs_color", "fs_depth");
  pd2.depthStencil = DepthStencilState{TextureFormat::Depth32Float, true, CompareFunction::Always};
  h.draw(color, pd2, h.vertices(quad(-1, -1, 1, 1, 0.5f, 1, 0, 0, 0.75f)), 6, {}, depth, 1.0f);
  REQUIRE(h.read(depth).pixel(2, 2)[0] == 0.75f);
}

// The early depth test (before shading) is an optimisation: it must drop exactly the fragments
// the merge's depth test would fail. Pixel history turns it off for the whole pass, so the same
// frame with a history recorder attached is the reference. The target is 61 pixels wide, so some
// 8x8 blocks straddle the right edge (tested pixel by pixel) and the rest are tested by rows.
TEST_CASE("the early depth test drops exactly the fragments the merge's depth test fails",
          "[raster][depth]") {
  const uint32_t W = 61, H = 37;
  // Overlapping triangles, deterministic (a linear congruential sequence), depths on a coarse grid
  // so that equal depths (ties for Equal and LessEqual) occur.
  uint32_t state = 12345;
  auto next = [&] { return (state = state * 1664525u + 1013904223u) >> 8; };
  std::vector<ColorVertex> tris;
  for (int i = 0; i < 90; ++i) {
    const float z = float(next() % 9) / 8.0f;
    for (int k = 0; k < 3; ++k) {
      const float x = float(next() % 2001) / 1000.0f - 1.0f,
                  y = float(next() % 2001) / 1000.0f - 1.0f;
      // Depth varies across some triangles (slopes for the bias), constant across others.
      const float zk = i % 2 ? z : std::min(1.0f, z + 0.05f * float(k));
      tris.push_back(
          {x, y, zk, 1.0f, float(i % 7) / 6.0f, float(i % 5) / 4.0f, float(i % 3) / 2.0f, 1.0f});
    }
  }
  struct Variant {
    CompareFunction fn;
    float clear;
    int32_t bias;
    float slope;
    bool narrowRange;
  };
  const Variant variants[] = {{CompareFunction::Less, 1.0f, 0, 0.0f, false},
                              {CompareFunction::LessEqual, 1.0f, 0, 0.0f, false},
                              {CompareFunction::Greater, 0.0f, 0, 0.0f, false},
                              {CompareFunction::GreaterEqual, 0.0f, 0, 0.0f, true},
                              {CompareFunction::Equal, 0.5f, 0, 0.0f, false},
                              {CompareFunction::NotEqual, 0.5f, 0, 0.0f, false},
                              {CompareFunction::Less, 1.0f, 1000, 2.0f, true}};
  for (const Variant& v : variants) {
    std::vector<uint8_t> color[2], depth[2];
    for (int withHistory = 0; withHistory < 2; ++withHistory) {
      Harness h(2);
      PixelHistoryRecorder hist(0, 0);
      if (withHistory) rasterizerOf(*h.device)->setPixelHistory(&hist);
      auto target = h.target(W, H);
      TextureDescriptor d;
      d.size = {W, H, 1};
      d.format = TextureFormat::Depth32Float;
      d.usage = TextureUsage::RenderAttachment | TextureUsage::CopySrc;
      auto z = h.device->createTexture(d);
      auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
      pd.depthStencil = DepthStencilState{TextureFormat::Depth32Float, true, v.fn};
      pd.depthStencil->depthBias = v.bias, pd.depthStencil->depthBiasSlopeScale = v.slope;
      h.draw(target, pd, h.vertices(tris), uint32_t(tris.size()), {0, 0, 0, 1}, z, v.clear,
             [&](RenderPassEncoder& p) {
               if (v.narrowRange) p.setViewport(0, 0, float(W), float(H), 0.25f, 0.75f);
             });
      color[withHistory] = h.readBytes(target), depth[withHistory] = h.readBytes(z);
    }
    INFO("compare function " << int(v.fn) << ", bias " << v.bias);
    REQUIRE(color[0] == color[1]);
    REQUIRE(depth[0] == depth[1]);
    // The frame is not trivial: some fragments landed and some failed.
    REQUIRE(std::count(color[0].begin(), color[0].end(), uint8_t(0)) <
            std::ptrdiff_t(color[0].size()));
  }
}

namespace {
// Values base..base+15 as the 16 lanes of four channels, rotated per channel so that the
// channels of a lane differ.
void lanesOf(const std::vector<float>& values, size_t base, F32<16> (&color)[4]) {
  for (int c = 0; c < 4; ++c)
    for (int l = 0; l < 16; ++l) color[c][l] = values[base + (size_t(l) + 5 * size_t(c)) % 16];
}
} // namespace

// The SIMD path encodes rgba16float targets 16 lanes at a time (by vcvtps2ph on x86-64-v4 CPUs,
// with NaNs made floatToHalf's quiet NaN): every value must encode as floatToHalf encodes it
// (which tests/core/half_test.cpp checks against an independent decode). Values: a sweep of bit
// patterns of every sign and exponent, the rounding midpoints of every finite half and the floats
// just above them, NaNs with payloads, the subnormal and overflow edges.
TEST_CASE("16-lane rgba16float encode equals floatToHalf lane by lane", "[raster][half]") {
  std::vector<float> values;
  for (uint64_t bits = 0; bits <= 0xffffffffu; bits += 65521)
    values.push_back(std::bit_cast<float>(uint32_t(bits)));
  for (uint32_t h = 0; h < 0x7bff; ++h) {
    const float a = halfToFloat(uint16_t(h)), b = halfToFloat(uint16_t(h + 1));
    const float mid = float((double(a) + double(b)) / 2); // exact: halves have 11 significant bits
    values.insert(values.end(), {mid, -mid, std::nextafter(mid, 1e9f), std::nextafter(mid, -1e9f)});
  }
  for (uint32_t nan :
       {0x7f800001u, 0x7fc00000u, 0x7fffffffu, 0xffbfffffu, 0x7f802000u, 0xffc01234u})
    values.push_back(std::bit_cast<float>(nan));
  values.insert(values.end(),
                {0.0f, -0.0f, 0x1p-24f, 0x1p-25f, 0x1.8p-25f, 0x1p-26f, 0x1p-14f, 0x1.ffcp-15f,
                 65504.0f, 65519.0f, 65520.0f, -65520.0f, 1e30f, INFINITY, -INFINITY, 1e-40f});
  while (values.size() % 16) values.push_back(1.0f);
  size_t mismatches = 0;
  for (size_t base = 0; base < values.size(); base += 16) {
    F32<16> color[4];
    lanesOf(values, base, color);
    std::byte packed[16 * 8];
    raster::encodeLanes<16>(TextureFormat::RGBA16Float, color, packed);
    for (int l = 0; l < 16; ++l)
      for (int c = 0; c < 4; ++c) {
        uint16_t got;
        std::memcpy(&got, packed + 8 * l + 2 * c, 2);
        if (got != floatToHalf(color[c][l])) ++mismatches;
      }
  }
  REQUIRE(values.size() > 150000);
  REQUIRE(mismatches == 0);
}

// The SIMD path encodes rgba8unorm, rgba8unorm-srgb and r8unorm targets 16 lanes at a time (in
// integer arithmetic and by gathers on x86-64-v4 CPUs): every value must encode as floatToUnorm
// (the exact double product) and linearToSrgb8 encode it (tests/core/format_test.cpp checks the
// latter against the sRGB formula). Values: every top-16-bit pattern (so every bucket and
// exponent, of both signs, the NaNs and infinities among them) with low halves at both ends and
// in between; every sRGB threshold and every unorm rounding midpoint (2k + 1) / 510, each with
// its neighbours; the ends of the range.
TEST_CASE("16-lane 8-bit unorm and sRGB encodes equal floatToUnorm and linearToSrgb8 lane by lane",
          "[raster][srgb]") {
  std::vector<float> values;
  for (uint32_t top = 0; top <= 0xffffu; ++top)
    for (uint32_t low : {0x0000u, 0x0001u, 0x7fffu, 0x8000u, 0xa5a5u, 0xffffu})
      values.push_back(std::bit_cast<float>(top << 16 | low));
  const auto around = [&](float t) {
    values.insert(values.end(),
                  {std::nextafter(std::nextafter(t, -1.0f), -1.0f), std::nextafter(t, -1.0f), t,
                   std::nextafter(t, 2.0f), std::nextafter(std::nextafter(t, 2.0f), 2.0f)});
  };
  for (int k = 0; k < 256; ++k) around(srgb8EncodeThresholds()[k]);
  for (int k = 0; k < 255; ++k) around(float((2.0 * k + 1.0) / 510.0));
  values.insert(values.end(), {0.0f, -0.0f, 1.0f, 0x1p-149f, 0x1p-9f, 0x1p-8f, INFINITY, -INFINITY,
                               std::nanf("")});
  while (values.size() % 16) values.push_back(0.5f);
  for (const TextureFormat format :
       {TextureFormat::RGBA8Unorm, TextureFormat::RGBA8UnormSrgb, TextureFormat::R8Unorm}) {
    const bool srgb = format == TextureFormat::RGBA8UnormSrgb;
    const int channels = format == TextureFormat::R8Unorm ? 1 : 4;
    size_t mismatches = 0;
    for (size_t base = 0; base < values.size(); base += 16) {
      F32<16> color[4];
      lanesOf(values, base, color);
      std::byte
          packed[16 * 16]; // room for any format's 16 texels (the format is not a constant here)
      raster::encodeLanes<16>(format, color, packed);
      for (int l = 0; l < 16; ++l)
        for (int c = 0; c < channels; ++c) {
          const uint8_t want =
              srgb && c < 3 ? linearToSrgb8(color[c][l]) : uint8_t(floatToUnorm(color[c][l], 8));
          if (uint8_t(packed[channels * l + c]) != want) ++mismatches;
        }
    }
    INFO(toString(format));
    REQUIRE(values.size() > 395000);
    REQUIRE(mismatches == 0);
  }
}
