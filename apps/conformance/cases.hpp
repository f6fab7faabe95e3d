// The conformance cases: focused semantic cases built on the test shaders, and the guide's
// workloads built from the sample scenes. Each renders through the public API on a device (with a
// TraceRecorder attached by the caller) and names the targets to compare.
#pragma once
#include "core/device.hpp"
#include "core/image_compare.hpp"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace tessera::conformance {

struct Target {
  std::string name;
  std::shared_ptr<Texture> texture;
};

struct Case {
  std::string name;
  std::string group; // "focused" or "workload"
  Tolerance tolerance;
  std::string freedom; // where the WebGPU spec leaves implementations freedom, if any
  std::function<std::vector<Target>(Device&)> run;
};

const std::vector<Case>& allCases();
// Size of the whole-frame workloads (default 1920x1080, the size the bounds were measured at;
// the offline golden tests use 320x180).
void setWorkloadSize(uint32_t width, uint32_t height);
// Bounds for whole frames at the small golden size, where single silhouette pixels weigh more:
// subpixel precision is the implementation's choice and moves silhouette edges by a fraction of
// a pixel (see docs/conformance.md).
Tolerance smallFrameTolerance();
// Bounds for whole frames at 1920x1080 (the workloads; the benchmark checks its outputs with them).
Tolerance wholeFrameTolerance();

// Decodes the raw rows of a readback (the replay's .bin) into linear RGBA.
Image decodeRaw(const std::string& bytes, TextureFormat format, uint32_t width, uint32_t height);
std::string rawBytes(const Texture& t); // mip 0, layer 0, rows tightly packed

} // namespace tessera::conformance
