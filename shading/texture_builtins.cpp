#include "shading/texture_builtins.hpp"

#include "core/format.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include "core/half.hpp"
#include <cmath>

namespace tessera::wgsl {

namespace {

// Coordinates that are NaN or infinite have no texel; the spec leaves the result undefined, and
// Tessera maps them to 0 so output stays finite and deterministic.
float finiteOr0(float v) { return std::isfinite(v) ? v : 0.0f; }

// Texel indices are int64: u = 1e6 with repeat on a 4096-texel texture is 4e9, past int32.
int64_t wrapIndex(int64_t i, int64_t size, AddressMode mode) {
  switch (mode) {
  case AddressMode::Repeat: {
    int64_t m = i % size;
    return m < 0 ? m + size : m;
  }
  case AddressMode::MirrorRepeat: {
    int64_t period = 2 * size;
    int64_t m = i % period;
    if (m < 0) m += period;
    return m < size ? m : period - 1 - m;
  }
  case AddressMode::ClampToEdge: return std::clamp<int64_t>(i, 0, size - 1);
  }
  return 0;
}

// Converts a normalized coordinate to a texel-space float without overflowing int64 later.
double texelSpace(float u, uint32_t size) {
  double x = double(finiteOr0(u)) * size;
  return std::clamp(x, -4.0e15, 4.0e15);
}

// One mip level of one layer of a view, resolved once per lookup so each tap is an index and a
// decode. The common formats decode inline (the same arithmetic as decodeTexel: unorm by
// division through a table, sRGB through its table, half by bits).
struct Level {
  const std::byte* base;
  int64_t width;
  uint32_t texelBytes;
  TextureFormat format;
  Level(const TextureView& t, uint32_t layer, uint32_t level)
      : base(t.texture().texel(t.baseMipLevel() + level, t.baseArrayLayer() + layer, 0, 0)), width(t.width(level)),
        texelBytes(t.texture().texelBytes()), format(t.format()) {}
  vec4f operator()(int64_t x, int64_t y) const {
    const std::byte* p = base + (size_t(y) * size_t(width) + size_t(x)) * texelBytes;
    switch (format) {
    case TextureFormat::RGBA8Unorm: {
      const float* u = unorm8Table();
      return {u[uint8_t(p[0])], u[uint8_t(p[1])], u[uint8_t(p[2])], u[uint8_t(p[3])]};
    }
    case TextureFormat::RGBA8UnormSrgb:
      return {srgb8ToLinear(uint8_t(p[0])), srgb8ToLinear(uint8_t(p[1])), srgb8ToLinear(uint8_t(p[2])), unorm8Table()[uint8_t(p[3])]};
    case TextureFormat::RGBA16Float: {
      uint16_t h[4];
      std::memcpy(h, p, 8);
      return {halfToFloat(h[0]), halfToFloat(h[1]), halfToFloat(h[2]), halfToFloat(h[3])};
    }
    default: {
      float v[4];
      decodeTexel(format, p, v);
      return {v[0], v[1], v[2], v[3]};
    }
    }
  }
  static const float* unorm8Table() {
    static const auto table = [] {
      std::array<float, 256> t{};
      for (int i = 0; i < 256; ++i) t[i] = unormToFloat(uint32_t(i), 8);
      return t;
    }();
    return table.data();
  }
};

vec4f fetch(const TextureView& t, int64_t x, int64_t y, uint32_t layer, uint32_t level) { return Level(t, layer, level)(x, y); }

vec4f lerp4(const vec4f& a, const vec4f& b, float t) {
  return {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t, a.w + (b.w - a.w) * t};
}

// One level, one filter: nearest or bilinear.
vec4f sampleOneLevel(const TextureView& t, const Sampler& s, SampleCoord c, uint32_t level, FilterMode filter) {
  const auto& d = s.descriptor();
  const int64_t w = t.width(level), h = t.height(level);
  const Level lv(t, c.layer, level);
  if (filter == FilterMode::Nearest) {
    int64_t i = int64_t(std::floor(texelSpace(c.u, uint32_t(w))));
    int64_t j = int64_t(std::floor(texelSpace(c.v, uint32_t(h))));
    return lv(wrapIndex(i, w, d.addressModeU), wrapIndex(j, h, d.addressModeV));
  }
  double x = texelSpace(c.u, uint32_t(w)) - 0.5, y = texelSpace(c.v, uint32_t(h)) - 0.5;
  double fx = std::floor(x), fy = std::floor(y);
  float ax = float(x - fx), ay = float(y - fy);
  int64_t i0 = int64_t(fx), j0 = int64_t(fy);
  int64_t xi[2] = {wrapIndex(i0, w, d.addressModeU), wrapIndex(i0 + 1, w, d.addressModeU)};
  int64_t yj[2] = {wrapIndex(j0, h, d.addressModeV), wrapIndex(j0 + 1, h, d.addressModeV)};
  vec4f t00 = lv(xi[0], yj[0]), t10 = lv(xi[1], yj[0]);
  vec4f t01 = lv(xi[0], yj[1]), t11 = lv(xi[1], yj[1]);
  return lerp4(lerp4(t00, t10, ax), lerp4(t01, t11, ax), ay);
}

// Mip selection and filtering at a given LOD (already biased and clamped).
vec4f sampleAtLod(const TextureView& t, const Sampler& s, SampleCoord c, float lod) {
  const auto& d = s.descriptor();
  const uint32_t levels = t.mipLevelCount();
  // LOD <= 0 magnifies (magFilter), otherwise minifies (minFilter).
  FilterMode filter = lod <= 0.0f ? d.magFilter : d.minFilter;
  float lodc = std::clamp(lod, 0.0f, float(levels - 1));
  if (d.mipmapFilter == MipmapFilterMode::Nearest || levels == 1) {
    // Vulkan's nearest mip rule: level = ceil(lod + 0.5) - 1 for lod > 0.5, else 0.
    uint32_t level = lodc <= 0.5f ? 0u : uint32_t(std::ceil(lodc + 0.5f)) - 1u;
    return sampleOneLevel(t, s, c, std::min(level, levels - 1), filter);
  }
  uint32_t l0 = uint32_t(std::floor(lodc));
  uint32_t l1 = std::min(l0 + 1, levels - 1);
  float f = lodc - float(l0);
  vec4f a = sampleOneLevel(t, s, c, l0, filter);
  if (f == 0.0f || l1 == l0) return a;
  return lerp4(a, sampleOneLevel(t, s, c, l1, filter), f);
}

// Anisotropy and LOD from a footprint: probes along the major axis (the spec leaves the
// anisotropic filter to the implementation; this is the usual EWA-free "N probes" scheme).
struct LodPlan {
  float lod;
  int probes;
  float du, dv; // major axis in normalized coordinates
};

LodPlan planLod(const TextureView& t, const Sampler& s, const Footprint& fp, float bias) {
  const float w = float(t.width()), h = float(t.height());
  float dxu = finiteOr0(fp.dudx) * w, dxv = finiteOr0(fp.dvdx) * h;
  float dyu = finiteOr0(fp.dudy) * w, dyv = finiteOr0(fp.dvdy) * h;
  float px = std::sqrt(dxu * dxu + dxv * dxv), py = std::sqrt(dyu * dyu + dyv * dyv);
  float pmax = std::max(px, py), pmin = std::min(px, py);
  LodPlan plan{0.0f, 1, 0.0f, 0.0f};
  int maxAniso = std::max<int>(1, s.descriptor().maxAnisotropy);
  if (maxAniso > 1 && pmax > 0.0f) {
    float ratio = pmin > 0.0f ? pmax / pmin : float(maxAniso);
    plan.probes = std::clamp(int(std::ceil(ratio)), 1, maxAniso);
    bool xMajor = px >= py;
    plan.du = xMajor ? fp.dudx : fp.dudy;
    plan.dv = xMajor ? fp.dvdx : fp.dvdy;
    pmax /= float(plan.probes);
  }
  // log2(0) = -inf: a zero footprint magnifies; the clamps below keep the LOD finite.
  float lod = pmax > 0.0f ? std::log2(pmax) : -1000.0f;
  if (!std::isfinite(lod)) lod = lod > 0 ? 1000.0f : -1000.0f;
  lod += bias;
  plan.lod = std::clamp(lod, s.descriptor().lodMinClamp, s.descriptor().lodMaxClamp);
  return plan;
}

} // namespace

float computeLod(const TextureView& t, const Footprint& fp) {
  const float w = float(t.width()), h = float(t.height());
  float px = std::hypot(fp.dudx * w, fp.dvdx * h), py = std::hypot(fp.dudy * w, fp.dvdy * h);
  return std::log2(std::max(px, py));
}

vec4f sampleLevel(const TextureView& t, const Sampler& s, SampleCoord c, float lod) {
  lod = std::clamp(finiteOr0(lod), s.descriptor().lodMinClamp, s.descriptor().lodMaxClamp);
  return sampleAtLod(t, s, c, lod);
}

vec4f sampleGradScalar(const TextureView& t, const Sampler& s, SampleCoord c, const Footprint& fp, float bias) {
  LodPlan plan = planLod(t, s, fp, bias);
  if (plan.probes == 1) return sampleAtLod(t, s, c, plan.lod);
  vec4f sum{0, 0, 0, 0};
  for (int i = 0; i < plan.probes; ++i) {
    float o = (float(i) + 0.5f) / float(plan.probes) - 0.5f;
    vec4f v = sampleAtLod(t, s, {c.u + plan.du * o, c.v + plan.dv * o, c.layer}, plan.lod);
    sum = {sum.x + v.x, sum.y + v.y, sum.z + v.z, sum.w + v.w};
  }
  float k = 1.0f / float(plan.probes);
  return {sum.x * k, sum.y * k, sum.z * k, sum.w * k};
}

vec4f loadTexel(const TextureView& t, int x, int y, uint32_t layer, uint32_t level) {
  // Out-of-bounds loads return 0 (one of the results the spec allows), never a stray read.
  if (level >= t.mipLevelCount() || layer >= t.arrayLayerCount() || x < 0 || y < 0 || uint32_t(x) >= t.width(level) ||
      uint32_t(y) >= t.height(level))
    return {0, 0, 0, 0};
  return fetch(t, x, y, layer, level);
}

float sampleCompareLevel(const TextureView& t, const Sampler& s, SampleCoord c, float ref, float lod) {
  const auto& d = s.descriptor();
  // textureSampleCompareLevel passes 0 (level 0); textureSampleCompare passes the implicit LOD,
  // which picks the nearest level of the view.
  lod = std::clamp(finiteOr0(lod), d.lodMinClamp, d.lodMaxClamp);
  const uint32_t levels = t.mipLevelCount();
  const uint32_t level = std::min(levels - 1, lod <= 0.5f ? 0u : uint32_t(std::ceil(lod + 0.5f)) - 1u);
  auto cmp = [&](int64_t x, int64_t y) {
    float v = fetch(t, x, y, c.layer, level).x;
    float r = std::clamp(ref, 0.0f, 1.0f); // depth formats hold [0, 1]; the reference is clamped
    switch (d.compare) {
    case CompareFunction::Never: return 0.0f;
    case CompareFunction::Less: return r < v ? 1.0f : 0.0f;
    case CompareFunction::Equal: return r == v ? 1.0f : 0.0f;
    case CompareFunction::LessEqual: return r <= v ? 1.0f : 0.0f;
    case CompareFunction::Greater: return r > v ? 1.0f : 0.0f;
    case CompareFunction::NotEqual: return r != v ? 1.0f : 0.0f;
    case CompareFunction::GreaterEqual: return r >= v ? 1.0f : 0.0f;
    default: return 1.0f;
    }
  };
  const int64_t w = t.width(level), h = t.height(level);
  if ((lod <= 0.0f ? d.magFilter : d.minFilter) == FilterMode::Nearest) {
    int64_t i = int64_t(std::floor(texelSpace(c.u, uint32_t(w)))), j = int64_t(std::floor(texelSpace(c.v, uint32_t(h))));
    return cmp(wrapIndex(i, w, d.addressModeU), wrapIndex(j, h, d.addressModeV));
  }
  double x = texelSpace(c.u, uint32_t(w)) - 0.5, y = texelSpace(c.v, uint32_t(h)) - 0.5;
  double fx = std::floor(x), fy = std::floor(y);
  float ax = float(x - fx), ay = float(y - fy);
  int64_t i0 = int64_t(fx), j0 = int64_t(fy);
  int64_t x0 = wrapIndex(i0, w, d.addressModeU), x1 = wrapIndex(i0 + 1, w, d.addressModeU);
  int64_t y0 = wrapIndex(j0, h, d.addressModeV), y1 = wrapIndex(j0 + 1, h, d.addressModeV);
  float top = cmp(x0, y0) * (1 - ax) + cmp(x1, y0) * ax;
  float bottom = cmp(x0, y1) * (1 - ax) + cmp(x1, y1) * ax;
  return top * (1 - ay) + bottom * ay;
}

SampleCoord cubeCoord(float x, float y, float z) {
  float ax = std::fabs(x), ay = std::fabs(y), az = std::fabs(z);
  uint32_t face;
  float sc, tc, ma;
  // Ties prefer z, then y, then x.
  if (az >= ax && az >= ay) face = z >= 0 ? 4 : 5, sc = z >= 0 ? x : -x, tc = -y, ma = az;
  else if (ay >= ax) face = y >= 0 ? 2 : 3, sc = x, tc = y >= 0 ? z : -z, ma = ay;
  else face = x >= 0 ? 0 : 1, sc = x >= 0 ? -z : z, tc = -y, ma = ax;
  if (!(ma > 0)) return {0.5f, 0.5f, 4};
  return {0.5f * (sc / ma + 1.0f), 0.5f * (tc / ma + 1.0f), face};
}

} // namespace tessera::wgsl
