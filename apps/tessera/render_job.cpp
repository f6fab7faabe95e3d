// tessera render [SCENE] [-o OUT] [--size WxH] [--threads N] [--effects LIST|none] [--msaa 1|4]
//                [--aov LIST] [--explain] [--stats] [--quiet]
#include "render_job.hpp"
#include "cli_util.hpp"

#include "core/image.hpp"
#include "raster/pixel_history.hpp"
#include "raster/rasterizer.hpp"
#include "scenes/demo_scenes.hpp"
#include "scenes/scene_loader.hpp"
#include "scenes/scene_renderer.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <sstream>

namespace tessera::cli {

namespace {

AovRequest parseAovs(const std::string& list) {
  AovRequest a;
  if (list.empty()) return a;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "depth")
      a.depth = true;
    else if (item == "normal")
      a.normal = true;
    else if (item == "albedo")
      a.albedo = true;
    else if (item == "ao")
      a.ao = true;
    else
      throw UsageError("unknown AOV '" + item + "' (known: depth, normal, albedo, ao)");
  }
  return a;
}

std::string lower(std::string s) {
  for (auto& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Linear view distance (positive, world units) from a [0,1] depth value, via the inverse projection.
float viewDistance(const float* invProj, float u, float v, float depth) {
  glm::mat4 m;
  std::memcpy(&m, invProj, 64);
  glm::vec4 p = m * glm::vec4(u * 2 - 1, 1 - v * 2, depth, 1);
  return depth >= 1.0f ? INFINITY : -p.z / p.w;
}

} // namespace

int runRender(const RenderOptions& o, RenderSummary* summary) {
  const std::string ext = lower(std::filesystem::path(o.output).extension().string());
  if (ext != ".png" && ext != ".exr")
    throw UsageError("-o must end in .png or .exr, got '" + o.output + "'");
  AovRequest aovs = parseAovs(o.aov);
  if ((aovs.depth || aovs.normal || aovs.albedo || aovs.ao) && ext != ".exr")
    throw UsageError("--aov needs an .exr output (PNG has no extra layers)");

  Scene scene = o.scene.empty() ? demoSpheresScene() : loadSceneOrBuiltin(o.scene);
  if (o.camera) {
    CameraData cam = scene.camera.value_or(CameraData{});
    cam.view = glm::lookAtRH(o.camera->position, o.camera->target, glm::vec3(0, 1, 0));
    if (o.camera->yfov > 0) cam.yfov = o.camera->yfov;
    scene.camera = cam;
  }
  FrameSettings s = scene.settings;
  if (!o.size.empty()) parseSize(o.size, s.width, s.height);
  if (!o.effects.empty()) {
    try {
      s.effects = parseEffects(o.effects);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--effects: ") + e.what());
    }
  }
  if (o.msaa) {
    if (o.msaa != 1 && o.msaa != 4) throw UsageError("--msaa must be 1 or 4");
    s.msaa = o.msaa;
  }
  if (aovs.ao && !s.effects.ssao) throw UsageError("--aov ao needs the ssao effect");
  if (o.ssaoSamples) {
    if (o.ssaoSamples > 64) throw UsageError("--ssao-samples must be 1..64");
    s.ssao.samples = o.ssaoSamples;
  }
  if (o.ssaoRadius > 0) s.ssao.radius = o.ssaoRadius;
  if (o.ssrSteps) s.ssr.steps = o.ssrSteps;
  if (o.ssrThickness > 0) s.ssr.thickness = o.ssrThickness;
  if (!o.arithmetic.empty()) {
    auto a = shaders::parseShadingArithmetic(o.arithmetic);
    if (!a)
      throw UsageError("--arithmetic must be exact, fast or reference, got '" + o.arithmetic + "'");
    s.arithmetic = *a;
  }
  if (!o.filter.empty()) {
    SamplerDescriptor d;
    d.addressModeU = d.addressModeV = AddressMode::Repeat;
    d.magFilter = d.minFilter = FilterMode::Linear;
    d.mipmapFilter = MipmapFilterMode::Linear;
    if (o.filter == "nearest")
      d.magFilter = d.minFilter = FilterMode::Nearest, d.mipmapFilter = MipmapFilterMode::Nearest;
    else if (o.filter == "bilinear")
      d.mipmapFilter = MipmapFilterMode::Nearest;
    else if (o.filter == "trilinear") {
    } else if (o.filter.rfind("aniso", 0) == 0) {
      int n = std::atoi(o.filter.c_str() + 5);
      if (n != 2 && n != 4 && n != 8 && n != 16)
        throw UsageError("--filter aniso must be aniso2, aniso4, aniso8 or aniso16");
      d.maxAnisotropy = uint16_t(n);
    } else {
      throw UsageError("--filter must be nearest, bilinear, trilinear or anisoN, got '" + o.filter +
                       "'");
    }
    for (auto& m : scene.materials) {
      AddressMode u = m.sampler.addressModeU, v = m.sampler.addressModeV;
      m.sampler = d;
      m.sampler.addressModeU = u, m.sampler.addressModeV = v;
    }
  }
  const uint32_t ss = std::max(1u, o.supersample);
  if (ss > 8) throw UsageError("--supersample must be 1..8 (N x N samples per pixel)");
  const uint32_t outW = s.width, outH = s.height;
  if (ss > 1) {
    // Render N x N larger in linear float, then box-filter: the ground truth for anti-aliasing.
    if (aovs.depth || aovs.normal || aovs.albedo || aovs.ao)
      throw UsageError("--supersample does not combine with --aov");
    s.width *= ss, s.height *= ss;
  }
  if (o.exrFloat && ext != ".exr") throw UsageError("--exr-float needs an .exr output");
  s.outputFormat = ext == ".png" ? TextureFormat::RGBA8UnormSrgb
                   : o.exrFloat  ? TextureFormat::RGBA32Float
                                 : TextureFormat::RGBA16Float;
  checkFrameLimits(s);

  RasterOptions ro;
  ro.threads = o.threads;
  if (o.subpixelBits) {
    if (o.subpixelBits != 4 && o.subpixelBits != 8)
      throw UsageError("--subpixel-bits must be 4 or 8");
    ro.subpixelBits = o.subpixelBits;
  }
  ro.exactTexelWeights = o.exactTexelWeights;
  if (!o.debugPixel.empty()) {
    int dummy = 0;
    parsePixel(o.debugPixel, ro.debugPixelX, ro.debugPixelY, dummy);
  }
  auto device = createDevice(ro);
  // --stats splits the tiles' time into rasterization, shading and merge (about 1% slower).
  if (o.stats) rasterizerOf(*device)->setStageTiming(true);
  std::unique_ptr<PixelHistoryRecorder> history;
  if (!o.pixel.empty() || !o.pixelJson.empty()) {
    if (o.pixel.empty()) throw UsageError("--pixel-json needs --pixel X,Y");
    int x, y, sample;
    parsePixel(o.pixel, x, y, sample);
    if (uint32_t(x) >= s.width || uint32_t(y) >= s.height)
      throw UsageError(
          fmt::format("--pixel {} is outside the {}x{} frame", o.pixel, s.width, s.height));
    bool explicitSample = std::count(o.pixel.begin(), o.pixel.end(), ',') == 2;
    history = std::make_unique<PixelHistoryRecorder>(x, y, explicitSample ? sample : -1);
    rasterizerOf(*device)->setPixelHistory(history.get());
  }
  SceneRenderer renderer(*device);
  auto t0 = std::chrono::steady_clock::now();
  GpuScene gpu = renderer.upload(scene, s);
  if (o.explain) {
    FrameGraph g;
    FrameOutput fo;
    renderer.frameRenderer().build(g, gpu, s, aovs, fo);
    std::printf("frame %ux%u, msaa %u, effects %s\n%s", s.width, s.height, s.msaa,
                toString(s.effects).c_str(), fo.explain.c_str());
    return 0;
  }
  bool progress = !o.quiet && stderrIsTerminal();
  if (progress)
    renderer.frameRenderer().setProgress([](size_t done, size_t total, const std::string& pass) {
      const int width = 30;
      int filled = int(width * done / std::max<size_t>(total, 1));
      std::fprintf(stderr, "\r\033[K[%s%s] pass %zu/%zu %s",
                   std::string(size_t(filled), '#').c_str(),
                   std::string(size_t(width - filled), '.').c_str(), done + 1, total, pass.c_str());
    });
  FrameOutput out = renderer.render(gpu, s, aovs);
  if (progress) std::fprintf(stderr, "\r\033[K");
  double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  Image img = readTexture(*out.color);
  if (ss > 1) {
    Image small;
    small.width = outW, small.height = outH;
    small.rgba.assign(size_t(outW) * outH * 4, 0.0f);
    const float k = 1.0f / float(ss * ss);
    for (uint32_t y = 0; y < outH; ++y)
      for (uint32_t x = 0; x < outW; ++x)
        for (uint32_t j = 0; j < ss; ++j)
          for (uint32_t i = 0; i < ss; ++i)
            for (int c = 0; c < 4; ++c)
              small.pixel(x, y)[c] += img.pixel(x * ss + i, y * ss + j)[c] * k;
    img = std::move(small);
    s.width = outW, s.height = outH;
  }
  std::vector<ImageLayer> layers;
  const size_t n = size_t(s.width) * s.height;
  if (out.depth) {
    Image d = readTexture(*out.depth);
    ImageLayer l{{"Z"}, std::vector<float>(n)};
    for (uint32_t y = 0; y < s.height; ++y)
      for (uint32_t x = 0; x < s.width; ++x)
        l.values[size_t(y) * s.width + x] = viewDistance(
            gpu.inverseProjection, (x + 0.5f) / s.width, (y + 0.5f) / s.height, d.pixel(x, y)[0]);
    layers.push_back(std::move(l));
  }
  // The first channels of a target, as a layer with the given channel names.
  auto channels = [n](const Texture& t, std::vector<std::string> names) {
    Image img = readTexture(t);
    const size_t k = names.size();
    ImageLayer l{std::move(names), std::vector<float>(n * k)};
    for (size_t i = 0; i < n; ++i)
      for (size_t c = 0; c < k; ++c) l.values[i * k + c] = img.rgba[i * 4 + c];
    return l;
  };
  if (out.normal) layers.push_back(channels(*out.normal, {"N.X", "N.Y", "N.Z"}));
  if (out.albedo) layers.push_back(channels(*out.albedo, {"albedo.R", "albedo.G", "albedo.B"}));
  if (out.ao) layers.push_back(channels(*out.ao, {"AO"}));
  writeImage(o.output, img, layers, o.exrFloat ? ExrPixels::Float : ExrPixels::Half);
  if (history) {
    std::fputs(history->table().c_str(), stdout);
    if (!o.pixelJson.empty()) {
      std::string tmp = o.pixelJson + ".tmp";
      if (FILE* f = std::fopen(tmp.c_str(), "w")) {
        std::fputs(history->json().c_str(), f);
        std::fclose(f);
        std::filesystem::rename(tmp, o.pixelJson);
      } else {
        throw std::runtime_error(o.pixelJson + ": cannot write the pixel history");
      }
    }
  }

  if (o.stats) {
    RasterStats& st = rasterizerOf(*device)->stats();
    std::printf("frame %ux%u: %.2f ms total (upload included), threads %u, simd %s\n", s.width,
                s.height, ms, rasterizerOf(*device)->options().threads, simdIsaName());
    for (size_t i = 0; i < out.passTimesMs.size(); ++i) {
      const auto& [name, pms] = out.passTimesMs[i];
      const FragmentWork fw = i < out.passWork.size() ? out.passWork[i] : FragmentWork{};
      std::printf("  pass %-20s %8.2f ms", name.c_str(), pms);
      if (fw.batches)
        std::printf("  %llu batches, %.1f%% helper lanes", (unsigned long long)fw.batches,
                    100.0 * fw.helperShare());
      if (fw.packedBatches)
        std::printf(", %llu packed batches", (unsigned long long)fw.packedBatches);
      if (fw.blocks) std::printf(", %llu block invocations", (unsigned long long)fw.blocks);
      std::printf("\n");
    }
    // Stage times sum over every pass (post-processing included); post is those passes' share.
    std::printf("  stages: vertex %.2f ms, clip/setup %.2f ms, binning %.2f ms, rasterization "
                "%.2f ms, fragment shading %.2f ms, output merge %.2f ms, resolve/store %.2f ms\n",
                st.vertexMs, st.setupMs, st.binMs, st.coverageMs, st.shadeMs, st.mergeMs,
                st.resolveMs);
    double postMs = 0;
    size_t postRun = 0;
    for (const auto& [name, pms] : out.passTimesMs)
      if (std::find(out.postPasses.begin(), out.postPasses.end(), name) != out.postPasses.end())
        postMs += pms, ++postRun;
    std::printf("  post-processing: %.2f ms in %zu passes (their stages are in the line above)\n",
                postMs, postRun);
    std::printf("  work: %llu vertices, %llu triangles (%llu culled, %llu clipped), %llu draws, "
                "%llu passes\n",
                (unsigned long long)st.vertices, (unsigned long long)st.triangles,
                (unsigned long long)st.trianglesCulled, (unsigned long long)st.trianglesClipped,
                (unsigned long long)st.draws, (unsigned long long)st.passes);
    const FragmentWork& fw = st.fragments;
    std::printf("  fragments: %llu batches, %llu quads, %llu lanes covered (%.1f%% helper lanes), "
                "%llu samples written; %llu batches of packed lanes (no helpers); %llu whole 8x8 "
                "blocks shaded as one 64-lane invocation (each also counted as 4 batches)\n",
                (unsigned long long)fw.batches, (unsigned long long)fw.quads,
                (unsigned long long)fw.coveredLanes, 100.0 * fw.helperShare(),
                (unsigned long long)fw.samplesWritten, (unsigned long long)fw.packedBatches,
                (unsigned long long)fw.blocks);
    std::printf("  peak transient texture memory: %.2f MiB\n",
                double(out.peakTransientBytes) / (1 << 20));
  }
  if (!o.quiet)
    std::fprintf(stderr, "wrote %s (%ux%u, %.0f ms)\n", o.output.c_str(), s.width, s.height, ms);
  if (summary) {
    RasterStats& st = rasterizerOf(*device)->stats();
    summary->ms = ms;
    summary->width = s.width, summary->height = s.height;
    summary->triangles = st.triangles, summary->draws = st.draws, summary->passes = st.passes;
    summary->peakTransientBytes = out.peakTransientBytes;
  }
  return 0;
}

} // namespace tessera::cli
