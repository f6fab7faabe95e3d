// The offline half of conformance: every conformance case rendered by Tessera against the
// committed goldens, which are Dawn + SwiftShader's readbacks of the same frames (regenerate
// with tools/conformance --update-goldens). Same subpixel precision as SwiftShader (4 bits).
#include "cases.hpp"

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
      Image golden = conformance::decodeRaw(slurp(bin), t.texture->format(), meta["width"], meta["height"]);
      Image ours = conformance::decodeRaw(conformance::rawBytes(*t.texture), t.texture->format(), t.texture->width(), t.texture->height());
      ImageDiff d = compareImages(ours, golden, t.texture->format() != TextureFormat::RGBA16Float);
      Tolerance tol = c.group == "workload" ? conformance::smallFrameTolerance() : c.tolerance;
      INFO(d.summary() << "; tolerance " << tol.describe());
      CHECK(tol.accepts(d));
      ++compared;
    }
  }
  REQUIRE(compared >= 50);
}
