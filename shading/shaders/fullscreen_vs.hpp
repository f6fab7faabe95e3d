// The shared full-screen vertex entry point (vs_fullscreen in every post WGSL file) and the
// reflection of a post fragment entry point.
#pragma once
#include "core/shader.hpp"
#include "shading/texture_builtins.hpp"

namespace tessera::shaders {

EntryPoint fullscreenVertexEntry();
// Bindings: 0 texture, 1 filtering sampler, 2 uniforms (if uniformSize > 0), extra textures.
EntryPoint postFragmentEntry(EntryPoint e, uint64_t uniformSize,
                             std::vector<uint32_t> extraTextures = {});
// A post entry point that reads its input with textureLoad at its own pixel (tone map, grade):
// bindings 0 texture and 2 uniforms (no sampler), no inter-stage input.
EntryPoint pixelLoadFragmentEntry(EntryPoint e, uint64_t uniformSize);
// What such an entry point reads: textureLoad(inputTex, vec2i(clip.xy), 0), binding 0 at each
// lane's own pixel (vec2i truncates the pixel centre x + 0.5, textureLoad floors it: the same
// for these non-negative values).
template <int N>
wgsl::Vec4<F32<N>> inputAtPixel(const FragmentInvocation<N>& f) {
  return wgsl::textureLoad(f.bindings->texture(0, 0), f.position[0], f.position[1]);
}

} // namespace tessera::shaders
