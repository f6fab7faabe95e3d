#include "passes/post_passes.hpp"

#include "shading/shaders/effects.hpp"
#include "shading/shaders/post.hpp"

#include <fmt/format.h>

namespace tessera {

PostPasses::PostPasses(Device& d) : device_(d), pipelines_(d) {
  toneMap_ = d.createShaderModule(shaders::toneMapShaderModule());
  bloom_ = d.createShaderModule(shaders::bloomShaderModule());
  grade_ = d.createShaderModule(shaders::gradeShaderModule());
  fxaa_ = d.createShaderModule(shaders::fxaaShaderModule());
  blit_ = d.createShaderModule(shaders::fullscreenShaderModule());
}

void PostPasses::addChain(FrameGraph& g, const FrameSettings& s, ResourceId hdr,
                          ResourceId output) {
  if (hdr == ~ResourceId(0)) return;
  const Effects& fx = s.effects;
  const uint32_t w = s.width, h = s.height;
  const TextureFormat hdrFormat = TextureFormat::RGBA16Float;
  // Post passes after tone mapping keep rgba16float so grade and FXAA see unquantised values;
  // only the final pass writes the output format.
  std::vector<int> steps; // 0 bloom, 1 tonemap, 2 grade, 3 fxaa
  if (fx.bloom) steps.push_back(0);
  if (fx.tonemap) steps.push_back(1);
  if (fx.grade) steps.push_back(2);
  if (fx.fxaa) steps.push_back(3);
  ResourceId current = hdr;
  auto linear = pipelines_.linearClamp();
  // Tone map and grade read their same-size input with textureLoad at their own pixel (no
  // sampler): a nearest sampler at the interpolated texel centre fetched that same texel, for the
  // cost of the uv's interpolation and the sampler's coordinate arithmetic (1080p tone map:
  // 12.0 -> 9.4 ms, medians of three alternated runs).
  for (size_t i = 0; i < steps.size(); ++i) {
    bool last = i + 1 == steps.size();
    ResourceId target =
        last ? output : g.createTexture(fmt::format("post {}", i), {w, h, hdrFormat});
    TextureFormat targetFormat = last ? s.outputFormat : hdrFormat;
    switch (steps[i]) {
    case 0: {
      // Bloom: prefilter to half size, then down to `levels` mips, back up, composite.
      uint32_t levels = std::max(1u, s.bloom.levels);
      std::vector<ResourceId> down;
      std::vector<std::pair<uint32_t, uint32_t>> sizes;
      uint32_t bw = w, bh = h;
      ResourceId src = current;
      uint32_t srcW = w, srcH = h;
      for (uint32_t l = 0; l < levels && bw > 1 && bh > 1; ++l) {
        bw = std::max(1u, bw / 2), bh = std::max(1u, bh / 2);
        ResourceId dst = g.createTexture(fmt::format("bloom down {}", l), {bw, bh, hdrFormat});
        // Taps one input texel from the output texel centre on each axis: a 4x4 input box.
        shaders::BloomUniforms u{s.bloom.threshold, s.bloom.intensity, 1.0f / float(srcW),
                                 1.0f / float(srcH)};
        pipelines_.add(g, {fmt::format("bloom down {}", l),
                           bloom_,
                           l == 0 ? "fs_bloom_prefilter" : "fs_bloom_down",
                           {{0, src}, {1, ~ResourceId(0), linear}},
                           uniformBytes(u),
                           2,
                           dst,
                           hdrFormat});
        down.push_back(dst);
        sizes.push_back({bw, bh});
        src = dst, srcW = bw, srcH = bh;
      }
      ResourceId up = down.back();
      for (int l = int(down.size()) - 2; l >= 0; --l) {
        ResourceId dst = g.createTexture(fmt::format("bloom up {}", l),
                                         {sizes[l].first, sizes[l].second, hdrFormat});
        pipelines_.add(g, {fmt::format("bloom up {}", l),
                           bloom_,
                           "fs_bloom_up",
                           {{0, down[l]}, {1, ~ResourceId(0), linear}, {3, up}},
                           {},
                           2,
                           dst,
                           hdrFormat});
        up = dst;
      }
      shaders::BloomUniforms u{s.bloom.threshold, s.bloom.intensity / float(down.size()),
                               1.0f / float(w), 1.0f / float(h)};
      pipelines_.add(g, {"bloom composite",
                         bloom_,
                         "fs_bloom_composite",
                         {{0, current}, {1, ~ResourceId(0), linear}, {3, up}},
                         uniformBytes(u),
                         2,
                         target,
                         targetFormat});
      break;
    }
    case 1: {
      shaders::ToneMapUniforms u;
      u.exposure = s.exposure;
      u.op = uint32_t(s.toneMap);
      pipelines_.add(g, {"tonemap",
                         toneMap_,
                         "fs_tonemap",
                         {{0, current}},
                         uniformBytes(u),
                         2,
                         target,
                         targetFormat});
      break;
    }
    case 2: {
      shaders::GradeUniforms u{};
      for (int c = 0; c < 3; ++c)
        u.lift[c] = s.grade.lift[c], u.gamma[c] = s.grade.gamma[c], u.gain[c] = s.grade.gain[c];
      u.contrast = s.grade.contrast, u.saturation = s.grade.saturation;
      pipelines_.add(
          g,
          {"grade", grade_, "fs_grade", {{0, current}}, uniformBytes(u), 2, target, targetFormat});
      break;
    }
    case 3: {
      shaders::FxaaUniforms u{1.0f / float(w), 1.0f / float(h), {0, 0}};
      pipelines_.add(g, {"fxaa",
                         fxaa_,
                         "fs_fxaa",
                         {{0, current}, {1, ~ResourceId(0), linear}},
                         uniformBytes(u),
                         2,
                         target,
                         targetFormat});
      break;
    }
    }
    current = target;
  }
  if (steps.empty()) {
    // SSR without post: copy the composited image to the output (a nearest sampler at the
    // texel centres fetches each texel as it is).
    auto nearest = pipelines_.nearestClamp();
    pipelines_.add(g, {"copy",
                       blit_,
                       "fs_blit",
                       {{0, current}, {1, ~ResourceId(0), nearest}},
                       {},
                       2,
                       output,
                       s.outputFormat});
  }
}

} // namespace tessera
