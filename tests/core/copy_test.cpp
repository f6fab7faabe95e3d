// Data movement: writeTexture, buffer<->texture copies with padded rows, texture copies, mapping.
#include "support/render_helpers.hpp"

#include <catch2/catch.hpp>
#include <cstring>

using namespace tessera;
using namespace tessera::test;

TEST_CASE("writeTexture then copyTextureToBuffer returns the bytes with 256-byte row padding",
          "[copy]") {
  Harness h;
  TextureDescriptor d;
  d.size = {5, 3, 1};
  d.format = TextureFormat::RGBA8Unorm;
  d.usage = TextureUsage::CopyDst | TextureUsage::CopySrc;
  auto t = h.device->createTexture(d);
  std::vector<uint8_t> src(5 * 3 * 4);
  for (size_t i = 0; i < src.size(); ++i) src[i] = uint8_t(i * 7 + 1);
  h.device->queue().writeTexture({t}, src.data(), src.size(), {0, 20, 3}, {5, 3, 1});
  auto buf = h.device->createBuffer({"rb", 256 * 3, BufferUsage::CopyDst | BufferUsage::MapRead});
  auto enc = h.device->createCommandEncoder();
  enc->copyTextureToBuffer({t}, {buf, 0, 256, 3}, {5, 3, 1});
  h.device->queue().submit({enc->finish()});
  buf->mapAsync(MapMode::Read);
  const std::byte* p = buf->getMappedRange();
  for (int y = 0; y < 3; ++y) REQUIRE(std::memcmp(p + y * 256, src.data() + y * 20, 20) == 0);
  buf->unmap();
  REQUIRE_THROWS(buf->getMappedRange()); // unmapped
}

TEST_CASE("copyBufferToTexture and copyTextureToTexture move texels exactly", "[copy]") {
  Harness h;
  TextureDescriptor d;
  d.size = {4, 4, 1};
  d.format = TextureFormat::RGBA16Float;
  d.usage = TextureUsage::CopyDst | TextureUsage::CopySrc;
  auto a = h.device->createTexture(d), b = h.device->createTexture(d);
  std::vector<uint8_t> rows(256 * 4, 0);
  for (int y = 0; y < 4; ++y)
    for (int i = 0; i < 32; ++i) rows[y * 256 + i] = uint8_t(y * 32 + i);
  auto src = h.buffer(rows.data(), rows.size(), BufferUsage::CopySrc);
  auto enc = h.device->createCommandEncoder();
  enc->copyBufferToTexture({src, 0, 256, 4}, {a}, {4, 4, 1});
  enc->copyTextureToTexture({a}, {b}, {4, 4, 1});
  h.device->queue().submit({enc->finish()});
  auto bytes = h.readBytes(b);
  for (int y = 0; y < 4; ++y)
    for (int i = 0; i < 32; ++i) REQUIRE(bytes[y * 32 + i] == uint8_t(y * 32 + i));
}

TEST_CASE("depth24plus has no copyable depth aspect; depth32float copies out but not in",
          "[copy][validation]") {
  Harness h;
  TextureDescriptor d;
  d.size = {4, 4, 1};
  d.usage = TextureUsage::CopySrc | TextureUsage::CopyDst | TextureUsage::RenderAttachment;
  d.format = TextureFormat::Depth24Plus;
  auto t24 = h.device->createTexture(d);
  d.format = TextureFormat::Depth32Float;
  auto t32 = h.device->createTexture(d);
  auto buf = h.device->createBuffer({"b", 1024, BufferUsage::CopyDst | BufferUsage::CopySrc});
  auto enc = h.device->createCommandEncoder();
  enc->copyTextureToBuffer({t24}, {buf, 0, 256, 4}, {4, 4, 1});
  REQUIRE_THROWS_WITH(enc->finish(), Catch::Matchers::Contains("not copyable"));
  auto enc2 = h.device->createCommandEncoder();
  enc2->copyTextureToBuffer({t32}, {buf, 0, 256, 4}, {4, 4, 1});
  REQUIRE_NOTHROW(h.device->queue().submit({enc2->finish()}));
  auto enc3 = h.device->createCommandEncoder();
  enc3->copyBufferToTexture({buf, 0, 256, 4}, {t32}, {4, 4, 1});
  REQUIRE_THROWS_WITH(enc3->finish(), Catch::Matchers::Contains("forbids"));
}

TEST_CASE("a buffer mapped while submitted is a submit-time error", "[copy][validation]") {
  Harness h;
  auto src =
      h.device->createBuffer({"staging", 256, BufferUsage::MapWrite | BufferUsage::CopySrc, true});
  auto dst = h.device->createBuffer({"dst", 256, BufferUsage::CopyDst});
  auto enc = h.device->createCommandEncoder();
  enc->copyBufferToBuffer(src, 0, dst, 0, 256);
  REQUIRE_THROWS_WITH(h.device->queue().submit({enc->finish()}),
                      Catch::Matchers::Contains("'staging'") &&
                          Catch::Matchers::Contains("mapped"));
  src->unmap();
}
