#include "passes/screen_space_passes.hpp"

#include "shading/shaders/pbr.hpp"
#include "shading/shaders/screen_space.hpp"

#include <cstring>

namespace tessera {

ScreenSpacePasses::ScreenSpacePasses(Device& d) : device_(d), pipelines_(d) {
  ssao_ = d.createShaderModule(shaders::ssaoShaderModule());
  ssr_ = d.createShaderModule(shaders::ssrShaderModule());
}

std::shared_ptr<ShaderModule> ScreenSpacePasses::pbrModule(shaders::ShadingArithmetic a) {
  auto& m = pbr_[size_t(a)];
  if (!m) m = device_.createShaderModule(shaders::pbrShaderModule(a));
  return m;
}

std::shared_ptr<RenderPipeline> ScreenSpacePasses::deferredPipeline(TextureFormat format,
                                                                    shaders::ShadingArithmetic a) {
  auto& p = deferred_[{format, a}];
  if (p) return p;
  RenderPipelineDescriptor dd;
  dd.label = std::string("deferred lighting ") + std::string(toString(format));
  dd.vertex.module = pbrModule(a);
  dd.vertex.entryPoint = "vs_fullscreen";
  dd.fragment = FragmentState{dd.vertex.module, "fs_deferred", {{format}}};
  p = device_.createRenderPipeline(dd);
  // @group(1) is empty in fs_deferred's auto layout but must still be bound.
  if (!empty_) empty_ = device_.createBindGroup({"empty group", p->getBindGroupLayout(1), {}});
  return p;
}

namespace {
void copyMatrix(wgsl::mat4x4f& dst, const float* src) { std::memcpy(&dst, src, 64); }
} // namespace

void ScreenSpacePasses::addDeferred(FrameGraph& g, const GpuScene& scene, const FrameSettings& s,
                                    const AovRequest& aovs, ResourceId lit, FrameOutput& out) {
  const uint32_t w = s.width, h = s.height;
  const Effects& fx = s.effects;
  ResourceId normal = g.createTexture("gbuffer normal", {w, h, kGBufferNormal});
  ResourceId albedo = g.createTexture("gbuffer albedo", {w, h, kGBufferAlbedo});
  ResourceId material = g.createTexture("gbuffer material", {w, h, kGBufferMaterial});
  ResourceId emissive = g.createTexture("gbuffer emissive", {w, h, kGBufferEmissive});
  ResourceId depth = g.createTexture("depth", {w, h, TextureFormat::Depth32Float});
  if (aovs.normal) g.markOutput(normal), out.normalId = normal;
  if (aovs.albedo) g.markOutput(albedo), out.albedoId = albedo;
  if (aovs.depth) g.markOutput(depth), out.depthId = depth;

  auto& gbuffer = gbuffer_[size_t(s.arithmetic)];
  if (!gbuffer) {
    // Same layouts as the forward material pipeline, so the scene's bind groups serve both.
    RenderPipelineDescriptor pd;
    pd.label = "gbuffer";
    pd.vertex.module = pbrModule(s.arithmetic);
    pd.vertex.entryPoint = "vs_main";
    pd.vertex.buffers = {sceneVertexLayout()};
    pd.primitive.cullMode = CullMode::Back;
    pd.depthStencil = DepthStencilState{TextureFormat::Depth32Float, true, CompareFunction::Less};
    pd.fragment =
        FragmentState{pd.vertex.module,
                      "fs_gbuffer",
                      {{kGBufferNormal}, {kGBufferAlbedo}, {kGBufferMaterial}, {kGBufferEmissive}}};
    if (!scene.draws.empty()) {
      pd.layout = device_.createPipelineLayout(
          {"gbuffer", {scene.draws[0].material->layoutRef(), scene.draws[0].object->layoutRef()}});
    }
    gbuffer = device_.createRenderPipeline(pd);
  }

  g.addPass(
      "gbuffer",
      [&](PassBuilder& b) {
        b.write(normal), b.write(albedo), b.write(material), b.write(emissive), b.write(depth);
      },
      [pipeline = gbuffer, &scene, normal, albedo, material, emissive,
       depth](const PassResources& r) {
        auto enc = r.device().createCommandEncoder({"gbuffer"});
        RenderPassDescriptor rp{"gbuffer", {}, {}};
        for (ResourceId id : {normal, albedo, material, emissive}) {
          RenderPassColorAttachment ca;
          ca.view = r.view(id);
          ca.loadOp = LoadOp::Clear, ca.storeOp = StoreOp::Store;
          rp.colorAttachments.push_back(ca);
        }
        rp.depthStencilAttachment = clearedDepth(r.view(depth));
        auto pass = enc->beginRenderPass(rp);
        pass->setPipeline(pipeline);
        drawScene(*pass, scene);
        pass->end();
        r.device().queue().submit({enc->finish()});
      });

  ResourceId ao = ~ResourceId(0);
  if (fx.ssao) {
    shaders::SsaoUniforms u{};
    copyMatrix(u.projection, scene.projection);
    copyMatrix(u.inverseProjection, scene.inverseProjection);
    auto kernel = shaders::ssaoKernel(s.ssao.samples);
    std::copy(kernel.begin(), kernel.end(), u.kernel);
    u.radius = s.ssao.radius, u.bias = s.ssao.bias;
    u.sampleCount = std::min(s.ssao.samples, shaders::kMaxSsaoSamples);
    u.blurRadius = s.ssao.blurRadius;
    u.width = float(w), u.height = float(h);
    ResourceId raw = g.createTexture("ssao raw", {w, h, kAoFormat});
    ao = g.createTexture("ssao", {w, h, kAoFormat});
    pipelines_.add(
        g,
        {"ssao", ssao_, "fs_ssao", {{0, depth}, {1, normal}}, uniformBytes(u), 2, raw, kAoFormat});
    pipelines_.add(g, {"ssao blur",
                       ssao_,
                       "fs_ssao_blur",
                       {{0, depth}, {3, raw}},
                       uniformBytes(u),
                       2,
                       ao,
                       kAoFormat});
    if (aovs.ao) g.markOutput(ao), out.aoId = ao;
  }

  ResourceId litTarget =
      fx.ssr ? g.createTexture("lit (before ssr)", {w, h, TextureFormat::RGBA16Float}) : lit;
  auto deferred = deferredPipeline(
      litTarget == out.colorId ? s.outputFormat : TextureFormat::RGBA16Float, s.arithmetic);
  shaders::DeferredUniforms du{};
  {
    // inverse(viewProj) and inverse(view) from the frame's matrices (computed by the scene).
    std::memcpy(&du.invViewProj, scene.inverseViewProj, 64);
    std::memcpy(&du.invView, scene.inverseView, 64);
    du.width = float(w), du.height = float(h), du.useAo = fx.ssao ? 1.0f : 0.0f;
  }
  g.addPass(
      "deferred lighting",
      [&](PassBuilder& b) {
        b.read(normal), b.read(albedo), b.read(material), b.read(emissive), b.read(depth);
        if (fx.ssao) b.read(ao);
        b.write(litTarget);
      },
      [this, deferred, &scene, du, normal, albedo, material, emissive, depth, ao,
       litTarget](const PassResources& r) {
        Device& dev = r.device();
        auto buf = dev.createBuffer(
            {"deferred uniforms", sizeof du, BufferUsage::Uniform | BufferUsage::CopyDst});
        dev.queue().writeBuffer(*buf, 0, &du, sizeof du);
        auto g0 = dev.createBindGroup(
            {"deferred frame", deferred->getBindGroupLayout(0), {{0, scene.frameUniforms}}});
        std::vector<BindGroupEntry> e;
        uint32_t b = 0;
        for (ResourceId id : {normal, albedo, material, emissive, depth}) {
          BindGroupEntry x;
          x.binding = b++;
          x.textureView = r.view(id);
          e.push_back(x);
        }
        BindGroupEntry aoEntry;
        aoEntry.binding = 5;
        // Without SSAO the shader ignores binding 5 (useAo = 0); the material texture fills it.
        aoEntry.textureView = ao != ~ResourceId(0) ? r.view(ao) : r.view(material);
        e.push_back(aoEntry);
        BindGroupEntry ub;
        ub.binding = 6;
        ub.buffer = buf;
        e.push_back(ub);
        auto g2 = dev.createBindGroup({"deferred gbuffer", deferred->getBindGroupLayout(2), e});
        auto enc = dev.createCommandEncoder({"deferred lighting"});
        RenderPassColorAttachment ca;
        ca.view = r.view(litTarget);
        ca.loadOp = LoadOp::Clear, ca.storeOp = StoreOp::Store;
        ca.clearValue = Color{0, 0, 0, 1};
        auto pass = enc->beginRenderPass({"deferred lighting", {ca}, {}});
        pass->setPipeline(deferred);
        pass->setBindGroup(0, g0);
        pass->setBindGroup(1, empty_);
        pass->setBindGroup(2, g2);
        pass->draw(3);
        pass->end();
        dev.queue().submit({enc->finish()});
      });

  if (fx.ssr) {
    shaders::SsrUniforms u{};
    copyMatrix(u.projection, scene.projection);
    copyMatrix(u.inverseProjection, scene.inverseProjection);
    u.steps = s.ssr.steps, u.thickness = s.ssr.thickness, u.maxDistance = s.ssr.maxDistance;
    u.width = float(w), u.height = float(h);
    pipelines_.add(g, {"ssr",
                       ssr_,
                       "fs_ssr",
                       {{0, litTarget}, {1, depth}, {2, normal}, {3, material}},
                       uniformBytes(u),
                       4,
                       lit,
                       TextureFormat::RGBA16Float});
  }
}

} // namespace tessera
