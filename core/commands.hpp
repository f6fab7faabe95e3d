// Command encoding: CommandEncoder, RenderPassEncoder and the recorded commands a CommandBuffer
// carries to Queue::submit. Encoding errors invalidate the encoder and surface at finish(), as
// the spec does.
#pragma once
#include "core/pipeline.hpp"
#include "core/resources.hpp"

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace tessera {

class Device;

struct Color {
  double r = 0, g = 0, b = 0, a = 0;
};

struct RenderPassColorAttachment {
  std::shared_ptr<TextureView> view;
  std::shared_ptr<TextureView> resolveTarget;
  std::optional<Color> clearValue; // default (0,0,0,0)
  LoadOp loadOp = LoadOp::Undefined;
  StoreOp storeOp = StoreOp::Undefined;
};
struct RenderPassDepthStencilAttachment {
  std::shared_ptr<TextureView> view;
  float depthClearValue = 0.0f;
  LoadOp depthLoadOp = LoadOp::Undefined;
  StoreOp depthStoreOp = StoreOp::Undefined;
  bool depthReadOnly = false;
  uint32_t stencilClearValue = 0;
  LoadOp stencilLoadOp = LoadOp::Undefined;
  StoreOp stencilStoreOp = StoreOp::Undefined;
  bool stencilReadOnly = false;
};
struct RenderPassDescriptor {
  std::string label;
  std::vector<std::optional<RenderPassColorAttachment>> colorAttachments;
  std::optional<RenderPassDepthStencilAttachment> depthStencilAttachment;
};

struct Viewport {
  float x = 0, y = 0, width = 0, height = 0, minDepth = 0, maxDepth = 1;
};
struct ScissorRect {
  uint32_t x = 0, y = 0, width = 0, height = 0;
};

struct VertexBufferBinding {
  std::shared_ptr<Buffer> buffer;
  uint64_t offset = 0, size = 0;
};
struct IndexBufferBinding {
  std::shared_ptr<Buffer> buffer;
  IndexFormat format = IndexFormat::Undefined;
  uint64_t offset = 0, size = 0;
};

// The full state one draw executes with, captured when the draw is recorded.
struct DrawCommand {
  std::shared_ptr<RenderPipeline> pipeline;
  std::array<std::shared_ptr<BindGroup>, kMaxBindGroups> bindGroups;
  std::array<std::vector<uint32_t>, kMaxBindGroups> dynamicOffsets;
  std::array<VertexBufferBinding, kMaxVertexBuffers> vertexBuffers;
  IndexBufferBinding indexBuffer;
  Viewport viewport;
  ScissorRect scissor;
  Color blendConstant;
  uint32_t stencilReference = 0;
  bool indexed = false;
  uint32_t count = 0, instanceCount = 1, first = 0, firstInstance = 0;
  int32_t baseVertex = 0;
  std::string label; // the innermost debug group / marker, for pixel history
};

struct RenderPassCommand {
  RenderPassDescriptor descriptor;
  uint32_t width = 0, height = 0, sampleCount = 1;
  std::vector<DrawCommand> draws;
};

struct ImageCopyBuffer {
  std::shared_ptr<Buffer> buffer;
  uint64_t offset = 0;
  uint32_t bytesPerRow = 0;
  std::optional<uint32_t> rowsPerImage;
};
struct ImageCopyTexture {
  std::shared_ptr<Texture> texture;
  uint32_t mipLevel = 0;
  Origin3D origin;
  TextureAspect aspect = TextureAspect::All;
};

struct CopyBufferToBufferCommand {
  std::shared_ptr<Buffer> src, dst;
  uint64_t srcOffset, dstOffset, size;
};
struct CopyBufferToTextureCommand {
  ImageCopyBuffer src;
  ImageCopyTexture dst;
  Extent3D size;
};
struct CopyTextureToBufferCommand {
  ImageCopyTexture src;
  ImageCopyBuffer dst;
  Extent3D size;
};
struct CopyTextureToTextureCommand {
  ImageCopyTexture src, dst;
  Extent3D size;
};

using Command =
    std::variant<RenderPassCommand, CopyBufferToBufferCommand, CopyBufferToTextureCommand,
                 CopyTextureToBufferCommand, CopyTextureToTextureCommand>;

class CommandBuffer {
public:
  const std::string& label() const { return label_; }
  const std::vector<Command>& commands() const { return commands_; }

private:
  friend class CommandEncoder;
  std::string label_;
  std::vector<Command> commands_;
};

class CommandEncoder;

class RenderPassEncoder {
public:
  void setPipeline(std::shared_ptr<RenderPipeline> pipeline);
  void setBindGroup(uint32_t index, std::shared_ptr<BindGroup> group,
                    std::vector<uint32_t> dynamicOffsets = {});
  void setVertexBuffer(uint32_t slot, std::shared_ptr<Buffer> buffer, uint64_t offset = 0,
                       std::optional<uint64_t> size = std::nullopt);
  void setIndexBuffer(std::shared_ptr<Buffer> buffer, IndexFormat format, uint64_t offset = 0,
                      std::optional<uint64_t> size = std::nullopt);
  void setViewport(float x, float y, float width, float height, float minDepth, float maxDepth);
  void setScissorRect(uint32_t x, uint32_t y, uint32_t width, uint32_t height);
  void setBlendConstant(const Color& color);
  void setStencilReference(uint32_t reference);
  void pushDebugGroup(std::string label) { debugGroups_.push_back(std::move(label)); }
  void popDebugGroup();
  void insertDebugMarker(std::string label) { marker_ = std::move(label); }
  void draw(uint32_t vertexCount, uint32_t instanceCount = 1, uint32_t firstVertex = 0,
            uint32_t firstInstance = 0);
  void drawIndexed(uint32_t indexCount, uint32_t instanceCount = 1, uint32_t firstIndex = 0,
                   int32_t baseVertex = 0, uint32_t firstInstance = 0);
  void end();

private:
  friend class CommandEncoder;
  void fail(const std::string& message);
  bool validateDraw(const char* call);
  CommandEncoder* encoder_ = nullptr;
  RenderPassCommand pass_;
  DrawCommand state_;
  std::vector<std::string> debugGroups_;
  std::string marker_;
  bool ended_ = false;
};

struct CommandEncoderDescriptor {
  std::string label;
};
struct CommandBufferDescriptor {
  std::string label;
};

class CommandEncoder {
public:
  std::unique_ptr<RenderPassEncoder> beginRenderPass(const RenderPassDescriptor& desc);
  void copyBufferToBuffer(std::shared_ptr<Buffer> src, uint64_t srcOffset,
                          std::shared_ptr<Buffer> dst, uint64_t dstOffset, uint64_t size);
  void copyBufferToTexture(const ImageCopyBuffer& src, const ImageCopyTexture& dst,
                           const Extent3D& size);
  void copyTextureToBuffer(const ImageCopyTexture& src, const ImageCopyBuffer& dst,
                           const Extent3D& size);
  void copyTextureToTexture(const ImageCopyTexture& src, const ImageCopyTexture& dst,
                            const Extent3D& size);
  // Raises the first encoding error, if any, on the device (the spec's finish() validation).
  std::shared_ptr<CommandBuffer> finish(const CommandBufferDescriptor& desc = {});
  const std::string& label() const { return label_; }

private:
  friend class Device;
  friend class RenderPassEncoder;
  void fail(const std::string& message);
  bool validateTextureCopy(const ImageCopyTexture& t, const Extent3D& size, const char* call,
                           uint32_t needUsage);
  bool validateBufferLayout(const ImageCopyBuffer& b, const ImageCopyTexture& t,
                            const Extent3D& size, const char* call, uint32_t needUsage);
  Device* device_ = nullptr;
  std::string label_;
  std::vector<Command> commands_;
  std::optional<std::string> error_;
  bool passOpen_ = false, finished_ = false;
};

} // namespace tessera
