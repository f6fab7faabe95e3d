// The top-left fill rule and watertightness: with additive blending, meshes of triangles with
// random subpixel vertices hit every covered pixel exactly once.
#include "support/render_helpers.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

using namespace tessera;
using namespace tessera::test;

namespace {
RenderPipelineDescriptor additive(Harness& h, const std::string& vs = "vs_color",
                                  const std::string& fs = "fs_color") {
  auto pd = h.colorPipeline(TextureFormat::RGBA16Float, vs, fs);
  BlendState b;
  b.color = {BlendOperation::Add, BlendFactor::One, BlendFactor::One};
  b.alpha = b.color;
  pd.fragment->targets[0].blend = b;
  return pd;
}
// Framebuffer pixel coordinates -> clip space for a W x H target.
ColorVertex at(float fx, float fy, uint32_t W, uint32_t H) {
  return {fx / W * 2 - 1, 1 - fy / H * 2, 0.5f, 1, 1, 0, 0, 1};
}
} // namespace

TEST_CASE("a jittered grid mesh covers each interior pixel exactly once", "[raster][fill]") {
  const uint32_t W = 64, H = 64, N = 12;
  std::mt19937 rng(1234);
  std::uniform_real_distribution<float> jitter(-1.7f, 1.7f);
  for (int trial = 0; trial < 4; ++trial) {
    Harness h(trial % 2 ? 2 : 1);
    // Grid vertices with random subpixel offsets (interior only, so the hull is a rectangle).
    std::vector<std::vector<std::pair<float, float>>> g(
        N + 1, std::vector<std::pair<float, float>>(N + 1));
    for (uint32_t j = 0; j <= N; ++j)
      for (uint32_t i = 0; i <= N; ++i) {
        float x = 4 + i * 56.0f / N, y = 4 + j * 56.0f / N;
        if (i > 0 && i < N) x += jitter(rng);
        if (j > 0 && j < N) y += jitter(rng);
        g[j][i] = {x, y};
      }
    std::vector<ColorVertex> v;
    for (uint32_t j = 0; j < N; ++j)
      for (uint32_t i = 0; i < N; ++i) {
        auto p = [&](uint32_t a, uint32_t b) { return at(g[b][a].first, g[b][a].second, W, H); };
        bool flip = (i + j + trial) % 2;
        if (flip)
          v.insert(v.end(),
                   {p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j), p(i + 1, j + 1), p(i, j + 1)});
        else
          v.insert(v.end(),
                   {p(i, j), p(i + 1, j), p(i, j + 1), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1)});
      }
    auto t = h.target(W, H, TextureFormat::RGBA16Float);
    h.draw(t, additive(h), h.vertices(v), uint32_t(v.size()));
    Image img = h.read(t);
    for (uint32_t y = 0; y < H; ++y)
      for (uint32_t x = 0; x < W; ++x) {
        float r = img.pixel(x, y)[0];
        bool inside = x >= 4 && x < 60 && y >= 4 && y < 60; // centres inside [4, 60)
        INFO("pixel " << x << "," << y);
        REQUIRE(r == (inside ? 1.0f : 0.0f));
      }
  }
}

TEST_CASE("a triangle fan with a shared centre leaves no gap and no double hit", "[raster][fill]") {
  const uint32_t W = 48, H = 48;
  Harness h;
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> jitter(-0.49f, 0.49f);
  float cx = 24.3f + jitter(rng), cy = 23.7f + jitter(rng);
  const int K = 29;
  std::vector<std::pair<float, float>> rim;
  for (int k = 0; k < K; ++k) {
    float a = 2 * 3.14159265f * k / K;
    rim.push_back({cx + 18 * std::cos(a) + jitter(rng), cy + 18 * std::sin(a) + jitter(rng)});
  }
  std::vector<ColorVertex> v;
  for (int k = 0; k < K; ++k) {
    auto& a = rim[k];
    auto& b = rim[(k + 1) % K];
    v.insert(v.end(), {at(cx, cy, W, H), at(a.first, a.second, W, H), at(b.first, b.second, W, H)});
  }
  auto t = h.target(W, H, TextureFormat::RGBA16Float);
  h.draw(t, additive(h), h.vertices(v), uint32_t(v.size()));
  Image img = h.read(t);
  int hits = 0;
  for (uint32_t y = 0; y < H; ++y)
    for (uint32_t x = 0; x < W; ++x) {
      float r = img.pixel(x, y)[0];
      REQUIRE((r == 0.0f || r == 1.0f));
      hits += r == 1.0f;
      float dx = x + 0.5f - cx, dy = y + 0.5f - cy;
      if (dx * dx + dy * dy < 15.0f * 15.0f) REQUIRE(r == 1.0f); // well inside the polygon
    }
  REQUIRE(hits > 600);
}

TEST_CASE("samples on an edge belong to the triangle only for top and left edges",
          "[raster][fill]") {
  // Rectangle with edges through pixel centres: x = 2.5 (left, inclusive), x = 5.5 (right,
  // exclusive), y = 2.5 (top, inclusive), y = 5.5 (bottom, exclusive) -> pixels 2..4 x 2..4.
  const uint32_t W = 8, H = 8;
  Harness h;
  std::vector<ColorVertex> v = {at(2.5f, 2.5f, W, H), at(5.5f, 2.5f, W, H), at(5.5f, 5.5f, W, H),
                                at(2.5f, 2.5f, W, H), at(5.5f, 5.5f, W, H), at(2.5f, 5.5f, W, H)};
  auto t = h.target(W, H, TextureFormat::RGBA16Float);
  h.draw(t, additive(h), h.vertices(v), 6);
  Image img = h.read(t);
  for (uint32_t y = 0; y < H; ++y)
    for (uint32_t x = 0; x < W; ++x) {
      bool in = x >= 2 && x <= 4 && y >= 2 && y <= 4;
      INFO("pixel " << x << "," << y);
      REQUIRE(img.pixel(x, y)[0] == (in ? 1.0f : 0.0f));
    }
}

TEST_CASE("the full-screen triangle from vertex_index covers every pixel exactly once",
          "[raster][fullscreen]") {
  for (auto [W, H] : {std::pair<uint32_t, uint32_t>{37, 23}, {128, 72}, {1, 1}}) {
    Harness h;
    RenderPipelineDescriptor pd;
    pd.label = "full-screen";
    pd.vertex.module = h.module;
    pd.vertex.entryPoint = "vs_fullscreen"; // no vertex buffers: draw(3)
    pd.fragment = FragmentState{h.module, "fs_ones", {{TextureFormat::RGBA16Float}}};
    BlendState b;
    b.color = b.alpha = {BlendOperation::Add, BlendFactor::One, BlendFactor::One};
    pd.fragment->targets[0].blend = b;
    auto t = h.target(W, H, TextureFormat::RGBA16Float);
    h.draw(t, pd, nullptr, 3);
    Image img = h.read(t);
    for (uint32_t y = 0; y < H; ++y)
      for (uint32_t x = 0; x < W; ++x) REQUIRE(img.pixel(x, y)[0] == 1.0f);
  }
}
