// EXR through OpenEXR's scanline interface. Half channels are written from floatToHalf's bits
// (round to nearest even) and read back converted by OpenEXR.
#include "core/half.hpp"
#include "core/image_codecs.hpp"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <stdexcept>

namespace tessera {

void writeExr(const std::string& path, uint32_t width, uint32_t height,
              const std::vector<ExrChannel>& channels, bool halfFloat) {
  try {
    Imf::Header header{int(width), int(height)};
    header.compression() = Imf::ZIP_COMPRESSION;
    const Imf::PixelType stored = halfFloat ? Imf::HALF : Imf::FLOAT;
    Imf::FrameBuffer fb;
    // A written slice must have its channel's type (OpenEXR converts only when reading), so half
    // channels are converted here first, one plane each.
    std::vector<std::vector<uint16_t>> halves;
    for (const ExrChannel& c : channels) {
      header.channels().insert(c.name, Imf::Channel(stored));
      if (!halfFloat) {
        const size_t xs = c.stride * sizeof(float);
        fb.insert(c.name,
                  Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(c.data)), xs,
                             xs * width));
        continue;
      }
      std::vector<uint16_t>& h = halves.emplace_back(size_t(width) * height);
      for (size_t i = 0; i < h.size(); ++i) h[i] = floatToHalf(c.data[i * c.stride]);
      fb.insert(c.name, Imf::Slice(Imf::HALF, reinterpret_cast<char*>(h.data()), 2, 2 * width));
    }
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(fb);
    file.writePixels(int(height));
  } catch (const std::exception& e) {
    throw std::runtime_error(e.what());
  }
}

RgbaPixels<float> readExr(const std::string& path, const DecodeLimits& limits) {
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
    limits.check(w, h);
    RgbaPixels<float> out;
    out.width = uint32_t(w), out.height = uint32_t(h);
    out.rgba.resize(size_t(w) * size_t(h) * 4);
    const Imf::ChannelList& present = file.header().channels();
    const bool grey = !present.findChannel("R") && !present.findChannel("G") &&
                      !present.findChannel("B") && present.findChannel("Y");
    Imf::FrameBuffer fb;
    const size_t xs = 4 * sizeof(float);
    const auto slice = [&](int c, double fill) {
      return Imf::Slice::Make(Imf::FLOAT, out.rgba.data() + c, dw, xs, xs * size_t(w), 1, 1, fill);
    };
    if (grey)
      fb.insert("Y", slice(0, 0.0));
    else
      for (int c = 0; c < 3; ++c) fb.insert(std::string(1, "RGB"[c]), slice(c, 0.0));
    fb.insert("A", slice(3, 1.0));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    if (grey)
      for (size_t i = 0; i < out.rgba.size(); i += 4)
        out.rgba[i + 1] = out.rgba[i + 2] = out.rgba[i];
    return out;
  } catch (const std::runtime_error&) {
    throw;
  } catch (const std::exception& e) {
    throw std::runtime_error(e.what());
  }
}

} // namespace tessera
