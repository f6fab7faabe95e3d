// Device and Queue. The device creates every object and validates it where WebGPU does; the
// queue executes command buffers, handing render passes to a RenderBackend (raster/ provides
// the tile rasterizer; core does not depend on it).
#pragma once
#include "core/binding.hpp"
#include "core/commands.hpp"
#include "core/error.hpp"
#include "core/limits.hpp"
#include "core/pipeline.hpp"
#include "core/resources.hpp"
#include "core/shader.hpp"

#include <functional>
#include <memory>

namespace tessera {

class CommandRecorder; // capture hook (conformance traces)

class RenderBackend {
public:
  virtual ~RenderBackend() = default;
  virtual void executeRenderPass(Device& device, const RenderPassCommand& pass) = 0;
  // Whether samplers filter with unquantized weights instead of 8 sub-texel bits (the samplers
  // the device creates take it; raster/options.hpp explains the choice).
  virtual bool exactTexelWeights() const { return false; }
};

struct DataLayout {
  uint64_t offset = 0;
  uint32_t bytesPerRow = 0;
  std::optional<uint32_t> rowsPerImage;
};

class Queue {
public:
  void submit(const std::vector<std::shared_ptr<CommandBuffer>>& buffers);
  void writeBuffer(Buffer& buffer, uint64_t offset, const void* data, uint64_t size);
  void writeTexture(const ImageCopyTexture& dst, const void* data, uint64_t dataSize,
                    const DataLayout& layout, const Extent3D& size);
  // Completion is immediate: submit runs the work before returning.
  void onSubmittedWorkDone(const std::function<void()>& cb) { cb(); }

private:
  friend class Device;
  Device* device_ = nullptr;
};

struct DeviceDescriptor {
  std::string label;
  Limits requiredLimits;
};

class Device {
public:
  Device(std::unique_ptr<RenderBackend> backend, const DeviceDescriptor& desc = {});
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  std::shared_ptr<Buffer> createBuffer(const BufferDescriptor& desc);
  std::shared_ptr<Texture> createTexture(const TextureDescriptor& desc);
  std::shared_ptr<Sampler> createSampler(const SamplerDescriptor& desc = {});
  std::shared_ptr<BindGroupLayout> createBindGroupLayout(const BindGroupLayoutDescriptor& desc);
  std::shared_ptr<BindGroup> createBindGroup(const BindGroupDescriptor& desc);
  std::shared_ptr<PipelineLayout> createPipelineLayout(const PipelineLayoutDescriptor& desc);
  std::shared_ptr<ShaderModule> createShaderModule(const ShaderModuleDescriptor& desc);
  std::shared_ptr<RenderPipeline> createRenderPipeline(const RenderPipelineDescriptor& desc);
  std::unique_ptr<CommandEncoder> createCommandEncoder(const CommandEncoderDescriptor& desc = {});
  Queue& queue() { return queue_; }
  const Limits& limits() const { return limits_; }

  void pushErrorScope(ErrorFilter f) { errors_.pushErrorScope(f); }
  std::optional<Error> popErrorScope() { return errors_.popErrorScope(); }
  void setUncapturedErrorCallback(std::function<void(const Error&)> cb) {
    errors_.setUncapturedErrorCallback(std::move(cb));
  }
  ErrorSink& errors() { return errors_; }
  RenderBackend& backend() { return *backend_; }

  // Capture: when set, every call that creates, writes or submits is reported to the recorder.
  void setRecorder(CommandRecorder* recorder) { recorder_ = recorder; }
  CommandRecorder* recorder() const { return recorder_; }

  // Reports a validation error naming the object (by label) and the rule broken.
  void validationError(const std::string& call, const std::string& label, const std::string& rule);

private:
  ErrorSink errors_;
  Limits limits_;
  Queue queue_;
  std::unique_ptr<RenderBackend> backend_;
  CommandRecorder* recorder_ = nullptr;
};

// Human-readable name of an object for error messages: "'label'" or "(unlabeled)".
std::string describe(const std::string& label);

} // namespace tessera
