#include "raster/pixel_history.hpp"

#include "core/format.hpp"

namespace tessera {

std::string_view toString(FragmentFate f) {
  switch (f) {
  case FragmentFate::Written: return "written";
  case FragmentFate::DepthFailed: return "depth test failed";
  case FragmentFate::StencilFailed: return "stencil test failed";
  case FragmentFate::Discarded: return "discarded";
  }
  return "?";
}

void PixelHistoryRecorder::blended(const float src[4], const float* dst, const std::byte* texel, TextureFormat f,
                                   uint32_t) {
  pendingBlend_ = true;
  for (int c = 0; c < 4; ++c) pendingSrc_[c] = src[c], pendingDst_[c] = dst ? dst[c] : 0.0f;
  decodeTexel(f, texel, pendingResult_);
}

} // namespace tessera
