// Captures a frame's WebGPU calls into a trace: JSON (docs/trace-format.md) plus one binary file
// of blobs. tools/dawn-replay replays it on Dawn with the WGSL named by each shader module.
#pragma once
#include "core/recorder.hpp"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace tessera {

class TraceRecorder : public CommandRecorder {
public:
  TraceRecorder();
  ~TraceRecorder() override;
  // Asks the replay to read back `texture` (mip 0, layer 0) under `name` after the last submit.
  void readback(const Texture& texture, const std::string& name);
  // Writes <stem>.json and <stem>.bin.
  void write(const std::string& stem) const;

  void onCreateBuffer(const Buffer&) override;
  void onCreateTexture(const Texture&) override;
  void onCreateSampler(const Sampler&) override;
  void onCreateBindGroupLayout(const BindGroupLayout&) override;
  void onCreatePipelineLayout(const PipelineLayout&) override;
  void onCreateShaderModule(const ShaderModule&) override;
  void onCreateBindGroup(const BindGroup&) override;
  void onCreateRenderPipeline(const RenderPipeline&) override;
  void onWriteBuffer(const Buffer&, uint64_t offset, const void* data, uint64_t size) override;
  void onWriteTexture(const ImageCopyTexture&, const void* data, uint64_t size,
                      const Extent3D&) override;
  void onSubmit(const CommandBuffer&) override;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace tessera
