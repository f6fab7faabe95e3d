// CPU images: linear float RGBA pixels (plus optional extra named channels for EXR AOVs), read
// back from textures and written to PNG (8-bit sRGB) or EXR (half float); core/image_codecs.hpp
// holds the codecs.
#pragma once
#include "core/resources.hpp"

#include <string>
#include <vector>

namespace tessera {

class Device;

struct Image {
  uint32_t width = 0, height = 0;
  std::vector<float> rgba; // row-major, top row first, 4 floats per pixel
  float* pixel(uint32_t x, uint32_t y) { return &rgba[(size_t(y) * width + x) * 4]; }
  const float* pixel(uint32_t x, uint32_t y) const { return &rgba[(size_t(y) * width + x) * 4]; }
};

// An extra image layer for EXR output; channel names follow OpenEXR convention (Z, N.X, ...).
struct ImageLayer {
  std::vector<std::string> channels;
  std::vector<float> values; // width*height*channels.size(), interleaved
};

// Decodes mip 0 / layer 0 of `texture` to linear floats (a direct read of the CPU backing store;
// the WebGPU path is copyTextureToBuffer + mapAsync, which tests use too).
Image readTexture(const Texture& texture, uint32_t mipLevel = 0, uint32_t layer = 0);

// Writes atomically: to "<path>.tmp-<pid>" first, then renamed over `path`. PNG output is
// sRGB-encoded 8-bit of the linear input; EXR output is linear half float (or 32-bit float)
// with `layers` added. Throws std::runtime_error naming the file on failure; an existing `path`
// is left untouched.
enum class ExrPixels { Half, Float };
void writeImage(const std::string& path, const Image& image,
                const std::vector<ImageLayer>& layers = {}, ExrPixels exrPixels = ExrPixels::Half);
// Installs SIGINT/SIGTERM handlers that delete an output's temporary file if the signal arrives
// while it is being written, then end the process with the signal's default action: an
// interrupted render leaves no partial file and any existing output untouched.
void installInterruptCleanup();

// Reads PNG (sRGB-decoded to linear) or EXR (linear) to RGBA.
Image readImage(const std::string& path);

} // namespace tessera
