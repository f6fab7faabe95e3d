// Mip-chain generation for 8-bit RGBA textures. Filter: each texel of level n+1 is the mean of
// the 2x2 block of level n at (2x, 2y)..(2x+1, 2y+1), with the block clamped at the edge for odd
// sizes (so a 5-wide level's last texel averages column 4 with itself). -srgb data is decoded to
// linear, averaged, and re-encoded; alpha and linear data are averaged directly.
#pragma once
#include "core/device.hpp"

#include <cstdint>
#include <vector>

namespace tessera {

// Returns levels 1..n (level 0 is the input), down to 1x1.
std::vector<std::vector<uint8_t>> generateMipChain(const uint8_t* rgba8, uint32_t width,
                                                   uint32_t height, bool srgb);
uint32_t mipLevelCountFor(uint32_t width, uint32_t height);

// Creates a TEXTURE_BINDING texture (rgba8unorm or rgba8unorm-srgb) with the full mip chain.
std::shared_ptr<Texture> createTextureWithMips(Device& device, const std::string& label,
                                               const uint8_t* rgba8, uint32_t width,
                                               uint32_t height, bool srgb, bool mips = true);

} // namespace tessera
