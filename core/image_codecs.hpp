// The image file formats Tessera reads and writes itself: PNG (libpng), EXR (OpenEXR) and, for
// glTF textures, JPEG (libjpeg-turbo). Each library is small to load; OpenImageIO, which the
// project used before, pulls in about 250 shared libraries (GDAL, FFmpeg, OpenCV), and their
// loading and relocation cost every process that linked Tessera 0.4 s at startup (measured:
// a program linking OpenImageIO took 394 ms to print a line, one linking OpenEXR 9 ms).
// Errors throw std::runtime_error with a one-line reason (callers prefix the file name).
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace tessera {

// Pixels as the file stores them, expanded to RGBA (grey replicated, a missing alpha opaque,
// palettes and transparency chunks applied) and not colour-converted: gAMA, cHRM, iCCP and sRGB
// chunks are ignored, as glTF asks of its clients and as readImage's callers expect.
template <class T>
struct RgbaPixels {
  uint32_t width = 0, height = 0;
  std::vector<T> rgba; // row-major, top row first
};

// Checked on the header, before any pixel memory is allocated: hostile sizes are an error. (PNG
// files also meet libpng's own limit of 10^6 texels per side.)
struct DecodeLimits {
  uint32_t maxDimension = 16384;                // WebGPU's maxTextureDimension2D
  uint64_t maxPixels = uint64_t(16384) * 16384; // 4 GiB of RGBA32F at most in readImage
  // Throws unless a width x height image is within the limits (and not empty).
  void check(int64_t width, int64_t height) const;
};

// PNG at 8 bits per channel (16-bit files rounded to 8 bits, as v / 257) or at 16 (8-bit files
// widened, v * 257).
RgbaPixels<uint8_t> decodePng8(std::span<const std::byte> file, const DecodeLimits& limits);
RgbaPixels<uint16_t> decodePng16(std::span<const std::byte> file, const DecodeLimits& limits);
// Baseline and progressive JPEG, greyscale or YCbCr, decoded to RGB with an opaque alpha.
RgbaPixels<uint8_t> decodeJpeg8(std::span<const std::byte> file, const DecodeLimits& limits);

// An 8-bit RGBA PNG with an sRGB chunk, zlib level `compression` (0-9).
void writePng8(const std::string& path, uint32_t width, uint32_t height, const uint8_t* rgba,
               int compression);

// A scanline EXR with ZIP compression: the named channels, each read from `data` (`stride` floats
// between one pixel's value and the next), stored as half or 32-bit float.
struct ExrChannel {
  std::string name;
  const float* data;
  size_t stride;
};
void writeExr(const std::string& path, uint32_t width, uint32_t height,
              const std::vector<ExrChannel>& channels, bool halfFloat);
// An EXR's R, G, B and A (a missing colour channel reads as 0, alpha as 1; a file with only Y,
// the luminance of greyscale images, reads it into R, G and B), as 32-bit floats.
RgbaPixels<float> readExr(const std::string& path, const DecodeLimits& limits);

} // namespace tessera
