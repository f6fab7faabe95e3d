// fs_ssao's per-sample test and texel (ssaoSampleTexels) against the WGSL's scalar semantics,
// written here from shading/wgsl/ssao.wgsl: `if (c.w <= 0.0) continue`, `any(suv < 0) ||
// any(suv >= 1)` and load_depth's clamp(vec2i(suv * size), 0, size - 1), on the values where a
// vector form can go wrong (exact 1, the largest float below it, -0, NaN, infinities).
#include "shading/shaders/screen_space.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

using namespace tessera;

namespace {

struct Lane {
  float w, u, v;
};

// The WGSL, lane by lane. A NaN suv passes the off-screen test (every comparison with it is
// false); its texel is then whatever i32() of NaN gives, so only its range is checked.
bool onScreen(const Lane& l) {
  return l.w > 0.0f && !(l.u < 0.0f || l.v < 0.0f || l.u >= 1.0f || l.v >= 1.0f);
}
float texelOf(float s, float size) {
  const float p = s * size; // vec2f * vec2f, in f32
  const double t = std::trunc(double(p));
  return float(std::clamp(t, 0.0, double(size) - 1.0));
}

template <int N>
void check(const std::vector<Lane>& lanes, float width, float height) {
  for (size_t base = 0; base < lanes.size(); base += N) {
    F32<N> w, u, v, qx, qy;
    for (int i = 0; i < N; ++i) {
      const Lane& l = lanes[std::min(base + size_t(i), lanes.size() - 1)];
      w[i] = l.w, u[i] = l.u, v[i] = l.v;
    }
    const LaneMask in = shaders::ssaoSampleTexels<N>(w, u, v, width, height, qx, qy);
    for (int i = 0; i < N; ++i) {
      const Lane l{w[i], u[i], v[i]};
      INFO("N " << N << " w " << l.w << " u " << l.u << " v " << l.v << " size " << width << "x"
                << height);
      const bool expected = onScreen(l);
      CHECK(bool((in >> i) & 1u) == expected);
      if (!expected) {
        CHECK(qx[i] == 0.0f);
        CHECK(qy[i] == 0.0f);
        continue;
      }
      if (std::isnan(l.u)) {
        CHECK((qx[i] >= 0.0f && qx[i] <= width - 1 && qx[i] == std::floor(qx[i])));
      } else {
        CHECK(qx[i] == texelOf(l.u, width));
      }
      if (std::isnan(l.v)) {
        CHECK((qy[i] >= 0.0f && qy[i] <= height - 1 && qy[i] == std::floor(qy[i])));
      } else {
        CHECK(qy[i] == texelOf(l.v, height));
      }
    }
  }
}

} // namespace

TEST_CASE("SSAO samples: in front, on screen and their texels, as the WGSL decides",
          "[shading][ssao]") {
  const float inf = std::numeric_limits<float>::infinity(),
              nan = std::numeric_limits<float>::quiet_NaN();
  const float below1 = std::nextafter(1.0f, 0.0f), tiny = std::numeric_limits<float>::denorm_min();
  const std::vector<float> coords = {0.0f, -0.0f, -tiny, tiny, 0.25f, 0.5f, below1,
                                     1.0f, 1.5f,  -0.5f, inf,  -inf,  nan};
  const std::vector<float> ws = {1.0f, 2.5f, tiny, 0.0f, -0.0f, -1.0f, inf, nan};
  std::vector<Lane> lanes;
  for (float w : ws)
    for (float u : coords)
      for (float v : coords) lanes.push_back({w, u, v});
  // 1920x1080 and odd sizes (the last texel of a row where suv * size rounds up to the size).
  for (auto [width, height] :
       {std::pair{1920.0f, 1080.0f}, std::pair{7.0f, 3.0f}, std::pair{1.0f, 1.0f}}) {
    check<4>(lanes, width, height);
    check<16>(lanes, width, height);
  }
}
