// Render pipelines with GPURenderPipelineDescriptor's structure, names and defaults.
#pragma once
#include "core/binding.hpp"
#include "core/shader.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace tessera {

struct VertexAttribute {
  VertexFormat format = VertexFormat::Float32x4;
  uint64_t offset = 0;
  uint32_t shaderLocation = 0;
};
struct VertexBufferLayout {
  uint64_t arrayStride = 0;
  VertexStepMode stepMode = VertexStepMode::Vertex;
  std::vector<VertexAttribute> attributes;
};
struct VertexState {
  std::shared_ptr<ShaderModule> module;
  std::string entryPoint;
  std::vector<VertexBufferLayout> buffers;
};

struct PrimitiveState {
  PrimitiveTopology topology = PrimitiveTopology::TriangleList;
  IndexFormat stripIndexFormat = IndexFormat::Undefined;
  FrontFace frontFace = FrontFace::CCW;
  CullMode cullMode = CullMode::None;
  bool unclippedDepth = false;
};

struct StencilFaceState {
  CompareFunction compare = CompareFunction::Always;
  StencilOperation failOp = StencilOperation::Keep;
  StencilOperation depthFailOp = StencilOperation::Keep;
  StencilOperation passOp = StencilOperation::Keep;
};

struct DepthStencilState {
  TextureFormat format = TextureFormat::Undefined;
  bool depthWriteEnabled = false;
  CompareFunction depthCompare = CompareFunction::Always;
  StencilFaceState stencilFront, stencilBack;
  uint32_t stencilReadMask = 0xFFFFFFFF, stencilWriteMask = 0xFFFFFFFF;
  int32_t depthBias = 0;
  float depthBiasSlopeScale = 0.0f, depthBiasClamp = 0.0f;
};

struct MultisampleState {
  uint32_t count = 1;
  uint32_t mask = 0xFFFFFFFF;
  bool alphaToCoverageEnabled = false;
};

struct BlendComponent {
  BlendOperation operation = BlendOperation::Add;
  BlendFactor srcFactor = BlendFactor::One;
  BlendFactor dstFactor = BlendFactor::Zero;
};
struct BlendState {
  BlendComponent color, alpha;
};
struct ColorTargetState {
  TextureFormat format = TextureFormat::Undefined;
  std::optional<BlendState> blend;
  uint32_t writeMask = ColorWrite::All;
};
struct FragmentState {
  std::shared_ptr<ShaderModule> module;
  std::string entryPoint;
  std::vector<ColorTargetState> targets;
};

struct RenderPipelineDescriptor {
  std::string label;
  std::shared_ptr<PipelineLayout> layout; // null: layout "auto"
  VertexState vertex;
  PrimitiveState primitive;
  std::optional<DepthStencilState> depthStencil;
  MultisampleState multisample;
  std::optional<FragmentState> fragment;
};

class RenderPipeline {
public:
  const std::string& label() const { return desc_.label; }
  const RenderPipelineDescriptor& descriptor() const { return desc_; }
  const PipelineLayout& layout() const { return *layout_; }
  // Pipelines with layout "auto" return their derived layouts here, as getBindGroupLayout does.
  std::shared_ptr<BindGroupLayout> getBindGroupLayout(uint32_t index) const;
  const EntryPoint& vertexEntry() const { return *vertexEntry_; }
  const EntryPoint* fragmentEntry() const { return fragmentEntry_; }
  bool valid() const { return valid_; }

private:
  friend class Device;
  RenderPipelineDescriptor desc_;
  std::shared_ptr<PipelineLayout> layout_;
  const EntryPoint* vertexEntry_ = nullptr;
  const EntryPoint* fragmentEntry_ = nullptr;
  bool valid_ = true;
};

} // namespace tessera
