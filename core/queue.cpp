// Queue: writes, copies and submit. Submission executes at once, in order; render passes go to
// the backend.
#include "core/device.hpp"
#include "core/recorder.hpp"

#include <cstring>
#include <fmt/format.h>

namespace tessera {

namespace {

// Copies texel rows between linear memory and a texture subresource. For the stencil aspect of
// depth24plus-stencil8 only the stencil byte moves.
void copyRows(Texture& tex, const ImageCopyTexture& t, std::byte* linear, uint32_t bytesPerRow,
              uint32_t rowsPerImage, const Extent3D& size, bool toTexture) {
  bool stencil = t.aspect == TextureAspect::StencilOnly;
  uint32_t tb = tex.texelBytes();
  for (uint32_t z = 0; z < size.depthOrArrayLayers; ++z)
    for (uint32_t y = 0; y < size.height; ++y) {
      std::byte* row = linear + (size_t(z) * rowsPerImage + y) * bytesPerRow;
      if (!stencil) {
        std::byte* texRow = tex.texel(t.mipLevel, t.origin.z + z, t.origin.x, t.origin.y + y);
        if (toTexture)
          std::memcpy(texRow, row, size_t(size.width) * tb);
        else
          std::memcpy(row, texRow, size_t(size.width) * tb);
        continue;
      }
      for (uint32_t x = 0; x < size.width; ++x) {
        std::byte* texel = tex.texel(t.mipLevel, t.origin.z + z, t.origin.x + x, t.origin.y + y);
        if (toTexture)
          encodeStencil(tex.format(), uint8_t(row[x]), texel);
        else
          row[x] = std::byte(decodeStencil(tex.format(), texel));
      }
    }
}

} // namespace

void Queue::writeBuffer(Buffer& buffer, uint64_t offset, const void* data, uint64_t size) {
  std::string rule;
  if (!buffer.valid())
    rule = "is invalid";
  else if (!(buffer.usage() & BufferUsage::CopyDst))
    rule = "lacks COPY_DST usage";
  else if (offset % 4 || size % 4)
    rule = "offset and size must be multiples of 4";
  else if (offset + size > buffer.size())
    rule =
        fmt::format("write [{}, {}) is outside its {} bytes", offset, offset + size, buffer.size());
  else if (buffer.mapState() != Buffer::MapState::Unmapped)
    rule = "is mapped";
  if (!rule.empty()) return device_->validationError("writeBuffer", buffer.label(), rule);
  std::memcpy(buffer.data() + offset, data, size);
  if (device_->recorder()) device_->recorder()->onWriteBuffer(buffer, offset, data, size);
}

void Queue::writeTexture(const ImageCopyTexture& dst, const void* data, uint64_t dataSize,
                         const DataLayout& layout, const Extent3D& size) {
  std::string rule;
  const Texture* tex = dst.texture.get();
  if (!tex || !tex->valid())
    rule = "is invalid";
  else if (!(tex->usage() & TextureUsage::CopyDst))
    rule = "lacks COPY_DST usage";
  else if (tex->sampleCount() > 1)
    rule = "is multisampled";
  else if (dst.mipLevel >= tex->mipLevelCount())
    rule = "mipLevel is out of range";
  else if (uint64_t(dst.origin.x) + size.width > tex->mipWidth(dst.mipLevel) ||
           uint64_t(dst.origin.y) + size.height > tex->mipHeight(dst.mipLevel) ||
           uint64_t(dst.origin.z) + size.depthOrArrayLayers > tex->depthOrArrayLayers())
    rule = "write region is outside the texture";
  if (rule.empty()) {
    const FormatInfo& fi = formatInfo(tex->format());
    uint32_t tb = dst.aspect == TextureAspect::StencilOnly ? 1 : fi.bytesPerTexel;
    uint64_t rowBytes = uint64_t(size.width) * tb;
    uint32_t rows = layout.rowsPerImage.value_or(size.height);
    if (fi.isDepth && dst.aspect != TextureAspect::StencilOnly)
      rule = "writes a depth aspect, which writeTexture cannot";
    else if ((size.height > 1 || size.depthOrArrayLayers > 1) && layout.bytesPerRow < rowBytes)
      rule = "bytesPerRow is less than a row";
    else if (size.width && size.height && size.depthOrArrayLayers &&
             layout.offset + uint64_t(layout.bytesPerRow) * rows * (size.depthOrArrayLayers - 1) +
                     uint64_t(layout.bytesPerRow) * (size.height - 1) + rowBytes >
                 dataSize)
      rule = "data is smaller than the layout needs";
  }
  if (!rule.empty()) return device_->validationError("writeTexture", tex ? tex->label() : "", rule);
  uint32_t bpr = layout.bytesPerRow ? layout.bytesPerRow
                                    : size.width * formatInfo(tex->format()).bytesPerTexel;
  copyRows(*dst.texture, dst,
           const_cast<std::byte*>(static_cast<const std::byte*>(data)) + layout.offset, bpr,
           layout.rowsPerImage.value_or(size.height), size, true);
  if (device_->recorder()) device_->recorder()->onWriteTexture(dst, data, dataSize, size);
}

void Queue::submit(const std::vector<std::shared_ptr<CommandBuffer>>& buffers) {
  for (auto& cb : buffers) {
    for (auto& cmd : cb->commands()) {
      // Submit-time rules: nothing used may be mapped or destroyed.
      auto usable = [&](const Buffer* b) {
        if (b && b->mapState() != Buffer::MapState::Unmapped) {
          device_->validationError("submit", b->label(),
                                   "is mapped while a submitted command uses it");
          return false;
        }
        if (b && b->destroyed()) {
          device_->validationError("submit", b->label(), "is destroyed");
          return false;
        }
        return true;
      };
      if (auto* p = std::get_if<RenderPassCommand>(&cmd)) {
        bool ok = true;
        for (auto& d : p->draws) {
          for (auto& vb : d.vertexBuffers) ok = ok && usable(vb.buffer.get());
          ok = ok && usable(d.indexBuffer.buffer.get());
          for (auto& bg : d.bindGroups)
            if (bg)
              for (auto& e : bg->entries()) ok = ok && usable(e.buffer.get());
        }
        if (!ok) return;
        device_->backend().executeRenderPass(*device_, *p);
      } else if (auto* c = std::get_if<CopyBufferToBufferCommand>(&cmd)) {
        if (!usable(c->src.get()) || !usable(c->dst.get())) return;
        std::memmove(c->dst->data() + c->dstOffset, c->src->data() + c->srcOffset, c->size);
      } else if (auto* c = std::get_if<CopyBufferToTextureCommand>(&cmd)) {
        if (!usable(c->src.buffer.get())) return;
        copyRows(*c->dst.texture, c->dst, c->src.buffer->data() + c->src.offset, c->src.bytesPerRow,
                 c->src.rowsPerImage.value_or(c->size.height), c->size, true);
      } else if (auto* c = std::get_if<CopyTextureToBufferCommand>(&cmd)) {
        if (!usable(c->dst.buffer.get())) return;
        copyRows(*c->src.texture, c->src, c->dst.buffer->data() + c->dst.offset, c->dst.bytesPerRow,
                 c->dst.rowsPerImage.value_or(c->size.height), c->size, false);
      } else if (auto* c = std::get_if<CopyTextureToTextureCommand>(&cmd)) {
        Texture& s = *c->src.texture;
        Texture& d = *c->dst.texture;
        size_t rowBytes = size_t(c->size.width) * s.texelBytes() * s.sampleCount();
        for (uint32_t z = 0; z < c->size.depthOrArrayLayers; ++z)
          for (uint32_t y = 0; y < c->size.height; ++y)
            std::memcpy(
                d.texel(c->dst.mipLevel, c->dst.origin.z + z, c->dst.origin.x, c->dst.origin.y + y),
                s.texel(c->src.mipLevel, c->src.origin.z + z, c->src.origin.x, c->src.origin.y + y),
                rowBytes);
      }
    }
    if (device_->recorder()) device_->recorder()->onSubmit(*cb);
  }
}

} // namespace tessera
