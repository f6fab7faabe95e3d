// Bind group layouts, bind groups and pipeline layouts, and the resolved binding table a shader
// reads its resources from during a draw.
#pragma once
#include "core/limits.hpp"
#include "core/resources.hpp"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace tessera {

struct BufferBindingLayout {
  BufferBindingType type = BufferBindingType::Uniform;
  bool hasDynamicOffset = false;
  uint64_t minBindingSize = 0;
};
struct SamplerBindingLayout {
  SamplerBindingType type = SamplerBindingType::Filtering;
};
struct TextureBindingLayout {
  TextureSampleType sampleType = TextureSampleType::Float;
  TextureViewDimension viewDimension = TextureViewDimension::D2;
  bool multisampled = false;
};

struct BindGroupLayoutEntry {
  uint32_t binding = 0;
  uint32_t visibility = 0;
  enum class Kind { Buffer, Sampler, Texture } kind = Kind::Buffer;
  BufferBindingLayout buffer;
  SamplerBindingLayout sampler;
  TextureBindingLayout texture;
};

struct BindGroupLayoutDescriptor {
  std::string label;
  std::vector<BindGroupLayoutEntry> entries;
};

class BindGroupLayout {
public:
  const std::string& label() const { return desc_.label; }
  const std::vector<BindGroupLayoutEntry>& entries() const { return desc_.entries; }
  const BindGroupLayoutEntry* find(uint32_t binding) const;
  bool valid() const { return valid_; }
  // Layouts are compatible when their entries are equal (the spec's group-equivalence); a layout
  // a pipeline derived for layout "auto" is compatible only with itself.
  bool equivalent(const BindGroupLayout& other) const;
  bool derivedFromAutoLayout() const { return autoDerived_; }

private:
  friend class Device;
  BindGroupLayoutDescriptor desc_;
  bool valid_ = true;
  bool autoDerived_ = false;
};

struct BindGroupEntry {
  uint32_t binding = 0;
  std::shared_ptr<Buffer> buffer;
  uint64_t offset = 0;
  std::optional<uint64_t> size; // default: the rest of the buffer
  std::shared_ptr<Sampler> sampler;
  std::shared_ptr<TextureView> textureView;
};

struct BindGroupDescriptor {
  std::string label;
  std::shared_ptr<BindGroupLayout> layout;
  std::vector<BindGroupEntry> entries;
};

class BindGroup {
public:
  const std::string& label() const { return desc_.label; }
  const BindGroupLayout& layout() const { return *desc_.layout; }
  const std::shared_ptr<BindGroupLayout>& layoutRef() const { return desc_.layout; }
  const std::vector<BindGroupEntry>& entries() const { return desc_.entries; }
  bool valid() const { return valid_; }

private:
  friend class Device;
  BindGroupDescriptor desc_;
  bool valid_ = true;
};

struct PipelineLayoutDescriptor {
  std::string label;
  std::vector<std::shared_ptr<BindGroupLayout>> bindGroupLayouts;
};

class PipelineLayout {
public:
  const std::string& label() const { return desc_.label; }
  const std::vector<std::shared_ptr<BindGroupLayout>>& bindGroupLayouts() const {
    return desc_.bindGroupLayouts;
  }
  bool valid() const { return valid_; }

private:
  friend class Device;
  friend class RenderPipeline;
  PipelineLayoutDescriptor desc_;
  bool valid_ = true;
};

// What a shader sees of one binding during a draw, resolved from the bound groups.
struct ResolvedBinding {
  const std::byte* data = nullptr; // buffer bindings: start of the bound range
  uint64_t size = 0;
  const TextureView* view = nullptr;
  const Sampler* sampler = nullptr;
};

// Bindings of all groups for one draw, indexed [group][binding]. Binding numbers are small in
// every shader the project ships; kMaxBindingSlots bounds the table (a shader reflecting a
// larger binding number is rejected at module creation).
constexpr uint32_t kMaxBindingSlots = 16;
struct BindingTable {
  std::array<std::array<ResolvedBinding, kMaxBindingSlots>, kMaxBindGroups> slots{};

  template <class T>
  const T& uniform(uint32_t group, uint32_t binding) const {
    return *reinterpret_cast<const T*>(slots[group][binding].data);
  }
  const TextureView& texture(uint32_t group, uint32_t binding) const {
    return *slots[group][binding].view;
  }
  const Sampler& sampler(uint32_t group, uint32_t binding) const {
    return *slots[group][binding].sampler;
  }
};

} // namespace tessera
