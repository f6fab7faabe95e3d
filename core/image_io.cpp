#include "core/image.hpp"

#include "core/format.hpp"
#include "core/image_codecs.hpp"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

namespace tessera {

Image readTexture(const Texture& t, uint32_t mip, uint32_t layer) {
  Image img;
  img.width = t.mipWidth(mip);
  img.height = t.mipHeight(mip);
  img.rgba.resize(size_t(img.width) * img.height * 4);
  for (uint32_t y = 0; y < img.height; ++y)
    for (uint32_t x = 0; x < img.width; ++x)
      decodeTexel(t.format(), t.texel(mip, layer, x, y), img.pixel(x, y));
  return img;
}

namespace {
// The temporary file being written, for the signal handler (a fixed buffer: async-signal-safe).
char gPendingTemp[4096];
std::atomic<bool> gPending{false};

void onInterrupt(int sig) {
  if (gPending.load()) ::unlink(gPendingTemp);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

struct PendingTemp {
  explicit PendingTemp(const std::string& path) {
    std::snprintf(gPendingTemp, sizeof gPendingTemp, "%s", path.c_str());
    gPending.store(true);
  }
  ~PendingTemp() { gPending.store(false); }
};

// zlib level of PNG output: zlib's default.
constexpr int kPngCompression = 6;

std::string extensionOf(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}
} // namespace

void DecodeLimits::check(int64_t width, int64_t height) const {
  if (width <= 0 || height <= 0 || width > maxDimension || height > maxDimension ||
      uint64_t(width) * uint64_t(height) > maxPixels)
    throw std::runtime_error(
        fmt::format("image is {}x{}, over the limit of {} per side / {} pixels", width, height,
                    maxDimension, maxPixels));
}

void writeImage(const std::string& path, const Image& image, const std::vector<ImageLayer>& layers,
                ExrPixels exrPixels) {
  namespace fs = std::filesystem;
  std::string ext = extensionOf(path);
  if (ext != ".png" && ext != ".exr")
    throw std::runtime_error(
        fmt::format("{}: unsupported output type '{}' (use .png or .exr)", path, ext));
  std::string tmp = (fs::path(path).parent_path() /
                     fmt::format(".{}.tmp-{}{}", fs::path(path).stem().string(), getpid(), ext))
                        .string();
  PendingTemp pending(tmp);
  try {
    if (ext == ".png") {
      std::vector<uint8_t> px(size_t(image.width) * image.height * 4);
      for (size_t i = 0; i < px.size(); ++i) {
        float v = image.rgba[i];
        px[i] = uint8_t(floatToUnorm(i % 4 == 3 ? v : linearToSrgb(v), 8));
      }
      writePng8(tmp, image.width, image.height, px.data(), kPngCompression);
    } else {
      std::vector<ExrChannel> channels;
      for (int c = 0; c < 4; ++c)
        channels.push_back({std::string(1, "RGBA"[c]), image.rgba.data() + c, 4});
      for (const ImageLayer& l : layers)
        for (size_t c = 0; c < l.channels.size(); ++c)
          channels.push_back({l.channels[c], l.values.data() + c, l.channels.size()});
      writeExr(tmp, image.width, image.height, channels, exrPixels == ExrPixels::Half);
    }
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw std::runtime_error(fmt::format("{}: cannot write image: {}", path, e.what()));
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error(fmt::format("{}: cannot move the finished image into place", path));
  }
}

void installInterruptCleanup() {
  std::signal(SIGINT, onInterrupt);
  std::signal(SIGTERM, onInterrupt);
}

Image readImage(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open image", path));
  std::vector<std::byte> head(8);
  in.read(reinterpret_cast<char*>(head.data()), std::streamsize(head.size()));
  head.resize(size_t(in.gcount()));
  const auto starts = [&](std::initializer_list<uint8_t> magic) {
    size_t i = 0;
    for (uint8_t m : magic)
      if (i >= head.size() || head[i++] != std::byte(m)) return false;
    return true;
  };
  Image img;
  try {
    if (starts({0x76, 0x2f, 0x31, 0x01})) { // OpenEXR's magic number
      RgbaPixels<float> px = readExr(path, {});
      img.width = px.width, img.height = px.height, img.rgba = std::move(px.rgba);
      return img;
    }
    if (!starts({0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'}))
      throw std::runtime_error("not a PNG or EXR file (the formats Tessera reads)");
    in.seekg(0, std::ios::end);
    std::vector<std::byte> file(size_t(in.tellg()));
    in.seekg(0);
    in.read(reinterpret_cast<char*>(file.data()), std::streamsize(file.size()));
    if (!in) throw std::runtime_error("read failed");
    // Stored values are sRGB-encoded (PNG's default, and what writeImage writes).
    RgbaPixels<uint16_t> px = decodePng16(file, {});
    img.width = px.width, img.height = px.height;
    img.rgba.resize(px.rgba.size());
    for (size_t i = 0; i < px.rgba.size(); ++i) {
      const float v = float(px.rgba[i]) / 65535.0f;
      img.rgba[i] = i % 4 == 3 ? v : srgbToLinear(v);
    }
    return img;
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: cannot read image: {}", path, e.what()));
  }
}

} // namespace tessera
