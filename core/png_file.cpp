// PNG through libpng. libpng reports errors by longjmp to a setjmp of the caller's; the steps
// that can fail therefore run in small functions holding no C++ object with a destructor (a
// longjmp past one is undefined), and the callers turn their false into an exception.
#include "core/image_codecs.hpp"

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fmt/format.h>
#include <memory>
#include <png.h>
#include <stdexcept>

namespace tessera {
namespace {

// What libpng's callbacks reach through png_get_error_ptr / png_get_io_ptr: plain data only.
struct PngIo {
  const png_byte* data = nullptr; // the file being decoded
  size_t size = 0, offset = 0;
  char message[256] = {}; // libpng's error text
};

[[noreturn]] void onError(png_structp png, png_const_charp msg) {
  auto* io = static_cast<PngIo*>(png_get_error_ptr(png));
  std::snprintf(io->message, sizeof io->message, "%s", msg);
  png_longjmp(png, 1);
}
void onWarning(png_structp, png_const_charp) {} // benign (unknown chunks, bad CRCs of ancillaries)

void readFromMemory(png_structp png, png_bytep out, png_size_t n) {
  auto* io = static_cast<PngIo*>(png_get_io_ptr(png));
  if (n > io->size - io->offset) png_error(png, "file is truncated");
  std::memcpy(out, io->data + io->offset, n);
  io->offset += n;
}

// Reads the header and sets the transforms to RGBA at `bits` per channel (8 or 16).
bool readHeader(png_structp png, png_infop info, int bits, png_uint_32& w, png_uint_32& h) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  w = png_get_image_width(png, info), h = png_get_image_height(png, info);
  png_set_expand(png); // palettes to RGB, grey below 8 bits to 8, tRNS to alpha
  if (bits == 8)
    png_set_scale_16(png); // round(v / 257)
  else
    png_set_expand_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, bits == 8 ? 0xff : 0xffff, PNG_FILLER_AFTER); // only where there is none
  if (bits == 16) png_set_swap(png); // the file's big-endian samples in host (x86) order
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  return png_get_rowbytes(png, info) == size_t(w) * 4 * (bits / 8);
}

bool readRows(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

struct ReadStruct {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~ReadStruct() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
};

template <class T>
RgbaPixels<T> decodePng(std::span<const std::byte> file, const DecodeLimits& limits) {
  if (file.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(file.data()), 0, 8))
    throw std::runtime_error("not a PNG file");
  PngIo io;
  io.data = reinterpret_cast<const png_byte*>(file.data()), io.size = file.size();
  ReadStruct rs;
  rs.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &io, onError, onWarning);
  if (!rs.png || !(rs.info = png_create_info_struct(rs.png)))
    throw std::runtime_error("out of memory");
  png_set_read_fn(rs.png, &io, readFromMemory);
  png_uint_32 w = 0, h = 0;
  constexpr int kBits = 8 * sizeof(T);
  if (!readHeader(rs.png, rs.info, kBits, w, h))
    throw std::runtime_error(io.message[0] ? io.message : "unsupported PNG layout");
  limits.check(w, h);
  RgbaPixels<T> out;
  out.width = w, out.height = h;
  out.rgba.resize(size_t(w) * h * 4);
  std::vector<png_bytep> rows(h);
  for (png_uint_32 y = 0; y < h; ++y)
    rows[y] = reinterpret_cast<png_bytep>(out.rgba.data() + size_t(y) * w * 4);
  if (!readRows(rs.png, rs.info, rows.data())) throw std::runtime_error(io.message);
  return out;
}

bool writeRows(png_structp png, png_infop info, FILE* f, png_uint_32 w, png_uint_32 h,
               png_bytepp rows, int compression) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, f);
  png_set_compression_level(png, compression);
  png_set_IHDR(png, info, w, h, 8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

} // namespace

RgbaPixels<uint8_t> decodePng8(std::span<const std::byte> file, const DecodeLimits& limits) {
  return decodePng<uint8_t>(file, limits);
}
RgbaPixels<uint16_t> decodePng16(std::span<const std::byte> file, const DecodeLimits& limits) {
  return decodePng<uint16_t>(file, limits);
}

void writePng8(const std::string& path, uint32_t width, uint32_t height, const uint8_t* rgba,
               int compression) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "wb"), std::fclose);
  if (!f) throw std::runtime_error(fmt::format("cannot create: {}", std::strerror(errno)));
  PngIo io;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &io, onError, onWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  std::vector<png_bytep> rows(height);
  for (uint32_t y = 0; y < height; ++y)
    rows[y] = const_cast<png_bytep>(rgba + size_t(y) * width * 4);
  const bool ok = info && writeRows(png, info, f.get(), width, height, rows.data(), compression);
  png_destroy_write_struct(&png, info ? &info : nullptr);
  if (!ok) throw std::runtime_error(io.message[0] ? io.message : "out of memory");
  if (std::fflush(f.get()) != 0 || std::ferror(f.get()))
    throw std::runtime_error(fmt::format("cannot write: {}", std::strerror(errno)));
}

} // namespace tessera
