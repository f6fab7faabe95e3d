#include "core/image.hpp"

#include "core/format.hpp"

#include <OpenImageIO/imageio.h>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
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

std::string extensionOf(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}
} // namespace

void writeImage(const std::string& path, const Image& image, const std::vector<ImageLayer>& layers,
                ExrPixels exrPixels) {
  namespace fs = std::filesystem;
  std::string ext = extensionOf(path);
  if (ext != ".png" && ext != ".exr")
    throw std::runtime_error(
        fmt::format("{}: unsupported output type '{}' (use .png or .exr)", path, ext));
  // The temporary keeps the extension so OpenImageIO picks the right writer.
  std::string tmp = (fs::path(path).parent_path() /
                     fmt::format(".{}.tmp-{}{}", fs::path(path).stem().string(), getpid(), ext))
                        .string();
  PendingTemp pending(tmp);
  auto out = OIIO::ImageOutput::create(tmp);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot create an image writer", path));
  bool ok = false;
  if (ext == ".png") {
    std::vector<uint8_t> px(size_t(image.width) * image.height * 4);
    for (size_t i = 0; i < px.size(); ++i) {
      float v = image.rgba[i];
      px[i] = uint8_t(floatToUnorm(i % 4 == 3 ? v : linearToSrgb(v), 8));
    }
    OIIO::ImageSpec spec(int(image.width), int(image.height), 4, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    ok = out->open(tmp, spec) && out->write_image(OIIO::TypeDesc::UINT8, px.data());
  } else {
    size_t extra = 0;
    for (auto& l : layers) extra += l.channels.size();
    int nch = int(4 + extra);
    OIIO::ImageSpec spec(int(image.width), int(image.height), nch,
                         exrPixels == ExrPixels::Float ? OIIO::TypeDesc::FLOAT
                                                       : OIIO::TypeDesc::HALF);
    spec.channelnames = {"R", "G", "B", "A"};
    for (auto& l : layers)
      for (auto& c : l.channels) spec.channelnames.push_back(c);
    spec.attribute("compression", "zip");
    std::vector<float> px(size_t(image.width) * image.height * nch);
    size_t n = size_t(image.width) * image.height;
    for (size_t i = 0; i < n; ++i) {
      for (int c = 0; c < 4; ++c) px[i * nch + c] = image.rgba[i * 4 + c];
      size_t base = 4;
      for (auto& l : layers) {
        for (size_t c = 0; c < l.channels.size(); ++c)
          px[i * nch + base + c] = l.values[i * l.channels.size() + c];
        base += l.channels.size();
      }
    }
    ok = out->open(tmp, spec) && out->write_image(OIIO::TypeDesc::FLOAT, px.data());
  }
  std::string err = out->geterror();
  ok = out->close() && ok;
  if (!ok) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw std::runtime_error(
        fmt::format("{}: cannot write image: {}", path, err.empty() ? "unknown error" : err));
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
  auto in = OIIO::ImageInput::open(path);
  if (!in)
    throw std::runtime_error(fmt::format("{}: cannot open image: {}", path, OIIO::geterror()));
  const OIIO::ImageSpec& spec = in->spec();
  Image img;
  img.width = uint32_t(spec.width);
  img.height = uint32_t(spec.height);
  int nch = spec.nchannels;
  std::vector<float> px(size_t(img.width) * img.height * nch);
  if (!in->read_image(0, 0, 0, nch, OIIO::TypeDesc::FLOAT, px.data()))
    throw std::runtime_error(fmt::format("{}: cannot decode image: {}", path, in->geterror()));
  bool srgb = spec.format.basetype == OIIO::TypeDesc::UINT8 ||
              spec.format.basetype == OIIO::TypeDesc::UINT16;
  img.rgba.assign(size_t(img.width) * img.height * 4, 0.0f);
  for (size_t i = 0; i < size_t(img.width) * img.height; ++i) {
    for (int c = 0; c < 4; ++c) {
      float v = c < nch ? px[i * nch + c] : (c == 3 ? 1.0f : (nch == 1 ? px[i * nch] : 0.0f));
      img.rgba[i * 4 + c] = (srgb && c < 3) ? srgbToLinear(v) : v;
    }
  }
  return img;
}

} // namespace tessera
