// The early depth test (DrawData::MergePlan::earlyDepth) drops fragments before they are shaded;
// with it off (RasterOptions::earlyDepth) the output merge tests each fragment after its shader
// ran, through its own code (depthStep, compare, storedDepth). The two must give the same frame,
// colour and depth, bit for bit, for every compare function, on the depth formats the early test
// reads in two ways (whole quads on depth32float as two rows of floats, other quads and formats
// pixel by pixel).
#include "raster/rasterizer.hpp"
#include "support/render_helpers.hpp"

#include <catch2/catch.hpp>

using namespace tessera;
using namespace tessera::test;

namespace {
constexpr uint32_t kW = 67, kH = 45; // odd: quads cut by the right and bottom edges

// Triangles of 2 to 40 pixels across, in piles around random centres (each pixel is covered
// several times), at depths on a grid of eighths (ties for Equal, NotEqual, LessEqual), both
// windings, and a few tilted ones whose depth varies across them.
std::vector<ColorVertex> piledTriangles() {
  uint32_t state = 777;
  const auto unit = [&] {
    state = state * 1664525u + 1013904223u;
    return float(state >> 8) / 16777216.0f;
  };
  std::vector<ColorVertex> v;
  for (int i = 0; i < 600; ++i) {
    const float cx = unit() * 2.2f - 1.1f, cy = unit() * 2.2f - 1.1f;
    const float size = (i % 4 == 0 ? 40.0f : 2.0f + 10.0f * unit()) / float(kW);
    const float z = float(int(unit() * 8.0f)) / 8.0f;
    const bool tilted = i % 7 == 0;
    for (int k = 0; k < 3; ++k) {
      const float zk = tilted ? std::min(1.0f, z + 0.3f * unit()) : z;
      v.push_back({cx + size * (unit() * 2.0f - 1.0f), cy + size * (unit() * 2.0f - 1.0f), zk, 1.0f,
                   unit(), unit(), unit(), 1.0f});
    }
  }
  return v;
}

struct Frame {
  std::vector<uint8_t> color, depth;
  uint64_t quads = 0; // quads shaded
};

Frame render(bool early, bool simd, TextureFormat depthFormat, CompareFunction compare,
             float clearDepth) {
  Harness h(2, simd);
  rasterizerOf(*h.device)->options().earlyDepth = early;
  const auto vertices = piledTriangles();
  auto color = h.target(kW, kH, TextureFormat::RGBA16Float);
  TextureDescriptor d;
  d.size = {kW, kH, 1};
  d.format = depthFormat;
  d.usage = TextureUsage::RenderAttachment | TextureUsage::CopySrc;
  auto depth = h.device->createTexture(d);
  auto pd = h.colorPipeline(TextureFormat::RGBA16Float);
  pd.primitive.cullMode = CullMode::None;
  pd.depthStencil = DepthStencilState{depthFormat, true, compare};
  h.draw(color, pd, h.vertices(vertices), uint32_t(vertices.size()), {0.1, 0.2, 0.3, 1.0}, depth,
         clearDepth);
  return {h.readBytes(color), h.readBytes(depth), rasterizerOf(*h.device)->stats().fragments.quads};
}
} // namespace

TEST_CASE("the early depth test gives the frame the output merge's own test gives",
          "[raster][depth]") {
  const CompareFunction compares[] = {CompareFunction::Less,    CompareFunction::LessEqual,
                                      CompareFunction::Greater, CompareFunction::GreaterEqual,
                                      CompareFunction::Equal,   CompareFunction::NotEqual,
                                      CompareFunction::Never};
  for (TextureFormat format : {TextureFormat::Depth32Float, TextureFormat::Depth16Unorm})
    for (CompareFunction compare : compares)
      for (bool simd : {true, false}) {
        // Greater tests pass against a clear to 0, the others against 1; Equal against 0, which
        // both formats hold exactly (the triangles at depth 0 pass).
        const bool towardZero = compare == CompareFunction::Greater ||
                                compare == CompareFunction::GreaterEqual ||
                                compare == CompareFunction::Equal;
        const float clear = towardZero ? 0.0f : 1.0f;
        INFO("format " << int(format) << " compare " << int(compare) << " simd " << simd);
        const Frame late = render(false, simd, format, compare, clear);
        const Frame early = render(true, simd, format, compare, clear);
        REQUIRE(early.color == late.color);
        REQUIRE(early.depth == late.depth);
        // Not vacuous: the early test dropped quads the late one shaded (Never: all of them),
        // and the frames hold more than the clear.
        CHECK(early.quads < late.quads);
        if (compare != CompareFunction::Never) {
          const Frame cleared = render(true, simd, format, CompareFunction::Never, clear);
          CHECK(early.color != cleared.color);
        }
      }
}
