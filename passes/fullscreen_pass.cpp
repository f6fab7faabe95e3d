#include "passes/fullscreen_pass.hpp"

#include <fmt/format.h>

namespace tessera {

std::shared_ptr<RenderPipeline>
FullscreenPipelines::get(const std::shared_ptr<ShaderModule>& module, const std::string& entry,
                         TextureFormat format, const std::optional<BlendState>& blend) {
  std::string key =
      fmt::format("{}/{}/{}/{}", module->label(), entry, toString(format), blend.has_value());
  auto it = cache_.find(key);
  if (it != cache_.end()) return it->second;
  RenderPipelineDescriptor pd;
  pd.label = module->label() + " " + entry;
  pd.vertex.module = module;
  pd.vertex.entryPoint = "vs_fullscreen";
  ColorTargetState target{format};
  target.blend = blend;
  pd.fragment = FragmentState{module, entry, {target}};
  return cache_[key] = device_.createRenderPipeline(pd);
}

std::shared_ptr<Sampler> FullscreenPipelines::linearClamp() {
  if (!linear_) {
    SamplerDescriptor d;
    d.label = "post linear clamp";
    d.magFilter = d.minFilter = FilterMode::Linear;
    linear_ = device_.createSampler(d);
  }
  return linear_;
}
std::shared_ptr<Sampler> FullscreenPipelines::nearestClamp() {
  if (!nearest_) nearest_ = device_.createSampler({"post nearest clamp"});
  return nearest_;
}

void FullscreenPipelines::add(FrameGraph& g, FullscreenPassDesc desc) {
  auto pipeline = get(desc.module, desc.fragmentEntry, desc.outputFormat, desc.blend);
  g.addPass(
      desc.name,
      [&](PassBuilder& b) {
        for (auto& bd : desc.bindings)
          if (!bd.sampler) b.read(bd.texture);
        b.write(desc.output);
      },
      [pipeline, desc](const PassResources& r) {
        Device& dev = r.device();
        std::vector<BindGroupEntry> entries;
        for (auto& bd : desc.bindings) {
          BindGroupEntry e;
          e.binding = bd.binding;
          if (bd.sampler)
            e.sampler = bd.sampler;
          else
            e.textureView = r.view(bd.texture);
          entries.push_back(e);
        }
        if (!desc.uniforms.empty()) {
          auto buf =
              dev.createBuffer({desc.name + " uniforms", (desc.uniforms.size() + 15) / 16 * 16,
                                BufferUsage::Uniform | BufferUsage::CopyDst});
          std::vector<std::byte> padded(buf->size());
          std::memcpy(padded.data(), desc.uniforms.data(), desc.uniforms.size());
          dev.queue().writeBuffer(*buf, 0, padded.data(), padded.size());
          BindGroupEntry e;
          e.binding = desc.uniformBinding;
          e.buffer = buf;
          entries.push_back(e);
        }
        auto group = dev.createBindGroup({desc.name, pipeline->getBindGroupLayout(0), entries});
        auto enc = dev.createCommandEncoder({desc.name});
        RenderPassColorAttachment ca;
        ca.view = r.view(desc.output);
        ca.loadOp = desc.loadOutput ? LoadOp::Load : LoadOp::Clear;
        ca.storeOp = StoreOp::Store;
        auto pass = enc->beginRenderPass({desc.name, {ca}, {}});
        pass->setPipeline(pipeline);
        pass->setBindGroup(0, group);
        pass->draw(3);
        pass->end();
        dev.queue().submit({enc->finish()});
      });
}

} // namespace tessera
