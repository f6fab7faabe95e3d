#include "passes/frame_graph.hpp"

#include "raster/rasterizer.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fmt/format.h>
#include <map>
#include <stdexcept>

namespace tessera {

uint64_t textureBytes(const GraphTextureDesc& d) {
  uint64_t total = 0;
  for (uint32_t l = 0; l < d.mipLevelCount; ++l)
    total += uint64_t(std::max(1u, d.width >> l)) * std::max(1u, d.height >> l) *
             formatInfo(d.format).bytesPerTexel;
  return total * d.sampleCount;
}

const std::shared_ptr<Texture>& PassResources::texture(ResourceId id) const {
  const auto& r = graph_->resources_.at(id);
  if (!r.texture)
    throw std::logic_error("frame graph: resource '" + r.name + "' is not live in this pass");
  return r.texture;
}

ResourceId PassBuilder::read(ResourceId id) {
  graph_->passes_[pass_].reads.push_back(id);
  return id;
}
ResourceId PassBuilder::write(ResourceId id) {
  auto& r = graph_->resources_.at(id);
  if (r.writer >= 0 && r.writer != int(pass_))
    throw std::logic_error(
        fmt::format("frame graph: '{}' is written by '{}' and '{}'; give each write its own "
                    "resource (ping-pong)",
                    r.name, graph_->passes_[r.writer].name, graph_->passes_[pass_].name));
  r.writer = int(pass_);
  graph_->passes_[pass_].writes.push_back(id);
  return id;
}

ResourceId FrameGraph::createTexture(std::string name, const GraphTextureDesc& desc) {
  resources_.push_back({std::move(name), desc, nullptr, nullptr});
  return ResourceId(resources_.size() - 1);
}

ResourceId FrameGraph::importTexture(std::string name, std::shared_ptr<Texture> texture) {
  GraphTextureDesc d{texture->width(), texture->height(), texture->format(), texture->sampleCount(),
                     texture->mipLevelCount()};
  resources_.push_back({std::move(name), d, std::move(texture), nullptr});
  return ResourceId(resources_.size() - 1);
}

void FrameGraph::markOutput(ResourceId id) { resources_.at(id).output = true; }

void FrameGraph::addPass(std::string name, const std::function<void(PassBuilder&)>& setup,
                         std::function<void(const PassResources&)> execute) {
  passes_.push_back({std::move(name), {}, {}, std::move(execute)});
  PassBuilder b;
  b.graph_ = this;
  b.pass_ = uint32_t(passes_.size() - 1);
  setup(b);
}

void FrameGraph::compile() {
  // Reference counts: a pass counts the resources it writes; a resource counts the passes that
  // read it (plus one if it is an output). Unreferenced resources release their writer.
  for (auto& p : passes_) p.refCount = uint32_t(p.writes.size());
  for (auto& r : resources_) r.refCount = r.output ? 1 : 0;
  for (auto& p : passes_)
    for (ResourceId id : p.reads) resources_[id].refCount++;
  std::vector<ResourceId> stack;
  for (ResourceId i = 0; i < resources_.size(); ++i)
    if (resources_[i].refCount == 0) stack.push_back(i);
  while (!stack.empty()) {
    ResourceId id = stack.back();
    stack.pop_back();
    int w = resources_[id].writer;
    if (w < 0) continue;
    Pass& p = passes_[w];
    if (p.refCount == 0 || --p.refCount > 0) continue;
    for (ResourceId rid : p.reads)
      if (resources_[rid].refCount > 0 && --resources_[rid].refCount == 0) stack.push_back(rid);
  }
  compiled_.clear();
  for (auto& r : resources_) r.firstUse = r.lastUse = -1;
  for (size_t i = 0; i < passes_.size(); ++i) {
    Pass& p = passes_[i];
    p.culled = p.refCount == 0;
    compiled_.push_back({p.name, p.culled});
    if (p.culled) continue;
    auto touch = [&](ResourceId id) {
      auto& r = resources_[id];
      if (r.firstUse < 0) r.firstUse = int(i);
      r.lastUse = int(i);
    };
    for (ResourceId id : p.writes) touch(id);
    for (ResourceId id : p.reads) touch(id);
  }
  // Peak transient memory with the pool's reuse: simulate allocation in pass order.
  std::vector<std::pair<GraphTextureDesc, bool>> pool; // desc, in use
  uint64_t live = 0;
  peakBytes_ = 0;
  std::vector<int> slot(resources_.size(), -1);
  for (size_t i = 0; i < passes_.size(); ++i) {
    for (ResourceId id = 0; id < resources_.size(); ++id) {
      auto& r = resources_[id];
      if (r.imported || r.firstUse != int(i)) continue;
      int found = -1;
      for (size_t k = 0; k < pool.size(); ++k)
        if (!pool[k].second && pool[k].first == r.desc) found = int(k);
      if (found < 0) {
        pool.push_back({r.desc, true});
        found = int(pool.size() - 1);
        live += textureBytes(r.desc);
      }
      pool[found].second = true;
      slot[id] = found;
    }
    peakBytes_ = std::max(peakBytes_, live);
    for (ResourceId id = 0; id < resources_.size(); ++id)
      if (slot[id] >= 0 && resources_[id].lastUse == int(i) && !resources_[id].output)
        pool[slot[id]].second = false;
  }
  compiled_flag_ = true;
}

void FrameGraph::execute(Device& device, TexturePool* external) {
  if (!compiled_flag_) compile();
  TexturePool local;
  TexturePool& tp = external ? *external : local;
  for (auto& e : tp.entries) e.inUse = false;
  auto& pool = tp.entries;
  passTimes_.clear(), passWork_.clear();
  TileRasterizer* rasterizer = rasterizerOf(device);
  PassResources res;
  res.device_ = &device;
  res.graph_ = this;
  size_t kept = 0, done = 0;
  for (auto& p : passes_) kept += !p.culled;
  for (size_t i = 0; i < passes_.size(); ++i) {
    Pass& p = passes_[i];
    if (p.culled) continue;
    if (progress_) progress_(done++, kept, p.name);
    for (auto& r : resources_) {
      if (r.firstUse != int(i)) continue;
      if (r.imported) {
        r.texture = r.imported;
        continue;
      }
      TexturePool::Entry* e = nullptr;
      for (auto& pe : pool)
        if (pe.available() && pe.desc == r.desc) e = &pe;
      if (!e) {
        TextureDescriptor td;
        td.label = r.name;
        td.size = {r.desc.width, r.desc.height, 1};
        td.format = r.desc.format;
        td.sampleCount = r.desc.sampleCount;
        td.mipLevelCount = r.desc.mipLevelCount;
        td.usage = TextureUsage::RenderAttachment | TextureUsage::CopySrc |
                   (r.desc.sampleCount == 1 ? TextureUsage::TextureBinding : 0u);
        pool.push_back({r.desc, device.createTexture(td), false});
        e = &pool.back();
      }
      e->inUse = true;
      e->output = r.output; // the caller keeps outputs: reusable once it lets go
      r.texture = e->texture;
    }
    const FragmentWork workBefore = rasterizer ? rasterizer->stats().fragments : FragmentWork{};
    auto t0 = std::chrono::steady_clock::now();
    p.execute(res);
    passTimes_.push_back(
        {p.name,
         std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()});
    passWork_.push_back(rasterizer ? rasterizer->stats().fragments - workBefore : FragmentWork{});
    for (auto& r : resources_) {
      if (r.lastUse != int(i) || r.imported || r.output) continue;
      for (auto& pe : pool)
        if (pe.texture == r.texture) pe.inUse = false;
      r.texture.reset();
    }
  }
}

bool FrameGraph::passKept(const std::string& name) const {
  for (auto& c : compiled_)
    if (c.name == name) return !c.culled;
  return false;
}
bool FrameGraph::hasPass(const std::string& name) const {
  for (auto& p : passes_)
    if (p.name == name) return true;
  return false;
}
bool FrameGraph::resourceUsed(const std::string& name) const {
  for (auto& r : resources_)
    if (r.name == name) return r.firstUse >= 0;
  return false;
}

std::string FrameGraph::explain() const {
  std::string s = "passes (in execution order):\n";
  for (size_t i = 0; i < passes_.size(); ++i) {
    const Pass& p = passes_[i];
    std::string reads, writes;
    for (auto id : p.reads) reads += (reads.empty() ? "" : ", ") + resources_[id].name;
    for (auto id : p.writes) writes += (writes.empty() ? "" : ", ") + resources_[id].name;
    s += fmt::format("  {:2} {:<18} {:<7} reads [{}] writes [{}]\n", i, p.name,
                     p.culled ? "CULLED" : "kept", reads, writes);
  }
  s += "resources:\n";
  for (const auto& r : resources_) {
    std::string life =
        r.firstUse < 0 ? "unused" : fmt::format("passes {}..{}", r.firstUse, r.lastUse);
    s += fmt::format("  {:<18} {}x{} {}{} {:>9.2f} MiB  {}{}\n", r.name, r.desc.width,
                     r.desc.height, toString(r.desc.format),
                     r.desc.sampleCount > 1 ? fmt::format(" x{}", r.desc.sampleCount) : "",
                     double(textureBytes(r.desc)) / (1 << 20), life,
                     r.imported ? " (imported)" : (r.output ? " (output)" : " (transient)"));
  }
  s += fmt::format("peak transient memory: {:.2f} MiB\n", double(peakBytes_) / (1 << 20));
  return s;
}

} // namespace tessera
