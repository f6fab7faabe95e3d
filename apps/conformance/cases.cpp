#include "cases.hpp"

#include "raster/rasterizer.hpp"
#include "scenes/demo_scenes.hpp"
#include "scenes/scene_renderer.hpp"
#include "shading/mipmaps.hpp"
#include "shading/shaders/test_shaders.hpp"

#include <cmath>
#include <cstring>
#include <random>

namespace tessera::conformance {

namespace {

struct V {
  float x, y, z, w, r, g, b, a;
};
std::vector<V> quad(float x0, float y0, float x1, float y1, float z, float r, float g, float b,
                    float a) {
  return {{x0, y0, z, 1, r, g, b, a}, {x1, y0, z, 1, r, g, b, a}, {x1, y1, z, 1, r, g, b, a},
          {x0, y0, z, 1, r, g, b, a}, {x1, y1, z, 1, r, g, b, a}, {x0, y1, z, 1, r, g, b, a}};
}

// Builds frames on one device with the test shader module.
struct Frame {
  Device& d;
  std::shared_ptr<ShaderModule> module;
  explicit Frame(Device& dev) : d(dev), module(dev.createShaderModule(test::testShaderModule())) {}

  std::shared_ptr<Texture> target(uint32_t w, uint32_t h, TextureFormat f, uint32_t samples = 1,
                                  uint32_t extra = 0) {
    TextureDescriptor t;
    t.label = "target";
    t.size = {w, h, 1};
    t.format = f;
    t.sampleCount = samples;
    t.usage = TextureUsage::RenderAttachment | (samples == 1 ? TextureUsage::CopySrc : 0u) | extra;
    return d.createTexture(t);
  }
  std::shared_ptr<Buffer> buffer(const void* data, size_t bytes, uint32_t usage) {
    auto b = d.createBuffer({"data", (bytes + 3) / 4 * 4, usage | BufferUsage::CopyDst});
    std::vector<std::byte> tmp(b->size());
    std::memcpy(tmp.data(), data, bytes);
    d.queue().writeBuffer(*b, 0, tmp.data(), tmp.size());
    return b;
  }
  std::shared_ptr<Buffer> vertices(const std::vector<V>& v) {
    return buffer(v.data(), v.size() * sizeof(V), BufferUsage::Vertex);
  }
  RenderPipelineDescriptor pipeline(TextureFormat f, const char* vs = "vs_color",
                                    const char* fs = "fs_color") {
    RenderPipelineDescriptor p;
    p.label = std::string(vs) + "/" + fs;
    p.vertex.module = module;
    p.vertex.entryPoint = vs;
    VertexBufferLayout l;
    l.arrayStride = sizeof(V);
    l.attributes = {{VertexFormat::Float32x4, 0, 0}, {VertexFormat::Float32x4, 16, 1}};
    p.vertex.buffers = {l};
    p.fragment = FragmentState{module, fs, {{f}}};
    return p;
  }
  struct Draw {
    RenderPipelineDescriptor pd;
    std::shared_ptr<Buffer> vb;
    uint32_t count;
    std::function<void(RenderPassEncoder&)> state;
    std::shared_ptr<RenderPipeline> pipeline; // prebuilt (its auto layout made the bind groups)
  };
  void pass(const std::shared_ptr<Texture>& color, const std::vector<Draw>& draws,
            Color clear = {0, 0, 0, 0}, const std::shared_ptr<Texture>& depth = nullptr,
            float depthClear = 1.0f, const std::shared_ptr<Texture>& resolve = nullptr) {
    auto enc = d.createCommandEncoder({"frame"});
    RenderPassColorAttachment ca;
    ca.view = color->createView();
    if (resolve) ca.resolveTarget = resolve->createView();
    ca.loadOp = LoadOp::Clear, ca.storeOp = resolve ? StoreOp::Discard : StoreOp::Store,
    ca.clearValue = clear;
    RenderPassDescriptor rp{"pass", {ca}, {}};
    if (depth) {
      RenderPassDepthStencilAttachment da;
      da.view = depth->createView();
      da.depthClearValue = depthClear, da.depthLoadOp = LoadOp::Clear,
      da.depthStoreOp = StoreOp::Store;
      if (formatInfo(depth->format()).hasStencil)
        da.stencilLoadOp = LoadOp::Clear, da.stencilStoreOp = StoreOp::Store;
      rp.depthStencilAttachment = da;
    }
    auto p = enc->beginRenderPass(rp);
    for (auto& dr : draws) {
      p->setPipeline(dr.pipeline ? dr.pipeline : d.createRenderPipeline(dr.pd));
      if (dr.vb) p->setVertexBuffer(0, dr.vb);
      if (dr.state) dr.state(*p);
      p->draw(dr.count);
    }
    p->end();
    d.queue().submit({enc->finish()});
  }
  std::shared_ptr<Texture> depth(uint32_t w, uint32_t h,
                                 TextureFormat f = TextureFormat::Depth32Float) {
    TextureDescriptor t;
    t.label = "depth";
    t.size = {w, h, 1};
    t.format = f;
    t.usage = TextureUsage::RenderAttachment | TextureUsage::CopySrc;
    return d.createTexture(t);
  }
};

V at(float fx, float fy, uint32_t W, uint32_t H, float r = 1, float g = 1, float b = 1,
     float a = 1) {
  return {fx / W * 2 - 1, 1 - fy / H * 2, 0.5f, 1, r, g, b, a};
}

Tolerance exact() {
  Tolerance t;
  t.maxAbs = 1e-6;
  return t;
}
Tolerance oneStep() { return Tolerance{}; }

// A texture sampled by fs_sample_texture over a quad whose colour.xy is the UV.
std::vector<Target> sampleCase(Device& dev, TextureFormat texFormat,
                               const std::vector<float>& texels, uint32_t tw, uint32_t th,
                               const SamplerDescriptor& sd, float u0, float u1, uint32_t W,
                               uint32_t H, uint32_t mips = 1) {
  Frame f(dev);
  TextureDescriptor td;
  td.label = "sampled";
  td.size = {tw, th, 1};
  td.format = texFormat;
  td.mipLevelCount = mips;
  td.usage = TextureUsage::TextureBinding | TextureUsage::CopyDst;
  auto tex = dev.createTexture(td);
  uint32_t tb = formatInfo(texFormat).bytesPerTexel;
  size_t off = 0;
  for (uint32_t l = 0; l < mips; ++l) {
    uint32_t w = std::max(1u, tw >> l), h = std::max(1u, th >> l);
    std::vector<std::byte> bytes(size_t(w) * h * tb);
    for (size_t i = 0; i < size_t(w) * h; ++i)
      encodeTexel(texFormat, &texels[(off + i) * 4], &bytes[i * tb]);
    dev.queue().writeTexture({tex, l}, bytes.data(), bytes.size(), {0, w * tb, h}, {w, h, 1});
    off += size_t(w) * h;
  }
  auto target = f.target(W, H, TextureFormat::RGBA16Float);
  auto pd = f.pipeline(TextureFormat::RGBA16Float, "vs_color", "fs_sample_texture");
  auto pipeline = dev.createRenderPipeline(pd);
  BindGroupEntry te, se;
  te.binding = 0, te.textureView = tex->createView();
  se.binding = 1, se.sampler = dev.createSampler(sd);
  auto group = dev.createBindGroup({"sample", pipeline->getBindGroupLayout(0), {te, se}});
  std::vector<V> v = {{-1, -1, 0.5f, 1, u0, u1, 0, 1}, {1, -1, 0.5f, 1, u1, u1, 0, 1},
                      {1, 1, 0.5f, 1, u1, u0, 0, 1},   {-1, -1, 0.5f, 1, u0, u1, 0, 1},
                      {1, 1, 0.5f, 1, u1, u0, 0, 1},   {-1, 1, 0.5f, 1, u0, u0, 0, 1}};
  f.pass(target, {{pd, f.vertices(v), 6,
                   [group](RenderPassEncoder& p) { p.setBindGroup(0, group); }, pipeline}});
  return {{"color", target}};
}

std::vector<float> checker(uint32_t w, uint32_t h, int levels = 1) {
  std::vector<float> t;
  for (int l = 0; l < levels; ++l) {
    uint32_t lw = std::max(1u, w >> l), lh = std::max(1u, h >> l);
    for (uint32_t y = 0; y < lh; ++y)
      for (uint32_t x = 0; x < lw; ++x) {
        // Distinct colour per texel and level: ramps in R and G, level in B.
        t.push_back((x + 0.5f) / lw);
        t.push_back((y + 0.5f) / lh);
        t.push_back(levels > 1 ? float(l) / float(levels - 1) : ((x + y) % 2 ? 0.8f : 0.2f));
        t.push_back(1.0f);
      }
  }
  return t;
}

std::vector<Target> sceneCase(Device& dev, const std::string& scene, uint32_t w, uint32_t h,
                              const std::string& effects = "") {
  SceneRenderer r(dev);
  Scene s = builtinScene(scene);
  FrameSettings fs = s.settings;
  fs.width = w, fs.height = h;
  if (!effects.empty()) fs.effects = parseEffects(effects);
  fs.outputFormat = TextureFormat::RGBA8Unorm;
  auto out = r.render(r.upload(s, fs), fs);
  return {{"color", out.color}};
}

uint32_t gWorkloadW = 1920, gWorkloadH = 1080;

} // namespace

void setWorkloadSize(uint32_t w, uint32_t h) { gWorkloadW = w, gWorkloadH = h; }

Tolerance wholeFrameTolerance() {
  Tolerance t;
  t.maxAbs = 1.0;
  t.minPsnr = 46.7;                // Dawn on llvmpipe vs Dawn on SwiftShader, measured here
  t.maxFractionOver0p05 = 0.00028; // ditto: 0.028% of pixels over 0.05
  return t;
}

Tolerance smallFrameTolerance() {
  Tolerance t;
  t.maxAbs = 1.0;
  t.minPsnr = 40.0;
  t.maxFractionOver0p05 = 0.0005; // 0.05%: about 29 pixels of 320x180
  return t;
}

std::string rawBytes(const Texture& t) {
  std::string out;
  for (uint32_t y = 0; y < t.height(); ++y)
    out.append(reinterpret_cast<const char*>(t.texel(0, 0, 0, y)),
               size_t(t.width()) * t.texelBytes());
  return out;
}

Image decodeRaw(const std::string& bytes, TextureFormat f, uint32_t w, uint32_t h) {
  Image img;
  img.width = w, img.height = h;
  img.rgba.resize(size_t(w) * h * 4);
  uint32_t tb = formatInfo(f).bytesPerTexel;
  for (size_t i = 0; i < size_t(w) * h && (i + 1) * tb <= bytes.size(); ++i)
    decodeTexel(f, reinterpret_cast<const std::byte*>(bytes.data() + i * tb), &img.rgba[i * 4]);
  if (formatInfo(f).isDepth)
    for (size_t i = 0; i < size_t(w) * h; ++i)
      img.rgba[i * 4 + 1] = img.rgba[i * 4 + 2] = img.rgba[i * 4];
  return img;
}

const std::vector<Case>& allCases() {
  static const std::vector<Case> cases = [] {
    std::vector<Case> c;
    auto add = [&](std::string name, Tolerance tol, std::string freedom,
                   std::function<std::vector<Target>(Device&)> run) {
      c.push_back({std::move(name), "focused", tol, std::move(freedom), std::move(run)});
    };
    add("y-down", exact(), "", [](Device& d) {
      Frame f(d);
      auto t = f.target(16, 16, TextureFormat::RGBA8Unorm);
      f.pass(t, {{f.pipeline(TextureFormat::RGBA8Unorm),
                  f.vertices(quad(-1, 0, 1, 1, 0.5f, 1, 0.5f, 0.25f, 1)), 6}});
      return std::vector<Target>{{"color", t}};
    });
    add("clip-z", exact(), "", [](Device& d) {
      Frame f(d);
      auto t = f.target(16, 16, TextureFormat::RGBA8Unorm);
      auto dt = f.depth(16, 16);
      auto pd = f.pipeline(TextureFormat::RGBA8Unorm);
      pd.depthStencil =
          DepthStencilState{TextureFormat::Depth32Float, true, CompareFunction::Always};
      // Left: z = -0.1 w (clipped); middle: 0.5; right: 1.1 w (clipped); w = 2.
      auto q = [](float x0, float x1, float z) {
        auto v = quad(x0 * 2, -2, x1 * 2, 2, z * 2, 1, 1, 1, 1);
        for (auto& x : v) x.w = 2;
        return v;
      };
      auto all = q(-1, -0.34f, -0.1f);
      auto mid = q(-0.34f, 0.34f, 0.5f);
      auto right = q(0.34f, 1, 1.1f);
      all.insert(all.end(), mid.begin(), mid.end());
      all.insert(all.end(), right.begin(), right.end());
      f.pass(t, {{pd, f.vertices(all), 18}}, {0, 0, 1, 1}, dt, 0.25f);
      return std::vector<Target>{{"color", t}, {"depth", dt}};
    });
    add("viewport-scissor", exact(), "", [](Device& d) {
      Frame f(d);
      auto t = f.target(32, 32, TextureFormat::RGBA8Unorm);
      auto pd = f.pipeline(TextureFormat::RGBA8Unorm);
      f.pass(t, {{pd, f.vertices(quad(-1, -1, 0, 1, 0.5f, 1, 0, 0, 1)), 6,
                  [](RenderPassEncoder& p) { p.setViewport(8, 4, 16, 8, 0, 1); }},
                 {pd, f.vertices(quad(-1, -1, 1, 1, 0.5f, 0, 1, 0, 1)), 6,
                  [](RenderPassEncoder& p) { p.setScissorRect(3, 20, 9, 7); }}});
      return std::vector<Target>{{"color", t}};
    });
    add("fill-rule", exact(), "edge tie-breaking (WebGPU requires a consistent rule, not top-left)",
        [](Device& d) {
          Frame f(d);
          const uint32_t W = 48, H = 48, N = 8;
          std::mt19937 rng(7);
          std::uniform_real_distribution<float> jit(-1.3f, 1.3f);
          std::vector<std::vector<std::pair<float, float>>> g(
              N + 1, std::vector<std::pair<float, float>>(N + 1));
          for (uint32_t j = 0; j <= N; ++j)
            for (uint32_t i = 0; i <= N; ++i)
              g[j][i] = {4 + i * 40.0f / N + (i % N ? jit(rng) : 0),
                         4 + j * 40.0f / N + (j % N ? jit(rng) : 0)};
          std::vector<V> v;
          for (uint32_t j = 0; j < N; ++j)
            for (uint32_t i = 0; i < N; ++i) {
              auto p = [&](uint32_t a, uint32_t b) {
                return at(g[b][a].first, g[b][a].second, W, H, 0.25f, 0.25f, 0.25f, 0.25f);
              };
              v.insert(v.end(), {p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j), p(i + 1, j + 1),
                                 p(i, j + 1)});
            }
          auto t = f.target(W, H, TextureFormat::RGBA16Float);
          auto pd = f.pipeline(TextureFormat::RGBA16Float);
          BlendState b;
          b.color = b.alpha = {BlendOperation::Add, BlendFactor::One, BlendFactor::One};
          pd.fragment->targets[0].blend = b;
          f.pass(t, {{pd, f.vertices(v), uint32_t(v.size())}});
          return std::vector<Target>{{"color", t}};
        });
    add("fill-rule-ties", exact(), "edge tie-breaking", [](Device& d) {
      // Edges through pixel centres: an axis-aligned rectangle (top/left/bottom/right ties) and
      // triangles with diagonal edges of slope 1/2 and 2 crossing centres exactly, both windings.
      Frame f(d);
      const uint32_t W = 32, H = 16;
      auto t = f.target(W, H, TextureFormat::RGBA16Float);
      auto pd = f.pipeline(TextureFormat::RGBA16Float);
      BlendState b;
      b.color = b.alpha = {BlendOperation::Add, BlendFactor::One, BlendFactor::One};
      pd.fragment->targets[0].blend = b;
      float c = 0.5f;
      std::vector<V> v = {at(2.5f, 2.5f, W, H, c, c, c, c), at(5.5f, 2.5f, W, H, c, c, c, c),
                          at(5.5f, 5.5f, W, H, c, c, c, c), at(2.5f, 2.5f, W, H, c, c, c, c),
                          at(5.5f, 5.5f, W, H, c, c, c, c), at(2.5f, 5.5f, W, H, c, c, c, c),
                          // slope-2 left edge and slope-1/2 right edge, through centres
                          at(10.5f, 12.5f, W, H, c, 0, 0, c), at(14.5f, 4.5f, W, H, c, 0, 0, c),
                          at(22.5f, 8.5f, W, H, c, 0, 0, c),
                          // the same triangle with the other winding, shifted
                          at(20.5f, 14.5f, W, H, 0, c, 0, c), at(30.5f, 10.5f, W, H, 0, c, 0, c),
                          at(24.5f, 2.5f, W, H, 0, c, 0, c)};
      f.pass(t, {{pd, f.vertices(v), uint32_t(v.size())}});
      return std::vector<Target>{{"color", t}};
    });
    add("srgb-encode", oneStep(), "", [](Device& d) {
      Frame f(d);
      auto t = f.target(64, 4, TextureFormat::RGBA8UnormSrgb);
      std::vector<V> v = {{-1, -1, 0.5f, 1, 0, 0, 0, 1}, {1, -1, 0.5f, 1, 1, 1, 1, 1},
                          {1, 1, 0.5f, 1, 1, 1, 1, 1},   {-1, -1, 0.5f, 1, 0, 0, 0, 1},
                          {1, 1, 0.5f, 1, 1, 1, 1, 1},   {-1, 1, 0.5f, 1, 0, 0, 0, 1}};
      f.pass(t, {{f.pipeline(TextureFormat::RGBA8UnormSrgb), f.vertices(v), 6}});
      return std::vector<Target>{{"color", t}};
    });
    struct Fmt {
      const char* name;
      TextureFormat f;
    };
    for (Fmt fm : {Fmt{"r8unorm", TextureFormat::R8Unorm},
                   {"rg8unorm", TextureFormat::RG8Unorm},
                   {"rgba8unorm", TextureFormat::RGBA8Unorm},
                   {"rgba8unorm-srgb", TextureFormat::RGBA8UnormSrgb},
                   {"bgra8unorm", TextureFormat::BGRA8Unorm},
                   {"bgra8unorm-srgb", TextureFormat::BGRA8UnormSrgb},
                   {"rgb10a2unorm", TextureFormat::RGB10A2Unorm},
                   {"r16float", TextureFormat::R16Float},
                   {"rg16float", TextureFormat::RG16Float},
                   {"rgba16float", TextureFormat::RGBA16Float},
                   {"rg11b10ufloat", TextureFormat::RG11B10Ufloat}}) {
      add(std::string("format-") + fm.name, oneStep(), "", [fm](Device& d) {
        SamplerDescriptor sd;
        return sampleCase(d, fm.f, checker(8, 8), 8, 8, sd, 0, 1, 16, 16);
      });
    }
    // Unfilterable formats, read with textureLoad.
    for (Fmt fm : {Fmt{"r32float", TextureFormat::R32Float},
                   {"rg32float", TextureFormat::RG32Float},
                   {"rgba32float", TextureFormat::RGBA32Float}}) {
      add(std::string("format-") + fm.name, exact(), "", [fm](Device& d) {
        Frame f(d);
        TextureDescriptor td;
        td.label = "unfilterable";
        td.size = {8, 8, 1};
        td.format = fm.f;
        td.usage = TextureUsage::TextureBinding | TextureUsage::CopyDst;
        auto tex = d.createTexture(td);
        auto texels = checker(8, 8);
        uint32_t tb = formatInfo(fm.f).bytesPerTexel;
        std::vector<std::byte> bytes(64 * tb);
        for (size_t i = 0; i < 64; ++i) encodeTexel(fm.f, &texels[i * 4], &bytes[i * tb]);
        d.queue().writeTexture({tex}, bytes.data(), bytes.size(), {0, 8 * tb, 8}, {8, 8, 1});
        auto target = f.target(16, 16, TextureFormat::RGBA16Float);
        auto pd = f.pipeline(TextureFormat::RGBA16Float, "vs_color", "fs_load_texture");
        auto pipeline = d.createRenderPipeline(pd);
        BindGroupEntry te;
        te.binding = 0, te.textureView = tex->createView();
        auto group = d.createBindGroup({"load", pipeline->getBindGroupLayout(0), {te}});
        std::vector<V> v = {{-1, -1, 0.5f, 1, 0, 1, 0, 1}, {1, -1, 0.5f, 1, 1, 1, 0, 1},
                            {1, 1, 0.5f, 1, 1, 0, 0, 1},   {-1, -1, 0.5f, 1, 0, 1, 0, 1},
                            {1, 1, 0.5f, 1, 1, 0, 0, 1},   {-1, 1, 0.5f, 1, 0, 0, 0, 1}};
        f.pass(target, {{pd, f.vertices(v), 6,
                         [group](RenderPassEncoder& p) { p.setBindGroup(0, group); }, pipeline}});
        return std::vector<Target>{{"color", target}};
      });
    }
    // Rendering into every renderable colour format: a vertex-colour gradient, encoded on write.
    for (Fmt fm : {Fmt{"r8unorm", TextureFormat::R8Unorm},
                   {"rg8unorm", TextureFormat::RG8Unorm},
                   {"bgra8unorm", TextureFormat::BGRA8Unorm},
                   {"bgra8unorm-srgb", TextureFormat::BGRA8UnormSrgb},
                   {"rgb10a2unorm", TextureFormat::RGB10A2Unorm},
                   {"r16float", TextureFormat::R16Float},
                   {"rg16float", TextureFormat::RG16Float},
                   {"r32float", TextureFormat::R32Float},
                   {"rg32float", TextureFormat::RG32Float},
                   {"rgba32float", TextureFormat::RGBA32Float}}) {
      add(std::string("target-") + fm.name, oneStep(), "", [fm](Device& d) {
        Frame f(d);
        auto t = f.target(32, 8, fm.f);
        std::vector<V> v = {{-1, -1, 0.5f, 1, 0, 1, 0.25f, 0}, {1, -1, 0.5f, 1, 1, 0, 0.75f, 1},
                            {1, 1, 0.5f, 1, 1, 0.5f, 0, 1},    {-1, -1, 0.5f, 1, 0, 1, 0.25f, 0},
                            {1, 1, 0.5f, 1, 1, 0.5f, 0, 1},    {-1, 1, 0.5f, 1, 0, 0.5f, 1, 0}};
        f.pass(t, {{f.pipeline(fm.f), f.vertices(v), 6}});
        return std::vector<Target>{{"color", t}};
      });
    }
    for (AddressMode am :
         {AddressMode::ClampToEdge, AddressMode::Repeat, AddressMode::MirrorRepeat})
      for (FilterMode fmode : {FilterMode::Nearest, FilterMode::Linear}) {
        std::string n = std::string("address-") +
                        (am == AddressMode::ClampToEdge ? "clamp"
                         : am == AddressMode::Repeat    ? "repeat"
                                                        : "mirror") +
                        (fmode == FilterMode::Nearest ? "-nearest" : "-linear");
        add(n, oneStep(),
            fmode == FilterMode::Linear
                ? "bilinear weight precision (GPUs quantise to 8 bits of subtexel)"
                : "",
            [am, fmode](Device& d) {
              SamplerDescriptor sd;
              sd.addressModeU = sd.addressModeV = am;
              sd.magFilter = sd.minFilter = fmode;
              return sampleCase(d, TextureFormat::RGBA8Unorm, checker(4, 4), 4, 4, sd, -0.5f, 1.5f,
                                32, 32);
            });
      }
    add("mip-selection", oneStep(), "LOD precision at mip transitions", [](Device& d) {
      SamplerDescriptor sd;
      sd.magFilter = sd.minFilter = FilterMode::Linear;
      sd.mipmapFilter = MipmapFilterMode::Linear;
      sd.addressModeU = sd.addressModeV = AddressMode::Repeat;
      // 64x64 texture with 7 levels on a 16x16 target spanning 0..8 in UV: LOD ~ 5.
      return sampleCase(d, TextureFormat::RGBA8Unorm, checker(64, 64, 7), 64, 64, sd, 0, 8, 16, 16,
                        7);
    });
    add("anisotropy-16x", oneStep(),
        "the anisotropic filter itself (the spec leaves it to the implementation)", [](Device& d) {
          SamplerDescriptor sd;
          sd.magFilter = sd.minFilter = FilterMode::Linear;
          sd.mipmapFilter = MipmapFilterMode::Linear;
          sd.addressModeU = sd.addressModeV = AddressMode::Repeat;
          sd.maxAnisotropy = 16;
          // Isotropic footprint here (equal derivatives), so any conforming anisotropic filter must
          // reduce to trilinear; the case checks that maxAnisotropy does not change isotropic results.
          return sampleCase(d, TextureFormat::RGBA8Unorm, checker(64, 64, 7), 64, 64, sd, 0, 8, 16,
                            16, 7);
        });
    add("fullscreen-triangle", exact(), "", [](Device& d) {
      // No vertex buffer, draw(3), three vertices from vertex_index, additive: every pixel once.
      Frame f(d);
      auto t = f.target(37, 23, TextureFormat::RGBA16Float);
      RenderPipelineDescriptor pd;
      pd.label = "full-screen";
      pd.vertex.module = f.module;
      pd.vertex.entryPoint = "vs_fullscreen";
      pd.fragment = FragmentState{f.module, "fs_ones", {{TextureFormat::RGBA16Float}}};
      BlendState b;
      b.color = b.alpha = {BlendOperation::Add, BlendFactor::One, BlendFactor::One};
      pd.fragment->targets[0].blend = b;
      f.pass(t, {{pd, nullptr, 3}}, {0.25, 0.25, 0.25, 0.25});
      return std::vector<Target>{{"color", t}};
    });
    const CompareFunction cmps[] = {CompareFunction::Never,        CompareFunction::Less,
                                    CompareFunction::Equal,        CompareFunction::LessEqual,
                                    CompareFunction::Greater,      CompareFunction::NotEqual,
                                    CompareFunction::GreaterEqual, CompareFunction::Always};
    for (CompareFunction cf : cmps)
      add(std::string("depth-") + std::string(toString(cf)), exact(), "", [cf](Device& d) {
        Frame f(d);
        auto t = f.target(16, 16, TextureFormat::RGBA8Unorm);
        auto dt = f.depth(16, 16);
        auto first = f.pipeline(TextureFormat::RGBA8Unorm);
        first.depthStencil =
            DepthStencilState{TextureFormat::Depth32Float, true, CompareFunction::Always};
        auto second = f.pipeline(TextureFormat::RGBA8Unorm);
        second.depthStencil = DepthStencilState{TextureFormat::Depth32Float, true, cf};
        // Left half at 0.25, right at 0.75; then a full quad at 0.5 (and at 0.25 on the bottom).
        auto a = quad(-1, -1, 0, 1, 0.25f, 1, 0, 0, 1), b = quad(0, -1, 1, 1, 0.75f, 1, 0, 0, 1);
        a.insert(a.end(), b.begin(), b.end());
        auto c = quad(-1, 0, 1, 1, 0.5f, 0, 1, 0, 1), e = quad(-1, -1, 1, 0, 0.25f, 0, 0, 1, 1);
        c.insert(c.end(), e.begin(), e.end());
        f.pass(t, {{first, f.vertices(a), 12}, {second, f.vertices(c), 12}}, {}, dt, 1.0f);
        return std::vector<Target>{{"color", t}, {"depth", dt}};
      });
    add("depth-bias", oneStep(), "slope computation precision", [](Device& d) {
      Frame f(d);
      auto t = f.target(16, 16, TextureFormat::RGBA8Unorm);
      auto dt = f.depth(16, 16);
      auto pd = f.pipeline(TextureFormat::RGBA8Unorm);
      pd.depthStencil =
          DepthStencilState{TextureFormat::Depth32Float, true, CompareFunction::Always};
      pd.depthStencil->depthBias = 5000;
      pd.depthStencil->depthBiasSlopeScale = 1.5f;
      pd.depthStencil->depthBiasClamp = 0.01f;
      std::vector<V> v = {
          {-1, -1, 0.2f, 1, 1, 1, 1, 1}, {1, -1, 0.6f, 1, 1, 1, 1, 1}, {1, 1, 0.6f, 1, 1, 1, 1, 1}};
      f.pass(t, {{pd, f.vertices(v), 3}}, {}, dt, 1.0f);
      return std::vector<Target>{{"depth", dt}};
    });
    add("blend-factors", Tolerance{2.0 / 255.0}, "blend arithmetic precision on unorm targets",
        [](Device& d) {
          Frame f(d);
          const BlendFactor fs[] = {BlendFactor::Zero,
                                    BlendFactor::One,
                                    BlendFactor::Src,
                                    BlendFactor::OneMinusSrc,
                                    BlendFactor::SrcAlpha,
                                    BlendFactor::OneMinusSrcAlpha,
                                    BlendFactor::Dst,
                                    BlendFactor::OneMinusDst,
                                    BlendFactor::DstAlpha,
                                    BlendFactor::OneMinusDstAlpha,
                                    BlendFactor::SrcAlphaSaturated,
                                    BlendFactor::Constant,
                                    BlendFactor::OneMinusConstant};
          const int n = 13;
          auto t = f.target(n * 2, n * 2, TextureFormat::RGBA8Unorm);
          std::vector<Frame::Draw> draws;
          for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
              auto pd = f.pipeline(TextureFormat::RGBA8Unorm);
              BlendState b;
              b.color = b.alpha = {BlendOperation::Add, fs[i], fs[j]};
              pd.fragment->targets[0].blend = b;
              float x0 = -1 + 2.0f * i / n, y0 = 1 - 2.0f * (j + 1) / n;
              draws.push_back({pd,
                               f.vertices(quad(x0, y0, x0 + 2.0f / n, y0 + 2.0f / n, 0.5f, 0.8f,
                                               0.4f, 0.2f, 0.6f)),
                               6, [](RenderPassEncoder& p) {
                                 p.setBlendConstant({0.3, 0.6, 0.9, 0.2});
                               }});
            }
          f.pass(t, draws, {0.25, 0.5, 0.75, 0.5});
          return std::vector<Target>{{"color", t}};
        });
    add("write-mask", exact(), "", [](Device& d) {
      Frame f(d);
      auto t = f.target(8, 8, TextureFormat::RGBA8Unorm);
      auto pd = f.pipeline(TextureFormat::RGBA8Unorm);
      pd.fragment->targets[0].writeMask = ColorWrite::Red | ColorWrite::Alpha;
      f.pass(t, {{pd, f.vertices(quad(-1, -1, 1, 1, 0.5f, 1, 1, 1, 1)), 6}}, {0.2, 0.4, 0.6, 0.0});
      return std::vector<Target>{{"color", t}};
    });
    add("msaa-resolve", oneStep(),
        "resolve filter (the spec leaves averaging to the implementation)", [](Device& d) {
          Frame f(d);
          auto ms = f.target(24, 24, TextureFormat::RGBA8Unorm, 4);
          auto res = f.target(24, 24, TextureFormat::RGBA8Unorm);
          auto pd = f.pipeline(TextureFormat::RGBA8Unorm);
          pd.multisample.count = 4;
          std::vector<V> v = {at(2.3f, 3.1f, 24, 24, 1, 0.5f, 0, 1),
                              at(21.7f, 8.4f, 24, 24, 1, 0.5f, 0, 1),
                              at(9.2f, 22.9f, 24, 24, 1, 0.5f, 0, 1)};
          f.pass(ms, {{pd, f.vertices(v), 3}}, {0, 0, 0, 1}, nullptr, 1, res);
          return std::vector<Target>{{"color", res}};
        });
    add("cull-front-face", exact(), "", [](Device& d) {
      Frame f(d);
      auto t = f.target(16, 16, TextureFormat::RGBA8Unorm);
      auto front = f.pipeline(TextureFormat::RGBA8Unorm, "vs_color", "fs_front");
      auto culled = front;
      culled.primitive.cullMode = CullMode::Back;
      std::vector<V> ccw = {{-1, -1, 0.5f, 1, 0, 0, 0, 1},
                            {0, -1, 0.5f, 1, 0, 0, 0, 1},
                            {-1, 0, 0.5f, 1, 0, 0, 0, 1}};
      std::vector<V> cw = {
          {0, 0, 0.5f, 1, 0, 0, 0, 1}, {0, 1, 0.5f, 1, 0, 0, 0, 1}, {1, 0, 0.5f, 1, 0, 0, 0, 1}};
      std::vector<V> cw2 = {
          {-1, 0, 0.5f, 1, 0, 0, 0, 1}, {-1, 1, 0.5f, 1, 0, 0, 0, 1}, {0, 0, 0.5f, 1, 0, 0, 0, 1}};
      f.pass(
          t,
          {{front, f.vertices(ccw), 3}, {front, f.vertices(cw), 3}, {culled, f.vertices(cw2), 3}},
          {0, 1, 0, 1});
      return std::vector<Target>{{"color", t}};
    });
    add("topologies", oneStep(),
        "line rasterization (WebGPU leaves the line algorithm to the implementation)",
        [](Device& d) {
          Frame f(d);
          const uint32_t W = 32, H = 16;
          auto t = f.target(W, H, TextureFormat::RGBA8Unorm);
          auto points = f.pipeline(TextureFormat::RGBA8Unorm);
          points.primitive.topology = PrimitiveTopology::PointList;
          auto strip = f.pipeline(TextureFormat::RGBA8Unorm);
          strip.primitive.topology = PrimitiveTopology::TriangleStrip;
          f.pass(
              t,
              {{points,
                f.vertices({at(1.5f, 1.5f, W, H), at(5.5f, 3.5f, W, H), at(9.5f, 1.5f, W, H)}), 3},
               {strip,
                f.vertices({at(16, 8, W, H, 0, 1, 0), at(16, 16, W, H, 0, 1, 0),
                            at(24, 8, W, H, 0, 1, 0), at(24, 16, W, H, 0, 1, 0),
                            at(32, 8, W, H, 0, 1, 0)}),
                5}});
          return std::vector<Target>{{"color", t}};
        });
    add("instancing", exact(), "", [](Device& d) {
      Frame f(d);
      auto t = f.target(16, 4, TextureFormat::RGBA8Unorm);
      auto pd = f.pipeline(TextureFormat::RGBA8Unorm, "vs_color_instanced", "fs_color");
      VertexBufferLayout inst;
      inst.arrayStride = 16;
      inst.stepMode = VertexStepMode::Instance;
      inst.attributes = {{VertexFormat::Float32x4, 0, 2}};
      pd.vertex.buffers.push_back(inst);
      float offsets[] = {0, 0, 0, 0, 0.5f, 0, 0, 0, 1.0f, 0, 0, 0, 1.5f, 0, 0, 0};
      auto ob = f.buffer(offsets, sizeof offsets, BufferUsage::Vertex);
      auto vb = f.vertices(quad(-1, -1, -0.75f, 1, 0.5f, 1, 1, 0, 1));
      auto pipeline = d.createRenderPipeline(pd);
      auto enc = d.createCommandEncoder();
      RenderPassColorAttachment ca;
      ca.view = t->createView();
      ca.loadOp = LoadOp::Clear, ca.storeOp = StoreOp::Store;
      auto p = enc->beginRenderPass({"instanced", {ca}, {}});
      p->setPipeline(pipeline);
      p->setVertexBuffer(0, vb);
      p->setVertexBuffer(1, ob);
      p->draw(6, 3, 0, 1);
      p->end();
      d.queue().submit({enc->finish()});
      return std::vector<Target>{{"color", t}};
    });
    add("interpolation", oneStep(), "", [](Device& d) {
      Frame f(d);
      auto t = f.target(32, 32, TextureFormat::RGBA16Float);
      std::vector<V> v = {{-0.9f, -0.8f, 0.1f, 1, 0, 0.2f, 1, 1},
                          {3.6f, -2.4f, 1.0f, 4, 1, 0.5f, 0, 1},
                          {-0.5f, 1.6f, 0.5f, 2, 0.5f, 1, 0.3f, 1}};
      auto vb = f.vertices(v);
      auto t2 = f.target(32, 32, TextureFormat::RGBA16Float);
      auto t3 = f.target(32, 32, TextureFormat::RGBA16Float);
      f.pass(t, {{f.pipeline(TextureFormat::RGBA16Float), vb, 3}});
      f.pass(t2, {{f.pipeline(TextureFormat::RGBA16Float, "vs_color_linear", "fs_color_linear"), vb,
                   3}});
      f.pass(t3,
             {{f.pipeline(TextureFormat::RGBA16Float, "vs_color_flat", "fs_color_flat"), vb, 3}});
      return std::vector<Target>{{"perspective", t}, {"linear", t2}, {"flat", t3}};
    });
    add("discard-frag-depth", exact(), "", [](Device& d) {
      Frame f(d);
      auto t = f.target(16, 16, TextureFormat::RGBA8Unorm);
      auto dt = f.depth(16, 16);
      auto disc = f.pipeline(TextureFormat::RGBA8Unorm, "vs_color", "fs_discard");
      disc.depthStencil =
          DepthStencilState{TextureFormat::Depth32Float, true, CompareFunction::Always};
      auto fd = f.pipeline(TextureFormat::RGBA8Unorm, "vs_color", "fs_depth");
      fd.depthStencil =
          DepthStencilState{TextureFormat::Depth32Float, true, CompareFunction::Always};
      std::vector<V> grad = {{-1, -1, 0.5f, 1, 1, 0, 0, 0}, {1, -1, 0.5f, 1, 1, 0, 0, 1},
                             {1, 0, 0.5f, 1, 1, 0, 0, 1},   {-1, -1, 0.5f, 1, 1, 0, 0, 0},
                             {1, 0, 0.5f, 1, 1, 0, 0, 1},   {-1, 0, 0.5f, 1, 1, 0, 0, 0}};
      f.pass(t,
             {{disc, f.vertices(grad), 6},
              {fd, f.vertices(quad(-1, 0, 1, 1, 0.5f, 0, 1, 0, 0.75f)), 6}},
             {}, dt, 1.0f);
      return std::vector<Target>{{"color", t}, {"depth", dt}};
    });

    // The guide's workloads, through the sample scenes and the pass graph.
    const Tolerance frame = wholeFrameTolerance();
    auto workload = [&](std::string name, std::string scene, std::string effects,
                        std::string freedom) {
      c.push_back(
          {std::move(name), "workload", frame, std::move(freedom), [scene, effects](Device& d) {
             return sceneCase(d, scene, gWorkloadW, gWorkloadH, effects);
           }});
    };
    workload("pbr-spheres", "demo", "none", "derivative and transcendental precision");
    workload("pbr-tonemap", "demo", "tonemap", "derivative and transcendental precision");
    workload("post-chain", "post", "", "");
    workload("gbuffer-ssao", "ssao", "", "");
    workload("ssr", "reflections", "", "");
    return c;
  }();
  return cases;
}

} // namespace tessera::conformance
