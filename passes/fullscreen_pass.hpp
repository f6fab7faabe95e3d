// One full-screen pass in the frame graph: a pipeline with no vertex buffers, draw(3), three
// vertices from vertex_index; its textures, samplers and uniform block bound in @group(0).
#pragma once
#include "passes/frame_graph.hpp"

#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace tessera {

struct FullscreenBinding {
  uint32_t binding;
  ResourceId texture = ~ResourceId(0); // a graph texture, or
  std::shared_ptr<Sampler> sampler;    // a sampler
};

struct FullscreenPassDesc {
  std::string name;
  std::shared_ptr<ShaderModule> module;
  std::string fragmentEntry;
  std::vector<FullscreenBinding> bindings;
  std::vector<std::byte> uniforms; // bound at `uniformBinding` when not empty
  uint32_t uniformBinding = 2;
  ResourceId output = 0;
  TextureFormat outputFormat = TextureFormat::RGBA16Float;
  std::optional<BlendState> blend; // additive bloom composite uses blending
  bool loadOutput = false;         // LoadOp::Load instead of Clear
};

template <class T>
std::vector<std::byte> uniformBytes(const T& value) {
  std::vector<std::byte> b(sizeof(T));
  std::memcpy(b.data(), &value, sizeof(T));
  return b;
}

class FullscreenPipelines {
public:
  explicit FullscreenPipelines(Device& d) : device_(d) {}
  std::shared_ptr<RenderPipeline> get(const std::shared_ptr<ShaderModule>& module,
                                      const std::string& entry, TextureFormat format,
                                      const std::optional<BlendState>& blend);
  void add(FrameGraph& g, FullscreenPassDesc desc);
  std::shared_ptr<Sampler> linearClamp();
  std::shared_ptr<Sampler> nearestClamp();

private:
  Device& device_;
  std::map<std::string, std::shared_ptr<RenderPipeline>> cache_;
  std::shared_ptr<Sampler> linear_, nearest_;
};

} // namespace tessera
