// Vertex fetch, vertex shading and primitive assembly.
#include "core/vertex_format.hpp"
#include "raster/stages.hpp"

#include <algorithm>
#include <cstring>
#include <tbb/parallel_for.h>
#include <tuple>
#include <utility>

namespace tessera::raster {

void resolveBindings(const DrawCommand& cmd, BindingTable& table) {
  for (uint32_t g = 0; g < kMaxBindGroups; ++g) {
    const auto& bg = cmd.bindGroups[g];
    if (!bg) continue;
    size_t dyn = 0;
    // Dynamic offsets apply to the group's dynamic buffers in increasing binding order.
    std::vector<const BindGroupEntry*> sorted;
    for (auto& e : bg->entries()) sorted.push_back(&e);
    std::sort(sorted.begin(), sorted.end(),
              [](auto* a, auto* b) { return a->binding < b->binding; });
    for (auto* e : sorted) {
      ResolvedBinding& r = table.slots[g][e->binding];
      const BindGroupLayoutEntry* le = bg->layout().find(e->binding);
      if (e->buffer) {
        uint64_t off = e->offset;
        if (le && le->buffer.hasDynamicOffset && dyn < cmd.dynamicOffsets[g].size())
          off += cmd.dynamicOffsets[g][dyn++];
        r.data = e->buffer->data() + off;
        r.size = e->size.value_or(e->buffer->size() - e->offset);
      }
      if (e->textureView) r.view = e->textureView.get();
      if (e->sampler) r.sampler = e->sampler.get();
    }
  }
}

namespace {

struct Fetch {
  const std::byte* base;
  uint64_t stride;
  VertexFormat format;
  uint64_t offset;
  uint32_t location;
  bool perInstance;
  uint32_t floats; // 1-4 for the float32 formats, whose bytes are the floats; else 0
};

uint32_t floatsOf(VertexFormat f) {
  switch (f) {
  case VertexFormat::Float32:
    return 1;
  case VertexFormat::Float32x2:
    return 2;
  case VertexFormat::Float32x3:
    return 3;
  case VertexFormat::Float32x4:
    return 4;
  default:
    return 0;
  }
}

// `count` indices from position `first` of the index buffer, widened to 32 bits (one loop per
// format, so the loops vectorize).
void readIndices(const IndexBufferBinding& ib, uint32_t first, uint32_t count,
                 std::vector<uint32_t>& out) {
  out.resize(count);
  const std::byte* p = ib.buffer->data() + ib.offset;
  if (ib.format == IndexFormat::Uint16) {
    for (uint32_t i = 0; i < count; ++i) {
      uint16_t v;
      std::memcpy(&v, p + (size_t(first) + i) * 2, 2);
      out[i] = v;
    }
  } else if (count)
    std::memcpy(out.data(), p + size_t(first) * 4, size_t(count) * 4);
}

using Float4 = VectorOf<float, 4>::type;

// A float32 attribute's n components, then the defaults (0, 0, 0, 1) for the rest: what
// fetchVertexAttribute gives, without its per-component switch, as one vector built in registers
// (a vector load of an array written component by component would wait on its narrower stores).
Float4 fetchFloats(const std::byte* src, uint32_t n) {
  float x[4];
  switch (n) {
  case 1:
    std::memcpy(x, src, 4);
    return Float4{x[0], 0.0f, 0.0f, 1.0f};
  case 2:
    std::memcpy(x, src, 8);
    return Float4{x[0], x[1], 0.0f, 1.0f};
  case 3:
    std::memcpy(x, src, 12);
    return Float4{x[0], x[1], x[2], 1.0f};
  default: {
    Float4 v;
    std::memcpy(&v, src, 16);
    return v;
  }
  }
}

// Attribute f of element `element` (its vertex or instance index), as the shader reads it.
Float4 fetchAttribute(const Fetch& f, uint64_t element) {
  const std::byte* src = f.base + element * f.stride + f.offset;
  if (f.floats) return fetchFloats(src, f.floats);
  float x[4];
  fetchVertexAttribute(f.format, src, x);
  Float4 v;
  std::memcpy(&v, x, sizeof v);
  return v;
}

// Four vectors of four transposed in place: lane j of vector i becomes lane i of vector j.
void transpose4(Float4& a, Float4& b, Float4& c, Float4& d) {
  const Float4 t0 = __builtin_shufflevector(a, b, 0, 4, 1, 5),
               t1 = __builtin_shufflevector(a, b, 2, 6, 3, 7),
               t2 = __builtin_shufflevector(c, d, 0, 4, 1, 5),
               t3 = __builtin_shufflevector(c, d, 2, 6, 3, 7);
  a = __builtin_shufflevector(t0, t2, 0, 1, 4, 5), b = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
  c = __builtin_shufflevector(t1, t3, 0, 1, 4, 5), d = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
}

} // namespace

void runVertexStage(DrawData& d, uint32_t threads, bool simd,
                    std::vector<AssembledPrimitive>& prims) {
  const DrawCommand& cmd = *d.cmd;
  const RenderPipeline& p = *d.pipeline;
  const auto& desc = p.descriptor();
  const EntryPoint& vs = p.vertexEntry();
  resolveBindings(cmd, d.bindings);

  // Inter-stage locations the fragment stage reads (vertex outputs nobody reads are not kept).
  d.locations = 0;
  if (const EntryPoint* fs = p.fragmentEntry())
    for (auto& in : fs->inputs) {
      d.locations = std::max(d.locations, in.location + 1);
      d.interpolation[in.location] = in.interpolation;
      d.components[in.location] = in.components;
    }
  d.stride = 4 + 4 * d.locations;

  std::vector<Fetch> fetches;
  for (size_t b = 0; b < desc.vertex.buffers.size(); ++b) {
    const auto& layout = desc.vertex.buffers[b];
    const auto& vb = cmd.vertexBuffers[b];
    for (auto& a : layout.attributes)
      fetches.push_back({vb.buffer ? vb.buffer->data() + vb.offset : nullptr, layout.arrayStride,
                         a.format, a.offset, a.shaderLocation,
                         layout.stepMode == VertexStepMode::Instance, floatsOf(a.format)});
  }

  // Which vertex ids to shade: [first, first+count) or the index range, per instance.
  const bool restart = desc.primitive.stripIndexFormat != IndexFormat::Undefined;
  const uint32_t restartValue =
      cmd.indexBuffer.format == IndexFormat::Uint16 ? 0xFFFFu : 0xFFFFFFFFu;
  std::vector<uint32_t> indices;
  int64_t lo = 0, hi = -1;
  if (cmd.indexed) {
    readIndices(cmd.indexBuffer, cmd.first, cmd.count, indices);
    // The range of the indices, restart values left out (the loop without them vectorizes).
    uint32_t mn = UINT32_MAX, mx = 0;
    bool any = false;
    if (!restart) {
      for (uint32_t idx : indices) mn = std::min(mn, idx), mx = std::max(mx, idx);
      any = !indices.empty();
    } else
      for (uint32_t idx : indices)
        if (idx != restartValue) mn = std::min(mn, idx), mx = std::max(mx, idx), any = true;
    if (any) lo = mn, hi = mx;
  } else if (cmd.count) {
    lo = cmd.first, hi = int64_t(cmd.first) + cmd.count - 1;
  }
  const uint32_t range = uint32_t(hi - lo + 1);
  const uint32_t total = range * cmd.instanceCount;
  // Not zero-filled (see DefaultInitAllocator): shade() below writes every float of every slot,
  // the position and each of the d.locations outputs.
  d.vertices.clear();
  d.vertices.resize(size_t(total) * d.stride);

  // One invocation per range of vertices, zeroed once: each vertex overwrites the attributes it
  // fetches and the outputs it writes (zeroing 512 bytes per vertex was 2% of the PBR frame).
  // Outputs the fragment stage reads are cleared per vertex all the same, so a vertex shader
  // that leaves one unwritten reads as 0, as with a fresh invocation.
  // A slot's vertex and instance index.
  const auto indicesOf = [&](uint32_t slot) {
    const uint32_t inst = slot / range, local = slot % range;
    const int64_t vid = lo + local;
    return std::pair{uint32_t(cmd.indexed ? vid + cmd.baseVertex : vid), cmd.firstInstance + inst};
  };
  auto shade = [&](VertexInvocation& inv, uint32_t slot) {
    for (uint32_t l = 0; l < d.locations; ++l) inv.outputs[l] = {0, 0, 0, 0};
    inv.position = {0, 0, 0, 1};
    std::tie(inv.vertexIndex, inv.instanceIndex) = indicesOf(slot);
    inv.bindings = &d.bindings;
    for (auto& f : fetches) {
      const Float4 v = fetchAttribute(f, f.perInstance ? inv.instanceIndex : inv.vertexIndex);
      std::memcpy(inv.attributes[f.location].data(), &v, sizeof v);
    }
    vs.vertex(inv);
    float* out = d.vertices.data() + size_t(slot) * d.stride;
    std::memcpy(out, inv.position.data(), 16);
    for (uint32_t l = 0; l < d.locations; ++l)
      std::memcpy(out + 4 + 4 * l, inv.outputs[l].data(), 16);
  };
  // The SIMD path, where the entry point has one (EntryPoint::vertexSimd): vertices
  // [first, first + count) as the lanes of one invocation (count <= 16; the lanes past it
  // repeat the first vertex and are not stored). Each lane's attributes are fetched as the scalar
  // path fetches them, and its results stored the same way, so only the shader runs across lanes
  // (the same IEEE operations lane by lane).
  constexpr int K = 16;
  auto shadeLanes = [&](VertexLanes<K>& inv, uint32_t first, uint32_t count) {
    for (int lane = 0; lane < K; ++lane)
      std::tie(inv.vertexIndex[lane], inv.instanceIndex[lane]) =
          indicesOf(first + (uint32_t(lane) < count ? uint32_t(lane) : 0u));
    // Each attribute four lanes at a time: the lanes' four components, as fetched one vertex at
    // a time, transposed into the components' lanes.
    for (auto& f : fetches) {
      const uint32_t* element = f.perInstance ? inv.instanceIndex : inv.vertexIndex;
      for (int g = 0; g < K; g += 4) {
        Float4 v[4];
        for (int j = 0; j < 4; ++j) v[j] = fetchAttribute(f, element[g + j]);
        transpose4(v[0], v[1], v[2], v[3]);
        for (int c = 0; c < 4; ++c)
          std::memcpy(inv.attributes[f.location][c].v + g, &v[c], sizeof v[c]);
      }
    }
    for (uint32_t l = 0; l < d.locations; ++l)
      for (int c = 0; c < 4; ++c) inv.outputs[l][c] = F32<K>(0.0f);
    inv.setPosition(F32<K>(0.0f), F32<K>(0.0f), F32<K>(0.0f), F32<K>(1.0f));
    inv.bindings = &d.bindings;
    vs.vertexSimd(inv);
    // Each output (the position first) transposed back, four lanes at a time, into the slots.
    const auto storeOut = [&](const F32<K>* comp, uint32_t offset) {
      for (uint32_t g = 0; g < count; g += 4) {
        Float4 v[4];
        for (int c = 0; c < 4; ++c) std::memcpy(&v[c], comp[c].v + g, sizeof v[c]);
        transpose4(v[0], v[1], v[2], v[3]);
        for (uint32_t j = 0; j < 4 && g + j < count; ++j)
          std::memcpy(d.vertices.data() + size_t(first + g + j) * d.stride + offset, &v[j],
                      sizeof v[j]);
      }
    };
    storeOut(inv.position, 0);
    for (uint32_t l = 0; l < d.locations; ++l) storeOut(inv.outputs[l], 4 + 4 * l);
  };
  const auto shadeRange = [&](uint32_t begin, uint32_t end) {
    if (simd && vs.vertexSimd) {
      VertexLanes<K> inv;
      for (uint32_t s = begin; s < end; s += K) shadeLanes(inv, s, std::min<uint32_t>(K, end - s));
    } else {
      VertexInvocation inv;
      for (uint32_t s = begin; s < end; ++s) shade(inv, s);
    }
  };
  constexpr uint32_t kGrain = 256; // vertices per task: amortises task overhead
  if (threads > 1 && total > kGrain)
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, total, kGrain),
                      [&](const auto& r) { shadeRange(r.begin(), r.end()); });
  else
    shadeRange(0, total);

  // Primitive assembly. A run is a stretch of the index list between strip restarts (the whole
  // list without them); its primitives are built straight from the list, no copy of the run.
  prims.clear();
  const auto topo = desc.primitive.topology;
  for (uint32_t inst = 0; inst < cmd.instanceCount; ++inst) {
    uint32_t primId = 0;
    // The shaded slot of the run's i-th vertex, for the run starting at list position `first`.
    uint32_t first = 0;
    const auto slot = [&](size_t i) {
      const size_t at = first + i;
      return inst * range + (cmd.indexed ? uint32_t(int64_t(indices[at]) - lo) : uint32_t(at));
    };
    const auto emitRun = [&](size_t n) {
      switch (topo) {
      case PrimitiveTopology::PointList:
        for (size_t i = 0; i < n; ++i) prims.push_back({{slot(i), 0, 0}, 1, primId++});
        break;
      case PrimitiveTopology::LineList:
        for (size_t i = 0; i + 1 < n; i += 2)
          prims.push_back({{slot(i), slot(i + 1), 0}, 2, primId++});
        break;
      case PrimitiveTopology::LineStrip:
        for (size_t i = 0; i + 1 < n; ++i)
          prims.push_back({{slot(i), slot(i + 1), 0}, 2, primId++});
        break;
      case PrimitiveTopology::TriangleList:
        for (size_t i = 0; i + 2 < n; i += 3)
          prims.push_back({{slot(i), slot(i + 1), slot(i + 2)}, 3, primId++});
        break;
      case PrimitiveTopology::TriangleStrip:
        // Vulkan's order (i, i+1+i%2, i+2-i%2) keeps the winding and vertex i as provoking.
        for (size_t i = 0; i + 2 < n; ++i) {
          if (i % 2 == 0)
            prims.push_back({{slot(i), slot(i + 1), slot(i + 2)}, 3, primId++});
          else
            prims.push_back({{slot(i), slot(i + 2), slot(i + 1)}, 3, primId++});
        }
        break;
      }
    };
    if (restart && cmd.indexed) {
      for (uint32_t i = 0; i < cmd.count; ++i)
        if (indices[i] == restartValue) {
          emitRun(i - first);
          first = i + 1;
        }
    }
    emitRun(cmd.count - first);
  }
}

} // namespace tessera::raster
