#include "core/trace_recorder.hpp"

#include "core/format.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace tessera {

using nlohmann::json;

namespace {

const char* str(TextureDimension d) {
  return d == TextureDimension::D1 ? "1d" : d == TextureDimension::D3 ? "3d" : "2d";
}
const char* str(TextureViewDimension d) {
  const char* n[] = {"undefined", "1d", "2d", "2d-array", "cube", "cube-array", "3d"};
  return n[size_t(d)];
}
const char* str(TextureAspect a) {
  return a == TextureAspect::All           ? "all"
         : a == TextureAspect::StencilOnly ? "stencil-only"
                                           : "depth-only";
}
const char* str(TextureSampleType t) {
  const char* n[] = {"float", "unfilterable-float", "depth", "sint", "uint"};
  return n[size_t(t)];
}
const char* str(AddressMode m) {
  return m == AddressMode::ClampToEdge ? "clamp-to-edge"
         : m == AddressMode::Repeat    ? "repeat"
                                       : "mirror-repeat";
}
const char* str(FilterMode f) { return f == FilterMode::Nearest ? "nearest" : "linear"; }
const char* str(MipmapFilterMode f) {
  return f == MipmapFilterMode::Nearest ? "nearest" : "linear";
}
const char* str(SamplerBindingType t) {
  return t == SamplerBindingType::Filtering      ? "filtering"
         : t == SamplerBindingType::NonFiltering ? "non-filtering"
                                                 : "comparison";
}
const char* str(BufferBindingType t) {
  return t == BufferBindingType::Uniform   ? "uniform"
         : t == BufferBindingType::Storage ? "storage"
                                           : "read-only-storage";
}
const char* str(PrimitiveTopology t) {
  const char* n[] = {"point-list", "line-list", "line-strip", "triangle-list", "triangle-strip"};
  return n[size_t(t)];
}
const char* str(IndexFormat f) { return f == IndexFormat::Uint16 ? "uint16" : "uint32"; }
const char* str(FrontFace f) { return f == FrontFace::CCW ? "ccw" : "cw"; }
const char* str(CullMode c) {
  return c == CullMode::None ? "none" : c == CullMode::Front ? "front" : "back";
}
const char* str(StencilOperation o) {
  const char* n[] = {
      "keep",           "zero",          "replace", "invert", "increment-clamp", "decrement-clamp",
      "increment-wrap", "decrement-wrap"};
  return n[size_t(o)];
}
const char* str(BlendOperation o) {
  const char* n[] = {"add", "subtract", "reverse-subtract", "min", "max"};
  return n[size_t(o)];
}
const char* str(BlendFactor f) {
  const char* n[] = {"zero",
                     "one",
                     "src",
                     "one-minus-src",
                     "src-alpha",
                     "one-minus-src-alpha",
                     "dst",
                     "one-minus-dst",
                     "dst-alpha",
                     "one-minus-dst-alpha",
                     "src-alpha-saturated",
                     "constant",
                     "one-minus-constant"};
  return n[size_t(f)];
}
const char* str(LoadOp o) { return o == LoadOp::Clear ? "clear" : "load"; }
const char* str(StoreOp o) { return o == StoreOp::Store ? "store" : "discard"; }
const char* str(VertexFormat f) {
  const char* n[] = {"uint8x2",   "uint8x4",   "sint8x2",   "sint8x4",   "unorm8x2",  "unorm8x4",
                     "snorm8x2",  "snorm8x4",  "uint16x2",  "uint16x4",  "sint16x2",  "sint16x4",
                     "unorm16x2", "unorm16x4", "snorm16x2", "snorm16x4", "float16x2", "float16x4",
                     "float32",   "float32x2", "float32x3", "float32x4", "uint32",    "uint32x2",
                     "uint32x3",  "uint32x4",  "sint32",    "sint32x2",  "sint32x3",  "sint32x4"};
  return n[size_t(f)];
}
std::string str(CompareFunction f) { return std::string(toString(f)); }

} // namespace

struct TraceRecorder::Impl {
  json commands = json::array();
  json readbacks = json::array();
  std::string blob;
  std::map<const void*, int> ids;
  std::map<const void*, std::pair<int, uint32_t>> autoLayouts; // layout -> (pipeline, group)
  int next = 1;

  int assign(const void* p) { return ids[p] = next++; }
  int id(const void* p) const {
    auto it = ids.find(p);
    if (it == ids.end())
      throw std::logic_error("trace: an object was used that was not created under the recorder");
    return it->second;
  }
  json addBlob(const void* data, size_t size) {
    size_t off = blob.size();
    blob.append(static_cast<const char*>(data), size);
    while (blob.size() % 4) blob.push_back(0);
    return {{"offset", off}, {"size", size}};
  }
  json view(const TextureView& v) const {
    return {{"texture", id(&v.texture())},          {"format", std::string(toString(v.format()))},
            {"dimension", str(v.dimension())},      {"aspect", str(v.aspect())},
            {"baseMipLevel", v.baseMipLevel()},     {"mipLevelCount", v.mipLevelCount()},
            {"baseArrayLayer", v.baseArrayLayer()}, {"arrayLayerCount", v.arrayLayerCount()}};
  }
  json layoutRef(const BindGroupLayout& l) const {
    auto it = autoLayouts.find(&l);
    if (it != autoLayouts.end())
      return {{"pipeline", it->second.first}, {"group", it->second.second}};
    return {{"layout", id(&l)}};
  }
};

TraceRecorder::TraceRecorder() : impl_(std::make_unique<Impl>()) {}
TraceRecorder::~TraceRecorder() = default;

void TraceRecorder::onCreateBuffer(const Buffer& b) {
  impl_->commands.push_back({{"op", "createBuffer"},
                             {"id", impl_->assign(&b)},
                             {"label", b.label()},
                             {"size", b.size()},
                             {"usage", b.usage()}});
}

void TraceRecorder::onCreateTexture(const Texture& t) {
  impl_->commands.push_back({{"op", "createTexture"},
                             {"id", impl_->assign(&t)},
                             {"label", t.label()},
                             {"size", {t.width(), t.height(), t.depthOrArrayLayers()}},
                             {"mipLevelCount", t.mipLevelCount()},
                             {"sampleCount", t.sampleCount()},
                             {"dimension", str(t.dimension())},
                             {"format", std::string(toString(t.format()))},
                             {"usage", t.usage()}});
}

void TraceRecorder::onCreateSampler(const Sampler& s) {
  const auto& d = s.descriptor();
  json j = {{"op", "createSampler"},
            {"id", impl_->assign(&s)},
            {"label", d.label},
            {"addressModeU", str(d.addressModeU)},
            {"addressModeV", str(d.addressModeV)},
            {"addressModeW", str(d.addressModeW)},
            {"magFilter", str(d.magFilter)},
            {"minFilter", str(d.minFilter)},
            {"mipmapFilter", str(d.mipmapFilter)},
            {"lodMinClamp", d.lodMinClamp},
            {"lodMaxClamp", d.lodMaxClamp},
            {"maxAnisotropy", d.maxAnisotropy}};
  if (d.compare != CompareFunction::Undefined) j["compare"] = str(d.compare);
  impl_->commands.push_back(j);
}

void TraceRecorder::onCreateBindGroupLayout(const BindGroupLayout& l) {
  json entries = json::array();
  for (auto& e : l.entries()) {
    json j = {{"binding", e.binding}, {"visibility", e.visibility}};
    if (e.kind == BindGroupLayoutEntry::Kind::Buffer)
      j["buffer"] = {{"type", str(e.buffer.type)},
                     {"hasDynamicOffset", e.buffer.hasDynamicOffset},
                     {"minBindingSize", e.buffer.minBindingSize}};
    else if (e.kind == BindGroupLayoutEntry::Kind::Sampler)
      j["sampler"] = {{"type", str(e.sampler.type)}};
    else
      j["texture"] = {{"sampleType", str(e.texture.sampleType)},
                      {"viewDimension", str(e.texture.viewDimension)},
                      {"multisampled", e.texture.multisampled}};
    entries.push_back(j);
  }
  impl_->commands.push_back({{"op", "createBindGroupLayout"},
                             {"id", impl_->assign(&l)},
                             {"label", l.label()},
                             {"entries", entries}});
}

void TraceRecorder::onCreatePipelineLayout(const PipelineLayout& p) {
  json layouts = json::array();
  for (auto& l : p.bindGroupLayouts()) layouts.push_back(impl_->id(l.get()));
  impl_->commands.push_back({{"op", "createPipelineLayout"},
                             {"id", impl_->assign(&p)},
                             {"label", p.label()},
                             {"bindGroupLayouts", layouts}});
}

void TraceRecorder::onCreateShaderModule(const ShaderModule& m) {
  impl_->commands.push_back({{"op", "createShaderModule"},
                             {"id", impl_->assign(&m)},
                             {"label", m.label()},
                             {"wgsl", m.wgslFile()}});
}

void TraceRecorder::onCreateBindGroup(const BindGroup& g) {
  json entries = json::array();
  for (auto& e : g.entries()) {
    json j = {{"binding", e.binding}};
    if (e.buffer) {
      j["buffer"] = impl_->id(e.buffer.get());
      j["offset"] = e.offset;
      j["size"] = e.size.value_or(e.buffer->size() - e.offset);
    }
    if (e.sampler) j["sampler"] = impl_->id(e.sampler.get());
    if (e.textureView) j["textureView"] = impl_->view(*e.textureView);
    entries.push_back(j);
  }
  impl_->commands.push_back({{"op", "createBindGroup"},
                             {"id", impl_->assign(&g)},
                             {"label", g.label()},
                             {"layout", impl_->layoutRef(g.layout())},
                             {"entries", entries}});
}

void TraceRecorder::onCreateRenderPipeline(const RenderPipeline& p) {
  const auto& d = p.descriptor();
  int pid = impl_->assign(&p);
  json j = {{"op", "createRenderPipeline"}, {"id", pid}, {"label", d.label}};
  j["layout"] = d.layout ? json(impl_->id(d.layout.get())) : json("auto");
  if (!d.layout)
    for (uint32_t g = 0; g < p.layout().bindGroupLayouts().size(); ++g)
      impl_->autoLayouts[p.layout().bindGroupLayouts()[g].get()] = {pid, g};
  json buffers = json::array();
  for (auto& b : d.vertex.buffers) {
    json attrs = json::array();
    for (auto& a : b.attributes)
      attrs.push_back(
          {{"format", str(a.format)}, {"offset", a.offset}, {"shaderLocation", a.shaderLocation}});
    buffers.push_back({{"arrayStride", b.arrayStride},
                       {"stepMode", b.stepMode == VertexStepMode::Vertex ? "vertex" : "instance"},
                       {"attributes", attrs}});
  }
  j["vertex"] = {{"module", impl_->id(d.vertex.module.get())},
                 {"entryPoint", p.vertexEntry().name},
                 {"buffers", buffers}};
  json prim = {{"topology", str(d.primitive.topology)},
               {"frontFace", str(d.primitive.frontFace)},
               {"cullMode", str(d.primitive.cullMode)},
               {"unclippedDepth", d.primitive.unclippedDepth}};
  if (d.primitive.stripIndexFormat != IndexFormat::Undefined)
    prim["stripIndexFormat"] = str(d.primitive.stripIndexFormat);
  j["primitive"] = prim;
  if (d.depthStencil) {
    const auto& s = *d.depthStencil;
    auto face = [](const StencilFaceState& f) {
      return json{{"compare", str(f.compare)},
                  {"failOp", str(f.failOp)},
                  {"depthFailOp", str(f.depthFailOp)},
                  {"passOp", str(f.passOp)}};
    };
    j["depthStencil"] = {
        {"format", std::string(toString(s.format))},    {"depthWriteEnabled", s.depthWriteEnabled},
        {"depthCompare", str(s.depthCompare)},          {"stencilFront", face(s.stencilFront)},
        {"stencilBack", face(s.stencilBack)},           {"stencilReadMask", s.stencilReadMask},
        {"stencilWriteMask", s.stencilWriteMask},       {"depthBias", s.depthBias},
        {"depthBiasSlopeScale", s.depthBiasSlopeScale}, {"depthBiasClamp", s.depthBiasClamp}};
  }
  j["multisample"] = {{"count", d.multisample.count},
                      {"mask", d.multisample.mask},
                      {"alphaToCoverageEnabled", d.multisample.alphaToCoverageEnabled}};
  if (d.fragment) {
    json targets = json::array();
    for (auto& t : d.fragment->targets) {
      json tj = {{"format", std::string(toString(t.format))}, {"writeMask", t.writeMask}};
      if (t.blend) {
        auto comp = [](const BlendComponent& c) {
          return json{{"operation", str(c.operation)},
                      {"srcFactor", str(c.srcFactor)},
                      {"dstFactor", str(c.dstFactor)}};
        };
        tj["blend"] = {{"color", comp(t.blend->color)}, {"alpha", comp(t.blend->alpha)}};
      }
      targets.push_back(tj);
    }
    j["fragment"] = {{"module", impl_->id(d.fragment->module.get())},
                     {"entryPoint", p.fragmentEntry()->name},
                     {"targets", targets}};
  }
  impl_->commands.push_back(j);
}

void TraceRecorder::onWriteBuffer(const Buffer& b, uint64_t offset, const void* data,
                                  uint64_t size) {
  impl_->commands.push_back({{"op", "writeBuffer"},
                             {"buffer", impl_->id(&b)},
                             {"offset", offset},
                             {"data", impl_->addBlob(data, size)}});
}

void TraceRecorder::onWriteTexture(const ImageCopyTexture& t, const void*, uint64_t,
                                   const Extent3D& size) {
  // Re-read the written region from the texture, tightly packed (bytesPerRow = width * texel).
  const Texture& tex = *t.texture;
  uint32_t tb = tex.texelBytes();
  std::string bytes;
  for (uint32_t z = 0; z < size.depthOrArrayLayers; ++z)
    for (uint32_t y = 0; y < size.height; ++y)
      bytes.append(reinterpret_cast<const char*>(
                       tex.texel(t.mipLevel, t.origin.z + z, t.origin.x, t.origin.y + y)),
                   size_t(size.width) * tb);
  impl_->commands.push_back({{"op", "writeTexture"},
                             {"texture", impl_->id(&tex)},
                             {"mipLevel", t.mipLevel},
                             {"origin", {t.origin.x, t.origin.y, t.origin.z}},
                             {"bytesPerRow", size.width * tb},
                             {"rowsPerImage", size.height},
                             {"size", {size.width, size.height, size.depthOrArrayLayers}},
                             {"data", impl_->addBlob(bytes.data(), bytes.size())}});
}

void TraceRecorder::onSubmit(const CommandBuffer& cb) {
  json cmds = json::array();
  for (auto& c : cb.commands()) {
    if (auto* p = std::get_if<RenderPassCommand>(&c)) {
      json colors = json::array();
      for (auto& ca : p->descriptor.colorAttachments) {
        if (!ca) {
          colors.push_back(nullptr);
          continue;
        }
        Color cv = ca->clearValue.value_or(Color{});
        json a = {{"view", impl_->view(*ca->view)},
                  {"loadOp", str(ca->loadOp)},
                  {"storeOp", str(ca->storeOp)},
                  {"clearValue", {cv.r, cv.g, cv.b, cv.a}}};
        if (ca->resolveTarget) a["resolveTarget"] = impl_->view(*ca->resolveTarget);
        colors.push_back(a);
      }
      json pass = {
          {"type", "renderPass"}, {"label", p->descriptor.label}, {"colorAttachments", colors}};
      if (auto& ds = p->descriptor.depthStencilAttachment) {
        const FormatInfo& fi = formatInfo(ds->view->format());
        json d = {{"view", impl_->view(*ds->view)}};
        if (fi.isDepth) {
          d["depthReadOnly"] = ds->depthReadOnly;
          if (!ds->depthReadOnly)
            d["depthLoadOp"] = str(ds->depthLoadOp), d["depthStoreOp"] = str(ds->depthStoreOp),
            d["depthClearValue"] = ds->depthClearValue;
        }
        if (fi.hasStencil) {
          d["stencilReadOnly"] = ds->stencilReadOnly;
          if (!ds->stencilReadOnly)
            d["stencilLoadOp"] = str(ds->stencilLoadOp),
            d["stencilStoreOp"] = str(ds->stencilStoreOp),
            d["stencilClearValue"] = ds->stencilClearValue;
        }
        pass["depthStencilAttachment"] = d;
      }
      json draws = json::array();
      for (auto& dc : p->draws) {
        json groups = json::array();
        for (uint32_t g = 0; g < kMaxBindGroups; ++g) {
          if (!dc.bindGroups[g]) continue;
          groups.push_back({{"index", g},
                            {"group", impl_->id(dc.bindGroups[g].get())},
                            {"dynamicOffsets", dc.dynamicOffsets[g]}});
        }
        json vbs = json::array();
        for (uint32_t s = 0; s < kMaxVertexBuffers; ++s)
          if (dc.vertexBuffers[s].buffer)
            vbs.push_back({{"slot", s},
                           {"buffer", impl_->id(dc.vertexBuffers[s].buffer.get())},
                           {"offset", dc.vertexBuffers[s].offset},
                           {"size", dc.vertexBuffers[s].size}});
        json dj = {
            {"pipeline", impl_->id(dc.pipeline.get())},
            {"bindGroups", groups},
            {"vertexBuffers", vbs},
            {"viewport",
             {dc.viewport.x, dc.viewport.y, dc.viewport.width, dc.viewport.height,
              dc.viewport.minDepth, dc.viewport.maxDepth}},
            {"scissor", {dc.scissor.x, dc.scissor.y, dc.scissor.width, dc.scissor.height}},
            {"blendConstant",
             {dc.blendConstant.r, dc.blendConstant.g, dc.blendConstant.b, dc.blendConstant.a}},
            {"stencilReference", dc.stencilReference},
            {"indexed", dc.indexed},
            {"count", dc.count},
            {"instanceCount", dc.instanceCount},
            {"first", dc.first},
            {"baseVertex", dc.baseVertex},
            {"firstInstance", dc.firstInstance}};
        if (dc.indexed)
          dj["indexBuffer"] = {{"buffer", impl_->id(dc.indexBuffer.buffer.get())},
                               {"format", str(dc.indexBuffer.format)},
                               {"offset", dc.indexBuffer.offset},
                               {"size", dc.indexBuffer.size}};
        draws.push_back(dj);
      }
      pass["draws"] = draws;
      cmds.push_back(pass);
    } else if (auto* c2 = std::get_if<CopyBufferToBufferCommand>(&c)) {
      cmds.push_back({{"type", "copyBufferToBuffer"},
                      {"src", impl_->id(c2->src.get())},
                      {"srcOffset", c2->srcOffset},
                      {"dst", impl_->id(c2->dst.get())},
                      {"dstOffset", c2->dstOffset},
                      {"size", c2->size}});
    } else if (auto* c3 = std::get_if<CopyTextureToTextureCommand>(&c)) {
      cmds.push_back({{"type", "copyTextureToTexture"},
                      {"src",
                       {{"texture", impl_->id(c3->src.texture.get())},
                        {"mipLevel", c3->src.mipLevel},
                        {"origin", {c3->src.origin.x, c3->src.origin.y, c3->src.origin.z}}}},
                      {"dst",
                       {{"texture", impl_->id(c3->dst.texture.get())},
                        {"mipLevel", c3->dst.mipLevel},
                        {"origin", {c3->dst.origin.x, c3->dst.origin.y, c3->dst.origin.z}}}},
                      {"size", {c3->size.width, c3->size.height, c3->size.depthOrArrayLayers}}});
    }
    // Buffer<->texture copies are readbacks or uploads whose data the trace already carries.
  }
  impl_->commands.push_back({{"op", "submit"}, {"label", cb.label()}, {"commands", cmds}});
}

void TraceRecorder::readback(const Texture& t, const std::string& name) {
  impl_->readbacks.push_back({{"texture", impl_->id(&t)},
                              {"name", name},
                              {"format", std::string(toString(t.format()))},
                              {"width", t.width()},
                              {"height", t.height()}});
}

void TraceRecorder::write(const std::string& stem) const {
  json doc = {{"format", "tessera-trace"},
              {"version", 1},
              {"blobs", stem.substr(stem.find_last_of('/') + 1) + ".bin"},
              {"commands", impl_->commands},
              {"readback", impl_->readbacks}};
  std::ofstream(stem + ".json") << doc.dump(1);
  std::ofstream(stem + ".bin", std::ios::binary) << impl_->blob;
}

} // namespace tessera
