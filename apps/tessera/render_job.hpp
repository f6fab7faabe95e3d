// One render, shared by `tessera render` and `tessera batch`: a batch job renders exactly what
// `tessera render` would with the same options, so outputs are byte-identical.
#pragma once
#include <cstdint>
#include <glm/glm.hpp>
#include <optional>
#include <string>

namespace tessera::cli {

struct CameraOverride {
  glm::vec3 position{0, 0, 5}, target{0, 0, 0};
  float yfov = 0; // 0: keep the scene's
};

struct RenderOptions {
  std::string scene;
  std::string output = "out.png";
  std::string size;
  uint32_t threads = 0;
  std::string effects;
  uint32_t msaa = 0;
  std::string aov;
  bool explain = false, quiet = false, stats = false;
  std::string pixel, pixelJson, debugPixel;
  std::optional<CameraOverride> camera;
  // Accuracy knobs (docs/accuracy.md).
  uint32_t supersample = 1; // N: render N x N samples per pixel and box-filter down (ground truth)
  bool exrFloat = false;    // EXR channels as 32-bit float (rendered to rgba32float), not half
  std::string arithmetic;   // exact | fast | reference: the PBR shading arithmetic
  std::string
      filter; // nearest | bilinear | trilinear | aniso2..aniso16: overrides every material sampler
  uint32_t ssaoSamples = 0, ssrSteps = 0, subpixelBits = 0; // 0: the scene's / default
  bool exactTexelWeights = false; // bilinear weights unrounded (RasterOptions::exactTexelWeights)
  float ssaoRadius = 0, ssrThickness = 0;
};

struct RenderSummary {
  double ms = 0;
  uint32_t width = 0, height = 0;
  uint64_t triangles = 0, draws = 0, passes = 0, peakTransientBytes = 0;
};

// Renders to o.output (atomically). Throws UsageError / std::exception like the CLI reports.
int runRender(const RenderOptions& o, RenderSummary* summary = nullptr);

} // namespace tessera::cli
