// The effect list decides the graph: which passes and targets exist for each combination.
#include "passes/frame_renderer.hpp"
#include "raster/rasterizer.hpp"
#include "scenes/demo_scenes.hpp"
#include "scenes/scene_renderer.hpp"

#include <catch2/catch.hpp>
#include <set>

using namespace tessera;

namespace {
struct Built {
  std::set<std::string> passes, culled, resources;
};
Built build(const std::string& effects, uint32_t msaa = 1, AovRequest aovs = {}) {
  static auto device = createDevice();
  static SceneRenderer renderer(*device);
  Scene s = ssaoShowcaseScene();
  FrameSettings fs;
  fs.width = 32, fs.height = 18, fs.msaa = msaa;
  fs.effects = parseEffects(effects);
  static GpuScene gpu = renderer.upload(s, fs);
  FrameGraph g;
  FrameOutput out;
  renderer.frameRenderer().build(g, gpu, fs, aovs, out);
  Built b;
  for (auto& p : g.compiledPasses()) (p.culled ? b.culled : b.passes).insert(p.name);
  for (const char* r : {"gbuffer normal", "depth", "lit", "lit msaa", "ssao", "ssao raw", "post 0",
                        "lit (before ssr)"})
    if (g.resourceUsed(r)) b.resources.insert(r);
  return b;
}
} // namespace

TEST_CASE("no effects: one forward pass writes the output directly", "[passes][effects]") {
  Built b = build("none");
  REQUIRE(b.passes == std::set<std::string>{"forward pbr"});
  REQUIRE_FALSE(b.resources.count("gbuffer normal"));
  REQUIRE_FALSE(b.resources.count("lit")); // no intermediate HDR target
}

TEST_CASE("post effects add one full-screen pass each, chained", "[passes][effects]") {
  REQUIRE(build("tonemap").passes == std::set<std::string>{"forward pbr", "tonemap"});
  Built all = build("tonemap,grade,fxaa");
  REQUIRE(all.passes == std::set<std::string>{"forward pbr", "tonemap", "grade", "fxaa"});
  REQUIRE(all.resources.count("lit"));
  Built bloom = build("bloom");
  REQUIRE(bloom.passes.count("bloom down 0"));
  REQUIRE(bloom.passes.count("bloom up 0"));
  REQUIRE(bloom.passes.count("bloom composite"));
  REQUIRE_FALSE(bloom.passes.count("tonemap"));
}

TEST_CASE("SSAO and SSR bring the G-buffer and the deferred path; nothing else does",
          "[passes][effects]") {
  Built ssao = build("ssao");
  REQUIRE(ssao.passes ==
          std::set<std::string>{"gbuffer", "ssao", "ssao blur", "deferred lighting"});
  REQUIRE(ssao.resources.count("gbuffer normal"));
  Built ssr = build("ssr,tonemap");
  REQUIRE(ssr.passes == std::set<std::string>{"gbuffer", "deferred lighting", "ssr", "tonemap"});
  REQUIRE_FALSE(ssr.resources.count("ssao"));
  Built both = build("ssao,ssr");
  REQUIRE(both.passes.count("ssao"));
  REQUIRE(both.passes.count("ssr"));
  REQUIRE(both.passes.count("copy")); // SSR without post: copied into the output
  for (const char* e : {"none", "tonemap", "bloom,fxaa", "grade"})
    REQUIRE_FALSE(build(e).resources.count("gbuffer normal"));
}

TEST_CASE("MSAA adds a multisampled target only when asked", "[passes][effects]") {
  REQUIRE(build("tonemap", 4).resources.count("lit msaa"));
  REQUIRE_FALSE(build("tonemap", 1).resources.count("lit msaa"));
}

TEST_CASE("a G-buffer AOV brings the G-buffer without SSAO", "[passes][effects]") {
  AovRequest a;
  a.normal = true;
  Built b = build("none", 1, a);
  REQUIRE(b.passes.count("gbuffer"));
  REQUIRE_FALSE(b.passes.count("ssao"));
}

TEST_CASE("each pass run reports its own fragment work", "[passes][effects][stats]") {
  auto device = createDevice();
  SceneRenderer renderer(*device);
  Scene s = ssaoShowcaseScene();
  FrameSettings fs;
  fs.width = 32, fs.height = 18;
  fs.effects = parseEffects("tonemap");
  GpuScene gpu = renderer.upload(s, fs);
  const FrameOutput out = renderer.render(gpu, fs);
  REQUIRE(out.passWork.size() == out.passTimesMs.size());
  // The post-processing passes are named apart (--stats sums their time as "post").
  CHECK(out.postPasses == std::vector<std::string>{"tonemap"});
  FragmentWork sum;
  for (size_t i = 0; i < out.passWork.size(); ++i) {
    sum += out.passWork[i];
    if (out.passTimesMs[i].first != "tonemap") continue;
    // The tone map is one full-screen triangle: every pixel once, 16 x 9 quads, no helpers.
    CHECK(out.passWork[i].coveredLanes == 32u * 18u);
    CHECK(out.passWork[i].quads == 16u * 9u);
    CHECK(out.passWork[i].samplesWritten == 32u * 18u);
  }
  // The passes' shares add up to the frame's.
  const FragmentWork total = rasterizerOf(*device)->stats().fragments;
  CHECK(sum.batches == total.batches);
  CHECK(sum.coveredLanes == total.coveredLanes);
  CHECK(out.passWork.front().coveredLanes > 0);
}
