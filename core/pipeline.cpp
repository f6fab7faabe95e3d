// createRenderPipeline: interface matching between stages, layouts ("auto" derivation included)
// and fixed-function state, validated as the spec's GPURenderPipelineDescriptor rules do.
#include "core/device.hpp"
#include "core/recorder.hpp"
#include "core/vertex_format.hpp"

#include <fmt/format.h>
#include <map>

namespace tessera {

std::shared_ptr<BindGroupLayout> RenderPipeline::getBindGroupLayout(uint32_t index) const {
  const auto& ls = layout_->bindGroupLayouts();
  return index < ls.size() ? ls[index] : nullptr;
}

namespace {

BindGroupLayoutEntry entryFromReflection(const BindingReflection& b, uint32_t visibility) {
  BindGroupLayoutEntry e;
  e.binding = b.binding;
  e.visibility = visibility;
  using K = BindingReflection::Kind;
  switch (b.kind) {
  case K::UniformBuffer:
  case K::StorageBuffer:
  case K::ReadOnlyStorageBuffer:
    e.kind = BindGroupLayoutEntry::Kind::Buffer;
    e.buffer.type = b.kind == K::UniformBuffer   ? BufferBindingType::Uniform
                    : b.kind == K::StorageBuffer ? BufferBindingType::Storage
                                                 : BufferBindingType::ReadOnlyStorage;
    e.buffer.minBindingSize = b.minBindingSize;
    break;
  case K::Texture:
  case K::DepthTexture:
    e.kind = BindGroupLayoutEntry::Kind::Texture;
    e.texture.sampleType = b.kind == K::DepthTexture ? TextureSampleType::Depth : b.sampleType;
    e.texture.viewDimension = b.viewDimension;
    break;
  case K::Sampler:
  case K::ComparisonSampler:
    e.kind = BindGroupLayoutEntry::Kind::Sampler;
    e.sampler.type = b.kind == K::ComparisonSampler ? SamplerBindingType::Comparison
                                                    : SamplerBindingType::Filtering;
    break;
  }
  return e;
}

// Whether a layout entry can serve what the shader declares for the binding.
bool layoutServes(const BindGroupLayoutEntry& le, const BindingReflection& b) {
  using K = BindingReflection::Kind;
  switch (b.kind) {
  case K::UniformBuffer:
    return le.kind == BindGroupLayoutEntry::Kind::Buffer &&
           le.buffer.type == BufferBindingType::Uniform &&
           (le.buffer.minBindingSize == 0 || le.buffer.minBindingSize >= b.minBindingSize);
  case K::StorageBuffer:
  case K::ReadOnlyStorageBuffer:
    return le.kind == BindGroupLayoutEntry::Kind::Buffer &&
           le.buffer.type != BufferBindingType::Uniform;
  case K::Texture:
    return le.kind == BindGroupLayoutEntry::Kind::Texture &&
           le.texture.viewDimension == b.viewDimension &&
           le.texture.sampleType != TextureSampleType::Depth;
  case K::DepthTexture:
    return le.kind == BindGroupLayoutEntry::Kind::Texture &&
           le.texture.viewDimension == b.viewDimension &&
           le.texture.sampleType == TextureSampleType::Depth;
  case K::Sampler:
    return le.kind == BindGroupLayoutEntry::Kind::Sampler &&
           le.sampler.type != SamplerBindingType::Comparison;
  case K::ComparisonSampler:
    return le.kind == BindGroupLayoutEntry::Kind::Sampler &&
           le.sampler.type == SamplerBindingType::Comparison;
  }
  return false;
}

} // namespace

std::shared_ptr<RenderPipeline> Device::createRenderPipeline(const RenderPipelineDescriptor& desc) {
  auto p = std::make_shared<RenderPipeline>();
  p->desc_ = desc;
  auto bad = [&](const std::string& rule) {
    validationError("createRenderPipeline", desc.label, rule);
    p->valid_ = false;
    return p;
  };

  // --- stages ---
  if (!desc.vertex.module || !desc.vertex.module->valid())
    return bad("has an invalid vertex module");
  p->vertexEntry_ = desc.vertex.module->find(desc.vertex.entryPoint, ShaderStageKind::Vertex);
  if (!p->vertexEntry_)
    return bad(fmt::format("names vertex entry point '{}', which module {} lacks",
                           desc.vertex.entryPoint, describe(desc.vertex.module->label())));
  if (desc.fragment) {
    if (!desc.fragment->module || !desc.fragment->module->valid())
      return bad("has an invalid fragment module");
    p->fragmentEntry_ =
        desc.fragment->module->find(desc.fragment->entryPoint, ShaderStageKind::Fragment);
    if (!p->fragmentEntry_)
      return bad(fmt::format("names fragment entry point '{}', which module {} lacks",
                             desc.fragment->entryPoint, describe(desc.fragment->module->label())));
  }
  std::vector<std::pair<const EntryPoint*, uint32_t>> stages{
      {p->vertexEntry_, ShaderStage::Vertex}};
  if (p->fragmentEntry_) stages.push_back({p->fragmentEntry_, ShaderStage::Fragment});

  // --- layout ---
  if (desc.layout) {
    if (!desc.layout->valid()) return bad("has an invalid pipeline layout");
    p->layout_ = desc.layout;
  } else {
    // layout: "auto": one group per @group used, entries from the union of both stages.
    std::map<uint32_t, std::map<uint32_t, BindGroupLayoutEntry>> groups;
    for (auto [ep, stage] : stages)
      for (auto& b : ep->bindings) {
        auto& slot = groups[b.group];
        auto it = slot.find(b.binding);
        if (it == slot.end())
          slot[b.binding] = entryFromReflection(b, stage);
        else
          it->second.visibility |= stage;
      }
    // Auto layouts mark a sampler 'non-filtering' only if... WebGPU keeps 'filtering' for every
    // non-comparison sampler; textures used with textureLoad only become 'unfilterable-float'
    // when the shader reflection says so.
    // The derived layouts are part of the pipeline, not objects the program created: a capture
    // records layout "auto" instead.
    CommandRecorder* recorder = recorder_;
    recorder_ = nullptr;
    PipelineLayoutDescriptor pld{desc.label + " (auto layout)", {}};
    uint32_t maxGroup = groups.empty() ? 0 : groups.rbegin()->first + 1;
    for (uint32_t g = 0; g < maxGroup; ++g) {
      BindGroupLayoutDescriptor d{fmt::format("{} group {}", desc.label, g), {}};
      for (auto& [_, e] : groups[g]) d.entries.push_back(e);
      auto layout = createBindGroupLayout(d);
      layout->autoDerived_ = true;
      pld.bindGroupLayouts.push_back(layout);
    }
    p->layout_ = createPipelineLayout(pld);
    recorder_ = recorder;
  }
  const auto& bgls = p->layout_->bindGroupLayouts();
  for (auto [ep, stage] : stages)
    for (auto& b : ep->bindings) {
      const BindGroupLayoutEntry* le =
          b.group < bgls.size() ? bgls[b.group]->find(b.binding) : nullptr;
      if (!le)
        return bad(
            fmt::format("entry point '{}' uses @group({}) @binding({}), which the layout lacks",
                        ep->name, b.group, b.binding));
      if (!(le->visibility & stage))
        return bad(fmt::format("@group({}) @binding({}) is not visible to entry point '{}'",
                               b.group, b.binding, ep->name));
      if (!layoutServes(*le, b))
        return bad(
            fmt::format("@group({}) @binding({}) in the layout does not match its type in '{}'",
                        b.group, b.binding, ep->name));
    }
  // A filtering sampler must not sample a depth or unfilterable-float texture.
  for (auto [ep, stage] : stages)
    for (auto& pair : ep->textureSamplerPairs) {
      auto* te = bgls[pair.textureGroup]->find(pair.textureBinding);
      auto* se = bgls[pair.samplerGroup]->find(pair.samplerBinding);
      if (te && se && se->sampler.type == SamplerBindingType::Filtering &&
          te->texture.sampleType != TextureSampleType::Float)
        return bad(fmt::format(
            "samples texture @group({}) @binding({}) ({}) with filtering sampler @group({}) "
            "@binding({}); depth and unfilterable-float textures need textureLoad, a "
            "non-filtering or a comparison sampler",
            pair.textureGroup, pair.textureBinding,
            te->texture.sampleType == TextureSampleType::Depth ? "depth" : "unfilterable-float",
            pair.samplerGroup, pair.samplerBinding));
    }

  // --- vertex buffers ---
  if (desc.vertex.buffers.size() > limits_.maxVertexBuffers)
    return bad("has more than maxVertexBuffers buffers");
  std::map<uint32_t, VertexFormat> provided;
  for (size_t i = 0; i < desc.vertex.buffers.size(); ++i) {
    const auto& vb = desc.vertex.buffers[i];
    if (vb.arrayStride > limits_.maxVertexBufferArrayStride || vb.arrayStride % 4 != 0)
      return bad(fmt::format("vertex buffer {} has arrayStride {} (a multiple of 4, at most {})", i,
                             vb.arrayStride, limits_.maxVertexBufferArrayStride));
    for (auto& a : vb.attributes) {
      const auto& fi = vertexFormatInfo(a.format);
      if (a.shaderLocation >= limits_.maxVertexAttributes)
        return bad(
            fmt::format("attribute location {} is over maxVertexAttributes", a.shaderLocation));
      if (a.offset % std::min<uint64_t>(4, fi.byteSize) != 0)
        return bad(fmt::format("attribute @location({}) offset is misaligned", a.shaderLocation));
      if (vb.arrayStride != 0 && a.offset + fi.byteSize > vb.arrayStride)
        return bad(fmt::format("attribute @location({}) ends past arrayStride", a.shaderLocation));
      if (!provided.emplace(a.shaderLocation, a.format).second)
        return bad(fmt::format("two attributes use @location({})", a.shaderLocation));
    }
  }
  for (auto& in : p->vertexEntry_->inputs) {
    auto it = provided.find(in.location);
    if (it == provided.end())
      return bad(fmt::format("vertex input @location({}) has no attribute in the vertex buffers",
                             in.location));
    if (vertexFormatInfo(it->second).baseType != in.type)
      return bad(fmt::format("vertex attribute @location({}) format does not match the shader type",
                             in.location));
  }

  // --- inter-stage interface ---
  if (p->fragmentEntry_)
    for (auto& in : p->fragmentEntry_->inputs) {
      const StageVariable* out = nullptr;
      for (auto& o : p->vertexEntry_->outputs)
        if (o.location == in.location) out = &o;
      if (!out)
        return bad(fmt::format("fragment input @location({}) is not a vertex output", in.location));
      if (out->type != in.type || out->components != in.components ||
          out->interpolation != in.interpolation || out->sampling != in.sampling)
        return bad(fmt::format("@location({}) differs between vertex output and fragment input",
                               in.location));
    }

  // --- primitive ---
  bool strip = desc.primitive.topology == PrimitiveTopology::LineStrip ||
               desc.primitive.topology == PrimitiveTopology::TriangleStrip;
  if (!strip && desc.primitive.stripIndexFormat != IndexFormat::Undefined)
    return bad("sets stripIndexFormat for a non-strip topology");

  // --- depth/stencil ---
  if (desc.depthStencil) {
    const auto& ds = *desc.depthStencil;
    const FormatInfo& fi = formatInfo(ds.format);
    if (!isDepthStencilFormat(ds.format))
      return bad(
          fmt::format("depthStencil.format {} is not a depth/stencil format", toString(ds.format)));
    if (fi.isDepth && ds.depthCompare == CompareFunction::Undefined)
      return bad("has a depth format but depthCompare is undefined");
    auto defaultFace = [](const StencilFaceState& s) {
      return s.compare == CompareFunction::Always && s.failOp == StencilOperation::Keep &&
             s.depthFailOp == StencilOperation::Keep && s.passOp == StencilOperation::Keep;
    };
    if (!fi.hasStencil && (!defaultFace(ds.stencilFront) || !defaultFace(ds.stencilBack)))
      return bad(
          fmt::format("uses stencil operations but format {} has no stencil", toString(ds.format)));
    if (desc.primitive.topology != PrimitiveTopology::TriangleList &&
        desc.primitive.topology != PrimitiveTopology::TriangleStrip &&
        (ds.depthBias != 0 || ds.depthBiasSlopeScale != 0.0f || ds.depthBiasClamp != 0.0f))
      return bad("sets depth bias for a point or line topology");
  }

  // --- multisample ---
  if (desc.multisample.count != 1 && desc.multisample.count != 4)
    return bad("has multisample.count other than 1 or 4");
  if (desc.multisample.alphaToCoverageEnabled && desc.multisample.count == 1)
    return bad("enables alphaToCoverage with multisample.count 1");

  // --- fragment targets ---
  if (desc.fragment) {
    if (desc.fragment->targets.size() > limits_.maxColorAttachments)
      return bad("has more than 8 targets");
    for (size_t i = 0; i < desc.fragment->targets.size(); ++i) {
      const auto& t = desc.fragment->targets[i];
      if (t.format == TextureFormat::Undefined) continue;
      const FormatInfo& fi = formatInfo(t.format);
      if (!fi.renderable || fi.isDepth)
        return bad(fmt::format("target {} format {} is not a renderable colour format", i,
                               toString(t.format)));
      if (t.blend && !fi.blendable)
        return bad(
            fmt::format("target {} blends but format {} is not blendable", i, toString(t.format)));
      if (t.writeMask > ColorWrite::All)
        return bad(fmt::format("target {} has an invalid writeMask", i));
      bool hasOutput = false;
      for (auto& o : p->fragmentEntry_->outputs) hasOutput |= o.location == i;
      if (!hasOutput && t.writeMask != 0)
        return bad(
            fmt::format("target {} has no @location({}) output but its writeMask is not 0", i, i));
    }
  }
  if (recorder_) recorder_->onCreateRenderPipeline(*p);
  return p;
}

} // namespace tessera
