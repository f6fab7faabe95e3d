// Homogeneous clipping and triangle setup: viewport transform, snapping to fixed point, facing
// and culling, the fill rule's edge biases, bounding box and depth bias.
#include "raster/stages.hpp"

#include <algorithm>
#include <cmath>

namespace tessera::raster {

namespace {

// A clip plane as dot(plane, (x, y, z, w)) >= 0.
struct Plane {
  float a, b, c, d;
  float eval(const float* p) const { return a * p[0] + b * p[1] + c * p[2] + d * p[3]; }
};

// w must stay positive when z clipping is off (unclippedDepth): 2^-20 keeps 1/w finite and is
// far below any real near plane.
constexpr float kMinW = 1.0f / (1 << 20);

// Sutherland-Hodgman on a polygon of vertex slots; new vertices are appended to the draw.
void clipPolygon(DrawData& d, std::vector<uint32_t>& poly, const Plane& pl) {
  if (poly.empty()) return;
  std::vector<uint32_t> out;
  std::vector<float> tmp(d.stride);
  for (size_t i = 0; i < poly.size(); ++i) {
    uint32_t a = poly[i], b = poly[(i + 1) % poly.size()];
    float da = pl.eval(d.vertex(a)), db = pl.eval(d.vertex(b));
    if (da >= 0) out.push_back(a);
    if ((da >= 0) != (db >= 0)) {
      // Interpolate from the inside vertex so the result does not depend on edge direction.
      uint32_t in = da >= 0 ? a : b, outV = da >= 0 ? b : a;
      float din = da >= 0 ? da : db, dout = da >= 0 ? db : da;
      float t = din / (din - dout);
      const float* pi = d.vertex(in);
      const float* po = d.vertex(outV);
      for (uint32_t k = 0; k < d.stride; ++k) tmp[k] = pi[k] + t * (po[k] - pi[k]);
      out.push_back(d.addVertex(tmp.data()));
    }
  }
  poly.swap(out);
}

// Whether the watched pixel's centre lies inside the (fixed-point) triangle, either winding.
template <typename Coordinate>
bool coversWatched(const SetupContext& ctx, const Coordinate x[3], const Coordinate y[3]) {
  int64_t S = int64_t(1) << ctx.subpixelBits;
  int64_t px = ctx.history->x() * S + S / 2, py = ctx.history->y() * S + S / 2;
  int64_t e0 = edgeFunction(x[1], y[1], x[2], y[2], px, py),
          e1 = edgeFunction(x[2], y[2], x[0], y[0], px, py),
          e2 = edgeFunction(x[0], y[0], x[1], y[1], px, py);
  return (e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0);
}

// Whether a pipeline's polygons have a depth bias.
bool hasDepthBias(const RenderPipelineDescriptor& desc) {
  return desc.depthStencil &&
         (desc.depthStencil->depthBias != 0 || desc.depthStencil->depthBiasSlopeScale != 0.0f);
}

// A triangle's depth bias (WebGPU spec, "depth bias"): bias = depthBias * r + slopeScale *
// maxSlope, clamped by depthBiasClamp; r is the format's minimum resolvable difference. Out of
// line: few pipelines set one.
[[gnu::noinline]] float depthBiasOf(const DepthStencilState& ds, const SetupContext& ctx,
                                    const ScreenVertex& a, const ScreenVertex& b,
                                    const ScreenVertex& c) {
  double x1 = b.fx - a.fx, y1 = b.fy - a.fy, x2 = c.fx - a.fx, y2 = c.fy - a.fy;
  double z1 = double(b.z) - a.z, z2 = double(c.z) - a.z;
  double den = x1 * y2 - x2 * y1;
  double dzdx = den != 0 ? (z1 * y2 - z2 * y1) / den : 0.0;
  double dzdy = den != 0 ? (x1 * z2 - x2 * z1) / den : 0.0;
  double maxSlope = std::max(std::fabs(dzdx), std::fabs(dzdy));
  double r;
  switch (ctx.depthFormat) {
  case TextureFormat::Depth16Unorm:
    r = std::ldexp(1.0, -16);
    break;
  case TextureFormat::Depth24Plus:
  case TextureFormat::Depth24PlusStencil8:
    r = std::ldexp(1.0, -24);
    break;
  default: {
    float maxZ = std::max({std::fabs(a.z), std::fabs(b.z), std::fabs(c.z)});
    int e = 0;
    std::frexp(maxZ, &e); // maxZ = m * 2^e with m in [0.5, 1): IEEE exponent is e - 1
    r = maxZ > 0 ? std::ldexp(1.0, (e - 1) - 23) : std::ldexp(1.0, -149);
  }
  }
  double bias = ds.depthBias * r + ds.depthBiasSlopeScale * maxSlope;
  if (ds.depthBiasClamp > 0)
    bias = std::min(bias, double(ds.depthBiasClamp));
  else if (ds.depthBiasClamp < 0)
    bias = std::max(bias, double(ds.depthBiasClamp));
  return float(bias);
}

// The vertices come by reference, in registers: a triangle's three are not copied, only
// reordered. (As an array of three pointers, the callee's 16-byte load of the first two could
// not take the caller's 8-byte stores forwarded.)
bool setupTriangle(const DrawData& d, uint32_t drawIndex, const ScreenVertex& v0,
                   const ScreenVertex& v1, const ScreenVertex& v2, uint32_t provoking,
                   uint32_t primId, const SetupContext& ctx, const ScreenVertexCache& cache,
                   TriangleList& out, uint64_t& culled, bool isPolygon) {
  const auto& desc = d.pipeline->descriptor();
  const ScreenVertex* p[3] = {&v0, &v1, &v2};
  const auto v = [&](int i) -> const ScreenVertex& { return *p[i]; };
  // Area and facing first, from the snapped positions (within the guard band, so the products
  // are the int32 fields' own): about half the PBR spheres' triangles face away and are culled
  // before the triangle is built.
  int64_t area = edgeFunction(v(0).x, v(0).y, v(1).x, v(1).y, v(2).x, v(2).y);
  if (area == 0) {
    ++culled; // zero area after snapping: covers no sample
    return false;
  }
  // Framebuffer Y points down, so a triangle counter-clockwise in clip space has area < 0 here.
  const bool ccwOnScreen = area < 0;
  const bool front = isPolygon ? (desc.primitive.frontFace == FrontFace::CCW) == ccwOnScreen : true;
  if (isPolygon && ((desc.primitive.cullMode == CullMode::Front && front) ||
                    (desc.primitive.cullMode == CullMode::Back && !front))) {
    ++culled;
    if (ctx.history) {
      const int64_t x[3] = {v(0).x, v(1).x, v(2).x}, y[3] = {v(0).y, v(1).y, v(2).y};
      if (coversWatched(ctx, x, y))
        ctx.history->rejected(*d.cmd, drawIndex, primId, FragmentFate::Culled);
    }
    return false;
  }
  if (area < 0) {
    std::swap(p[1], p[2]);
    area = -area;
  }
  // Bounding box in pixels, clipped to the draw's target, scissor and viewport: the pixels with
  // a sample position inside the vertices' extent (pixel x's samples lie at x S + sampleX[s]),
  // the only ones the triangle can cover. A triangle between sample positions has an empty box
  // and is dropped here, before binning: against the box of every pixel the extent touches,
  // the PBR spheres' frame drops 7% of its triangle-tile visits (a third of those that covered
  // nothing), and measured 0.982 (5 alternated rounds). The same pixels are covered.
  const int64_t mnx = std::min({v(0).x, v(1).x, v(2).x}), mxx = std::max({v(0).x, v(1).x, v(2).x});
  const int64_t mny = std::min({v(0).y, v(1).y, v(2).y}), mxy = std::max({v(0).y, v(1).y, v(2).y});
  // x >= (mnx - sampleMaxX) / S, rounded up; x <= (mxx - sampleMinX) / S, rounded down (the
  // shifts are floors, also below 0 in the guard band).
  const int64_t roundUp = (int64_t(1) << ctx.subpixelBits) - 1;
  const int32_t minX =
      int32_t(std::max(cache.clipMinX, (mnx - ctx.sampleMaxX + roundUp) >> ctx.subpixelBits));
  const int32_t minY =
      int32_t(std::max(cache.clipMinY, (mny - ctx.sampleMaxY + roundUp) >> ctx.subpixelBits));
  const int32_t maxX =
      int32_t(std::min(cache.clipMaxX, (mxx - ctx.sampleMinX) >> ctx.subpixelBits));
  const int32_t maxY =
      int32_t(std::min(cache.clipMaxY, (mxy - ctx.sampleMinY) >> ctx.subpixelBits));
  if (ctx.history) {
    const int hx = ctx.history->x(), hy = ctx.history->y();
    const bool inClip = hx >= cache.clipMinX && hx <= cache.clipMaxX && hy >= cache.clipMinY &&
                        hy <= cache.clipMaxY;
    const int64_t x[3] = {v(0).x, v(1).x, v(2).x}, y[3] = {v(0).y, v(1).y, v(2).y};
    if (!inClip && uint32_t(hx) < ctx.targetWidth && uint32_t(hy) < ctx.targetHeight &&
        coversWatched(ctx, x, y))
      ctx.history->rejected(*d.cmd, drawIndex, primId, FragmentFate::Scissored);
  }
  if (minX > maxX || minY > maxY) {
    ++culled;
    return false;
  }
  // Built in its slot of the output, field by field. (Built on the stack and copied, the copy's
  // wide loads read fields still in narrow stores, which they cannot take forwarded.)
  Triangle& t = out.emplace_back();
  t.front = front;
  for (int i = 0; i < 3; ++i) {
    t.x[i] = int32_t(v(i).x); // within the guard band (see Triangle)
    t.y[i] = int32_t(v(i).y);
    t.z[i] = v(i).z;
    t.invW[i] = v(i).invW;
    t.v[i] = v(i).slot;
  }
  t.minX = minX, t.minY = minY, t.maxX = maxX, t.maxY = maxY;
  t.invArea2 = 1.0 / double(area); // once per triangle, not per tile it touches
  t.provoking = provoking;
  // Edge i is opposite vertex i: (v1->v2), (v2->v0), (v0->v1). Top-left rule: with this
  // orientation an edge going up (dy < 0) is a left edge, a horizontal one going right is a top
  // edge; samples exactly on other edges belong to the neighbour.
  for (int i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, b = (i + 2) % 3;
    const int64_t dx = v(b).x - v(a).x, dy = v(b).y - v(a).y;
    const bool topLeft = dy < 0 || (dy == 0 && dx > 0);
    t.edgeBias[i] = topLeft ? 0 : -1;
  }
  t.depthBias = isPolygon && hasDepthBias(desc)
                    ? depthBiasOf(*desc.depthStencil, ctx, v(0), v(1), v(2))
                    : 0.0f;
  t.draw = drawIndex;
  t.primitiveId = primId;
  return true;
}

// Rounds a framebuffer position to the fixed-point grid of the setup.
void snap(ScreenVertex& s, const SetupContext& ctx) {
  const double scale = double(1u << ctx.subpixelBits);
  s.x = std::llround(s.fx * scale), s.y = std::llround(s.fy * scale);
}

ScreenVertex toScreen(const DrawData& d, const SetupContext& ctx, uint32_t slot) {
  const float* p = d.vertex(slot);
  const auto& vp = d.cmd->viewport;
  double invW = 1.0 / double(p[3]);
  double nx = p[0] * invW, ny = p[1] * invW, nz = p[2] * invW;
  ScreenVertex s;
  s.fx = vp.x + 0.5 * (nx + 1.0) * vp.width;
  s.fy = vp.y + 0.5 * (1.0 - ny) * vp.height;
  s.z = float(vp.minDepth + nz * (double(vp.maxDepth) - vp.minDepth));
  s.invW = float(invW);
  s.slot = slot;
  snap(s, ctx);
  return s;
}

// Whether a clip-space position is inside the clip volume (the planes clipAndSetup clips to).
struct ClipVolume {
  explicit ClipVolume(bool unclippedDepth) : unclipped(unclippedDepth) {}
  bool unclipped;
  const Plane all[6] = {{1, 0, 0, kGuardBand},  {-1, 0, 0, kGuardBand}, {0, 1, 0, kGuardBand},
                        {0, -1, 0, kGuardBand}, {0, 0, 1, 0},           {0, 0, -1, 1}};
  const Plane wPositive{0, 0, 0, 1};
  int planes() const { return unclipped ? 5 : 6; }
  // Planes as dot(plane, position) >= 0: the guard band in x and y, then 0 <= z <= w (or only
  // w > 0 with unclippedDepth).
  const Plane& plane(int i) const { return unclipped && i == 4 ? wPositive : all[i]; }
  bool inside(const float* p) const {
    if (!(p[3] > kMinW)) return false;
    for (int i = 0; i < planes(); ++i)
      if (!(plane(i).eval(p) >= 0)) return false;
    return true;
  }
};

// The clip volumes without and with unclippedDepth, built once.
const ClipVolume kClipVolumes[2] = {ClipVolume(false), ClipVolume(true)};
const ClipVolume& clipVolumeOf(const DrawData& d) {
  return kClipVolumes[d.pipeline->descriptor().primitive.unclippedDepth ? 1 : 0];
}

} // namespace

void prepareScreenVertices(const DrawData& d, const SetupContext& ctx, ScreenVertexCache& cache) {
  const ClipVolume& clip = clipVolumeOf(d);
  const auto& vp = d.cmd->viewport;
  const auto& sc = d.cmd->scissor;
  cache.clipMinX = std::max<int64_t>({0, int64_t(sc.x), int64_t(std::floor(vp.x))});
  cache.clipMinY = std::max<int64_t>({0, int64_t(sc.y), int64_t(std::floor(vp.y))});
  cache.clipMaxX = std::min<int64_t>({int64_t(ctx.targetWidth) - 1, int64_t(sc.x) + sc.width - 1,
                                      int64_t(std::ceil(vp.x + vp.width)) - 1});
  cache.clipMaxY = std::min<int64_t>({int64_t(ctx.targetHeight) - 1, int64_t(sc.y) + sc.height - 1,
                                      int64_t(std::ceil(vp.y + vp.height)) - 1});
  const uint32_t n = uint32_t(d.vertices.size() / d.stride);
  cache.screen.resize(n), cache.inside.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    cache.inside[i] = clip.inside(d.vertex(i));
    if (cache.inside[i]) cache.screen[i] = toScreen(d, ctx, i);
  }
}

// Clips one primitive in homogeneous space and appends the set-up triangles (lines and points
// become 1-pixel-wide quads of two triangles). Returns the number appended.
static uint32_t clipAndSetup(DrawData& d, uint32_t drawIndex, const AssembledPrimitive& prim,
                             const SetupContext& ctx, const ScreenVertexCache& cache,
                             TriangleList& out, uint64_t& clippedCount, uint64_t& culledCount) {
  const ClipVolume& clip = clipVolumeOf(d);
  const auto inside = [&](uint32_t slot) {
    return slot < cache.inside.size() ? cache.inside[slot] != 0 : clip.inside(d.vertex(slot));
  };
  const auto toScreenCached = [&](uint32_t slot) {
    // Only inside vertices are cached (a clipped polygon can keep a vertex whose w is below
    // kMinW: the planes alone accept it).
    return slot < cache.inside.size() && cache.inside[slot] ? cache.screen[slot]
                                                            : toScreen(d, ctx, slot);
  };
  size_t before = out.size();

  if (prim.count == 3) {
    if (inside(prim.v[0]) && inside(prim.v[1]) && inside(prim.v[2])) {
      // No clipping (setupPrimitives takes this case where all three are cached).
      const ScreenVertex a = toScreenCached(prim.v[0]), b = toScreenCached(prim.v[1]),
                         c = toScreenCached(prim.v[2]);
      setupTriangle(d, drawIndex, a, b, c, prim.v[0], prim.primitiveId, ctx, cache, out,
                    culledCount, true);
      return uint32_t(out.size() - before);
    }
    std::vector<uint32_t> poly{prim.v[0], prim.v[1], prim.v[2]};
    {
      ++clippedCount;
      // A whole triangle inside the x/y frustum at -w <= z < 0 is what a WebGL projection
      // produces; a correct [0,1] projection only puts geometry closer than the near plane there.
      bool webgl = true;
      for (uint32_t s : poly) {
        const float* p = d.vertex(s);
        webgl = webgl && p[3] > 0 && p[2] < 0 && p[2] >= -p[3] && std::fabs(p[0]) <= p[3] &&
                std::fabs(p[1]) <= p[3];
      }
      d.webglDepthTriangles += webgl;
      for (int i = 0; i < clip.planes(); ++i) clipPolygon(d, poly, clip.plane(i));
      if (clip.unclipped) clipPolygon(d, poly, Plane{0, 0, 0, 1}); // keep w >= 0 exactly
      // Drop vertices whose w is still too small to divide by (only possible at w ~ 0).
      poly.erase(std::remove_if(poly.begin(), poly.end(),
                                [&](uint32_t s) { return !(d.vertex(s)[3] > 0); }),
                 poly.end());
      if (poly.size() < 3) {
        ++culledCount;
        // Outside the clip volume: report it where the unclipped projection covers the pixel.
        if (ctx.history && d.vertex(prim.v[0])[3] > 0 && d.vertex(prim.v[1])[3] > 0 &&
            d.vertex(prim.v[2])[3] > 0) {
          const double S = double(1u << ctx.subpixelBits);
          int64_t x[3], y[3];
          for (int i = 0; i < 3; ++i) {
            ScreenVertex sv = toScreen(d, ctx, prim.v[i]);
            x[i] = std::llround(std::clamp(sv.fx, -1e12, 1e12) * S),
            y[i] = std::llround(std::clamp(sv.fy, -1e12, 1e12) * S);
          }
          if (coversWatched(ctx, x, y))
            ctx.history->rejected(*d.cmd, drawIndex, prim.primitiveId, FragmentFate::Clipped);
        }
        return 0;
      }
    }
    std::vector<ScreenVertex> sv;
    for (uint32_t s : poly) sv.push_back(toScreenCached(s));
    for (size_t i = 1; i + 1 < sv.size(); ++i) {
      setupTriangle(d, drawIndex, sv[0], sv[i], sv[i + 1], prim.v[0], prim.primitiveId, ctx, cache,
                    out, culledCount, true);
    }
    return uint32_t(out.size() - before);
  }

  // Points and lines: clipped as points/segments, then expanded to two triangles covering a
  // 1-pixel-wide square (points) or a parallelogram one pixel wide along the minor axis (lines),
  // the non-strict line rasterization Vulkan implementations use.
  std::vector<uint32_t> seg(prim.v, prim.v + prim.count);
  if (prim.count == 1) {
    if (!inside(seg[0])) {
      ++culledCount;
      return 0;
    }
  } else if (!(inside(seg[0]) && inside(seg[1]))) {
    ++clippedCount;
    for (int i = 0; i < clip.planes(); ++i) {
      const Plane& pl = clip.plane(i);
      float da = pl.eval(d.vertex(seg[0])), db = pl.eval(d.vertex(seg[1]));
      if (da < 0 && db < 0) {
        ++culledCount;
        return 0;
      }
      if ((da < 0) != (db < 0)) {
        std::vector<uint32_t> poly{seg[0], seg[1]};
        clipPolygon(d, poly, pl); // a 2-gon: yields the clipped segment
        if (poly.size() < 2) return 0;
        seg = {poly[0], poly[1]};
      }
    }
  }
  ScreenVertex a = toScreenCached(seg[0]);
  ScreenVertex b = prim.count == 2 ? toScreenCached(seg[1]) : a;
  double ox, oy, ex = 0, ey = 0;
  if (prim.count == 1)
    ox = 0.5, oy = 0.5, ex = 0.5, ey = 0.5;
  else if (std::fabs(b.fx - a.fx) >= std::fabs(b.fy - a.fy))
    ox = 0.0, oy = 0.5;
  else
    ox = 0.5, oy = 0.0;
  auto shifted = [&](ScreenVertex s, double sx, double sy) {
    s.fx += sx, s.fy += sy;
    snap(s, ctx);
    return s;
  };
  ScreenVertex q[4];
  if (prim.count == 1) {
    q[0] = shifted(a, -ex, -ey), q[1] = shifted(a, ex, -ey), q[2] = shifted(a, ex, ey),
    q[3] = shifted(a, -ex, ey);
  } else {
    q[0] = shifted(a, -ox, -oy), q[1] = shifted(b, -ox, -oy), q[2] = shifted(b, ox, oy),
    q[3] = shifted(a, ox, oy);
  }
  setupTriangle(d, drawIndex, q[0], q[1], q[2], prim.v[0], prim.primitiveId, ctx, cache, out,
                culledCount, false);
  setupTriangle(d, drawIndex, q[0], q[2], q[3], prim.v[0], prim.primitiveId, ctx, cache, out,
                culledCount, false);
  return uint32_t(out.size() - before);
}

void setupPrimitives(DrawData& d, uint32_t drawIndex, const std::vector<AssembledPrimitive>& prims,
                     const SetupContext& ctx, const ScreenVertexCache& cache, TriangleList& out,
                     uint64_t& clippedCount, uint64_t& culledCount) {
  const size_t cached = cache.inside.size();
  const auto inside = [&](uint32_t slot) { return slot < cached && cache.inside[slot]; };
  for (const AssembledPrimitive& prim : prims) {
    // The common case, a triangle whose three vertices are inside the clip volume, here;
    // clipping, lines and points in clipAndSetup (a call per primitive with a large frame was
    // a third of the setup's time).
    if (prim.count == 3 && inside(prim.v[0]) && inside(prim.v[1]) && inside(prim.v[2])) {
      setupTriangle(d, drawIndex, cache.screen[prim.v[0]], cache.screen[prim.v[1]],
                    cache.screen[prim.v[2]], prim.v[0], prim.primitiveId, ctx, cache, out,
                    culledCount, true);
    } else
      clipAndSetup(d, drawIndex, prim, ctx, cache, out, clippedCount, culledCount);
  }
}

} // namespace tessera::raster
