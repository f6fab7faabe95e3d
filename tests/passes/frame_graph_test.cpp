// Frame graph compilation: culling by reference count, lifetimes, pooled memory, explain().
#include "passes/frame_graph.hpp"
#include "raster/rasterizer.hpp"

#include <catch2/catch.hpp>

using namespace tessera;

TEST_CASE("passes whose results nobody reads are culled, transitively", "[passes][graph]") {
  FrameGraph g;
  std::vector<std::string> ran;
  auto a = g.createTexture("a", {8, 8});
  auto b = g.createTexture("b", {8, 8});
  auto unused = g.createTexture("unused", {8, 8});
  auto out = g.createTexture("out", {8, 8});
  g.markOutput(out);
  auto pass = [&](const char* name) {
    return [&ran, name](const PassResources&) { ran.push_back(name); };
  };
  g.addPass(
      "make a", [&](PassBuilder& p) { p.write(a); }, pass("make a"));
  g.addPass(
      "make b from a", [&](PassBuilder& p) { p.read(a), p.write(b); }, pass("make b from a"));
  g.addPass(
      "make unused from b", [&](PassBuilder& p) { p.read(b), p.write(unused); },
      pass("make unused from b"));
  g.addPass(
      "make out from a", [&](PassBuilder& p) { p.read(a), p.write(out); }, pass("make out from a"));
  g.compile();
  REQUIRE(g.passKept("make a"));
  REQUIRE(g.passKept("make out from a"));
  REQUIRE_FALSE(g.passKept("make unused from b"));
  REQUIRE_FALSE(g.passKept("make b from a")); // only fed the culled pass
  auto device = createDevice();
  g.execute(*device);
  REQUIRE(ran == std::vector<std::string>{"make a", "make out from a"});
  REQUIRE_FALSE(g.resourceUsed("b"));
  REQUIRE(g.explain().find("CULLED") != std::string::npos);
}

TEST_CASE("transients live from first to last use and their memory is reused", "[passes][graph]") {
  // A ping-pong chain of 4 passes over same-sized textures needs 2 textures, not 4.
  FrameGraph g;
  GraphTextureDesc d{64, 64, TextureFormat::RGBA16Float};
  std::vector<ResourceId> r;
  for (int i = 0; i < 4; ++i) r.push_back(g.createTexture("t" + std::to_string(i), d));
  auto out = g.createTexture("out", d);
  g.markOutput(out);
  std::vector<const Texture*> seen;
  g.addPass(
      "p0", [&](PassBuilder& p) { p.write(r[0]); },
      [&](const PassResources& res) { seen.push_back(res.texture(r[0]).get()); });
  for (int i = 1; i < 4; ++i)
    g.addPass(
        "p" + std::to_string(i), [&, i](PassBuilder& p) { p.read(r[i - 1]), p.write(r[i]); },
        [&, i](const PassResources& res) { seen.push_back(res.texture(r[i]).get()); });
  g.addPass(
      "final", [&](PassBuilder& p) { p.read(r[3]), p.write(out); }, [](const PassResources&) {});
  g.compile();
  // Two ping-pong textures; the output reuses the one freed after its last read.
  REQUIRE(g.peakTransientBytes() == 2 * textureBytes(d));
  auto device = createDevice();
  g.execute(*device);
  REQUIRE(seen.size() == 4);
  REQUIRE(seen[0] == seen[2]); // t2 reuses t0's texture after t0's last use
  REQUIRE(seen[1] == seen[3]);
  REQUIRE(seen[0] != seen[1]);
  REQUIRE(g.texture(out)); // outputs stay alive after execute
}

TEST_CASE("a resource written by two passes is rejected (each write gets its own resource)",
          "[passes][graph]") {
  FrameGraph g;
  auto a = g.createTexture("a", {8, 8});
  g.addPass(
      "w1", [&](PassBuilder& p) { p.write(a); }, [](const PassResources&) {});
  REQUIRE_THROWS_WITH(g.addPass(
                          "w2", [&](PassBuilder& p) { p.write(a); }, [](const PassResources&) {}),
                      Catch::Matchers::Contains("ping-pong"));
}
