#include "passes/frame_renderer.hpp"

#include "passes/post_passes.hpp"
#include "passes/screen_space_passes.hpp"
#include "shading/shaders/pbr.hpp"

#include <fmt/format.h>

namespace tessera {

struct FrameRenderer::Impl {
  Device& device;
  std::shared_ptr<BindGroupLayout> materialLayout, objectLayout;
  std::shared_ptr<PipelineLayout> pbrLayout;
  std::map<std::tuple<TextureFormat, uint32_t, shaders::ShadingArithmetic>,
           std::shared_ptr<RenderPipeline>>
      pbrPipelines;
  PostPasses post;
  ScreenSpacePasses screenSpace;
  TexturePool pool; // transient targets reused from frame to frame

  explicit Impl(Device& d) : device(d), post(d), screenSpace(d) {
    using E = BindGroupLayoutEntry;
    auto buffer = [](uint32_t b, uint32_t vis, uint64_t size) {
      E e;
      e.binding = b, e.visibility = vis, e.kind = E::Kind::Buffer, e.buffer.minBindingSize = size;
      return e;
    };
    auto texture = [](uint32_t b) {
      E e;
      e.binding = b, e.visibility = ShaderStage::Fragment, e.kind = E::Kind::Texture;
      return e;
    };
    E samp;
    samp.binding = 5, samp.visibility = ShaderStage::Fragment, samp.kind = E::Kind::Sampler;
    materialLayout = d.createBindGroupLayout(
        {"pbr material",
         {buffer(0, ShaderStage::Vertex | ShaderStage::Fragment, sizeof(shaders::FrameUniforms)),
          buffer(1, ShaderStage::Fragment, sizeof(shaders::MaterialUniforms)), texture(2),
          texture(3), texture(4), samp}});
    objectLayout = d.createBindGroupLayout(
        {"pbr object", {buffer(0, ShaderStage::Vertex, sizeof(shaders::ObjectUniforms))}});
    pbrLayout = d.createPipelineLayout({"pbr", {materialLayout, objectLayout}});
  }

  std::shared_ptr<ShaderModule> pbrModule(shaders::ShadingArithmetic a) {
    return screenSpace.pbrModule(a);
  }

  std::shared_ptr<RenderPipeline> pbrPipeline(TextureFormat color, uint32_t samples,
                                              shaders::ShadingArithmetic a) {
    auto key = std::make_tuple(color, samples, a);
    auto it = pbrPipelines.find(key);
    if (it != pbrPipelines.end()) return it->second;
    RenderPipelineDescriptor pd;
    pd.label = fmt::format(
        "pbr forward {} x{}{}", toString(color), samples,
        a == shaders::ShadingArithmetic::Exact ? "" : fmt::format(" ({})", shaders::toString(a)));
    pd.layout = pbrLayout;
    pd.vertex.module = pbrModule(a);
    pd.vertex.entryPoint = "vs_main";
    pd.vertex.buffers = {sceneVertexLayout()};
    pd.primitive.cullMode = CullMode::Back;
    pd.depthStencil = DepthStencilState{TextureFormat::Depth32Float, true, CompareFunction::Less};
    pd.multisample.count = samples;
    pd.fragment = FragmentState{pd.vertex.module, "fs_main", {{color}}};
    return pbrPipelines[key] = device.createRenderPipeline(pd);
  }
};

FrameRenderer::FrameRenderer(Device& device) : impl_(std::make_unique<Impl>(device)) {}
FrameRenderer::~FrameRenderer() = default;
const std::shared_ptr<BindGroupLayout>& FrameRenderer::materialLayout() const {
  return impl_->materialLayout;
}
const std::shared_ptr<BindGroupLayout>& FrameRenderer::objectLayout() const {
  return impl_->objectLayout;
}

void FrameRenderer::build(FrameGraph& g, const GpuScene& scene, const FrameSettings& s,
                          const AovRequest& aovs, FrameOutput& out) {
  Impl& m = *impl_;
  const Effects& fx = s.effects;
  const uint32_t w = s.width, h = s.height;
  // The G-buffer exists only when a screen-space effect or a G-buffer AOV asks for it.
  const bool screenSpace = fx.ssao || fx.ssr || aovs.normal || aovs.albedo;
  const bool post = fx.post();
  // The lit image goes straight to the output when nothing follows it.
  const bool litIsOutput = !post && !fx.ssr;
  const TextureFormat hdr = TextureFormat::RGBA16Float;

  ResourceId output = g.createTexture("output", {w, h, s.outputFormat});
  g.markOutput(output);
  out.colorId = output;
  ResourceId lit = litIsOutput ? output : g.createTexture("lit", {w, h, hdr});

  if (!screenSpace) {
    // Forward: PBR straight into the lit target (multisampled + resolve when MSAA is on).
    ResourceId msColor =
        s.msaa > 1 ? g.createTexture("lit msaa", {w, h, litIsOutput ? s.outputFormat : hdr, s.msaa})
                   : 0;
    ResourceId depth = g.createTexture("depth", {w, h, TextureFormat::Depth32Float, s.msaa});
    TextureFormat litFormat = litIsOutput ? s.outputFormat : hdr;
    g.addPass(
        "forward pbr",
        [&](PassBuilder& b) {
          b.write(lit);
          b.write(depth);
          if (s.msaa > 1) b.write(msColor);
        },
        [&m, &scene, lit, depth, msColor, samples = s.msaa, litFormat,
         arithmetic = s.arithmetic](const PassResources& r) {
          auto pipeline = m.pbrPipeline(litFormat, samples, arithmetic);
          auto enc = r.device().createCommandEncoder({"forward pbr"});
          RenderPassDescriptor rp{"forward pbr", {}, {}};
          RenderPassColorAttachment ca;
          ca.view = samples > 1 ? r.view(msColor) : r.view(lit);
          if (samples > 1) ca.resolveTarget = r.view(lit);
          ca.loadOp = LoadOp::Clear, ca.storeOp = samples > 1 ? StoreOp::Discard : StoreOp::Store;
          ca.clearValue = Color{0, 0, 0, 1};
          rp.colorAttachments.push_back(ca);
          rp.depthStencilAttachment = clearedDepth(r.view(depth));
          auto pass = enc->beginRenderPass(rp);
          pass->setPipeline(pipeline);
          drawScene(*pass, scene);
          pass->end();
          r.device().queue().submit({enc->finish()});
        });
    if (aovs.depth && s.msaa == 1) {
      g.markOutput(depth); // the depth AOV reads the forward depth buffer after the graph runs
      out.depthId = depth;
    }
  } else {
    m.screenSpace.addDeferred(g, scene, s, aovs, lit, out);
  }
  const size_t firstPost = g.passCount();
  m.post.addChain(g, s, litIsOutput ? ResourceId(~0u) : lit, output);
  for (size_t i = firstPost; i < g.passCount(); ++i) out.postPasses.push_back(g.passName(i));
  g.compile();
  out.explain = g.explain();
}

FrameOutput FrameRenderer::render(const GpuScene& scene, const FrameSettings& s,
                                  const AovRequest& aovs) {
  FrameGraph g;
  FrameOutput out;
  build(g, scene, s, aovs, out);
  if (progress_) g.setProgress(progress_);
  g.execute(impl_->device, &impl_->pool);
  for (auto& p : g.compiledPasses())
    if (!p.culled) out.passesRun.push_back(p.name);
  out.passTimesMs = g.passTimesMs();
  out.passWork = g.passWork();
  out.peakTransientBytes = g.peakTransientBytes();
  auto get = [&](ResourceId id) { return id == FrameOutput::kNone ? nullptr : g.texture(id); };
  out.color = get(out.colorId);
  out.depth = get(out.depthId);
  out.normal = get(out.normalId);
  out.albedo = get(out.albedoId);
  out.ao = get(out.aoId);
  return out;
}

} // namespace tessera
