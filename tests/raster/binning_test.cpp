// Binning, the contract between setup and the tile kernel: every tile a triangle can cover lists
// it, tiles wholly outside one of its edges do not, and every list keeps primitive order. The
// expected bins come from evaluating the edge functions at all four corners of every tile and
// at every pixel centre (raster/primitives.hpp's edgeFunction), not from the binning code.
#include "raster/binning.hpp"
#include "raster/options.hpp"
#include "support/render_helpers.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

using namespace tessera;
using namespace tessera::raster;

namespace {
constexpr uint32_t kBits = 8;               // subpixel bits, as the rasterizer's default
constexpr int64_t kS = int64_t(1) << kBits; // one pixel in fixed point
constexpr int kTilesX = 6, kTilesY = 4;     // a 384 x 256 target
constexpr int kWidth = kTilesX * kTileSize, kHeight = kTilesY * kTileSize;

// A triangle from pixel-space vertices (fixed point, wound so its area is positive) with its
// pixel bounding box clipped to the target, as setup leaves it; the fields binning does not read
// stay zero.
Triangle triangle(double x0, double y0, double x1, double y1, double x2, double y2,
                  uint32_t primitiveId) {
  Triangle t{};
  const double xs[3] = {x0, x1, x2}, ys[3] = {y0, y1, y2};
  for (int i = 0; i < 3; ++i)
    t.x[i] = int32_t(std::lround(xs[i] * double(kS))),
    t.y[i] = int32_t(std::lround(ys[i] * double(kS)));
  if (edgeFunction(t.x[0], t.y[0], t.x[1], t.y[1], t.x[2], t.y[2]) < 0)
    std::swap(t.x[1], t.x[2]), std::swap(t.y[1], t.y[2]);
  const auto [xmin, xmax] = std::minmax({t.x[0], t.x[1], t.x[2]});
  const auto [ymin, ymax] = std::minmax({t.y[0], t.y[1], t.y[2]});
  t.minX = std::max<int32_t>(0, xmin >> kBits),
  t.maxX = std::min<int32_t>(kWidth - 1, xmax >> kBits);
  t.minY = std::max<int32_t>(0, ymin >> kBits),
  t.maxY = std::min<int32_t>(kHeight - 1, ymax >> kBits);
  t.primitiveId = primitiveId;
  return t;
}

// Edge i of t (from vertex i + 1 to vertex i + 2) at the fixed-point point (X, Y).
int64_t edgeAtPoint(const Triangle& t, int i, int64_t X, int64_t Y) {
  const int a = (i + 1) % 3, b = (i + 2) % 3;
  return edgeFunction(t.x[a], t.y[a], t.x[b], t.y[b], X, Y);
}

// Whether some pixel centre of tile (tx, ty) inside t's box is inside (or on) all three edges.
bool coversAPixel(const Triangle& t, int tx, int ty) {
  for (int y = std::max(ty * kTileSize, t.minY); y <= std::min((ty + 1) * kTileSize - 1, t.maxY);
       ++y)
    for (int x = std::max(tx * kTileSize, t.minX); x <= std::min((tx + 1) * kTileSize - 1, t.maxX);
         ++x) {
      const int64_t X = x * kS + kS / 2, Y = y * kS + kS / 2;
      if (edgeAtPoint(t, 0, X, Y) >= 0 && edgeAtPoint(t, 1, X, Y) >= 0 &&
          edgeAtPoint(t, 2, X, Y) >= 0)
        return true;
    }
  return false;
}

// Whether the closed rectangle of tile (tx, ty) lies wholly outside one edge of t: that edge is
// negative at all four corners.
bool outsideOneEdge(const Triangle& t, int tx, int ty) {
  const int64_t xs[2] = {int64_t(tx) * kTileSize * kS, int64_t(tx + 1) * kTileSize * kS};
  const int64_t ys[2] = {int64_t(ty) * kTileSize * kS, int64_t(ty + 1) * kTileSize * kS};
  for (int i = 0; i < 3; ++i) {
    bool allOut = true;
    for (int64_t X : xs)
      for (int64_t Y : ys) allOut &= edgeAtPoint(t, i, X, Y) < 0;
    if (allOut) return true;
  }
  return false;
}

bool boxMeetsTile(const Triangle& t, int tx, int ty) {
  return t.minX <= (tx + 1) * kTileSize - 1 && t.maxX >= tx * kTileSize &&
         t.minY <= (ty + 1) * kTileSize - 1 && t.maxY >= ty * kTileSize;
}

std::vector<std::vector<const Triangle*>> emptyBins() {
  return std::vector<std::vector<const Triangle*>>(size_t(kTilesX) * kTilesY);
}
bool listed(const std::vector<const Triangle*>& bin, const Triangle& t) {
  return std::find(bin.begin(), bin.end(), &t) != bin.end();
}
} // namespace

TEST_CASE("a tile lists a triangle exactly where its box meets the tile and no edge excludes it",
          "[raster][binning]") {
  // Random triangles over and around the target (some past its edges, some thin slivers).
  std::mt19937 rng(20261218);
  std::uniform_real_distribution<double> px(-40.0, kWidth + 40.0), py(-40.0, kHeight + 40.0);
  std::vector<Triangle> tris;
  for (uint32_t i = 0; i < 300; ++i) {
    Triangle t = triangle(px(rng), py(rng), px(rng), py(rng), px(rng), py(rng), i);
    if (t.minX > t.maxX || t.minY > t.maxY) continue; // wholly off the target: setup drops it
    if (edgeFunction(t.x[0], t.y[0], t.x[1], t.y[1], t.x[2], t.y[2]) == 0) continue;
    tris.push_back(t);
  }
  REQUIRE(tris.size() > 200);
  auto bins = emptyBins();
  binTriangles(tris, kTilesX, kBits, bins);
  int rejected = 0;
  for (const Triangle& t : tris)
    for (int ty = 0; ty < kTilesY; ++ty)
      for (int tx = 0; tx < kTilesX; ++tx) {
        const auto& bin = bins[size_t(ty) * kTilesX + tx];
        const bool expected = boxMeetsTile(t, tx, ty) && !outsideOneEdge(t, tx, ty);
        INFO("triangle " << t.primitiveId << ", tile " << tx << "," << ty);
        CHECK(listed(bin, t) == expected);
        // The contract the tile kernel relies on: no covered pixel's tile misses the triangle.
        if (coversAPixel(t, tx, ty)) CHECK(listed(bin, t));
        rejected += boxMeetsTile(t, tx, ty) && !expected;
      }
  CHECK(rejected > 0); // the random set has triangles whose box meets tiles they cannot cover
}

TEST_CASE("bins keep primitive order across draws binned in order", "[raster][binning]") {
  // Two draws of overlapping triangles (a fan around the target's centre), binned draw by draw.
  std::vector<Triangle> draws[2];
  uint32_t id = 0;
  for (auto& draw : draws)
    for (int k = 0; k < 12; ++k) {
      const double a0 = k * 0.5236, a1 = (k + 1) * 0.5236; // 30 degrees each
      draw.push_back(triangle(kWidth / 2.0, kHeight / 2.0, kWidth / 2.0 + 300 * std::cos(a0),
                              kHeight / 2.0 + 300 * std::sin(a0), kWidth / 2.0 + 300 * std::cos(a1),
                              kHeight / 2.0 + 300 * std::sin(a1), id++));
    }
  auto bins = emptyBins();
  for (const auto& draw : draws) binTriangles(draw, kTilesX, kBits, bins);
  for (const auto& bin : bins) {
    // The fan covers the whole target (its chords stay 290 pixels from the centre, the corners
    // 231), so every tile lists triangles of both draws, the first draw's first.
    REQUIRE(!bin.empty());
    CHECK(bin.front()->primitiveId < 12);
    CHECK(bin.back()->primitiveId >= 12);
    for (size_t i = 1; i < bin.size(); ++i) CHECK(bin[i - 1]->primitiveId < bin[i]->primitiveId);
  }
}

TEST_CASE("a triangle inside one tile is listed by that tile alone", "[raster][binning]") {
  const std::vector<Triangle> tris = {triangle(70.2, 70.7, 100.5, 72.0, 80.0, 120.9, 0)};
  auto bins = emptyBins();
  binTriangles(tris, kTilesX, kBits, bins);
  for (int ty = 0; ty < kTilesY; ++ty)
    for (int tx = 0; tx < kTilesX; ++tx)
      CHECK(bins[size_t(ty) * kTilesX + tx].size() == size_t(tx == 1 && ty == 1));
}

TEST_CASE("draws whose geometry runs in chunks on several threads keep primitive order in every "
          "tile",
          "[raster][binning]") {
  // Overlapping rectangles, one draw each, with no blending and no depth: each pixel shows the
  // last draw that covers it, worked out here from the rectangles. Their edges lie on pixel
  // edges (no centre is on one), they span several tiles of a 200 x 150 target, and their
  // triangle counts differ by a hundredfold (rectangles of 1 to 10 x 10 cells), so the chunks of
  // draws (render_pass.cpp) get uneven shares; some draws are off the target (no triangles).
  constexpr uint32_t W = 200, H = 150;
  constexpr int kDraws = 61;
  std::mt19937 rng(61);
  std::uniform_int_distribution<int> corner(-20, 210), size(1, 120), cells(1, 10);
  std::vector<test::ColorVertex> v;
  std::vector<uint32_t> first, count;
  std::vector<int> expected(W * H, -1); // the last draw covering each pixel
  for (int d = 0; d < kDraws; ++d) {
    const int x0 = corner(rng), y0 = corner(rng);
    const int x1 = x0 + size(rng), y1 = y0 + size(rng);
    const bool off = d % 13 == 5; // wholly left of the target
    const int ox = off ? -400 : 0;
    const int n = cells(rng);
    first.push_back(uint32_t(v.size()));
    const float r = float(d + 1) / 255.0f, g = float((d * 37) % 256) / 255.0f;
    const auto at = [&](double px, double py) {
      return test::ColorVertex{float(px / W * 2 - 1), float(1 - py / H * 2), 0.5f, 1, r, g, 0, 1};
    };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double ax = ox + x0 + (x1 - x0) * double(i) / n,
                     bx = ox + x0 + (x1 - x0) * double(i + 1) / n;
        const double ay = y0 + (y1 - y0) * double(j) / n, by = y0 + (y1 - y0) * double(j + 1) / n;
        v.insert(v.end(), {at(ax, ay), at(bx, ay), at(bx, by), at(ax, ay), at(bx, by), at(ax, by)});
      }
    count.push_back(uint32_t(v.size()) - first.back());
    if (!off)
      for (int py = std::max(y0, 0); py < std::min(y1, int(H)); ++py)
        for (int px = std::max(x0, 0); px < std::min(x1, int(W)); ++px) expected[py * W + px] = d;
  }
  for (uint32_t threads : {1u, 2u, 3u, 7u}) {
    INFO("threads " << threads);
    test::Harness h(threads);
    auto color = h.target(W, H);
    auto pd = h.colorPipeline(TextureFormat::RGBA8Unorm);
    pd.primitive.cullMode = CullMode::None;
    auto pipeline = h.device->createRenderPipeline(pd);
    auto vb = h.vertices(v);
    auto enc = h.device->createCommandEncoder();
    auto pass = enc->beginRenderPass({"rectangles", {test::clearStore(color)}, {}});
    pass->setPipeline(pipeline);
    pass->setVertexBuffer(0, vb);
    for (int d = 0; d < kDraws; ++d) pass->draw(count[size_t(d)], 1, first[size_t(d)]);
    pass->end();
    h.device->queue().submit({enc->finish()});
    const std::vector<uint8_t> bytes = h.readBytes(color);
    int wrong = 0;
    for (uint32_t p = 0; p < W * H; ++p) {
      const int d = expected[p];
      const uint8_t r = d < 0 ? 0 : uint8_t(d + 1), g = d < 0 ? 0 : uint8_t((d * 37) % 256);
      wrong += bytes[4 * p] != r || bytes[4 * p + 1] != g;
    }
    CHECK(wrong == 0);
  }
}
