// Encoding-time validation (the spec's "validate encoder state" rules). The first failure marks
// the encoder invalid; finish() then reports it, naming the encoder and the rule.
#include "core/commands.hpp"

#include "core/device.hpp"
#include "core/vertex_format.hpp"

#include <fmt/format.h>

namespace tessera {

namespace {
bool sameTexture(const TextureView& a, const TextureView& b) {
  return &a.texture() == &b.texture();
}
// The WebGPU copy rule: bytesPerRow must be a multiple of 256 for buffer<->texture copies.
constexpr uint32_t kBytesPerRowAlignment = 256;
} // namespace

void CommandEncoder::fail(const std::string& message) {
  if (!error_) error_ = message;
}

void RenderPassEncoder::fail(const std::string& message) { encoder_->fail(message); }

std::unique_ptr<RenderPassEncoder>
CommandEncoder::beginRenderPass(const RenderPassDescriptor& desc) {
  auto enc = std::unique_ptr<RenderPassEncoder>(new RenderPassEncoder());
  enc->encoder_ = this;
  enc->pass_.descriptor = desc;
  auto bad = [&](const std::string& rule) {
    fail(fmt::format("beginRenderPass: {} {}", describe(desc.label), rule));
    return std::move(enc);
  };
  if (passOpen_) return bad("begins while another pass is open");
  passOpen_ = true;
  if (desc.colorAttachments.size() > kMaxColorAttachments)
    return bad("has more than 8 colour attachments");
  bool any = false;
  uint32_t w = 0, h = 0, samples = 0;
  auto checkSize = [&](const TextureView& v, const char* what) -> std::string {
    uint32_t vw = v.width(), vh = v.height(), vs = v.texture().sampleCount();
    if (!any) {
      w = vw, h = vh, samples = vs, any = true;
      return {};
    }
    if (vw != w || vh != h)
      return fmt::format("{} {} is {}x{} but other attachments are {}x{}", what,
                         describe(v.texture().label()), vw, vh, w, h);
    if (vs != samples)
      return fmt::format("{} {} has sampleCount {} but other attachments have {}", what,
                         describe(v.texture().label()), vs, samples);
    return {};
  };
  for (size_t i = 0; i < desc.colorAttachments.size(); ++i) {
    const auto& ca = desc.colorAttachments[i];
    if (!ca) continue;
    if (!ca->view || !ca->view->valid())
      return bad(fmt::format("colour attachment {} has an invalid view", i));
    const TextureView& v = *ca->view;
    const FormatInfo& fi = formatInfo(v.format());
    if (!(v.texture().usage() & TextureUsage::RenderAttachment))
      return bad(fmt::format("colour attachment {}: texture {} lacks RENDER_ATTACHMENT usage", i,
                             describe(v.texture().label())));
    if (!fi.renderable || fi.isDepth)
      return bad(fmt::format("colour attachment {}: format {} is not a renderable colour format", i,
                             toString(v.format())));
    if (v.mipLevelCount() != 1 || v.arrayLayerCount() != 1)
      return bad(
          fmt::format("colour attachment {}: the view has more than one mip level or layer", i));
    if (ca->loadOp == LoadOp::Undefined || ca->storeOp == StoreOp::Undefined)
      return bad(fmt::format("colour attachment {}: loadOp and storeOp are required", i));
    if (auto e = checkSize(v, "colour attachment"); !e.empty()) return bad(e);
    if (ca->resolveTarget) {
      const TextureView& r = *ca->resolveTarget;
      if (v.texture().sampleCount() == 1)
        return bad(
            fmt::format("colour attachment {} has a resolveTarget but is not multisampled", i));
      if (r.texture().sampleCount() != 1)
        return bad(fmt::format("colour attachment {}: resolveTarget is multisampled", i));
      if (r.format() != v.format())
        return bad(fmt::format("colour attachment {}: resolveTarget format differs", i));
      if (r.width() != v.width() || r.height() != v.height())
        return bad(fmt::format("colour attachment {}: resolveTarget size differs", i));
      if (!(r.texture().usage() & TextureUsage::RenderAttachment))
        return bad(
            fmt::format("colour attachment {}: resolveTarget lacks RENDER_ATTACHMENT usage", i));
    }
  }
  if (desc.depthStencilAttachment) {
    const auto& da = *desc.depthStencilAttachment;
    if (!da.view || !da.view->valid()) return bad("depthStencilAttachment has an invalid view");
    const TextureView& v = *da.view;
    const FormatInfo& fi = formatInfo(v.format());
    if (!isDepthStencilFormat(v.format()))
      return bad(fmt::format("depthStencilAttachment format {} is not depth/stencil",
                             toString(v.format())));
    if (!(v.texture().usage() & TextureUsage::RenderAttachment))
      return bad(fmt::format("depthStencilAttachment texture {} lacks RENDER_ATTACHMENT usage",
                             describe(v.texture().label())));
    if (fi.isDepth && !da.depthReadOnly &&
        (da.depthLoadOp == LoadOp::Undefined || da.depthStoreOp == StoreOp::Undefined))
      return bad("depthStencilAttachment needs depthLoadOp and depthStoreOp");
    if (fi.hasStencil && !da.stencilReadOnly &&
        (da.stencilLoadOp == LoadOp::Undefined || da.stencilStoreOp == StoreOp::Undefined))
      return bad("depthStencilAttachment needs stencilLoadOp and stencilStoreOp");
    if (da.depthLoadOp == LoadOp::Clear &&
        !(da.depthClearValue >= 0.0f && da.depthClearValue <= 1.0f))
      return bad("depthClearValue is outside [0, 1]");
    if (auto e = checkSize(v, "depthStencilAttachment"); !e.empty()) return bad(e);
  }
  if (!any) return bad("has no attachments");
  enc->pass_.width = w;
  enc->pass_.height = h;
  enc->pass_.sampleCount = samples;
  enc->state_.viewport = {0, 0, float(w), float(h), 0, 1};
  enc->state_.scissor = {0, 0, w, h};
  return enc;
}

void RenderPassEncoder::setPipeline(std::shared_ptr<RenderPipeline> pipeline) {
  if (!pipeline || !pipeline->valid()) return fail("setPipeline: the pipeline is invalid");
  state_.pipeline = std::move(pipeline);
}

void RenderPassEncoder::setBindGroup(uint32_t index, std::shared_ptr<BindGroup> group,
                                     std::vector<uint32_t> dynamicOffsets) {
  if (index >= kMaxBindGroups)
    return fail(fmt::format("setBindGroup: index {} is over maxBindGroups", index));
  if (!group || !group->valid())
    return fail(fmt::format("setBindGroup({}): the bind group is invalid", index));
  // Usage scope: a texture bound for sampling must not be an attachment of this pass.
  for (auto& e : group->entries()) {
    if (!e.textureView) continue;
    auto clash = [&](const std::shared_ptr<TextureView>& att) {
      return att && sameTexture(*att, *e.textureView);
    };
    for (auto& ca : pass_.descriptor.colorAttachments)
      if (ca && (clash(ca->view) || clash(ca->resolveTarget)))
        return fail(fmt::format(
            "setBindGroup({}): bind group {} samples texture {} in the pass that "
            "has it as an attachment",
            index, describe(group->label()), describe(e.textureView->texture().label())));
    if (auto& ds = pass_.descriptor.depthStencilAttachment;
        ds && clash(ds->view) && !(ds->depthReadOnly && ds->stencilReadOnly))
      return fail(
          fmt::format("setBindGroup({}): bind group {} samples depth texture {} in the pass "
                      "that writes it as its depth attachment",
                      index, describe(group->label()), describe(e.textureView->texture().label())));
  }
  state_.bindGroups[index] = std::move(group);
  state_.dynamicOffsets[index] = std::move(dynamicOffsets);
}

void RenderPassEncoder::setVertexBuffer(uint32_t slot, std::shared_ptr<Buffer> buffer,
                                        uint64_t offset, std::optional<uint64_t> size) {
  if (slot >= kMaxVertexBuffers)
    return fail(fmt::format("setVertexBuffer: slot {} is over maxVertexBuffers", slot));
  if (!buffer) {
    state_.vertexBuffers[slot] = {};
    return;
  }
  if (!(buffer->usage() & BufferUsage::Vertex))
    return fail(
        fmt::format("setVertexBuffer: buffer {} lacks VERTEX usage", describe(buffer->label())));
  if (offset % 4 != 0) return fail("setVertexBuffer: offset is not a multiple of 4");
  uint64_t s = size.value_or(buffer->size() > offset ? buffer->size() - offset : 0);
  if (offset + s > buffer->size())
    return fail(
        fmt::format("setVertexBuffer: range is outside buffer {}", describe(buffer->label())));
  state_.vertexBuffers[slot] = {std::move(buffer), offset, s};
}

void RenderPassEncoder::setIndexBuffer(std::shared_ptr<Buffer> buffer, IndexFormat format,
                                       uint64_t offset, std::optional<uint64_t> size) {
  if (!buffer) return fail("setIndexBuffer: no buffer");
  if (!(buffer->usage() & BufferUsage::Index))
    return fail(
        fmt::format("setIndexBuffer: buffer {} lacks INDEX usage", describe(buffer->label())));
  if (format == IndexFormat::Undefined) return fail("setIndexBuffer: format is undefined");
  uint32_t isz = format == IndexFormat::Uint16 ? 2 : 4;
  if (offset % isz != 0) return fail("setIndexBuffer: offset is not a multiple of the index size");
  uint64_t s = size.value_or(buffer->size() > offset ? buffer->size() - offset : 0);
  if (offset + s > buffer->size())
    return fail(
        fmt::format("setIndexBuffer: range is outside buffer {}", describe(buffer->label())));
  state_.indexBuffer = {std::move(buffer), format, offset, s};
}

void RenderPassEncoder::setViewport(float x, float y, float w, float h, float minDepth,
                                    float maxDepth) {
  if (!(w >= 0 && h >= 0)) return fail("setViewport: negative width or height");
  if (!(x >= 0 && y >= 0 && x + w <= float(pass_.width) && y + h <= float(pass_.height)))
    return fail("setViewport: the viewport is outside the render targets");
  if (!(minDepth >= 0 && minDepth <= 1 && maxDepth >= 0 && maxDepth <= 1 && minDepth <= maxDepth))
    return fail("setViewport: minDepth/maxDepth must satisfy 0 <= minDepth <= maxDepth <= 1");
  state_.viewport = {x, y, w, h, minDepth, maxDepth};
}

void RenderPassEncoder::setScissorRect(uint32_t x, uint32_t y, uint32_t w, uint32_t h) {
  if (uint64_t(x) + w > pass_.width || uint64_t(y) + h > pass_.height)
    return fail("setScissorRect: the rectangle is outside the render targets");
  state_.scissor = {x, y, w, h};
}

void RenderPassEncoder::setBlendConstant(const Color& c) { state_.blendConstant = c; }
void RenderPassEncoder::setStencilReference(uint32_t r) { state_.stencilReference = r; }

void RenderPassEncoder::popDebugGroup() {
  if (debugGroups_.empty()) return fail("popDebugGroup: no debug group is open");
  debugGroups_.pop_back();
}

bool RenderPassEncoder::validateDraw(const char* call) {
  auto bad = [&](const std::string& rule) {
    fail(fmt::format("{}: {}", call, rule));
    return false;
  };
  if (ended_) return bad("the pass has ended");
  if (!state_.pipeline) return bad("no pipeline is set");
  const RenderPipeline& p = *state_.pipeline;
  const auto& desc = p.descriptor();
  // Attachment state: formats and sample count must match the pass.
  if (desc.multisample.count != pass_.sampleCount)
    return bad(fmt::format("pipeline {} has sampleCount {} but the pass has {}",
                           describe(p.label()), desc.multisample.count, pass_.sampleCount));
  size_t nTargets = desc.fragment ? desc.fragment->targets.size() : 0;
  size_t nAtt = pass_.descriptor.colorAttachments.size();
  for (size_t i = 0; i < std::max(nTargets, nAtt); ++i) {
    TextureFormat tf = i < nTargets ? desc.fragment->targets[i].format : TextureFormat::Undefined;
    TextureFormat af = i < nAtt && pass_.descriptor.colorAttachments[i]
                           ? pass_.descriptor.colorAttachments[i]->view->format()
                           : TextureFormat::Undefined;
    if (tf != af)
      return bad(fmt::format("pipeline {} target {} is {} but the pass attachment is {}",
                             describe(p.label()), i, toString(tf), toString(af)));
  }
  TextureFormat pdf = desc.depthStencil ? desc.depthStencil->format : TextureFormat::Undefined;
  TextureFormat adf = pass_.descriptor.depthStencilAttachment
                          ? pass_.descriptor.depthStencilAttachment->view->format()
                          : TextureFormat::Undefined;
  if (pdf != adf)
    return bad(fmt::format("pipeline {} depthStencil format {} does not match the pass's {}",
                           describe(p.label()), toString(pdf), toString(adf)));
  if (desc.depthStencil && pass_.descriptor.depthStencilAttachment) {
    const auto& da = *pass_.descriptor.depthStencilAttachment;
    if (da.depthReadOnly && desc.depthStencil->depthWriteEnabled)
      return bad("the pipeline writes depth but the pass's depth attachment is read-only");
  }
  // Bind groups must match the pipeline layout's group layouts.
  const auto& bgls = p.layout().bindGroupLayouts();
  for (size_t g = 0; g < bgls.size(); ++g) {
    const auto& bg = state_.bindGroups[g];
    if (!bg)
      return bad(fmt::format("pipeline {} needs a bind group at index {}", describe(p.label()), g));
    if (!bg->layout().equivalent(*bgls[g]))
      return bad(fmt::format(
          "bind group {} at index {} does not match layout {} of pipeline {}{}",
          describe(bg->label()), g, describe(bgls[g]->label()), describe(p.label()),
          bgls[g]->derivedFromAutoLayout() || bg->layout().derivedFromAutoLayout()
              ? " (a layout \"auto\" pipeline accepts only bind groups made with its own "
                "getBindGroupLayout)"
              : ""));
  }
  return true;
}

void RenderPassEncoder::draw(uint32_t vertexCount, uint32_t instanceCount, uint32_t firstVertex,
                             uint32_t firstInstance) {
  if (!validateDraw("draw")) return;
  const auto& desc = state_.pipeline->descriptor();
  // Vertex buffers big enough for the draw (the spec's "validate vertex buffers" steps).
  for (size_t i = 0; i < desc.vertex.buffers.size(); ++i) {
    const auto& layout = desc.vertex.buffers[i];
    if (layout.attributes.empty()) continue;
    const auto& vb = state_.vertexBuffers[i];
    if (!vb.buffer)
      return fail(fmt::format("draw: pipeline {} needs a vertex buffer in slot {}",
                              describe(state_.pipeline->label()), i));
    uint64_t lastStride = 0;
    for (auto& a : layout.attributes)
      lastStride = std::max(lastStride, a.offset + vertexFormatInfo(a.format).byteSize);
    uint64_t n = layout.stepMode == VertexStepMode::Vertex
                     ? uint64_t(firstVertex) + vertexCount
                     : uint64_t(firstInstance) + instanceCount;
    if (n == 0 || (layout.stepMode == VertexStepMode::Vertex ? vertexCount : instanceCount) == 0)
      continue;
    uint64_t need = (n - 1) * layout.arrayStride + lastStride;
    if (need > vb.size)
      return fail(fmt::format("draw: vertex buffer {} in slot {} holds {} bytes, the draw needs {}",
                              describe(vb.buffer->label()), i, vb.size, need));
  }
  if (desc.vertex.buffers.empty()) {
    for (size_t i = 0; i < kMaxVertexBuffers; ++i)
      if (state_.vertexBuffers[i].buffer)
        encoder_->device_->errors().warnOnce(
            "vertex-buffer-unused", state_.pipeline->label(),
            fmt::format("pipeline {} declares no vertex buffers (a full-screen pass builds its "
                        "vertices from vertex_index) but buffer {} is bound in slot {}: unbind it",
                        describe(state_.pipeline->label()),
                        describe(state_.vertexBuffers[i].buffer->label()), i));
  }
  DrawCommand d = state_;
  d.indexed = false;
  d.count = vertexCount, d.instanceCount = instanceCount, d.first = firstVertex,
  d.firstInstance = firstInstance;
  d.label =
      !marker_.empty() ? marker_ : (debugGroups_.empty() ? std::string() : debugGroups_.back());
  pass_.draws.push_back(std::move(d));
}

void RenderPassEncoder::drawIndexed(uint32_t indexCount, uint32_t instanceCount,
                                    uint32_t firstIndex, int32_t baseVertex,
                                    uint32_t firstInstance) {
  if (!validateDraw("drawIndexed")) return;
  const auto& desc = state_.pipeline->descriptor();
  const auto& ib = state_.indexBuffer;
  if (!ib.buffer) return fail("drawIndexed: no index buffer is set");
  uint32_t isz = ib.format == IndexFormat::Uint16 ? 2 : 4;
  if ((uint64_t(firstIndex) + indexCount) * isz > ib.size)
    return fail(fmt::format(
        "drawIndexed: index buffer {} holds {} indices, the draw reads up to {}",
        describe(ib.buffer->label()), ib.size / isz, uint64_t(firstIndex) + indexCount));
  bool strip = desc.primitive.topology == PrimitiveTopology::LineStrip ||
               desc.primitive.topology == PrimitiveTopology::TriangleStrip;
  if (strip && desc.primitive.stripIndexFormat != ib.format)
    return fail("drawIndexed: the index format does not match the pipeline's stripIndexFormat");
  for (size_t i = 0; i < desc.vertex.buffers.size(); ++i) {
    const auto& layout = desc.vertex.buffers[i];
    if (layout.attributes.empty()) continue;
    const auto& vb = state_.vertexBuffers[i];
    if (!vb.buffer)
      return fail(fmt::format("drawIndexed: pipeline {} needs a vertex buffer in slot {}",
                              describe(state_.pipeline->label()), i));
    if (layout.stepMode == VertexStepMode::Instance && instanceCount > 0) {
      uint64_t lastStride = 0;
      for (auto& a : layout.attributes)
        lastStride = std::max(lastStride, a.offset + vertexFormatInfo(a.format).byteSize);
      uint64_t need =
          (uint64_t(firstInstance) + instanceCount - 1) * layout.arrayStride + lastStride;
      if (need > vb.size)
        return fail(fmt::format("drawIndexed: instance buffer {} holds {} bytes, the draw needs {}",
                                describe(vb.buffer->label()), vb.size, need));
    }
  }
  DrawCommand d = state_;
  d.indexed = true;
  d.count = indexCount, d.instanceCount = instanceCount, d.first = firstIndex,
  d.baseVertex = baseVertex, d.firstInstance = firstInstance;
  d.label =
      !marker_.empty() ? marker_ : (debugGroups_.empty() ? std::string() : debugGroups_.back());
  pass_.draws.push_back(std::move(d));
}

void RenderPassEncoder::end() {
  if (ended_) return fail("end: the pass has already ended");
  ended_ = true;
  encoder_->passOpen_ = false;
  encoder_->commands_.push_back(std::move(pass_));
}

// ---------------------------------------------------------------------------------------------
bool CommandEncoder::validateTextureCopy(const ImageCopyTexture& t, const Extent3D& size,
                                         const char* call, uint32_t needUsage) {
  auto bad = [&](const std::string& rule) {
    fail(fmt::format("{}: texture {} {}", call, t.texture ? describe(t.texture->label()) : "(null)",
                     rule));
    return false;
  };
  if (!t.texture || !t.texture->valid()) return bad("is invalid");
  const Texture& tex = *t.texture;
  if (!(tex.usage() & needUsage))
    return bad(needUsage == TextureUsage::CopySrc ? "lacks COPY_SRC usage"
                                                  : "lacks COPY_DST usage");
  if (t.mipLevel >= tex.mipLevelCount()) return bad("mipLevel is out of range");
  if (uint64_t(t.origin.x) + size.width > tex.mipWidth(t.mipLevel) ||
      uint64_t(t.origin.y) + size.height > tex.mipHeight(t.mipLevel) ||
      uint64_t(t.origin.z) + size.depthOrArrayLayers > tex.depthOrArrayLayers())
    return bad("copy region is outside the texture");
  if (tex.sampleCount() > 1 && std::string_view(call) != "copyTextureToTexture")
    return bad("is multisampled; only copyTextureToTexture copies multisampled textures");
  const FormatInfo& fi = formatInfo(tex.format());
  if (fi.isDepth || fi.hasStencil) {
    if (size.width != tex.mipWidth(t.mipLevel) || size.height != tex.mipHeight(t.mipLevel))
      return bad("is a depth/stencil texture; copies must cover whole subresources");
  }
  return true;
}

bool CommandEncoder::validateBufferLayout(const ImageCopyBuffer& b, const ImageCopyTexture& t,
                                          const Extent3D& size, const char* call,
                                          uint32_t needUsage) {
  auto bad = [&](const std::string& rule) {
    fail(fmt::format("{}: buffer {} {}", call, b.buffer ? describe(b.buffer->label()) : "(null)",
                     rule));
    return false;
  };
  if (!b.buffer || !b.buffer->valid()) return bad("is invalid");
  if (!(b.buffer->usage() & needUsage))
    return bad(needUsage == BufferUsage::CopySrc ? "lacks COPY_SRC usage" : "lacks COPY_DST usage");
  const FormatInfo& fi = formatInfo(t.texture->format());
  // Aspect rules: depth24plus formats have no copyable depth; depth32float cannot be written from a buffer.
  TextureFormat f = t.texture->format();
  if (fi.isDepth && t.aspect != TextureAspect::StencilOnly) {
    if (f == TextureFormat::Depth24Plus || f == TextureFormat::Depth24PlusStencil8)
      return bad(fmt::format("copies the depth aspect of {}, which is not copyable", toString(f)));
    if (f == TextureFormat::Depth32Float && needUsage == BufferUsage::CopySrc)
      return bad("copies into depth32float from a buffer, which WebGPU forbids");
  }
  uint32_t texel = (fi.hasStencil && t.aspect == TextureAspect::StencilOnly) ? 1 : fi.bytesPerTexel;
  uint64_t rowBytes = uint64_t(size.width) * texel;
  bool multiRow = size.height > 1 || size.depthOrArrayLayers > 1;
  if (b.bytesPerRow % kBytesPerRowAlignment != 0 && (multiRow || b.bytesPerRow != 0))
    return bad(fmt::format("bytesPerRow {} is not a multiple of {}", b.bytesPerRow,
                           kBytesPerRowAlignment));
  if (multiRow && b.bytesPerRow < rowBytes)
    return bad(
        fmt::format("bytesPerRow {} is less than a row's {} bytes", b.bytesPerRow, rowBytes));
  uint32_t rows = b.rowsPerImage.value_or(size.height);
  if (rows < size.height) return bad("rowsPerImage is less than the copy height");
  if (b.offset % texel != 0) return bad("offset is not a multiple of the texel size");
  uint64_t need = 0;
  if (size.width && size.height && size.depthOrArrayLayers)
    need = b.offset + uint64_t(b.bytesPerRow) * rows * (size.depthOrArrayLayers - 1) +
           uint64_t(b.bytesPerRow) * (size.height - 1) + rowBytes;
  if (need > b.buffer->size())
    return bad(fmt::format("holds {} bytes; the copy needs {}", b.buffer->size(), need));
  return true;
}

void CommandEncoder::copyBufferToBuffer(std::shared_ptr<Buffer> src, uint64_t srcOffset,
                                        std::shared_ptr<Buffer> dst, uint64_t dstOffset,
                                        uint64_t size) {
  if (!src || !dst) return fail("copyBufferToBuffer: null buffer");
  if (!(src->usage() & BufferUsage::CopySrc))
    return fail(
        fmt::format("copyBufferToBuffer: source {} lacks COPY_SRC usage", describe(src->label())));
  if (!(dst->usage() & BufferUsage::CopyDst))
    return fail(fmt::format("copyBufferToBuffer: destination {} lacks COPY_DST usage",
                            describe(dst->label())));
  if (size % 4 || srcOffset % 4 || dstOffset % 4)
    return fail("copyBufferToBuffer: offsets and size must be multiples of 4");
  if (srcOffset + size > src->size() || dstOffset + size > dst->size())
    return fail("copyBufferToBuffer: range is outside a buffer");
  if (src == dst) return fail("copyBufferToBuffer: source and destination are the same buffer");
  commands_.push_back(
      CopyBufferToBufferCommand{std::move(src), std::move(dst), srcOffset, dstOffset, size});
}

void CommandEncoder::copyBufferToTexture(const ImageCopyBuffer& src, const ImageCopyTexture& dst,
                                         const Extent3D& size) {
  if (!validateTextureCopy(dst, size, "copyBufferToTexture", TextureUsage::CopyDst)) return;
  if (!validateBufferLayout(src, dst, size, "copyBufferToTexture", BufferUsage::CopySrc)) return;
  commands_.push_back(CopyBufferToTextureCommand{src, dst, size});
}

void CommandEncoder::copyTextureToBuffer(const ImageCopyTexture& src, const ImageCopyBuffer& dst,
                                         const Extent3D& size) {
  if (!validateTextureCopy(src, size, "copyTextureToBuffer", TextureUsage::CopySrc)) return;
  if (!validateBufferLayout(dst, src, size, "copyTextureToBuffer", BufferUsage::CopyDst)) return;
  commands_.push_back(CopyTextureToBufferCommand{src, dst, size});
}

void CommandEncoder::copyTextureToTexture(const ImageCopyTexture& src, const ImageCopyTexture& dst,
                                          const Extent3D& size) {
  if (!validateTextureCopy(src, size, "copyTextureToTexture", TextureUsage::CopySrc)) return;
  if (!validateTextureCopy(dst, size, "copyTextureToTexture", TextureUsage::CopyDst)) return;
  auto strip = [](TextureFormat f) {
    if (f == TextureFormat::RGBA8UnormSrgb) return TextureFormat::RGBA8Unorm;
    if (f == TextureFormat::BGRA8UnormSrgb) return TextureFormat::BGRA8Unorm;
    return f;
  };
  if (strip(src.texture->format()) != strip(dst.texture->format()))
    return fail("copyTextureToTexture: formats are not copy-compatible");
  if (src.texture->sampleCount() != dst.texture->sampleCount())
    return fail("copyTextureToTexture: sample counts differ");
  if (src.texture == dst.texture && src.mipLevel == dst.mipLevel)
    return fail("copyTextureToTexture: source and destination subresources overlap");
  commands_.push_back(CopyTextureToTextureCommand{src, dst, size});
}

std::shared_ptr<CommandBuffer> CommandEncoder::finish(const CommandBufferDescriptor& desc) {
  auto cb = std::make_shared<CommandBuffer>();
  cb->label_ = desc.label;
  if (finished_)
    fail("finish: the encoder has already finished");
  else if (passOpen_)
    fail("finish: a render pass is still open");
  finished_ = true;
  if (error_) {
    device_->validationError("CommandEncoder.finish", label_, "is invalid: " + *error_);
    return cb; // an empty, invalid buffer: submitting it does nothing
  }
  cb->commands_ = std::move(commands_);
  return cb;
}

} // namespace tessera
