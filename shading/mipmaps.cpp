#include "shading/mipmaps.hpp"

#include "core/format.hpp"

#include <algorithm>
#include <bit>

namespace tessera {

uint32_t mipLevelCountFor(uint32_t w, uint32_t h) {
  return uint32_t(std::bit_width(std::max(w, h)));
}

std::vector<std::vector<uint8_t>> generateMipChain(const uint8_t* rgba8, uint32_t w, uint32_t h,
                                                   bool srgb) {
  std::vector<std::vector<uint8_t>> levels;
  std::vector<float> cur(size_t(w) * h * 4);
  for (size_t i = 0; i < cur.size(); ++i) {
    float v = rgba8[i] / 255.0f;
    cur[i] = (srgb && i % 4 != 3) ? srgbToLinear(v) : v;
  }
  while (w > 1 || h > 1) {
    uint32_t nw = std::max(1u, w / 2), nh = std::max(1u, h / 2);
    std::vector<float> next(size_t(nw) * nh * 4);
    std::vector<uint8_t> bytes(next.size());
    for (uint32_t y = 0; y < nh; ++y)
      for (uint32_t x = 0; x < nw; ++x)
        for (int c = 0; c < 4; ++c) {
          uint32_t x0 = std::min(2 * x, w - 1), x1 = std::min(2 * x + 1, w - 1);
          uint32_t y0 = std::min(2 * y, h - 1), y1 = std::min(2 * y + 1, h - 1);
          float s = cur[(size_t(y0) * w + x0) * 4 + c] + cur[(size_t(y0) * w + x1) * 4 + c] +
                    cur[(size_t(y1) * w + x0) * 4 + c] + cur[(size_t(y1) * w + x1) * 4 + c];
          float v = s * 0.25f;
          size_t i = (size_t(y) * nw + x) * 4 + c;
          next[i] = v;
          bytes[i] = uint8_t(floatToUnorm((srgb && c != 3) ? linearToSrgb(v) : v, 8));
        }
    levels.push_back(std::move(bytes));
    cur.swap(next);
    w = nw, h = nh;
  }
  return levels;
}

std::shared_ptr<Texture> createTextureWithMips(Device& device, const std::string& label,
                                               const uint8_t* rgba8, uint32_t w, uint32_t h,
                                               bool srgb, bool mips) {
  TextureDescriptor td;
  td.label = label;
  td.size = {w, h, 1};
  td.format = srgb ? TextureFormat::RGBA8UnormSrgb : TextureFormat::RGBA8Unorm;
  td.mipLevelCount = mips ? mipLevelCountFor(w, h) : 1;
  td.usage = TextureUsage::TextureBinding | TextureUsage::CopyDst;
  auto tex = device.createTexture(td);
  device.queue().writeTexture({tex, 0}, rgba8, size_t(w) * h * 4, {0, w * 4, h}, {w, h, 1});
  if (mips) {
    auto chain = generateMipChain(rgba8, w, h, srgb);
    for (uint32_t l = 1; l < td.mipLevelCount; ++l) {
      uint32_t lw = std::max(1u, w >> l), lh = std::max(1u, h >> l);
      device.queue().writeTexture({tex, l}, chain[l - 1].data(), chain[l - 1].size(),
                                  {0, lw * 4, lh}, {lw, lh, 1});
    }
  }
  return tex;
}

} // namespace tessera
