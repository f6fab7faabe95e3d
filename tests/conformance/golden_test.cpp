// The offline half of conformance: every conformance case rendered by Tessera against the
// committed goldens, which are Dawn + SwiftShader's readbacks of the same frames (regenerate
// with tools/conformance --update-goldens). Same subpixel precision as SwiftShader (4 bits).
#include "cases.hpp"

#include "core/testing/golden_matcher.hpp"
#include "raster/rasterizer.hpp"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

using namespace tessera;
namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
} // namespace

TEST_CASE("every conformance case matches its Dawn golden", "[conformance][golden]") {
  const char* src = std::getenv("TESSERA_SOURCE_DIR");
  REQUIRE(src);
  fs::path goldens = fs::path(src) / "tests/conformance/golden";
  conformance::setWorkloadSize(320, 180);
  int compared = 0;
  for (const auto& c : conformance::allCases()) {
    RasterOptions ro;
    ro.subpixelBits = 4;
    auto device = createDevice(ro);
    auto targets = c.run(*device);
    for (auto& t : targets) {
      fs::path bin = goldens / c.name / (t.name + ".bin");
      INFO(c.name << "/" << t.name);
      REQUIRE(fs::exists(bin));
      auto meta = nlohmann::json::parse(slurp(goldens / c.name / (t.name + ".json")));
      REQUIRE(meta["format"] == std::string(toString(t.texture->format())));
      Image golden =
          conformance::decodeRaw(slurp(bin), t.texture->format(), meta["width"], meta["height"]);
      Image ours = conformance::decodeRaw(conformance::rawBytes(*t.texture), t.texture->format(),
                                          t.texture->width(), t.texture->height());
      ImageDiff d = compareImages(ours, golden, t.texture->format() != TextureFormat::RGBA16Float);
      Tolerance tol = c.group == "workload" ? conformance::smallFrameTolerance() : c.tolerance;
      INFO(d.summary() << "; tolerance " << tol.describe());
      CHECK(tol.accepts(d));
      ++compared;
    }
  }
  REQUIRE(compared >= 50);
}

TEST_CASE("the public golden matcher accepts Tessera's sRGB output against Dawn's PNG",
          "[conformance][golden][testing-api]") {
  const char* src = std::getenv("TESSERA_SOURCE_DIR");
  REQUIRE(src);
  for (const auto& c : conformance::allCases()) {
    if (c.name != "srgb-encode") continue;
    RasterOptions ro;
    ro.subpixelBits = 4;
    auto device = createDevice(ro);
    auto targets = c.run(*device);
    Image img = readTexture(*targets[0].texture);
    Tolerance tol; // within one 8-bit step
    REQUIRE_THAT(
        img, testing::MatchesGolden(
                 (fs::path(src) / "tests/conformance/golden/srgb-encode/color.png").string(), tol));
    // And it rejects a wrong image, writing the artifacts.
    img.pixel(3, 1)[0] += 0.5f;
    REQUIRE_THAT(img,
                 !testing::MatchesGolden(
                     (fs::path(src) / "tests/conformance/golden/srgb-encode/color.png").string(),
                     tol, (fs::temp_directory_path() / "tessera-golden-failures").string()));
    REQUIRE(fs::exists(fs::temp_directory_path() / "tessera-golden-failures" / "color.diff.png"));
  }
}
