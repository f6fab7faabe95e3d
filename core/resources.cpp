#include "core/device.hpp"

#include <fmt/format.h>

namespace tessera {

void Buffer::mapAsync(MapMode mode, uint64_t offset, uint64_t size) {
  if (size == ~uint64_t(0)) size = offset <= data_.size() ? data_.size() - offset : 0;
  std::string rule;
  if (!valid_)
    rule = "is invalid";
  else if (mapState_ != MapState::Unmapped)
    rule = "is already mapped or pending";
  else if (mode == MapMode::Read && !(usage_ & BufferUsage::MapRead))
    rule = "lacks MAP_READ usage";
  else if (mode == MapMode::Write && !(usage_ & BufferUsage::MapWrite))
    rule = "lacks MAP_WRITE usage";
  else if (offset % 8 != 0 || size % 4 != 0)
    rule = "map range is misaligned (offset % 8, size % 4)";
  else if (offset + size > data_.size())
    rule = "map range is outside the buffer";
  if (!rule.empty()) {
    device_->validationError("mapAsync", label_, rule);
    return;
  }
  mapState_ = MapState::Mapped;
  mapMode_ = mode;
  mapOffset_ = offset;
  mapSize_ = size;
}

std::byte* Buffer::getMappedRange(uint64_t offset, uint64_t size) {
  if (size == ~uint64_t(0)) size = mapOffset_ + mapSize_ - std::min(offset, mapOffset_ + mapSize_);
  if (mapState_ != MapState::Mapped || offset < mapOffset_ ||
      offset + size > mapOffset_ + mapSize_) {
    // The spec throws OperationError here rather than generating a GPU error.
    throw std::logic_error(fmt::format("getMappedRange: buffer {} is not mapped over [{}, {})",
                                       describe(label_), offset, offset + size));
  }
  return data_.data() + offset;
}

void Buffer::unmap() {
  mapState_ = MapState::Unmapped;
  mapMode_ = MapMode::None;
}

std::shared_ptr<TextureView> Texture::createView(const TextureViewDescriptor& d) {
  auto v = std::make_shared<TextureView>();
  v->label_ = d.label;
  v->texture_ = shared_from_this();
  v->format_ = d.format == TextureFormat::Undefined ? format() : d.format;
  v->aspect_ = d.aspect;
  v->baseMip_ = d.baseMipLevel;
  v->mipCount_ = d.mipLevelCount.value_or(
      mipLevelCount() > d.baseMipLevel ? mipLevelCount() - d.baseMipLevel : 0);
  v->baseLayer_ = d.baseArrayLayer;
  TextureViewDimension dim = d.dimension;
  if (dim == TextureViewDimension::Undefined)
    dim = depthOrArrayLayers() > 1 && !d.arrayLayerCount.has_value()
              ? TextureViewDimension::D2Array
              : (d.arrayLayerCount.value_or(1) > 1 ? TextureViewDimension::D2Array
                                                   : TextureViewDimension::D2);
  v->dimension_ = dim;
  uint32_t restLayers =
      depthOrArrayLayers() > d.baseArrayLayer ? depthOrArrayLayers() - d.baseArrayLayer : 0;
  uint32_t defaultLayers = dim == TextureViewDimension::D2     ? 1
                           : dim == TextureViewDimension::Cube ? 6
                                                               : restLayers;
  v->layerCount_ = d.arrayLayerCount.value_or(defaultLayers);

  std::string rule;
  auto compatible = [&](TextureFormat a, TextureFormat b) {
    if (a == b) return true;
    for (auto f : desc_.viewFormats)
      if (f == b) return true;
    return false;
  };
  if (!valid_)
    rule = "belongs to an invalid texture";
  else if (!compatible(format(), v->format_))
    rule = fmt::format("has format {}, not the texture's and not in its viewFormats",
                       toString(v->format_));
  else if (v->mipCount_ == 0 || v->baseMip_ + v->mipCount_ > mipLevelCount())
    rule = "has a mip range outside the texture";
  else if (v->layerCount_ == 0 || v->baseLayer_ + v->layerCount_ > depthOrArrayLayers())
    rule = "has an array layer range outside the texture";
  else if (dim == TextureViewDimension::D2 && v->layerCount_ != 1)
    rule = "is '2d' with more than one layer";
  else if (dim == TextureViewDimension::Cube && v->layerCount_ != 6)
    rule = "is 'cube' without exactly 6 layers";
  else if (dim == TextureViewDimension::CubeArray && v->layerCount_ % 6 != 0)
    rule = "is 'cube-array' with layers not a multiple of 6";
  else if ((dim == TextureViewDimension::Cube || dim == TextureViewDimension::CubeArray) &&
           width() != height())
    rule = "is a cube view of a non-square texture";
  else if (d.aspect == TextureAspect::StencilOnly && !formatInfo(format()).hasStencil)
    rule = "selects the stencil aspect of a format without stencil";
  else if (d.aspect == TextureAspect::DepthOnly && !formatInfo(format()).isDepth)
    rule = "selects the depth aspect of a format without depth";
  if (!rule.empty()) {
    device_->validationError("createView", d.label.empty() ? label() : d.label, rule);
    v->valid_ = false;
  }
  return v;
}

} // namespace tessera
