// Capture hook: a Device with a recorder reports each resource creation, write and submit, so a
// frame can be written out as a trace and replayed on another WebGPU implementation.
#pragma once
#include "core/binding.hpp"
#include "core/commands.hpp"
#include "core/pipeline.hpp"
#include "core/resources.hpp"
#include "core/shader.hpp"

namespace tessera {

class CommandRecorder {
public:
  virtual ~CommandRecorder() = default;
  virtual void onCreateBuffer(const Buffer&) {}
  virtual void onCreateTexture(const Texture&) {}
  virtual void onCreateSampler(const Sampler&) {}
  virtual void onCreateBindGroupLayout(const BindGroupLayout&) {}
  virtual void onCreatePipelineLayout(const PipelineLayout&) {}
  virtual void onCreateShaderModule(const ShaderModule&) {}
  virtual void onCreateBindGroup(const BindGroup&) {}
  virtual void onCreateRenderPipeline(const RenderPipeline&) {}
  virtual void onWriteBuffer(const Buffer&, uint64_t /*offset*/, const void*, uint64_t /*size*/) {}
  virtual void onWriteTexture(const ImageCopyTexture&, const void*, uint64_t, const Extent3D&) {}
  virtual void onSubmit(const CommandBuffer&) {}
};

} // namespace tessera
