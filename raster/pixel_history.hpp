// Pixel history: every event of a frame at one watched pixel, pass by pass, with why each
// fragment did or did not land (PIX's kill reasons). The rasterizer calls these hooks only for
// the watched pixel and only when a recorder is installed; without one, the cost is one pointer
// test per covered pixel and per rejected triangle.
#pragma once
#include "core/commands.hpp"
#include "core/shader.hpp"
#include "raster/primitives.hpp"

#include <array>
#include <string>
#include <vector>

namespace tessera {

enum class FragmentFate {
  Written,
  DepthFailed,
  StencilFailed,
  Discarded,
  WriteMasked,
  Culled,
  Scissored,
  Clipped
};
std::string_view toString(FragmentFate f);

struct PixelEvent {
  uint32_t pass = 0, draw = 0, primitiveId = 0, sample = 0;
  std::string passLabel, drawLabel, pipeline;
  FragmentFate fate = FragmentFate::Written;
  bool shaded = false; // the fragment shader ran (false for culled/clipped/scissored)
  float position[4]{}; // @builtin(position)
  std::vector<std::array<float, 4>> inputs; // interpolated @location inputs
  float shaderOutput[4]{};                  // @location(0)
  bool depthTested = false;
  float depth = 0, storedDepth = 0; // fragment depth (biased, clamped) vs the buffer
  uint32_t stencilRef = 0, storedStencil = 0;
  bool blended = false, hasResult = false;
  float blendSrc[4]{}, blendDst[4]{}, result[4]{}; // result: the stored value after encoding
};

struct PassAfter {
  uint32_t pass = 0;
  std::string label;
  bool hasColor = false, hasDepth = false;
  float color[4]{};
  float depth = 0;
};

class PixelHistoryRecorder {
public:
  // sample < 0: every sample of the pixel.
  PixelHistoryRecorder(int x, int y, int sample = -1) : x_(x), y_(y), sample_(sample) {}
  int x() const { return x_; }
  int y() const { return y_; }
  bool watches(int x, int y) const { return x == x_ && y == y_; }
  bool watchesSample(uint32_t s) const { return sample_ < 0 || uint32_t(sample_) == s; }
  const std::vector<PixelEvent>& events() const { return events_; }
  const std::vector<PassAfter>& passes() const { return passes_; }
  std::string table() const; // readable, pass by pass
  std::string json() const;

  // Hooks called by the rasterizer.
  void beginPass(const std::string& label);
  void endPass(const float* color, const float* depth);
  template <int N>
  void fragment(const raster::Triangle& t, const DrawCommand& cmd, const FragmentInvocation<N>& inv,
                int lane, FragmentFate fate, uint32_t sample = 0, float depth = 0, float stored = 0,
                bool depthTested = false);
  void rejected(const DrawCommand& cmd, uint32_t draw, uint32_t primitiveId, FragmentFate fate);
  // The stored result of a colour write (after encoding), with source and destination if blended.
  void stored(const float src[4], const float* dst, const float result[4], bool blended);

private:
  int x_, y_, sample_;
  uint32_t pass_ = 0;
  std::string passLabel_;
  std::vector<PixelEvent> events_;
  std::vector<PassAfter> passes_;
  bool pendingBlend_ = false, pendingResult = false;
  float pendingSrc_[4]{}, pendingDst_[4]{}, pendingResult_[4]{};
};

template <int N>
void PixelHistoryRecorder::fragment(const raster::Triangle& t, const DrawCommand& cmd,
                                    const FragmentInvocation<N>& inv, int lane, FragmentFate fate,
                                    uint32_t sample, float depth, float stored, bool depthTested) {
  if (!watchesSample(sample)) return;
  PixelEvent e;
  e.pass = pass_;
  e.passLabel = passLabel_;
  e.draw = t.draw;
  e.primitiveId = t.primitiveId;
  e.sample = sample;
  e.drawLabel = cmd.label;
  e.pipeline = cmd.pipeline ? cmd.pipeline->label() : "";
  e.fate = fate;
  e.shaded = true;
  for (int c = 0; c < 4; ++c) e.position[c] = inv.position[c][lane];
  for (int c = 0; c < 4; ++c) e.shaderOutput[c] = inv.color[0][c][lane];
  if (const EntryPoint* fs = cmd.pipeline ? cmd.pipeline->fragmentEntry() : nullptr)
    for (auto& in : fs->inputs)
      e.inputs.push_back({inv.inputs[in.location][0][lane], inv.inputs[in.location][1][lane],
                          inv.inputs[in.location][2][lane], inv.inputs[in.location][3][lane]});
  e.depthTested = depthTested;
  e.depth = depth;
  e.storedDepth = stored;
  if (fate == FragmentFate::Written && pendingResult) {
    e.blended = pendingBlend_;
    e.hasResult = true;
    for (int c = 0; c < 4; ++c)
      e.blendSrc[c] = pendingSrc_[c], e.blendDst[c] = pendingDst_[c],
      e.result[c] = pendingResult_[c];
  }
  pendingBlend_ = pendingResult = false;
  events_.push_back(std::move(e));
}

// The hook a debugger breaks on: called (scalar reference path, --debug-pixel) right before the
// fragment shader runs for the 2x2 quad containing the debugged pixel. `lane` is the pixel's lane.
struct FragmentDebugInfo {
  int x, y, lane;
  uint32_t draw, primitiveId;
  const char* pipeline;
  const char* entryPoint;
};
extern "C" void tessera_debug_fragment(const FragmentDebugInfo* info);

} // namespace tessera
