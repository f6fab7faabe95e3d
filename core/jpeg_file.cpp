// JPEG decoding through libjpeg(-turbo). Its error handler must not return, so it longjmps back
// to a setjmp; as with libpng (png_file.cpp) the steps that can fail run in functions holding no
// C++ object with a destructor.
#include "core/image_codecs.hpp"

#include <csetjmp>
#include <jpeglib.h>
#include <stdexcept>

namespace tessera {
namespace {

struct JpegError {
  jpeg_error_mgr mgr; // first: libjpeg's err pointer is this struct's address
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

[[noreturn]] void onError(j_common_ptr c) {
  auto* e = reinterpret_cast<JpegError*>(c->err);
  e->mgr.format_message(c, e->message);
  std::longjmp(e->jump, 1);
}
void onMessage(j_common_ptr, int) {} // warnings (corrupt but decodable data) stay quiet

bool readHeader(jpeg_decompress_struct& d, JpegError& e, const std::byte* data, size_t size) {
  if (setjmp(e.jump)) return false;
  jpeg_create_decompress(&d);
  jpeg_mem_src(&d, reinterpret_cast<const unsigned char*>(data), static_cast<unsigned long>(size));
  jpeg_read_header(&d, TRUE);
  // libjpeg-turbo's RGBA output (alpha 255): greyscale and YCbCr convert, CMYK / YCCK fail in start.
  d.out_color_space = JCS_EXT_RGBA;
  return true;
}

bool readRows(jpeg_decompress_struct& d, JpegError& e, uint8_t* rgba) {
  if (setjmp(e.jump)) return false;
  jpeg_start_decompress(&d);
  if (d.output_components != 4 || d.output_width != d.image_width ||
      d.output_height != d.image_height)
    return false;
  while (d.output_scanline < d.output_height) {
    JSAMPROW row = rgba + size_t(d.output_scanline) * d.output_width * 4;
    jpeg_read_scanlines(&d, &row, 1);
  }
  jpeg_finish_decompress(&d);
  return true;
}

struct Decompress {
  jpeg_decompress_struct d{};
  JpegError e{};
  ~Decompress() { jpeg_destroy_decompress(&d); }
};

} // namespace

RgbaPixels<uint8_t> decodeJpeg8(std::span<const std::byte> file, const DecodeLimits& limits) {
  Decompress j;
  j.d.err = jpeg_std_error(&j.e.mgr);
  j.e.mgr.error_exit = onError, j.e.mgr.emit_message = onMessage;
  if (!readHeader(j.d, j.e, file.data(), file.size())) throw std::runtime_error(j.e.message);
  const uint32_t w = j.d.image_width, h = j.d.image_height;
  limits.check(w, h);
  RgbaPixels<uint8_t> out;
  out.width = w, out.height = h;
  out.rgba.resize(size_t(w) * h * 4);
  if (!readRows(j.d, j.e, out.rgba.data()))
    throw std::runtime_error(j.e.message[0] ? j.e.message : "unsupported JPEG colour space");
  return out;
}

} // namespace tessera
