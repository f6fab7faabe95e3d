// The shared full-screen vertex entry point (vs_fullscreen in every post WGSL file) and the
// reflection of a post fragment entry point.
#pragma once
#include "core/shader.hpp"

namespace tessera::shaders {

EntryPoint fullscreenVertexEntry();
// Bindings: 0 texture, 1 filtering sampler, 2 uniforms (if uniformSize > 0), extra textures.
EntryPoint postFragmentEntry(EntryPoint e, uint64_t uniformSize,
                             std::vector<uint32_t> extraTextures = {});
// A post entry point that reads its input with textureLoad at its own pixel (tone map, grade):
// bindings 0 texture and 2 uniforms (no sampler), no inter-stage input.
EntryPoint pixelLoadFragmentEntry(EntryPoint e, uint64_t uniformSize);

} // namespace tessera::shaders
