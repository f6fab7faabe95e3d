// Buffers, textures, texture views and samplers with WebGPU's descriptors and defaults.
#pragma once
#include "core/enums.hpp"
#include "core/format.hpp"

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace tessera {

class Device;

struct Extent3D {
  uint32_t width = 1, height = 1, depthOrArrayLayers = 1;
};
struct Origin3D {
  uint32_t x = 0, y = 0, z = 0;
};

struct BufferDescriptor {
  std::string label;
  uint64_t size = 0;
  uint32_t usage = 0;
  bool mappedAtCreation = false;
};

class Buffer {
public:
  enum class MapState { Unmapped, Pending, Mapped };
  const std::string& label() const { return label_; }
  uint64_t size() const { return data_.size(); }
  uint32_t usage() const { return usage_; }
  MapState mapState() const { return mapState_; }
  bool valid() const { return valid_; }
  // Mapping completes at once: the CPU device has no queue in flight when mapAsync is called.
  void mapAsync(MapMode mode, uint64_t offset = 0, uint64_t size = ~uint64_t(0));
  std::byte* getMappedRange(uint64_t offset = 0, uint64_t size = ~uint64_t(0));
  void unmap();
  void destroy() { destroyed_ = true; }
  bool destroyed() const { return destroyed_; }

  // Internal: backing store, read by the rasterizer.
  std::byte* data() { return data_.data(); }
  const std::byte* data() const { return data_.data(); }

private:
  friend class Device;
  Device* device_ = nullptr;
  std::string label_;
  uint32_t usage_ = 0;
  std::vector<std::byte> data_;
  MapState mapState_ = MapState::Unmapped;
  MapMode mapMode_ = MapMode::None;
  uint64_t mapOffset_ = 0, mapSize_ = 0;
  bool valid_ = true, destroyed_ = false;
};

struct TextureDescriptor {
  std::string label;
  Extent3D size;
  uint32_t mipLevelCount = 1;
  uint32_t sampleCount = 1;
  TextureDimension dimension = TextureDimension::D2;
  TextureFormat format = TextureFormat::Undefined;
  uint32_t usage = 0;
  std::vector<TextureFormat> viewFormats;
};

class TextureView;
struct TextureViewDescriptor {
  std::string label;
  TextureFormat format = TextureFormat::Undefined; // undefined: the texture's
  TextureViewDimension dimension = TextureViewDimension::Undefined;
  TextureAspect aspect = TextureAspect::All;
  uint32_t baseMipLevel = 0;
  std::optional<uint32_t> mipLevelCount; // default: the rest
  uint32_t baseArrayLayer = 0;
  std::optional<uint32_t> arrayLayerCount; // default per dimension
};

class Texture : public std::enable_shared_from_this<Texture> {
public:
  const std::string& label() const { return desc_.label; }
  uint32_t width() const { return desc_.size.width; }
  uint32_t height() const { return desc_.size.height; }
  uint32_t depthOrArrayLayers() const { return desc_.size.depthOrArrayLayers; }
  uint32_t mipLevelCount() const { return desc_.mipLevelCount; }
  uint32_t sampleCount() const { return desc_.sampleCount; }
  TextureFormat format() const { return desc_.format; }
  uint32_t usage() const { return desc_.usage; }
  TextureDimension dimension() const { return desc_.dimension; }
  bool valid() const { return valid_; }
  void destroy() { destroyed_ = true; }
  bool destroyed() const { return destroyed_; }
  std::shared_ptr<TextureView> createView(const TextureViewDescriptor& desc = {});

  uint32_t mipWidth(uint32_t level) const { return std::max(1u, width() >> level); }
  uint32_t mipHeight(uint32_t level) const { return std::max(1u, height() >> level); }
  // Texel storage of one subresource: rows of mipWidth texels, each `sampleCount` samples wide.
  std::byte* texel(uint32_t level, uint32_t layer, uint32_t x, uint32_t y, uint32_t sample = 0) {
    auto& s = subresources_[level * depthOrArrayLayers() + layer];
    return s.data() + ((size_t(y) * mipWidth(level) + x) * sampleCount() + sample) * texelBytes_;
  }
  const std::byte* texel(uint32_t level, uint32_t layer, uint32_t x, uint32_t y,
                         uint32_t sample = 0) const {
    return const_cast<Texture*>(this)->texel(level, layer, x, y, sample);
  }
  std::vector<std::byte>& subresource(uint32_t level, uint32_t layer) {
    return subresources_[level * depthOrArrayLayers() + layer];
  }
  uint32_t texelBytes() const { return texelBytes_; }

private:
  friend class Device;
  Device* device_ = nullptr;
  TextureDescriptor desc_;
  uint32_t texelBytes_ = 0;
  std::vector<std::vector<std::byte>> subresources_;
  bool valid_ = true, destroyed_ = false;
};

class TextureView {
public:
  const std::string& label() const { return label_; }
  Texture& texture() const { return *texture_; }
  const std::shared_ptr<Texture>& textureRef() const { return texture_; }
  TextureFormat format() const { return format_; }
  TextureViewDimension dimension() const { return dimension_; }
  TextureAspect aspect() const { return aspect_; }
  uint32_t baseMipLevel() const { return baseMip_; }
  uint32_t mipLevelCount() const { return mipCount_; }
  uint32_t baseArrayLayer() const { return baseLayer_; }
  uint32_t arrayLayerCount() const { return layerCount_; }
  bool valid() const { return valid_; }
  // Size of the view's mip `level` (relative to baseMipLevel).
  uint32_t width(uint32_t level = 0) const { return texture_->mipWidth(baseMip_ + level); }
  uint32_t height(uint32_t level = 0) const { return texture_->mipHeight(baseMip_ + level); }

private:
  friend class Texture;
  std::string label_;
  std::shared_ptr<Texture> texture_;
  TextureFormat format_{};
  TextureViewDimension dimension_{};
  TextureAspect aspect_{};
  uint32_t baseMip_ = 0, mipCount_ = 1, baseLayer_ = 0, layerCount_ = 1;
  bool valid_ = true;
};

struct SamplerDescriptor {
  std::string label;
  AddressMode addressModeU = AddressMode::ClampToEdge;
  AddressMode addressModeV = AddressMode::ClampToEdge;
  AddressMode addressModeW = AddressMode::ClampToEdge;
  FilterMode magFilter = FilterMode::Nearest;
  FilterMode minFilter = FilterMode::Nearest;
  MipmapFilterMode mipmapFilter = MipmapFilterMode::Nearest;
  float lodMinClamp = 0.0f;
  float lodMaxClamp = 32.0f;
  CompareFunction compare = CompareFunction::Undefined;
  uint16_t maxAnisotropy = 1;
};

class Sampler {
public:
  const SamplerDescriptor& descriptor() const { return desc_; }
  const std::string& label() const { return desc_.label; }
  bool isFiltering() const {
    return desc_.magFilter == FilterMode::Linear || desc_.minFilter == FilterMode::Linear ||
           desc_.mipmapFilter == MipmapFilterMode::Linear;
  }
  bool isComparison() const { return desc_.compare != CompareFunction::Undefined; }
  bool valid() const { return valid_; }
  // Whether the bilinear weights are left unquantized (the device's backend decides; see
  // RenderBackend::exactTexelWeights).
  bool exactTexelWeights() const { return exactTexelWeights_; }

private:
  friend class Device;
  SamplerDescriptor desc_;
  bool valid_ = true;
  bool exactTexelWeights_ = false;
};

} // namespace tessera
