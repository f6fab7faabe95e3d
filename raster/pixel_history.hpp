// Pixel history: every fragment event of a frame at one watched pixel, with why it did or did not
// land (PIX's kill reasons). The rasterizer calls these hooks only for the watched pixel, and only
// when a recorder is installed, so asking for nothing costs one pointer test per quad pixel.
#pragma once
#include "core/commands.hpp"
#include "core/shader.hpp"
#include "raster/primitives.hpp"

#include <string>
#include <vector>

namespace tessera {

enum class FragmentFate { Written, DepthFailed, StencilFailed, Discarded };
std::string_view toString(FragmentFate f);

struct PixelEvent {
  uint32_t pass = 0, draw = 0, primitiveId = 0, sample = 0;
  std::string label;
  FragmentFate fate = FragmentFate::Written;
  float position[4]{};
  std::vector<std::array<float, 4>> inputs;
  float shaderOutput[4]{};
  float depth = 0, storedDepth = 0;
  bool blended = false;
  float blendSrc[4]{}, blendDst[4]{}, result[4]{};
};

class PixelHistoryRecorder {
public:
  PixelHistoryRecorder(int x, int y) : x_(x), y_(y) {}
  bool watches(int x, int y) const { return x == x_ && y == y_; }
  const std::vector<PixelEvent>& events() const { return events_; }
  void beginPass() { ++pass_; }

  // Hooks called by the rasterizer.
  template <int N>
  void fragment(const raster::Triangle& t, const DrawCommand& cmd, int x, int y, const FragmentInvocation<N>& inv,
                int lane, FragmentFate fate, uint32_t sample = 0, float depth = 0, float stored = 0);
  void blended(const float src[4], const float* dst, const std::byte* texel, TextureFormat f, uint32_t writeMask);

private:
  int x_, y_;
  uint32_t pass_ = 0;
  std::vector<PixelEvent> events_;
  bool pendingBlend_ = false;
  float pendingSrc_[4]{}, pendingDst_[4]{}, pendingResult_[4]{};
};

template <int N>
void PixelHistoryRecorder::fragment(const raster::Triangle& t, const DrawCommand& cmd, int, int,
                                    const FragmentInvocation<N>& inv, int lane, FragmentFate fate, uint32_t sample,
                                    float depth, float stored) {
  PixelEvent e;
  e.pass = pass_ - 1;
  e.draw = t.draw;
  e.primitiveId = t.primitiveId;
  e.sample = sample;
  e.label = cmd.label;
  e.fate = fate;
  for (int c = 0; c < 4; ++c) e.position[c] = inv.position[c][lane];
  for (int c = 0; c < 4; ++c) e.shaderOutput[c] = inv.color[0][c][lane];
  for (int l = 0; l < kMaxInterStageLocations; ++l) {
    std::array<float, 4> v{inv.inputs[l][0][lane], inv.inputs[l][1][lane], inv.inputs[l][2][lane], inv.inputs[l][3][lane]};
    e.inputs.push_back(v);
  }
  e.depth = depth;
  e.storedDepth = stored;
  if (fate == FragmentFate::Written && pendingBlend_) {
    e.blended = true;
    for (int c = 0; c < 4; ++c) e.blendSrc[c] = pendingSrc_[c], e.blendDst[c] = pendingDst_[c], e.result[c] = pendingResult_[c];
  }
  pendingBlend_ = false;
  events_.push_back(std::move(e));
}

} // namespace tessera
