#include "core/device.hpp"

#include "core/recorder.hpp"

#include <algorithm>
#include <bit>
#include <fmt/format.h>
#include <set>

namespace tessera {

std::string describe(const std::string& label) {
  return label.empty() ? std::string("(unlabeled)") : "'" + label + "'";
}

Device::Device(std::unique_ptr<RenderBackend> backend, const DeviceDescriptor& desc)
    : limits_(desc.requiredLimits), backend_(std::move(backend)) {
  queue_.device_ = this;
}

void Device::validationError(const std::string& call, const std::string& label,
                             const std::string& rule) {
  errors_.report(ErrorType::Validation, fmt::format("{}: {} {}", call, describe(label), rule));
}

std::unique_ptr<CommandEncoder> Device::createCommandEncoder(const CommandEncoderDescriptor& d) {
  auto e = std::make_unique<CommandEncoder>();
  e->device_ = this;
  e->label_ = d.label;
  return e;
}

// ---------------------------------------------------------------------------------------------
std::shared_ptr<Buffer> Device::createBuffer(const BufferDescriptor& desc) {
  auto b = std::make_shared<Buffer>();
  b->device_ = this;
  b->label_ = desc.label;
  b->usage_ = desc.usage;
  auto bad = [&](const std::string& rule) {
    validationError("createBuffer", desc.label, rule);
    b->valid_ = false;
    return b;
  };
  if (desc.usage == 0) return bad("has no usage flags");
  if ((desc.usage & BufferUsage::MapRead) &&
      (desc.usage & ~(BufferUsage::MapRead | BufferUsage::CopyDst)))
    return bad("combines MAP_READ with usages other than COPY_DST");
  if ((desc.usage & BufferUsage::MapWrite) &&
      (desc.usage & ~(BufferUsage::MapWrite | BufferUsage::CopySrc)))
    return bad("combines MAP_WRITE with usages other than COPY_SRC");
  if (desc.mappedAtCreation && desc.size % 4 != 0)
    return bad("is mappedAtCreation but its size is not a multiple of 4");
  if (desc.size > limits_.maxBufferSize) {
    errors_.report(ErrorType::OutOfMemory,
                   fmt::format("createBuffer: {} size {} exceeds maxBufferSize {}",
                               describe(desc.label), desc.size, limits_.maxBufferSize));
    b->valid_ = false;
    return b;
  }
  b->data_.assign(desc.size, std::byte{0});
  if (desc.mappedAtCreation) {
    b->mapState_ = Buffer::MapState::Mapped;
    b->mapMode_ = MapMode::Write;
    b->mapSize_ = desc.size;
  }
  if (recorder_) recorder_->onCreateBuffer(*b);
  return b;
}

// ---------------------------------------------------------------------------------------------
std::shared_ptr<Texture> Device::createTexture(const TextureDescriptor& desc) {
  auto t = std::make_shared<Texture>();
  t->device_ = this;
  t->desc_ = desc;
  auto bad = [&](const std::string& rule) {
    validationError("createTexture", desc.label, rule);
    t->valid_ = false;
    return t;
  };
  const FormatInfo& fi = formatInfo(desc.format);
  const auto& s = desc.size;
  if (desc.format == TextureFormat::Undefined) return bad("has format 'undefined'");
  if (desc.usage == 0) return bad("has no usage flags");
  if (desc.dimension != TextureDimension::D2)
    return bad("is not 2D (only 2D textures are supported)");
  if (s.width == 0 || s.height == 0 || s.depthOrArrayLayers == 0) return bad("has a zero size");
  if (s.width > limits_.maxTextureDimension2D || s.height > limits_.maxTextureDimension2D)
    return bad(fmt::format("is {}x{}, over maxTextureDimension2D ({})", s.width, s.height,
                           limits_.maxTextureDimension2D));
  if (s.depthOrArrayLayers > limits_.maxTextureArrayLayers)
    return bad("has more array layers than maxTextureArrayLayers");
  uint32_t maxMips = std::bit_width(std::max(s.width, s.height));
  if (desc.mipLevelCount == 0 || desc.mipLevelCount > maxMips)
    return bad(fmt::format("has mipLevelCount {} (1..{} allowed for its size)", desc.mipLevelCount,
                           maxMips));
  if (desc.sampleCount != 1 && desc.sampleCount != 4)
    return bad("has a sampleCount other than 1 or 4");
  if ((desc.usage & TextureUsage::RenderAttachment) && !fi.renderable)
    return bad(fmt::format("has RENDER_ATTACHMENT usage but format {} is not renderable",
                           toString(desc.format)));
  if (desc.sampleCount == 4) {
    if (desc.mipLevelCount != 1 || s.depthOrArrayLayers != 1)
      return bad("is multisampled with more than one mip level or layer");
    if (!fi.multisample)
      return bad(fmt::format("format {} does not support multisampling", toString(desc.format)));
    if (!(desc.usage & TextureUsage::RenderAttachment))
      return bad("is multisampled without RENDER_ATTACHMENT usage");
    if (desc.usage & TextureUsage::StorageBinding)
      return bad("is multisampled with STORAGE_BINDING usage");
  }
  uint64_t bytes = 0;
  for (uint32_t l = 0; l < desc.mipLevelCount; ++l)
    bytes += uint64_t(std::max(1u, s.width >> l)) * std::max(1u, s.height >> l) * fi.bytesPerTexel *
             desc.sampleCount * s.depthOrArrayLayers;
  if (bytes > limits_.maxTextureBytes) {
    errors_.report(ErrorType::OutOfMemory,
                   fmt::format("createTexture: {} needs {} bytes, over the limit of {}",
                               describe(desc.label), bytes, limits_.maxTextureBytes));
    t->valid_ = false;
    return t;
  }
  t->texelBytes_ = fi.bytesPerTexel;
  for (uint32_t l = 0; l < desc.mipLevelCount; ++l)
    for (uint32_t layer = 0; layer < s.depthOrArrayLayers; ++layer)
      t->subresources_.emplace_back(size_t(std::max(1u, s.width >> l)) *
                                    std::max(1u, s.height >> l) * fi.bytesPerTexel *
                                    desc.sampleCount);
  if (recorder_) recorder_->onCreateTexture(*t);
  return t;
}

// ---------------------------------------------------------------------------------------------
std::shared_ptr<Sampler> Device::createSampler(const SamplerDescriptor& desc) {
  auto s = std::make_shared<Sampler>();
  s->desc_ = desc;
  s->exactTexelWeights_ = backend_->exactTexelWeights();
  auto bad = [&](const std::string& rule) {
    validationError("createSampler", desc.label, rule);
    s->valid_ = false;
    return s;
  };
  if (!(desc.lodMinClamp >= 0.0f)) return bad("has lodMinClamp < 0");
  if (!(desc.lodMaxClamp >= desc.lodMinClamp)) return bad("has lodMaxClamp < lodMinClamp");
  if (desc.maxAnisotropy < 1) return bad("has maxAnisotropy < 1");
  if (desc.maxAnisotropy > 1 &&
      !(desc.magFilter == FilterMode::Linear && desc.minFilter == FilterMode::Linear &&
        desc.mipmapFilter == MipmapFilterMode::Linear))
    return bad("has maxAnisotropy > 1 but not all filters linear");
  if (recorder_) recorder_->onCreateSampler(*s);
  return s;
}

// ---------------------------------------------------------------------------------------------
const BindGroupLayoutEntry* BindGroupLayout::find(uint32_t binding) const {
  for (auto& e : desc_.entries)
    if (e.binding == binding) return &e;
  return nullptr;
}

static bool sameEntry(const BindGroupLayoutEntry& a, const BindGroupLayoutEntry& b) {
  if (a.binding != b.binding || a.visibility != b.visibility || a.kind != b.kind) return false;
  switch (a.kind) {
  case BindGroupLayoutEntry::Kind::Buffer:
    return a.buffer.type == b.buffer.type &&
           a.buffer.hasDynamicOffset == b.buffer.hasDynamicOffset &&
           a.buffer.minBindingSize == b.buffer.minBindingSize;
  case BindGroupLayoutEntry::Kind::Sampler:
    return a.sampler.type == b.sampler.type;
  case BindGroupLayoutEntry::Kind::Texture:
    return a.texture.sampleType == b.texture.sampleType &&
           a.texture.viewDimension == b.texture.viewDimension &&
           a.texture.multisampled == b.texture.multisampled;
  }
  return false;
}

bool BindGroupLayout::equivalent(const BindGroupLayout& o) const {
  if (this == &o) return true;
  if (autoDerived_ || o.autoDerived_) return false;
  if (desc_.entries.size() != o.desc_.entries.size()) return false;
  for (auto& e : desc_.entries) {
    auto* f = o.find(e.binding);
    if (!f || !sameEntry(e, *f)) return false;
  }
  return true;
}

std::shared_ptr<BindGroupLayout>
Device::createBindGroupLayout(const BindGroupLayoutDescriptor& desc) {
  auto l = std::make_shared<BindGroupLayout>();
  l->desc_ = desc;
  std::set<uint32_t> seen;
  for (auto& e : desc.entries) {
    std::string rule;
    if (!seen.insert(e.binding).second)
      rule = fmt::format("uses binding {} twice", e.binding);
    else if (e.binding >= kMaxBindingSlots)
      rule =
          fmt::format("uses binding {} (Tessera supports 0..{})", e.binding, kMaxBindingSlots - 1);
    else if (e.kind == BindGroupLayoutEntry::Kind::Texture && e.texture.multisampled &&
             e.texture.sampleType == TextureSampleType::Float)
      rule = fmt::format("binding {} is multisampled with sampleType 'float'", e.binding);
    if (!rule.empty()) {
      validationError("createBindGroupLayout", desc.label, rule);
      l->valid_ = false;
      return l;
    }
  }
  if (recorder_) recorder_->onCreateBindGroupLayout(*l);
  return l;
}

// Which layout sample types accept a view of `format` (the spec's texture format tables):
// depth formats bind as 'depth' or 'unfilterable-float'; filterable colour formats bind as
// 'float' or 'unfilterable-float'.
static bool sampleTypeCompatible(TextureSampleType layout, TextureFormat format) {
  TextureSampleType f = formatInfo(format).sampleType;
  if (layout == f) return true;
  if (layout == TextureSampleType::UnfilterableFloat)
    return f == TextureSampleType::Float || f == TextureSampleType::Depth;
  return false;
}

std::shared_ptr<BindGroup> Device::createBindGroup(const BindGroupDescriptor& desc) {
  auto g = std::make_shared<BindGroup>();
  g->desc_ = desc;
  auto bad = [&](const std::string& rule) {
    validationError("createBindGroup", desc.label, rule);
    g->valid_ = false;
    return g;
  };
  if (!desc.layout || !desc.layout->valid()) return bad("has an invalid layout");
  const auto& layout = *desc.layout;
  if (desc.entries.size() != layout.entries().size())
    return bad(fmt::format("has {} entries but its layout {} has {}", desc.entries.size(),
                           describe(layout.label()), layout.entries().size()));
  std::set<uint32_t> seen;
  for (auto& e : desc.entries) {
    const BindGroupLayoutEntry* le = layout.find(e.binding);
    if (!le) return bad(fmt::format("binding {} is not in its layout", e.binding));
    if (!seen.insert(e.binding).second)
      return bad(fmt::format("binding {} appears twice", e.binding));
    switch (le->kind) {
    case BindGroupLayoutEntry::Kind::Buffer: {
      if (!e.buffer) return bad(fmt::format("binding {} needs a buffer", e.binding));
      if (!e.buffer->valid())
        return bad(fmt::format("binding {} has an invalid buffer", e.binding));
      bool uniform = le->buffer.type == BufferBindingType::Uniform;
      uint32_t need = uniform ? BufferUsage::Uniform : BufferUsage::Storage;
      if (!(e.buffer->usage() & need))
        return bad(fmt::format("binding {}: buffer {} lacks {} usage", e.binding,
                               describe(e.buffer->label()), uniform ? "UNIFORM" : "STORAGE"));
      if (e.offset % limits_.minUniformBufferOffsetAlignment != 0)
        return bad(fmt::format("binding {}: offset {} is not a multiple of {}", e.binding, e.offset,
                               limits_.minUniformBufferOffsetAlignment));
      if (e.offset > e.buffer->size())
        return bad(fmt::format("binding {}: offset is past the end of the buffer", e.binding));
      uint64_t size = e.size.value_or(e.buffer->size() - e.offset);
      if (e.offset + size > e.buffer->size())
        return bad(fmt::format("binding {}: range {}+{} is outside buffer {} of size {}", e.binding,
                               e.offset, size, describe(e.buffer->label()), e.buffer->size()));
      if (size == 0) return bad(fmt::format("binding {}: the bound range is empty", e.binding));
      if (size < le->buffer.minBindingSize)
        return bad(fmt::format("binding {}: {} bytes bound, below minBindingSize {}", e.binding,
                               size, le->buffer.minBindingSize));
      if (uniform && size > limits_.maxUniformBufferBindingSize)
        return bad(fmt::format("binding {}: over maxUniformBufferBindingSize", e.binding));
      break;
    }
    case BindGroupLayoutEntry::Kind::Sampler: {
      if (!e.sampler) return bad(fmt::format("binding {} needs a sampler", e.binding));
      bool cmp = e.sampler->isComparison();
      switch (le->sampler.type) {
      case SamplerBindingType::Filtering:
        if (cmp)
          return bad(
              fmt::format("binding {}: a comparison sampler in a 'filtering' slot", e.binding));
        break;
      case SamplerBindingType::NonFiltering:
        if (cmp || e.sampler->isFiltering())
          return bad(fmt::format("binding {}: sampler {} filters but the slot is 'non-filtering'",
                                 e.binding, describe(e.sampler->label())));
        break;
      case SamplerBindingType::Comparison:
        if (!cmp)
          return bad(fmt::format("binding {}: the slot needs a comparison sampler", e.binding));
        break;
      }
      break;
    }
    case BindGroupLayoutEntry::Kind::Texture: {
      if (!e.textureView) return bad(fmt::format("binding {} needs a texture view", e.binding));
      const TextureView& v = *e.textureView;
      if (!v.valid()) return bad(fmt::format("binding {} has an invalid texture view", e.binding));
      if (!(v.texture().usage() & TextureUsage::TextureBinding))
        return bad(fmt::format("binding {}: texture {} lacks TEXTURE_BINDING usage", e.binding,
                               describe(v.texture().label())));
      if (v.dimension() != le->texture.viewDimension)
        return bad(fmt::format("binding {}: view dimension does not match the layout", e.binding));
      if ((v.texture().sampleCount() > 1) != le->texture.multisampled)
        return bad(fmt::format("binding {}: multisampling does not match the layout", e.binding));
      if (!sampleTypeCompatible(le->texture.sampleType, v.format()))
        return bad(fmt::format("binding {}: format {} of texture {} is not compatible with the "
                               "layout's sample type",
                               e.binding, toString(v.format()), describe(v.texture().label())));
      break;
    }
    }
  }
  if (recorder_) recorder_->onCreateBindGroup(*g);
  return g;
}

std::shared_ptr<PipelineLayout> Device::createPipelineLayout(const PipelineLayoutDescriptor& desc) {
  auto p = std::make_shared<PipelineLayout>();
  p->desc_ = desc;
  if (desc.bindGroupLayouts.size() > limits_.maxBindGroups) {
    validationError("createPipelineLayout", desc.label,
                    "has more bind group layouts than maxBindGroups");
    p->valid_ = false;
  }
  for (auto& l : desc.bindGroupLayouts)
    if (!l || !l->valid()) {
      validationError("createPipelineLayout", desc.label, "has an invalid bind group layout");
      p->valid_ = false;
      break;
    }
  if (recorder_ && p->valid_) recorder_->onCreatePipelineLayout(*p);
  return p;
}

std::shared_ptr<ShaderModule> Device::createShaderModule(const ShaderModuleDescriptor& desc) {
  auto m = std::make_shared<ShaderModule>();
  m->desc_ = desc;
  for (auto& e : desc.entryPoints) {
    std::string rule;
    if (e.stage == ShaderStageKind::Vertex && !e.vertex)
      rule = "has a vertex entry point without code";
    if (e.stage == ShaderStageKind::Fragment && (!e.fragmentRef || !e.fragmentSimd))
      rule = "has a fragment entry point without code";
    for (auto& b : e.bindings)
      if (b.group >= kMaxBindGroups || b.binding >= kMaxBindingSlots)
        rule = fmt::format("uses @group({}) @binding({}), outside Tessera's table", b.group,
                           b.binding);
    for (auto& v : e.outputs)
      if (v.location >= kMaxInterStageLocations) rule = "uses an output @location above the limit";
    if (!rule.empty()) {
      validationError("createShaderModule", desc.label, "entry point '" + e.name + "' " + rule);
      m->valid_ = false;
      break;
    }
  }
  if (recorder_ && m->valid_) recorder_->onCreateShaderModule(*m);
  return m;
}

const EntryPoint* ShaderModule::find(const std::string& name, ShaderStageKind stage) const {
  for (auto& e : desc_.entryPoints)
    if (e.stage == stage && (name.empty() || e.name == name)) return &e;
  return nullptr;
}

} // namespace tessera
