// Builds the frame graph a FrameSettings asks for and runs it: forward PBR (or deferred from a
// G-buffer when SSAO or SSR is on), then one full-screen pass per post effect.
#pragma once
#include "passes/frame_graph.hpp"
#include "passes/frame_settings.hpp"
#include "passes/gpu_scene.hpp"

#include <map>
#include <memory>
#include <string>

namespace tessera {

struct FrameOutput {
  std::shared_ptr<Texture> color; // outputFormat, single-sampled
  // Arbitrary output variables kept for EXR layers when requested (single-sampled).
  std::shared_ptr<Texture> depth, normal, albedo, ao;
  std::string explain; // the compiled graph (tessera render --explain)
  std::vector<std::string> passesRun;
  std::vector<std::pair<std::string, double>> passTimesMs;
  std::vector<FragmentWork> passWork;  // each pass's fragment work, in passTimesMs' order
  std::vector<std::string> postPasses; // the post-processing passes' names (bloom ... fxaa)
  uint64_t peakTransientBytes = 0;
  // Graph resource ids of the above (internal to build/render).
  static constexpr ResourceId kNone = ~ResourceId(0);
  ResourceId colorId = kNone, depthId = kNone, normalId = kNone, albedoId = kNone, aoId = kNone;
};

struct AovRequest {
  bool depth = false, normal = false, albedo = false, ao = false;
};

class FrameRenderer {
public:
  explicit FrameRenderer(Device& device);
  ~FrameRenderer();
  const std::shared_ptr<BindGroupLayout>& materialLayout() const;
  const std::shared_ptr<BindGroupLayout>& objectLayout() const;

  // Builds and compiles the graph only (for --explain and graph tests).
  void build(FrameGraph& graph, const GpuScene& scene, const FrameSettings& settings,
             const AovRequest& aovs, FrameOutput& out);
  FrameOutput render(const GpuScene& scene, const FrameSettings& settings,
                     const AovRequest& aovs = {});
  // Progress of render(): called before each pass (done, total, pass name).
  void setProgress(std::function<void(size_t, size_t, const std::string&)> cb) {
    progress_ = std::move(cb);
  }

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::function<void(size_t, size_t, const std::string&)> progress_;
};

} // namespace tessera
