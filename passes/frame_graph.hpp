// A frame graph in the manner of Filament's: passes declare the textures they read and write;
// compile() culls passes whose results nobody reads (reference counting from the outputs),
// gives each transient texture a lifetime from its first to its last use, and execute() creates
// transients at first use from a pool and returns them after last use, so later passes reuse the
// memory (ping-pong post chains alias naturally).
#pragma once
#include "core/device.hpp"
#include "raster/stats.hpp"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace tessera {

using ResourceId = uint32_t;

struct GraphTextureDesc {
  uint32_t width = 0, height = 0;
  TextureFormat format = TextureFormat::RGBA16Float;
  uint32_t sampleCount = 1;
  uint32_t mipLevelCount = 1;
  bool operator==(const GraphTextureDesc&) const = default;
};

class FrameGraph;

// What a pass's execute callback sees: its device and the textures behind its resource ids.
class PassResources {
public:
  Device& device() const { return *device_; }
  const std::shared_ptr<Texture>& texture(ResourceId id) const;
  std::shared_ptr<TextureView> view(ResourceId id) const { return texture(id)->createView(); }

private:
  friend class FrameGraph;
  Device* device_ = nullptr;
  const FrameGraph* graph_ = nullptr;
};

class PassBuilder {
public:
  ResourceId read(ResourceId id);  // sampled or loaded
  ResourceId write(ResourceId id); // rendered to (attachment)

private:
  friend class FrameGraph;
  FrameGraph* graph_ = nullptr;
  uint32_t pass_ = 0;
};

struct CompiledPass {
  std::string name;
  bool culled = false;
};

// Textures kept between frames, so repeated renders reuse transient memory instead of
// allocating (and faulting in) fresh targets every frame. Outputs are handed to the caller and
// leave the pool.
struct TexturePool {
  struct Entry {
    GraphTextureDesc desc;
    std::shared_ptr<Texture> texture;
    bool inUse = false;
    // An output handed to the caller: free again once the caller has dropped it (the pool then
    // holds the only reference), so a renderer drawing frame after frame allocates and zeroes
    // its outputs only while earlier ones are still held.
    bool output = false;
    bool available() const { return !inUse && (!output || texture.use_count() == 1); }
  };
  std::vector<Entry> entries;
};

class FrameGraph {
public:
  ResourceId createTexture(std::string name, const GraphTextureDesc& desc);
  ResourceId importTexture(std::string name, std::shared_ptr<Texture> texture);
  void markOutput(ResourceId id);
  void addPass(std::string name, const std::function<void(PassBuilder&)>& setup,
               std::function<void(const PassResources&)> execute);

  void compile();
  void execute(Device& device, TexturePool* pool = nullptr);
  // Called before each kept pass runs (index among kept passes, their count, the pass name).
  void setProgress(std::function<void(size_t, size_t, const std::string&)> cb) {
    progress_ = std::move(cb);
  }
  // The compiled graph as text: passes kept and culled, resources with size and lifetime, and
  // the peak memory of transient textures.
  std::string explain() const;

  // The texture behind an output after execute() (outputs stay alive; transients do not).
  std::shared_ptr<Texture> texture(ResourceId id) const { return resources_.at(id).texture; }
  bool passKept(const std::string& name) const;
  // The passes added so far, in order (kept or not).
  size_t passCount() const { return passes_.size(); }
  const std::string& passName(size_t i) const { return passes_.at(i).name; }
  bool hasPass(const std::string& name) const;
  bool resourceUsed(const std::string& name) const;
  uint64_t peakTransientBytes() const { return peakBytes_; }
  // Wall time of each pass run by the last execute(), in execution order.
  const std::vector<std::pair<std::string, double>>& passTimesMs() const { return passTimes_; }
  // The fragment work of each pass run by the last execute(), in the same order (zero where the
  // device's backend is not the tile rasterizer).
  const std::vector<FragmentWork>& passWork() const { return passWork_; }
  const std::vector<CompiledPass>& compiledPasses() const { return compiled_; }

private:
  friend class PassBuilder;
  friend class PassResources;
  struct Resource {
    std::string name;
    GraphTextureDesc desc;
    std::shared_ptr<Texture> imported;
    std::shared_ptr<Texture> texture; // live during execute
    bool output = false;
    int firstUse = -1, lastUse = -1; // pass indices among kept passes
    uint32_t refCount = 0;
    int writer = -1;
  };
  struct Pass {
    std::string name;
    std::vector<ResourceId> reads, writes;
    std::function<void(const PassResources&)> execute;
    uint32_t refCount = 0;
    bool culled = false;
  };
  std::vector<Resource> resources_;
  std::vector<Pass> passes_;
  std::vector<CompiledPass> compiled_;
  bool compiled_flag_ = false;
  uint64_t peakBytes_ = 0;
  std::vector<std::pair<std::string, double>> passTimes_;
  std::vector<FragmentWork> passWork_;
  std::function<void(size_t, size_t, const std::string&)> progress_;
};

uint64_t textureBytes(const GraphTextureDesc& d);

} // namespace tessera
